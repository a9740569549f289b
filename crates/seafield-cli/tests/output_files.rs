//! `seafield plan` writing to what is not a plain new file: links, hard links, FIFOs,
//! character devices, sockets. Each case in its own temporary directory; device nodes are
//! made there too where possible (as root), so the machine's `/dev` is only ever read or,
//! failing that, written through (`/dev/null`, `/dev/full`), never replaced.
#![cfg(unix)]

use std::ffi::OsStr;
use std::fs;
use std::os::unix::fs::{FileTypeExt, MetadataExt, symlink};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use serde_json::Value;

mod common;
use common::{BIN, Run, assert_one_line, read_json, run_in};

/// Open water: one circle well off the straight track from (0, 0) to (0, 12).
const GOOD: &str = r#"
name = "open water"
[ship]
position = [0.0, 0.0]
course = 0.0
speed = 10
[goal]
position = [0.0, 12.0]
radius = 0.2
[[obstacles]]
kind = "circle"
center = [3.0, 6.0]
radius = 0.5
"#;

/// A directory with the scenario `open.toml` in it.
fn scenario_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("open.toml"), GOOD).unwrap();
    dir
}

/// The sorted names in `dir`.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn file_type(p: &Path) -> fs::FileType {
    fs::symlink_metadata(p).unwrap().file_type()
}

/// Checks a report of GOOD.
fn check_report(v: &Value) {
    assert_eq!(v["name"], "open water", "{v}");
    assert_eq!(v["status"], "reached", "{v}");
    assert!(v["points"].as_array().is_some_and(|p| p.len() > 2), "{v}");
}

/// Runs `seafield plan open.toml --output OUTPUT` in `dir`.
fn plan_to<S: AsRef<OsStr>>(dir: &Path, output: S) -> Run {
    let output = output.as_ref();
    run_in(
        dir,
        &[
            OsStr::new("plan"),
            OsStr::new("open.toml"),
            OsStr::new("--output"),
            output,
        ],
    )
}

/// As [`plan_to`], but fails instead of waiting for ever (a FIFO nobody reads).
fn plan_to_within_60_s(dir: &Path, output: &Path) -> Run {
    let args = [
        OsStr::new("plan"),
        OsStr::new("open.toml"),
        OsStr::new("--output"),
        output.as_os_str(),
    ];
    run_within_60_s(dir, &args)
}

fn mkfifo(p: &Path) {
    assert!(Command::new("mkfifo").arg(p).status().unwrap().success());
    assert!(file_type(p).is_fifo());
}

/// Reads the FIFO `p` to its end in a thread; the content arrives on the channel.
fn read_fifo(p: &Path) -> mpsc::Receiver<Vec<u8>> {
    let (tx, rx) = mpsc::channel();
    let p = p.to_owned();
    std::thread::spawn(move || {
        let _ = tx.send(fs::read(p).unwrap());
    });
    rx
}

/// A device node in `dir` (needs root), or `None`.
fn mknod(p: &Path, kind: &str, major: u32, minor: u32) -> Option<PathBuf> {
    Command::new("mknod")
        .arg(p)
        .args([kind, &major.to_string(), &minor.to_string()])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
        .then(|| p.to_owned())
}

/// A character device 1:`minor` (3 null, 7 full): made in `dir` where that is allowed,
/// else the machine's own `/dev/NAME`, which then only root could replace, and root can
/// make the node.
fn char_device(dir: &Path, name: &str, minor: u32) -> PathBuf {
    let p = mknod(&dir.join(name), "c", 1, minor)
        .unwrap_or_else(|| PathBuf::from(format!("/dev/{name}")));
    assert!(file_type(&p).is_char_device(), "{}", p.display());
    p
}

#[test]
fn a_report_is_written_through_a_fifo() {
    let dir = scenario_dir();
    let fifo = dir.path().join("report.fifo");
    mkfifo(&fifo);
    let content = read_fifo(&fifo);
    let r = plan_to_within_60_s(dir.path(), Path::new("report.fifo"));
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    assert_eq!(r.stderr, "");
    let bytes = content.recv_timeout(Duration::from_secs(10)).unwrap();
    check_report(&serde_json::from_slice(&bytes).unwrap());
    assert!(file_type(&fifo).is_fifo());
    assert_eq!(entries(dir.path()), ["open.toml", "report.fifo"]);
}

#[test]
fn a_report_to_a_null_device_leaves_the_device() {
    let dir = scenario_dir();
    let null = char_device(dir.path(), "null", 3);
    let rdev = fs::symlink_metadata(&null).unwrap().rdev();
    let r = plan_to(dir.path(), &null);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    assert_eq!(r.stderr, "");
    let m = fs::symlink_metadata(&null).unwrap();
    assert!(m.file_type().is_char_device());
    assert_eq!(m.rdev(), rdev);
    let left = entries(dir.path());
    assert!(
        left == ["open.toml"] || left == ["null", "open.toml"],
        "{left:?}"
    );
}

/// The one line for an output on a full device.
fn no_space_on(full: &std::path::Path) -> String {
    format!(
        "seafield: {}: cannot write: No space left on device",
        full.display()
    )
}

#[test]
fn a_full_device_is_a_one_line_error_and_exit_2() {
    let dir = scenario_dir();
    let full = char_device(dir.path(), "full", 7);
    let r = plan_to(dir.path(), &full);
    assert_eq!(r.code, 2, "stderr: {}", r.stderr);
    assert_eq!(assert_one_line(&r), no_space_on(&full));
    assert!(file_type(&full).is_char_device());
    let left = entries(dir.path());
    assert!(
        left == ["open.toml"] || left == ["full", "open.toml"],
        "{left:?}"
    );
}

#[test]
fn when_one_output_cannot_be_written_the_others_are_left_as_they_were() {
    // The report and the plot can be made, the CSV goes to a full device: none of the
    // user's files is replaced (they once were, one after the other, up to the failure).
    let dir = scenario_dir();
    let full = char_device(dir.path(), "full", 7);
    fs::write(dir.path().join("r.json"), "last week's report").unwrap();
    fs::write(dir.path().join("r.svg"), "last week's plot").unwrap();
    let r = run_in(
        dir.path(),
        &[
            OsStr::new("plan"),
            OsStr::new("open.toml"),
            OsStr::new("--output"),
            OsStr::new("r.json"),
            OsStr::new("--plot"),
            OsStr::new("r.svg"),
            OsStr::new("--csv"),
            full.as_os_str(),
        ],
    );
    assert_eq!(r.code, 2, "stderr: {}", r.stderr);
    assert_eq!(assert_one_line(&r), no_space_on(&full));
    assert_eq!(
        fs::read_to_string(dir.path().join("r.json")).unwrap(),
        "last week's report"
    );
    assert_eq!(
        fs::read_to_string(dir.path().join("r.svg")).unwrap(),
        "last week's plot"
    );
    let mut left = entries(dir.path());
    left.retain(|n| n != "full");
    assert_eq!(left, ["open.toml", "r.json", "r.svg"]);
}

#[test]
fn a_dangling_link_creates_the_file_it_points_to_and_stays_a_link() {
    let dir = scenario_dir();
    fs::create_dir(dir.path().join("links")).unwrap();
    fs::create_dir(dir.path().join("out")).unwrap();
    // Relative to the link's directory, not to the current one.
    symlink("../out/real.json", dir.path().join("links/report.json")).unwrap();
    let r = plan_to(dir.path(), "links/report.json");
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    let link = dir.path().join("links/report.json");
    assert!(file_type(&link).is_symlink());
    assert_eq!(fs::read_link(&link).unwrap(), Path::new("../out/real.json"));
    let real = dir.path().join("out/real.json");
    assert!(file_type(&real).is_file());
    check_report(&read_json(&real));
    assert_eq!(entries(&dir.path().join("out")), ["real.json"]);
    assert_eq!(entries(&dir.path().join("links")), ["report.json"]);
}

#[test]
fn a_link_to_an_existing_file_is_kept_and_its_target_replaced() {
    let dir = scenario_dir();
    let real = dir.path().join("real.json");
    fs::write(&real, "OLD").unwrap();
    symlink("real.json", dir.path().join("report.json")).unwrap();
    let r = plan_to(dir.path(), "report.json");
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    assert!(file_type(&dir.path().join("report.json")).is_symlink());
    assert!(file_type(&real).is_file());
    check_report(&read_json(&real));
    assert_eq!(
        entries(dir.path()),
        ["open.toml", "real.json", "report.json"]
    );
}

#[test]
fn a_hard_linked_report_is_rewritten_in_place_under_both_names() {
    let dir = scenario_dir();
    let a = dir.path().join("report.json");
    let b = dir.path().join("copy.json");
    fs::write(&a, "OLD").unwrap();
    fs::hard_link(&a, &b).unwrap();
    let ino = fs::metadata(&a).unwrap().ino();
    let r = plan_to(dir.path(), "report.json");
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    for p in [&a, &b] {
        let m = fs::symlink_metadata(p).unwrap();
        assert!(m.is_file());
        assert_eq!((m.ino(), m.nlink()), (ino, 2), "{}", p.display());
        check_report(&read_json(p));
    }
    assert_eq!(
        entries(dir.path()),
        ["copy.json", "open.toml", "report.json"]
    );
}

#[test]
fn a_loop_of_links_is_a_one_line_error_and_exit_2() {
    let dir = scenario_dir();
    symlink("b.json", dir.path().join("a.json")).unwrap();
    symlink("a.json", dir.path().join("b.json")).unwrap();
    let r = plan_to(dir.path(), "a.json");
    assert_eq!(r.code, 2, "stderr: {}", r.stderr);
    assert_eq!(
        assert_one_line(&r),
        "seafield: a.json: cannot write: a loop of symbolic links (or more than 40 in a row)"
    );
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(file_type(&dir.path().join("a.json")).is_symlink());
    assert!(file_type(&dir.path().join("b.json")).is_symlink());
    assert_eq!(entries(dir.path()), ["a.json", "b.json", "open.toml"]);
}

#[test]
fn a_socket_is_refused_with_exit_2() {
    let dir = scenario_dir();
    let sock = dir.path().join("report.sock");
    let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
    let r = plan_to(dir.path(), "report.sock");
    assert_eq!(r.code, 2, "stderr: {}", r.stderr);
    assert_eq!(
        assert_one_line(&r),
        "seafield: report.sock: cannot write: is a socket \
         (only regular files, character devices and FIFOs are written)"
    );
    assert!(file_type(&sock).is_socket());
    assert_eq!(entries(dir.path()), ["open.toml", "report.sock"]);
}

#[test]
fn a_block_device_is_refused_with_exit_2() {
    let dir = scenario_dir();
    // An unused loop device number, made in the test's own directory.
    let Some(blk) = mknod(&dir.path().join("blk"), "b", 7, 250) else {
        eprintln!("skipped: cannot make a block device here (not root)");
        return;
    };
    let r = plan_to(dir.path(), "blk");
    assert_eq!(r.code, 2, "stderr: {}", r.stderr);
    assert_eq!(
        assert_one_line(&r),
        "seafield: blk: cannot write: is a block device \
         (only regular files, character devices and FIFOs are written)"
    );
    assert!(file_type(&blk).is_block_device());
    assert_eq!(entries(dir.path()), ["blk", "open.toml"]);
}

#[test]
fn plan_help_says_what_happens_to_links_devices_and_fifos() {
    let dir = tempfile::tempdir().unwrap();
    let r = run_in(dir.path(), &["plan", "--help"]);
    assert_eq!(r.code, 0);
    for s in [
        "Output files (--output, --csv, --plot)",
        "hard links",
        "symbolic link",
        "loop of links",
        "/dev/null",
        "FIFO",
        "waits for a reader",
        "block device",
        "socket",
    ] {
        assert!(r.stdout.contains(s), "plan --help lacks {s:?}");
    }
}

/// Runs `seafield ARGS` in `dir`; fails instead of waiting for ever.
fn run_within_60_s(dir: &Path, args: &[&OsStr]) -> Run {
    let mut child = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("seafield {args:?} still running after 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    Run {
        code: out.status.code().expect("exited by a signal"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[test]
fn an_input_that_is_no_regular_file_is_refused_at_once() {
    // /dev/zero as the scenario was read for ever; a FIFO nobody writes was waited on.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    mkfifo(&d.join("pipe.toml"));
    fs::write(d.join("open.toml"), GOOD).unwrap();
    let os = |s: &str| OsStr::new(s).to_owned();
    let cases: Vec<(Vec<std::ffi::OsString>, &str)> = vec![
        (
            vec![os("plan"), os("/dev/zero"), os("-o"), os("r.json")],
            "seafield: /dev/zero: cannot read: not a regular file (a device, a pipe or a socket)",
        ),
        (
            vec![os("plan"), os("pipe.toml"), os("-o"), os("r.json")],
            "seafield: pipe.toml: cannot read: not a regular file (a device, a pipe or a socket)",
        ),
        (
            vec![os("plan"), os("."), os("-o"), os("r.json")],
            "seafield: .: cannot read: not a regular file (a folder)",
        ),
        (
            vec![
                os("check"),
                os("--scenario"),
                os("open.toml"),
                d.join("pipe.toml").with_extension("gpx").into_os_string(),
            ],
            "",
        ),
    ];
    mkfifo(&d.join("pipe.gpx"));
    for (args, want) in cases {
        let args: Vec<&OsStr> = args.iter().map(|a| a.as_os_str()).collect();
        let r = run_within_60_s(d, &args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        let line = assert_one_line(&r);
        if want.is_empty() {
            assert!(
                line.ends_with(
                    "pipe.gpx: cannot read: not a regular file (a device, a pipe or a socket)"
                ),
                "{line}"
            );
        } else {
            assert_eq!(line, want);
        }
    }
    assert!(!d.join("r.json").exists());
}
