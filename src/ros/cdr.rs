//! Plain CDR (OMG XCDR1), little-endian: the encoding of ROS 2 messages on DDS and in bags.
//!
//! The body is written by the `cdr-encoding` crate, the serializer ros2-client uses for the
//! node's DDS traffic, so the node and the bag writer put the same bytes on the wire. This module
//! adds the 4-byte encapsulation header `00 01 00 00` (CDR_LE, options 0) in front, as rosbag2
//! stores it; alignment counts from the end of the header. No trailing padding is added (as
//! `rosbags`).

use byteorder::LittleEndian;
use serde::Serialize;

/// The encapsulation header of little-endian plain CDR.
pub const ENCAPSULATION_CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Why a value has no CDR encoding.
pub type CdrError = cdr_encoding::Error;

/// Serializes `value` with the encapsulation header into a new buffer.
pub fn to_vec<T: Serialize>(value: &T) -> Result<Vec<u8>, CdrError> {
    let mut buf = Vec::new();
    serialize_into(&mut buf, value)?;
    Ok(buf)
}

/// Clears `buf` and writes header + `value` into it (reuses its capacity).
pub fn serialize_into<T: Serialize>(buf: &mut Vec<u8>, value: &T) -> Result<(), CdrError> {
    buf.clear();
    buf.extend_from_slice(&ENCAPSULATION_CDR_LE);
    // `cdr-encoding` counts alignment from where its writer starts: the end of the header, as
    // CDR requires.
    cdr_encoding::to_writer::<_, LittleEndian, _>(buf, value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Mixed {
        a: u8,
        b: f64,
        s: String,
        v: Vec<u16>,
        arr: [u32; 2],
    }

    #[test]
    fn alignment_counts_from_after_the_header() {
        let b = to_vec(&Mixed {
            a: 7,
            b: 1.5,
            s: "ab".into(),
            v: vec![3],
            arr: [1, 2],
        })
        .unwrap();
        assert_eq!(b[..4], ENCAPSULATION_CDR_LE);
        let body = &b[4..];
        assert_eq!(body[0], 7);
        assert_eq!(body[1..8], [0; 7]);
        assert_eq!(body[8..16], 1.5f64.to_le_bytes());
        assert_eq!(body[16..20], 3u32.to_le_bytes());
        assert_eq!(&body[20..23], b"ab\0");
        // u32 count aligned to 4 (offset 24), one u16, then [u32; 2] aligned to 4 (offset 32).
        assert_eq!(body[24..28], 1u32.to_le_bytes());
        assert_eq!(body[28..30], 3u16.to_le_bytes());
        assert_eq!(body[32..40], [1, 0, 0, 0, 2, 0, 0, 0]);
        assert_eq!(body.len(), 40);
    }
}
