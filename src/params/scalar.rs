//! rcl's typing of YAML scalars: booleans, C `strtoll`/`strtod` numbers, strings, and what
//! counts as null.

use super::value::ParameterValue;

/// The type rcl infers for one scalar (`get_value` in `rcl_yaml_param_parser/src/parse.c`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Scalar {
    Bool(bool),
    Integer(i64),
    Double(f64),
    String(String),
}

impl Scalar {
    pub(crate) fn type_name(&self) -> &'static str {
        match self {
            Self::Bool(_) => "bool",
            Self::Integer(_) => "integer",
            Self::Double(_) => "double",
            Self::String(_) => "string",
        }
    }

    pub(crate) fn into_value(self) -> ParameterValue {
        match self {
            Self::Bool(b) => ParameterValue::Bool(b),
            Self::Integer(i) => ParameterValue::Integer(i),
            Self::Double(x) => ParameterValue::Double(x),
            Self::String(s) => ParameterValue::String(s),
        }
    }
}

/// Types a YAML scalar exactly as rcl does.
///
/// `!!str` forces a string; quoted scalars are strings; otherwise the YAML 1.1 booleans rcl
/// lists (`true/True/TRUE/yes/y/on/...`), then C `strtoll(s, 0)` over the whole text
/// (so `0x1F` is 31 and `010` is 8), then C `strtod` (`1e3`, `.5`, `inf`, `nan`, rcl's
/// `.inf`/`.nan` spellings; out-of-range values stay strings), else a string.
/// Null is the caller's business (see [`is_null`]).
pub(crate) fn type_scalar(text: &str, quoted: bool, str_tag: bool) -> Scalar {
    if str_tag || quoted {
        return Scalar::String(text.to_owned());
    }
    match text {
        "Y" | "y" | "yes" | "Yes" | "YES" | "true" | "True" | "TRUE" | "on" | "On" | "ON" => {
            return Scalar::Bool(true);
        }
        "N" | "n" | "no" | "No" | "NO" | "false" | "False" | "FALSE" | "off" | "Off" | "OFF" => {
            return Scalar::Bool(false);
        }
        _ => {}
    }
    if let Some(i) = c_strtoll_full(text) {
        return Scalar::Integer(i);
    }
    let yaml_special = match text {
        ".nan" | ".NaN" | ".NAN" => Some(f64::NAN),
        ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => Some(f64::INFINITY),
        "-.inf" | "-.Inf" | "-.INF" => Some(f64::NEG_INFINITY),
        _ => None,
    };
    if let Some(x) = yaml_special.or_else(|| c_strtod_full(text)) {
        return Scalar::Double(x);
    }
    Scalar::String(text.to_owned())
}

/// A YAML null in our (stricter than rcl) sense: an empty unquoted scalar (rcl: "No value at
/// line"), or plain `~`/`null`/`Null`/`NULL` (rcl would keep those as strings), or `!!null`.
pub(crate) fn is_null(text: &str, quoted: bool, plain: bool, null_tag: bool) -> bool {
    if quoted {
        return false;
    }
    null_tag || text.is_empty() || (plain && matches!(text, "~" | "null" | "Null" | "NULL"))
}

fn is_c_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

fn skip_space(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && is_c_space(b[i]) {
        i += 1;
    }
    i
}

/// `strtoll(text, &end, 0)` that must consume all of a non-empty `text` without `ERANGE`.
fn c_strtoll_full(text: &str) -> Option<i64> {
    let b = text.as_bytes();
    let mut i = skip_space(b, 0);
    let negative = match b.get(i) {
        Some(b'-') => {
            i += 1;
            true
        }
        Some(b'+') => {
            i += 1;
            false
        }
        _ => false,
    };
    let hex_digit_follows = b.get(i + 2).is_some_and(u8::is_ascii_hexdigit);
    let (radix, start) = if b.get(i) == Some(&b'0')
        && matches!(b.get(i + 1), Some(b'x' | b'X'))
        && hex_digit_follows
    {
        (16, i + 2)
    } else if b.get(i) == Some(&b'0') {
        (8, i)
    } else {
        (10, i)
    };
    let mut magnitude: u128 = 0;
    let mut j = start;
    while let Some(d) = b.get(j).and_then(|&c| (c as char).to_digit(radix)) {
        // Saturate: anything above 2^64 is out of range anyway.
        magnitude = (magnitude * u128::from(radix) + u128::from(d)).min(u128::from(u64::MAX) + 1);
        j += 1;
    }
    if j == start || j != b.len() {
        return None; // no digits, or trailing characters
    }
    let limit = if negative {
        u128::from(i64::MAX.unsigned_abs()) + 1
    } else {
        u128::from(i64::MAX.unsigned_abs())
    };
    if magnitude > limit {
        return None; // ERANGE
    }
    let m = i128::try_from(magnitude).ok()?;
    i64::try_from(if negative { -m } else { m }).ok()
}

/// `strtod(text, &end)` (C locale) that must consume all of a non-empty `text` without `ERANGE`.
fn c_strtod_full(text: &str) -> Option<f64> {
    let b = text.as_bytes();
    let mut i = skip_space(b, 0);
    let sign_start = i;
    let negative = match b.get(i) {
        Some(b'-') => {
            i += 1;
            true
        }
        Some(b'+') => {
            i += 1;
            false
        }
        _ => false,
    };
    let rest = &text[i..];
    let lower = rest.to_ascii_lowercase();
    let signed = |x: f64| if negative { -x } else { x };
    // inf / infinity
    if lower.starts_with("inf") {
        let len = if lower.starts_with("infinity") { 8 } else { 3 };
        return (i + len == b.len()).then_some(signed(f64::INFINITY));
    }
    // nan / nan(n-char-sequence)
    if lower.starts_with("nan") {
        let mut j = i + 3;
        if b.get(j) == Some(&b'(') {
            let mut k = j + 1;
            while b
                .get(k)
                .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_')
            {
                k += 1;
            }
            if b.get(k) == Some(&b')') {
                j = k + 1;
            }
        }
        return (j == b.len()).then_some(signed(f64::NAN));
    }
    // hexadecimal floating point
    if b.get(i) == Some(&b'0') && matches!(b.get(i + 1), Some(b'x' | b'X')) {
        if let Some(x) = hex_float(&b[i + 2..]) {
            return Some(signed(x?));
        }
        // "0x" without hex digits: strtod reads "0" and stops at 'x'.
        return None;
    }
    // decimal
    let mut j = i;
    let mut digits = 0usize;
    let mut nonzero = false;
    while let Some(c) = b.get(j).filter(|c| c.is_ascii_digit()) {
        nonzero |= *c != b'0';
        digits += 1;
        j += 1;
    }
    if b.get(j) == Some(&b'.') {
        j += 1;
        while let Some(c) = b.get(j).filter(|c| c.is_ascii_digit()) {
            nonzero |= *c != b'0';
            digits += 1;
            j += 1;
        }
    }
    if digits == 0 {
        return None;
    }
    if matches!(b.get(j), Some(b'e' | b'E')) {
        let mut k = j + 1;
        if matches!(b.get(k), Some(b'+' | b'-')) {
            k += 1;
        }
        let exp_start = k;
        while b.get(k).is_some_and(u8::is_ascii_digit) {
            k += 1;
        }
        if k > exp_start {
            j = k;
        }
    }
    if j != b.len() {
        return None;
    }
    let x: f64 = text[sign_start..j].parse().ok()?;
    range_checked(x, nonzero)
}

/// glibc sets `ERANGE` on overflow and on underflow to zero or a subnormal.
fn range_checked(x: f64, nonzero: bool) -> Option<f64> {
    if x.is_infinite() || (nonzero && (x == 0.0 || x.is_subnormal())) {
        None
    } else {
        Some(x)
    }
}

/// The hex-float body after `0x`: `None` if no hex digit (strtod then stops at `x`),
/// `Some(None)` if it does not consume all of `b` or is out of range.
fn hex_float(b: &[u8]) -> Option<Option<f64>> {
    let mut j = 0;
    let mut mantissa: u64 = 0;
    let mut exp2: i64 = 0;
    let mut digits = 0usize;
    let mut nonzero = false;
    let mut seen_point = false;
    loop {
        match b.get(j) {
            Some(&c) if c.is_ascii_hexdigit() => {
                let d = u64::from((c as char).to_digit(16).unwrap_or(0));
                nonzero |= d != 0;
                if mantissa >> 56 == 0 {
                    mantissa = mantissa * 16 + d;
                    if seen_point {
                        exp2 -= 4;
                    }
                } else if !seen_point {
                    exp2 += 4; // digit beyond u64 precision
                }
                digits += 1;
            }
            Some(b'.') if !seen_point => seen_point = true,
            _ => break,
        }
        j += 1;
    }
    if digits == 0 {
        return None;
    }
    if matches!(b.get(j), Some(b'p' | b'P')) {
        let mut k = j + 1;
        let neg = match b.get(k) {
            Some(b'-') => {
                k += 1;
                true
            }
            Some(b'+') => {
                k += 1;
                false
            }
            _ => false,
        };
        let start = k;
        let mut e: i64 = 0;
        while let Some(&c) = b.get(k).filter(|c| c.is_ascii_digit()) {
            e = (e * 10 + i64::from(c - b'0')).min(100_000);
            k += 1;
        }
        if k > start {
            exp2 += if neg { -e } else { e };
            j = k;
        }
    }
    if j != b.len() {
        return Some(None);
    }
    let e = i32::try_from(exp2.clamp(-5000, 5000)).unwrap_or(0);
    // Split the scaling so that intermediate powers stay finite.
    let x = (mantissa as f64) * 2f64.powi(e / 2) * 2f64.powi(e - e / 2);
    Some(range_checked(x, nonzero))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Scalar {
        type_scalar(s, false, false)
    }

    #[test]
    fn rcl_typing_of_plain_scalars() {
        assert_eq!(t("9824"), Scalar::Integer(9824));
        assert_eq!(t("-12"), Scalar::Integer(-12));
        assert_eq!(t("+7"), Scalar::Integer(7));
        assert_eq!(t("0x1F"), Scalar::Integer(31));
        assert_eq!(t("010"), Scalar::Integer(8)); // strtoll base 0: octal
        assert_eq!(t("08"), Scalar::Double(8.0)); // not octal, but strtod takes it
        assert_eq!(t("55.17"), Scalar::Double(55.17));
        assert_eq!(t("1e3"), Scalar::Double(1000.0));
        assert_eq!(t(".5"), Scalar::Double(0.5));
        assert_eq!(t("5."), Scalar::Double(5.0));
        assert_eq!(t("0x1.8p1"), Scalar::Double(3.0));
        assert_eq!(t(".inf"), Scalar::Double(f64::INFINITY));
        assert_eq!(t("-.Inf"), Scalar::Double(f64::NEG_INFINITY));
        assert_eq!(t("inf"), Scalar::Double(f64::INFINITY));
        assert!(matches!(t(".nan"), Scalar::Double(x) if x.is_nan()));
        assert!(matches!(t("NaN"), Scalar::Double(x) if x.is_nan()));
        assert_eq!(t("9223372036854775807"), Scalar::Integer(i64::MAX));
        assert_eq!(t("-9223372036854775808"), Scalar::Integer(i64::MIN));
        assert_eq!(
            t("9223372036854775808"),
            Scalar::Double(9.223372036854776e18)
        );
        assert_eq!(t("1e999"), Scalar::String("1e999".into())); // ERANGE
        assert_eq!(t("1e-999"), Scalar::String("1e-999".into()));
        assert_eq!(t("true"), Scalar::Bool(true));
        assert_eq!(t("Yes"), Scalar::Bool(true));
        assert_eq!(t("off"), Scalar::Bool(false));
        assert_eq!(t("tRUE"), Scalar::String("tRUE".into()));
        assert_eq!(t("odom"), Scalar::String("odom".into()));
        assert_eq!(t("1.0.0"), Scalar::String("1.0.0".into()));
        assert_eq!(t("0x"), Scalar::String("0x".into()));
        assert_eq!(t("1_000"), Scalar::String("1_000".into()));
        assert_eq!(t("0o17"), Scalar::String("0o17".into()));
        assert_eq!(t("-"), Scalar::String("-".into()));
        assert_eq!(t("5\n"), Scalar::String("5\n".into()));
    }

    #[test]
    fn quoted_and_tagged_stay_strings() {
        assert_eq!(type_scalar("5", true, false), Scalar::String("5".into()));
        assert_eq!(
            type_scalar("true", false, true),
            Scalar::String("true".into())
        );
    }

    #[test]
    fn nulls() {
        assert!(is_null("", false, true, false));
        assert!(is_null("~", false, true, false));
        assert!(is_null("null", false, true, false));
        assert!(!is_null("null", true, false, false));
        assert!(!is_null("", true, false, false));
        assert!(is_null("", false, false, false)); // empty block scalar
        assert!(!is_null("~", false, false, false));
    }
}
