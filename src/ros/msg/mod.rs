//! Message structs for the wire, one module per ROS package.
//!
//! Field order equals the `.msg` order (CDR is positional). Each struct implements
//! [`RosMessage`](super::RosMessage), which names its ROS and DDS types.

pub mod builtin_interfaces;
pub mod diagnostic_msgs;
pub mod geometry_msgs;
pub mod lifecycle_msgs;
pub mod nav_msgs;
pub mod quartic_gait;
pub mod rosgraph_msgs;
pub mod std_msgs;
pub mod tf2_msgs;

/// Serde helpers for fixed arrays longer than 32 (serde's own impls stop at 32).
///
/// Encoded as a tuple, like serde's arrays: no length on the CDR wire. Use with
/// `#[serde(with = "big_array")]`.
pub mod big_array {
    use serde::de::{Deserialize, Deserializer, Error, SeqAccess, Visitor};
    use serde::ser::{Serialize, SerializeTuple, Serializer};
    use std::fmt;
    use std::marker::PhantomData;

    /// Serializes `[T; N]` as an `N`-tuple.
    pub fn serialize<S: Serializer, T: Serialize, const N: usize>(
        array: &[T; N],
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        let mut tuple = serializer.serialize_tuple(N)?;
        for x in array {
            tuple.serialize_element(x)?;
        }
        tuple.end()
    }

    /// Deserializes `[T; N]` from an `N`-tuple.
    pub fn deserialize<'de, D, T, const N: usize>(deserializer: D) -> Result<[T; N], D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de> + Copy + Default,
    {
        struct ArrayVisitor<T, const N: usize>(PhantomData<T>);
        impl<'de, T: Deserialize<'de> + Copy + Default, const N: usize> Visitor<'de>
            for ArrayVisitor<T, N>
        {
            type Value = [T; N];
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(f, "an array of length {N}")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
                let mut out = [T::default(); N];
                for (i, slot) in out.iter_mut().enumerate() {
                    *slot = seq
                        .next_element()?
                        .ok_or_else(|| A::Error::invalid_length(i, &self))?;
                }
                Ok(out)
            }
        }
        deserializer.deserialize_tuple(N, ArrayVisitor::<T, N>(PhantomData))
    }
}
