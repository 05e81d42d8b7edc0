//! `metadata.yaml` of a rosbag2 directory, version 9 (Jazzy): QoS profiles as YAML lists with
//! names (`keep_last`, `reliable`, …), `type_description_hash` per topic, one file.

use std::fmt::Write;

use crate::ros::qos::{Durability, History, Qos, Reliability};

/// RMW_DURATION_INFINITE as rosbag2 writes it.
const INFINITE: &str = "sec: 9223372036\n  nsec: 854775807";

fn qos_items(qos: &[Qos], indent: &str) -> String {
    let mut s = String::new();
    for q in qos {
        let history = match q.history {
            History::KeepLast => "keep_last",
            History::KeepAll => "keep_all",
        };
        let reliability = match q.reliability {
            Reliability::Reliable => "reliable",
            Reliability::BestEffort => "best_effort",
        };
        let durability = match q.durability {
            Durability::Volatile => "volatile",
            Durability::TransientLocal => "transient_local",
        };
        let inf = INFINITE.replace("\n  ", &format!("\n{indent}    "));
        let _ = write!(
            s,
            "{indent}- history: {history}\n\
             {indent}  depth: {}\n\
             {indent}  reliability: {reliability}\n\
             {indent}  durability: {durability}\n\
             {indent}  deadline:\n{indent}    {inf}\n\
             {indent}  lifespan:\n{indent}    {inf}\n\
             {indent}  liveliness: automatic\n\
             {indent}  liveliness_lease_duration:\n{indent}    {inf}\n\
             {indent}  avoid_ros_namespace_conventions: false\n",
            q.depth
        );
    }
    s
}

/// The QoS list as the YAML string of the MCAP channel metadata `offered_qos_profiles`.
pub fn qos_yaml_string(qos: &[Qos]) -> String {
    qos_items(qos, "").trim_end().to_owned()
}

/// One topic's entry.
pub(super) struct TopicEntry<'a> {
    pub name: &'a str,
    pub type_name: &'a str,
    pub type_hash: &'a str,
    pub qos: &'a [Qos],
    pub count: u64,
}

/// What `metadata.yaml` says.
pub(super) struct BagInfo<'a> {
    pub file_name: &'a str,
    pub start_ns: u64,
    pub duration_ns: u64,
    pub topics: Vec<TopicEntry<'a>>,
    pub ros_distro: &'a str,
}

/// A YAML double-quoted scalar.
fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\x{:02x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

impl BagInfo<'_> {
    /// The body under `rosbag2_bagfile_information:`, unindented.
    pub fn inner_yaml(&self) -> String {
        let total: u64 = self.topics.iter().map(|t| t.count).sum();
        let mut s = String::new();
        let _ = writeln!(s, "version: 9");
        let _ = writeln!(s, "storage_identifier: mcap");
        let _ = writeln!(s, "duration:\n  nanoseconds: {}", self.duration_ns);
        let _ = writeln!(
            s,
            "starting_time:\n  nanoseconds_since_epoch: {}",
            self.start_ns
        );
        let _ = writeln!(s, "message_count: {total}");
        let _ = writeln!(s, "topics_with_message_count:");
        for t in &self.topics {
            let _ = writeln!(s, "  - topic_metadata:");
            let _ = writeln!(s, "      name: {}", quoted(t.name));
            let _ = writeln!(s, "      type: {}", quoted(t.type_name));
            let _ = writeln!(s, "      serialization_format: cdr");
            let _ = writeln!(s, "      offered_qos_profiles:");
            s.push_str(&qos_items(t.qos, "        "));
            let _ = writeln!(s, "      type_description_hash: {}", quoted(t.type_hash));
            let _ = writeln!(s, "    message_count: {}", t.count);
        }
        let _ = writeln!(s, "compression_format: \"\"");
        let _ = writeln!(s, "compression_mode: \"\"");
        let _ = writeln!(s, "relative_file_paths:\n  - {}", quoted(self.file_name));
        let _ = writeln!(s, "files:");
        let _ = writeln!(s, "  - path: {}", quoted(self.file_name));
        let _ = writeln!(
            s,
            "    starting_time:\n      nanoseconds_since_epoch: {}",
            self.start_ns
        );
        let _ = writeln!(s, "    duration:\n      nanoseconds: {}", self.duration_ns);
        let _ = writeln!(s, "    message_count: {total}");
        let _ = writeln!(s, "custom_data: ~");
        let _ = writeln!(s, "ros_distro: {}", quoted(self.ros_distro));
        s
    }

    /// The whole file.
    pub fn to_yaml(&self) -> String {
        let mut s = String::from("rosbag2_bagfile_information:\n");
        for line in self.inner_yaml().lines() {
            s.push_str("  ");
            s.push_str(line);
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metadata_parses_as_yaml_with_the_counts() {
        let qos = [Qos::reliable(10)];
        let info = BagInfo {
            file_name: "b_0.mcap",
            start_ns: 5,
            duration_ns: 7,
            topics: vec![TopicEntry {
                name: "/a",
                type_name: "std_msgs/msg/Float64",
                type_hash: "RIHS01_00",
                qos: &qos,
                count: 3,
            }],
            ros_distro: "jazzy",
        };
        let v: serde_json::Value = serde_saphyr::from_str(&info.to_yaml()).expect("valid YAML");
        let b = &v["rosbag2_bagfile_information"];
        assert_eq!(b["version"], 9);
        assert_eq!(b["message_count"], 3);
        let t = &b["topics_with_message_count"][0];
        assert_eq!(t["topic_metadata"]["name"], "/a");
        assert_eq!(
            t["topic_metadata"]["offered_qos_profiles"][0]["deadline"]["nsec"],
            854775807u64
        );
        assert_eq!(t["topic_metadata"]["offered_qos_profiles"][0]["depth"], 10);
        let q: serde_json::Value = serde_saphyr::from_str(&qos_yaml_string(&qos)).expect("YAML");
        assert_eq!(q[0]["history"], "keep_last");
    }
}
