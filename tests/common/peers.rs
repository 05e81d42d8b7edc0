//! The Python test peers (`tests/peers/`): finding a Python that has their packages, and
//! running one with JSON in and out.
//!
//! Python is `$QG_PYTHON`, else `.venv/bin/python` of the package, else `python3`. Without the
//! packages a test prints SKIPPED and passes, unless `QG_REQUIRE_PEERS=1`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::Value;

use super::manifest_dir;

/// `$QG_PYTHON`, else the package's `.venv/bin/python` if it exists, else `python3`.
pub fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("QG_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = manifest_dir().join(".venv/bin/python");
    if venv.exists() {
        venv
    } else {
        PathBuf::from("python3")
    }
}

/// `Some(python)` if it imports `modules`; else prints SKIPPED (or panics under QG_REQUIRE_PEERS=1).
pub fn python_with(test: &str, modules: &str) -> Option<PathBuf> {
    let py = python();
    let ok = Command::new(&py)
        .args(["-c", &format!("import {modules}")])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        return Some(py);
    }
    let msg = format!(
        "{test}: SKIPPED: {} cannot import {modules} (pip install -r tests/peers/requirements.txt, or set QG_PYTHON)",
        py.display()
    );
    if std::env::var("QG_REQUIRE_PEERS").is_ok_and(|v| v == "1") {
        panic!("{msg}, and QG_REQUIRE_PEERS=1");
    }
    // Straight to stderr, past the test harness capture, so a skip is seen.
    let _ = writeln!(std::io::stderr(), "{msg}");
    None
}

/// Runs `tests/peers/<script>` with `args`, `stdin` as its input; its stdout as JSON.
pub fn run_peer(py: &Path, script: &str, args: &[&str], stdin: &Value) -> Value {
    let mut child = Command::new(py)
        .arg(manifest_dir().join("tests/peers").join(script))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn python");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{script} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("peer JSON")
}
