//! Plain CDR (OMG XCDR1), little-endian, as a `serde::Serializer`.
//!
//! The layout of ROS 2 messages on DDS and in bags:
//! - a 4-byte encapsulation header `00 01 00 00` (CDR_LE, options 0);
//! - each primitive aligned to its own size (1, 2, 4, 8), counted from the end of the header;
//! - `string`: aligned `u32` length including the NUL, the bytes, a NUL;
//! - sequence (`Vec<T>`): aligned `u32` count, then the elements;
//! - fixed array (`[T; N]`, a serde tuple) and struct: the elements only, no length, no padding
//!   of their own.
//!
//! No trailing padding is added (as `rosbags`). An empty ROS message (unit struct) is its one
//! placeholder `uint8`. `Option`, maps and non-unit enum variants have no CDR form and fail.

use serde::ser::{self, Serialize};
use std::fmt::Display;

/// The encapsulation header of little-endian plain CDR.
pub const ENCAPSULATION_CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Why a value has no CDR encoding.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CdrError {
    /// The type has no CDR form (e.g. `Option`, a map).
    #[error("CDR cannot encode {0}")]
    Unsupported(&'static str),
    /// A string or sequence longer than `u32::MAX`.
    #[error("length {0} does not fit the u32 length of CDR")]
    TooLong(usize),
    /// A `char` above U+00FF (ROS `char` is one byte).
    #[error("char {0:?} does not fit one byte")]
    WideChar(char),
    /// An error raised by a `Serialize` impl.
    #[error("{0}")]
    Custom(String),
}

impl ser::Error for CdrError {
    fn custom<T: Display>(msg: T) -> Self {
        CdrError::Custom(msg.to_string())
    }
}

/// Serializes `value` with the encapsulation header into a new buffer.
pub fn to_vec<T: Serialize + ?Sized>(value: &T) -> Result<Vec<u8>, CdrError> {
    let mut buf = Vec::new();
    serialize_into(&mut buf, value)?;
    Ok(buf)
}

/// Clears `buf` and writes header + `value` into it (reuses its capacity).
pub fn serialize_into<T: Serialize + ?Sized>(buf: &mut Vec<u8>, value: &T) -> Result<(), CdrError> {
    buf.clear();
    buf.extend_from_slice(&ENCAPSULATION_CDR_LE);
    let mut ser = CdrSerializer::new(buf);
    value.serialize(&mut ser)
}

/// Appends the CDR body of values to a buffer; alignment counts from where it started.
pub struct CdrSerializer<'a> {
    buf: &'a mut Vec<u8>,
    origin: usize,
}

impl<'a> CdrSerializer<'a> {
    /// A serializer whose alignment origin is the current end of `buf` (put the
    /// encapsulation header there first).
    pub fn new(buf: &'a mut Vec<u8>) -> Self {
        let origin = buf.len();
        CdrSerializer { buf, origin }
    }

    fn align(&mut self, n: usize) {
        let offset = self.buf.len() - self.origin;
        let pad = (n - offset % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    fn put<const N: usize>(&mut self, bytes: [u8; N]) {
        self.align(N);
        self.buf.extend_from_slice(&bytes);
    }

    fn put_len(&mut self, len: usize) -> Result<(), CdrError> {
        let n = u32::try_from(len).map_err(|_| CdrError::TooLong(len))?;
        self.put(n.to_le_bytes());
        Ok(())
    }
}

/// A sequence in progress: its count is written at the end.
pub struct SeqSerializer<'s, 'a> {
    ser: &'s mut CdrSerializer<'a>,
    count_at: usize,
    count: usize,
}

impl ser::SerializeSeq for SeqSerializer<'_, '_> {
    type Ok = ();
    type Error = CdrError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CdrError> {
        self.count += 1;
        value.serialize(&mut *self.ser)
    }
    fn end(self) -> Result<(), CdrError> {
        let n = u32::try_from(self.count).map_err(|_| CdrError::TooLong(self.count))?;
        self.ser.buf[self.count_at..self.count_at + 4].copy_from_slice(&n.to_le_bytes());
        Ok(())
    }
}

impl<'s, 'a> ser::Serializer for &'s mut CdrSerializer<'a> {
    type Ok = ();
    type Error = CdrError;
    type SerializeSeq = SeqSerializer<'s, 'a>;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = ser::Impossible<(), CdrError>;
    type SerializeMap = ser::Impossible<(), CdrError>;
    type SerializeStruct = Self;
    type SerializeStructVariant = ser::Impossible<(), CdrError>;

    fn serialize_bool(self, v: bool) -> Result<(), CdrError> {
        self.put([u8::from(v)]);
        Ok(())
    }
    fn serialize_i8(self, v: i8) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_i16(self, v: i16) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_i32(self, v: i32) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_i64(self, v: i64) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_u8(self, v: u8) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_u16(self, v: u16) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_u32(self, v: u32) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_u64(self, v: u64) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_f64(self, v: f64) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_char(self, v: char) -> Result<(), CdrError> {
        let byte = u8::try_from(u32::from(v)).map_err(|_| CdrError::WideChar(v))?;
        self.serialize_u8(byte)
    }
    fn serialize_str(self, v: &str) -> Result<(), CdrError> {
        self.put_len(v.len() + 1)?;
        self.buf.extend_from_slice(v.as_bytes());
        self.buf.push(0);
        Ok(())
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<(), CdrError> {
        self.put_len(v.len())?;
        self.buf.extend_from_slice(v);
        Ok(())
    }
    fn serialize_none(self) -> Result<(), CdrError> {
        Err(CdrError::Unsupported("Option"))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<(), CdrError> {
        Err(CdrError::Unsupported("Option"))
    }
    fn serialize_unit(self) -> Result<(), CdrError> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), CdrError> {
        // An empty ROS message carries one uint8 placeholder.
        self.serialize_u8(0)
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        index: u32,
        _: &'static str,
    ) -> Result<(), CdrError> {
        // A CDR enum is 32 bits.
        self.serialize_u32(index)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), CdrError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), CdrError> {
        Err(CdrError::Unsupported("an enum variant with data"))
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<SeqSerializer<'s, 'a>, CdrError> {
        self.put(0u32.to_le_bytes());
        let count_at = self.buf.len() - 4;
        Ok(SeqSerializer {
            ser: self,
            count_at,
            count: 0,
        })
    }
    fn serialize_tuple(self, _len: usize) -> Result<Self, CdrError> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _len: usize) -> Result<Self, CdrError> {
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, CdrError> {
        Err(CdrError::Unsupported("an enum variant with data"))
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, CdrError> {
        Err(CdrError::Unsupported("a map"))
    }
    fn serialize_struct(self, _: &'static str, _len: usize) -> Result<Self, CdrError> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, CdrError> {
        Err(CdrError::Unsupported("an enum variant with data"))
    }
    fn is_human_readable(&self) -> bool {
        false
    }
}

impl ser::SerializeTuple for &mut CdrSerializer<'_> {
    type Ok = ();
    type Error = CdrError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CdrError> {
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), CdrError> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for &mut CdrSerializer<'_> {
    type Ok = ();
    type Error = CdrError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CdrError> {
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), CdrError> {
        Ok(())
    }
}

impl ser::SerializeStruct for &mut CdrSerializer<'_> {
    type Ok = ();
    type Error = CdrError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        _key: &'static str,
        value: &T,
    ) -> Result<(), CdrError> {
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), CdrError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[test]
    fn alignment_counts_from_after_the_header() {
        #[derive(Serialize)]
        struct S {
            a: u8,
            b: u64,
            c: String,
            d: Vec<u16>,
        }
        let bytes = to_vec(&S {
            a: 1,
            b: 2,
            c: "hi".into(),
            d: vec![3, 4],
        })
        .unwrap();
        let mut want = vec![0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0];
        want.extend_from_slice(&2u64.to_le_bytes());
        want.extend_from_slice(&[3, 0, 0, 0, b'h', b'i', 0]);
        want.extend_from_slice(&[0, 2, 0, 0, 0, 3, 0, 4, 0]);
        assert_eq!(bytes, want);
    }

    #[test]
    fn options_and_maps_are_rejected() {
        assert_eq!(to_vec(&Some(1u8)), Err(CdrError::Unsupported("Option")));
        let map = std::collections::BTreeMap::from([(1u8, 2u8)]);
        assert_eq!(to_vec(&map), Err(CdrError::Unsupported("a map")));
    }
}
