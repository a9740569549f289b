//! `seafield serve` as a user runs it: the URL printed, the page and the API answering,
//! and one-line errors (exit 2) for bad files.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};

fn seafield() -> Command {
    Command::new(env!("CARGO_BIN_EXE_seafield"))
}

/// A plain HTTP/1.1 request; the status line and the body.
fn request(addr: &str, method: &str, path: &str, body: &str) -> (String, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    let status = text.lines().next().unwrap_or_default().to_owned();
    let body = text
        .split_once("\r\n\r\n")
        .map(|(_, b)| b.to_owned())
        .unwrap_or_default();
    (status, body)
}

#[test]
fn serve_prints_its_url_and_answers_the_page_and_plans() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut child = seafield()
        .current_dir(root)
        .args(["serve", "examples/paper/situation-1.toml", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let result = std::panic::catch_unwind(|| {
        assert!(
            line.starts_with(
                "seafield: serving examples/paper/situation-1.toml at http://127.0.0.1:"
            ),
            "{line}"
        );
        let addr = line
            .split("http://")
            .nth(1)
            .and_then(|r| r.split('/').next())
            .unwrap()
            .to_owned();
        let (status, page) = request(&addr, "GET", "/", "");
        assert!(status.contains("200"), "{status}");
        assert!(page.contains("app.js"));
        let scenario = r#"{"ship": {"position": [0, 0], "course": 0, "speed": 10}, "goal": {"position": [0, 12]}}"#;
        let (status, report) = request(&addr, "POST", "/api/plan", scenario);
        assert!(status.contains("200"), "{status}");
        assert!(report.contains(r#""status":"reached""#), "{report}");
        let bad = r#"{"ship": {"position": [0, 0], "course": 0, "speed": -1}, "goal": {"position": [0, 12]}}"#;
        let (status, e) = request(&addr, "POST", "/api/plan", bad);
        assert!(status.contains("400"), "{status}");
        assert!(e.contains("ship.speed = -1: must be greater than 0"), "{e}");
    });
    child.kill().unwrap();
    child.wait().unwrap();
    if let Err(e) = result {
        std::panic::resume_unwind(e);
    }
}

#[test]
fn serve_refuses_bad_files_in_one_line() {
    let out = seafield()
        .args(["serve", "no-such-file.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "seafield: no-such-file.toml: cannot read: No such file or directory\n"
    );
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let out = seafield()
        .current_dir(root)
        .args([
            "serve",
            "examples/paper/situation-1.toml",
            "--chart",
            "examples/geo/bergen-hjeltefjorden.geojson",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("a chart needs a geographic scenario") && err.lines().count() == 1,
        "{err}"
    );
}
