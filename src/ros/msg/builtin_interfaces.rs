//! `builtin_interfaces`: [`Time`].

use crate::ros::{defs, ros_message};
use serde::{Deserialize, Serialize};

/// Nanoseconds per second.
const NANOS_PER_SEC: i128 = 1_000_000_000;

/// `builtin_interfaces/msg/Time`: `sec` + `nanosec`·1e-9 seconds, `nanosec` in [0, 1e9).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub struct Time {
    /// Whole seconds, the floor of the time (s).
    pub sec: i32,
    /// Nanoseconds past `sec`, in [0, 1e9) (ns).
    pub nanosec: u32,
}
ros_message!(
    Time,
    "builtin_interfaces",
    "Time",
    defs::BUILTIN_INTERFACES_TIME
);

/// A time that `builtin_interfaces/Time` cannot hold.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum TimeError {
    /// The seconds value is NaN or infinite.
    #[error("time {0} s is not finite")]
    NonFinite(f64),
    /// Outside [-2^31, 2^31) s, the range of `sec: int32`.
    #[error("time is outside the int32 seconds range of builtin_interfaces/Time")]
    OutOfRange,
}

impl Time {
    /// Time zero.
    pub const ZERO: Time = Time { sec: 0, nanosec: 0 };
    /// The largest representable time.
    pub const MAX: Time = Time {
        sec: i32::MAX,
        nanosec: 999_999_999,
    };
    /// The smallest representable time.
    pub const MIN: Time = Time {
        sec: i32::MIN,
        nanosec: 0,
    };

    /// From seconds, rounded to the nearest nanosecond (ties to even), computed exactly from
    /// the binary value of `t` (no floating-point rounding). `sec` is the floor, so negative
    /// times have `nanosec` in [0, 1e9) too: −0.25 s is `{sec: -1, nanosec: 750_000_000}`.
    pub fn from_secs_f64(t: f64) -> Result<Time, TimeError> {
        let nanos = exact_nanos(t).ok_or(if t.is_finite() {
            TimeError::OutOfRange
        } else {
            TimeError::NonFinite(t)
        })?;
        Self::from_nanos_i128(nanos)
    }

    /// From integer nanoseconds since time zero.
    pub fn from_nanos(nanos: i64) -> Result<Time, TimeError> {
        Self::from_nanos_i128(i128::from(nanos))
    }

    fn from_nanos_i128(nanos: i128) -> Result<Time, TimeError> {
        let sec =
            i32::try_from(nanos.div_euclid(NANOS_PER_SEC)).map_err(|_| TimeError::OutOfRange)?;
        let nanosec =
            u32::try_from(nanos.rem_euclid(NANOS_PER_SEC)).map_err(|_| TimeError::OutOfRange)?;
        Ok(Time { sec, nanosec })
    }

    /// Integer nanoseconds since time zero.
    pub fn as_nanos(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// Seconds as `f64` (the nearest double while |t| < 2^53 ns ≈ 104 days).
    pub fn as_secs_f64(self) -> f64 {
        self.as_nanos() as f64 / 1e9
    }
}

/// `t`·1e9 rounded to the nearest integer (ties to even), exactly; `None` if not finite or
/// far out of range.
fn exact_nanos(t: f64) -> Option<i128> {
    if !t.is_finite() {
        return None;
    }
    let bits = t.to_bits();
    let negative = bits >> 63 == 1;
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    // t = ±mantissa · 2^exponent
    let (mantissa, exponent) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    let scaled = i128::from(mantissa) * NANOS_PER_SEC; // < 2^83
    let magnitude = if exponent >= 0 {
        if exponent > 40 {
            return None; // ≥ 2^92 s
        }
        scaled << exponent
    } else {
        let shift = -exponent;
        if shift >= 120 {
            0 // < 2^-37 ns
        } else {
            let quotient = scaled >> shift;
            let remainder = scaled - (quotient << shift);
            let half = 1i128 << (shift - 1);
            if remainder > half || (remainder == half && quotient & 1 == 1) {
                quotient + 1
            } else {
                quotient
            }
        }
    };
    Some(if negative { -magnitude } else { magnitude })
}
