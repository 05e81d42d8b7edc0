//! tf2 frame ids: what the node accepts as `world_frame` (it rides on every message).

/// Longest accepted frame id (it rides on every message, at the loop rate).
pub const MAX_FRAME_ID: usize = 256;

/// A tf2 frame id: 1 to [`MAX_FRAME_ID`] characters of letters, digits, `_`, `-`, `.` and `/`
/// (namespace separators), not starting with `/` (tf2 refuses a leading slash) and without
/// empty segments.
pub fn check_frame_id(id: &str) -> Result<(), &'static str> {
    if id.is_empty() {
        return Err("a frame id must not be empty");
    }
    if id.len() > MAX_FRAME_ID {
        return Err("a frame id has at most 256 characters");
    }
    if id.starts_with('/') {
        return Err("a frame id must not start with '/' (tf2 frame ids are relative)");
    }
    if id.ends_with('/') || id.contains("//") {
        return Err("a frame id has no empty segments ('//' or a trailing '/')");
    }
    if !id
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '/'))
    {
        return Err("a frame id holds only letters, digits, '_', '-', '.' and '/'");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_ids_follow_tf2() {
        for ok in ["odom", "map", "robot_1/odom", "base.link", "a-b"] {
            assert_eq!(check_frame_id(ok), Ok(()), "{ok}");
        }
        let long = "f".repeat(257);
        for bad in [
            "",
            "/odom",
            "odom/",
            "a//b",
            "has space",
            "tab\t",
            long.as_str(),
            "é",
        ] {
            assert!(check_frame_id(bad).is_err(), "{bad}");
        }
        assert!(check_frame_id(&"f".repeat(256)).is_ok());
    }
}
