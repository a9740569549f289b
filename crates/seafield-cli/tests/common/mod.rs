//! Helpers shared by the integration tests: run the real binary, check its one-line errors.

#![allow(dead_code)] // each test file uses its own subset

use std::ffi::OsStr;
use std::fs;
use std::path::Path;
use std::process::Command;

use serde_json::Value;

/// The `seafield` binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_seafield");

/// What a run of the binary gave.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs `seafield ARGS` in `dir`, without backtraces.
pub fn run_in<S: AsRef<OsStr>>(dir: &Path, args: &[S]) -> Run {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .output()
        .expect("run seafield");
    Run {
        code: out.status.code().expect("exited by a signal"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Asserts one line on stderr that starts with `seafield: `, and no panic or backtrace hint.
pub fn assert_one_line(r: &Run) -> &str {
    assert!(!r.stderr.contains("panicked"), "panic: {}", r.stderr);
    assert!(
        !r.stderr.contains("RUST_BACKTRACE"),
        "backtrace hint: {}",
        r.stderr
    );
    assert_eq!(
        r.stderr.matches('\n').count(),
        1,
        "not one line on stderr: {:?}",
        r.stderr
    );
    assert!(r.stderr.ends_with('\n'), "{:?}", r.stderr);
    assert!(r.stderr.starts_with("seafield: "), "{:?}", r.stderr);
    r.stderr.trim_end()
}

/// Parses a JSON file.
pub fn read_json(p: &Path) -> Value {
    serde_json::from_str(&fs::read_to_string(p).unwrap()).unwrap()
}
