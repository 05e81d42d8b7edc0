//! rosbag2 directories with MCAP storage, written without ROS: a `<name>_0.mcap` file (the
//! `ros2` profile, `ros2msg` schemas with the full concatenated definitions, CDR messages,
//! channel metadata `offered_qos_profiles` and `topic_type_hash`) and a `metadata.yaml` in the
//! rosbag2 version-9 layout (Jazzy).
//!
//! A bag is written into a hidden sibling directory and renamed into place by
//! [`BagWriter::finish`]; on any error (or a drop without `finish`) the partial directory is
//! removed, so no incomplete bag ever looks complete.

pub mod gait;
mod metadata;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::ros::{RosMessage, cdr, msgdef};

pub use crate::ros::qos::{Durability, History, Qos, Reliability};

/// Bag-writing failures; each names the path and what to do.
#[derive(Debug, thiserror::Error)]
pub enum BagError {
    /// The output directory exists already.
    #[error("{0} exists already: choose a new bag directory or remove the old one")]
    Exists(PathBuf),
    /// The output's parent directory does not exist.
    #[error("the parent directory of {0} does not exist: create it first")]
    NoParent(PathBuf),
    /// A file-system error.
    #[error("writing the bag {path}: {source} (no bag was left behind)")]
    Io {
        /// The bag directory.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// An MCAP-level error (usually an I/O error underneath).
    #[error("writing the MCAP file of {path}: {source} (no bag was left behind)")]
    Mcap {
        /// The bag directory.
        path: PathBuf,
        /// The MCAP writer's error.
        source: mcap::McapError,
    },
    /// A message that has no CDR form or no known definition.
    #[error("encoding a {type_name} message: {reason}")]
    Encode {
        /// The ROS type.
        type_name: &'static str,
        /// Why.
        reason: String,
    },
    /// A topic id that this writer did not hand out, or of another type.
    #[error("topic {0} was not added to this bag with this type")]
    UnknownTopic(usize),
}

/// A topic added with [`BagWriter::add_topic`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Topic {
    index: usize,
    channel: u16,
}

struct TopicInfo {
    name: String,
    type_name: &'static str,
    type_hash: String,
    qos: Vec<Qos>,
    count: u64,
    sequence: u32,
}

/// The MCAP file's sink: a buffered file that can be told to fail after a byte budget (tests of
/// the disk-full path).
struct Sink {
    file: BufWriter<File>,
    written: u64,
    limit: Option<u64>,
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if let Some(limit) = self.limit
            && self.written + buf.len() as u64 > limit
        {
            return Err(std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                "no space left on device (byte limit)",
            ));
        }
        let n = self.file.write(buf)?;
        self.written += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Seek for Sink {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.file.seek(pos)
    }
}

/// Options of a bag.
#[derive(Clone, Debug)]
pub struct BagOptions {
    /// `ros_distro` written into the metadata.
    pub ros_distro: String,
    /// Fail with "no space left" after this many MCAP bytes (to test the disk-full path).
    #[doc(hidden)]
    pub byte_limit: Option<u64>,
}

impl Default for BagOptions {
    fn default() -> Self {
        Self {
            ros_distro: if cfg!(feature = "humble") {
                "humble".into()
            } else {
                "jazzy".into()
            },
            byte_limit: None,
        }
    }
}

/// Writes one rosbag2 directory (one MCAP file).
pub struct BagWriter {
    dir: PathBuf,
    partial: PathBuf,
    file_name: String,
    mcap: Option<mcap::Writer<Sink>>,
    topics: Vec<TopicInfo>,
    schemas: BTreeMap<&'static str, u16>,
    start_ns: Option<u64>,
    end_ns: u64,
    options: BagOptions,
    done: bool,
    buf: Vec<u8>,
}

impl BagWriter {
    /// Starts a bag at `dir`, which must not exist (its parent must).
    pub fn create(dir: &Path, options: BagOptions) -> Result<Self, BagError> {
        if dir.exists() || dir.symlink_metadata().is_ok() {
            return Err(BagError::Exists(dir.to_path_buf()));
        }
        let name = dir
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| !n.is_empty() && *n != "." && *n != "..")
            .ok_or_else(|| BagError::NoParent(dir.to_path_buf()))?
            .to_owned();
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !parent.is_dir() {
            return Err(BagError::NoParent(dir.to_path_buf()));
        }
        let partial = parent.join(format!(".{name}.partial-{}", std::process::id()));
        let io = |source| BagError::Io {
            path: dir.to_path_buf(),
            source,
        };
        if partial.exists() {
            std::fs::remove_dir_all(&partial).map_err(io)?;
        }
        std::fs::create_dir(&partial).map_err(io)?;
        let file_name = format!("{name}_0.mcap");
        // From here on, Drop removes `partial` on failure.
        let mut w = Self {
            dir: dir.to_path_buf(),
            partial,
            file_name,
            mcap: None,
            topics: Vec::new(),
            schemas: BTreeMap::new(),
            start_ns: None,
            end_ns: 0,
            options,
            done: false,
            buf: Vec::with_capacity(1024),
        };
        let file = File::create(w.partial.join(&w.file_name)).map_err(io)?;
        let sink = Sink {
            file: BufWriter::with_capacity(1 << 20, file),
            written: 0,
            limit: w.options.byte_limit,
        };
        let mcap = mcap::WriteOptions::new()
            .profile("ros2")
            .library(format!("quartic_gait {}", env!("CARGO_PKG_VERSION")))
            .compression(None)
            .create(sink)
            .map_err(|source| w.mcap_error(source))?;
        w.mcap = Some(mcap);
        Ok(w)
    }

    fn mcap_error(&self, source: mcap::McapError) -> BagError {
        match source {
            mcap::McapError::Io(source) => BagError::Io {
                path: self.dir.clone(),
                source,
            },
            source => BagError::Mcap {
                path: self.dir.clone(),
                source,
            },
        }
    }

    fn writer(&mut self) -> Result<&mut mcap::Writer<Sink>, BagError> {
        self.mcap.as_mut().ok_or_else(|| BagError::Io {
            path: self.dir.clone(),
            source: std::io::Error::other("the bag is already finished"),
        })
    }

    /// Adds topic `name` (absolute, e.g. `/leg_force`) of type `T` offered with `qos`.
    pub fn add_topic<T: RosMessage>(&mut self, name: &str, qos: Qos) -> Result<Topic, BagError> {
        let encode = |reason: String| BagError::Encode {
            type_name: T::TYPE_NAME,
            reason,
        };
        let type_hash = T::type_hash().map_err(|e| encode(e.to_string()))?;
        let schema = match self.schemas.get(T::TYPE_NAME) {
            Some(id) => *id,
            None => {
                let text = msgdef::concatenated(T::TYPE_NAME).map_err(|e| encode(e.to_string()))?;
                let id = self
                    .writer()?
                    .add_schema(T::TYPE_NAME, "ros2msg", text.as_bytes())
                    .map_err(|e| self.mcap_error(e))?;
                self.schemas.insert(T::TYPE_NAME, id);
                id
            }
        };
        let mut meta = BTreeMap::new();
        meta.insert(
            "offered_qos_profiles".to_owned(),
            metadata::qos_yaml_string(std::slice::from_ref(&qos)),
        );
        meta.insert("topic_type_hash".to_owned(), type_hash.clone());
        let channel = self
            .writer()?
            .add_channel(schema, name, "cdr", &meta)
            .map_err(|e| self.mcap_error(e))?;
        self.topics.push(TopicInfo {
            name: name.to_owned(),
            type_name: T::TYPE_NAME,
            type_hash,
            qos: vec![qos],
            count: 0,
            sequence: 0,
        });
        Ok(Topic {
            index: self.topics.len() - 1,
            channel,
        })
    }

    /// Writes `msg` on `topic` at `time_ns` (log and publish time, nanoseconds).
    pub fn write<T: RosMessage>(
        &mut self,
        topic: Topic,
        time_ns: u64,
        msg: &T,
    ) -> Result<(), BagError> {
        match self.topics.get(topic.index) {
            Some(t) if t.type_name == T::TYPE_NAME => {}
            _ => return Err(BagError::UnknownTopic(topic.index)),
        }
        let mut buf = std::mem::take(&mut self.buf);
        cdr::serialize_into(&mut buf, msg).map_err(|e| BagError::Encode {
            type_name: T::TYPE_NAME,
            reason: e.to_string(),
        })?;
        let info = &mut self.topics[topic.index];
        let header = mcap::records::MessageHeader {
            channel_id: topic.channel,
            sequence: info.sequence,
            log_time: time_ns,
            publish_time: time_ns,
        };
        info.sequence = info.sequence.wrapping_add(1);
        info.count += 1;
        self.start_ns = Some(self.start_ns.map_or(time_ns, |s| s.min(time_ns)));
        self.end_ns = self.end_ns.max(time_ns);
        let r = self.writer()?.write_to_known_channel(&header, &buf);
        self.buf = buf;
        r.map_err(|e| self.mcap_error(e))
    }

    /// Messages written so far on `topic`.
    pub fn count(&self, topic: Topic) -> u64 {
        self.topics.get(topic.index).map_or(0, |t| t.count)
    }

    /// Closes the MCAP file, writes `metadata.yaml`, syncs, and renames the directory into
    /// place; returns the bag directory.
    pub fn finish(mut self) -> Result<PathBuf, BagError> {
        let start = self.start_ns.unwrap_or(0);
        let duration = self.end_ns.saturating_sub(start);
        let info = metadata::BagInfo {
            file_name: &self.file_name,
            start_ns: start,
            duration_ns: duration,
            topics: self
                .topics
                .iter()
                .map(|t| metadata::TopicEntry {
                    name: &t.name,
                    type_name: t.type_name,
                    type_hash: &t.type_hash,
                    qos: &t.qos,
                    count: t.count,
                })
                .collect(),
            ros_distro: &self.options.ros_distro,
        };
        let yaml = info.to_yaml();
        let mut rosbag2 = BTreeMap::new();
        rosbag2.insert("ROS_DISTRO".to_owned(), self.options.ros_distro.clone());
        rosbag2.insert("serialized_metadata".to_owned(), info.inner_yaml());
        let io = |dir: &Path, source| BagError::Io {
            path: dir.to_path_buf(),
            source,
        };
        {
            let w = self.writer()?;
            let r = w
                .write_metadata(&mcap::records::Metadata {
                    name: "rosbag2".into(),
                    metadata: rosbag2,
                })
                .and_then(|_| w.finish().map(|_| ()));
            r.map_err(|e| self.mcap_error(e))?;
        }
        let Some(mcap) = self.mcap.take() else {
            return Err(io(&self.dir, std::io::Error::other("no MCAP writer")));
        };
        let mut sink = mcap.into_inner();
        sink.flush().map_err(|e| io(&self.dir, e))?;
        let file = sink
            .file
            .into_inner()
            .map_err(|e| io(&self.dir, e.into_error()))?;
        file.sync_all().map_err(|e| io(&self.dir, e))?;
        let meta_path = self.partial.join("metadata.yaml");
        let mut f = File::create(&meta_path).map_err(|e| io(&self.dir, e))?;
        f.write_all(yaml.as_bytes())
            .and_then(|_| f.sync_all())
            .map_err(|e| io(&self.dir, e))?;
        if self.dir.symlink_metadata().is_ok() {
            return Err(BagError::Exists(self.dir.clone()));
        }
        std::fs::rename(&self.partial, &self.dir).map_err(|e| io(&self.dir, e))?;
        self.done = true;
        Ok(self.dir.clone())
    }
}

impl Drop for BagWriter {
    fn drop(&mut self) {
        if !self.done {
            // Close the file before removing its directory.
            self.mcap.take();
            let _ = std::fs::remove_dir_all(&self.partial);
        }
    }
}
