//! Other ships on the command line: `[colregs]`, the report's encounters and vessel
//! breaches, the CSV's per-vessel columns, the summary, and `--ais` / `--at`, run on real
//! files by the real binary.
//!
//! Whether the planner avoids the vessels (and so what the encounters say) is the core's
//! business: these tests check structure, and that exit codes follow `vessel_breaches`.

use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::{Run, assert_one_line, read_json, run_in};

/// Own ship 12 Nm due north at 12 kn; one vessel 20 Nm ahead, southbound at 12 kn: head-on.
const HEAD_ON: &str = r#"
name = "head-on"
[ship]
position = [0.0, 0.0]
course = 0.0
speed = 12
[goal]
position = [0.0, 12.0]
[planner]
safety_distance = 1.0
detection_range = 1.5
[[vessels]]
position = [0.0, 20.0]
course = 180.0
speed = 12.0
radius = 0.1
"#;

const ENCOUNTER_KEYS: [&str; 10] = [
    "vessel",
    "encounter",
    "role",
    "rule",
    "dangerous_from_s",
    "first_alteration",
    "dcpa_nm",
    "tcpa_s",
    "compliance",
    "breaches",
];

fn write(dir: &Path, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, contents).unwrap();
    p
}

fn example(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(rel)
}

/// Checks one `encounters` entry: every key, with a value of its kind.
fn check_encounter(e: &Value, vessel: usize) {
    for key in ENCOUNTER_KEYS {
        assert!(e.get(key).is_some(), "{key} missing in {e}");
    }
    assert_eq!(e["vessel"], vessel, "{e}");
    let encounter = e["encounter"].as_str().unwrap();
    assert!(
        [
            "head_on",
            "crossing_give_way",
            "crossing_stand_on",
            "overtaking",
            "being_overtaken",
            "safe"
        ]
        .contains(&encounter),
        "{e}"
    );
    assert!(
        e["role"].is_null() || ["give_way", "stand_on"].contains(&e["role"].as_str().unwrap()),
        "{e}"
    );
    assert!(
        e["rule"].is_null() || (13..=17).contains(&e["rule"].as_u64().unwrap()),
        "{e}"
    );
    assert!(e["dcpa_nm"].is_number() && e["tcpa_s"].is_number(), "{e}");
    let a = &e["first_alteration"];
    if !a.is_null() {
        assert!(a["t_s"].is_number() && a["size_deg"].is_number(), "{e}");
        assert!(
            ["port", "starboard"].contains(&a["side"].as_str().unwrap()),
            "{e}"
        );
    }
    let compliance = e["compliance"].as_str().unwrap();
    assert!(
        ["complied", "breached", "not_applicable"].contains(&compliance),
        "{e}"
    );
    let breaches = e["breaches"].as_array().unwrap();
    assert_eq!(compliance == "breached", !breaches.is_empty(), "{e}");
    for b in breaches {
        assert!(!b.as_str().unwrap().contains('\n'), "{e}");
    }
}

/// Checks the report's traffic parts against `vessels` vessels and the exit code of `r`:
/// one encounter per vessel in order, vessel breaches well formed, and exit 1 with a line
/// naming the vessel when there are any.
fn check_traffic(r: &Run, report: &Value, vessels: usize) {
    let encounters = report["encounters"].as_array().expect("encounters array");
    assert_eq!(encounters.len(), vessels, "{encounters:?}");
    for (k, e) in encounters.iter().enumerate() {
        check_encounter(e, k);
    }
    assert!(r.stdout.contains("  encounters: #0 "), "{}", r.stdout);
    let breaches = report["vessel_breaches"]
        .as_array()
        .expect("vessel_breaches");
    for b in breaches {
        for key in ["vessel", "t_s", "distance_nm", "required_nm"] {
            assert!(b[key].is_number(), "{key} in {b}");
        }
        assert!(b["vessel"].as_u64().unwrap() < vessels as u64);
    }
    if !breaches.is_empty() {
        assert_eq!(
            r.code, 1,
            "vessel breaches but exit {}: {}",
            r.code, r.stderr
        );
        let v = breaches[0]["vessel"].as_u64().unwrap();
        assert!(
            r.stderr
                .lines()
                .any(|l| l.contains(&format!("vessels[{v}]")) && l.contains(" Nm ")),
            "{}",
            r.stderr
        );
    } else if report["status"] == "reached" {
        assert_eq!(r.code, 0, "{}", r.stderr);
    } else {
        assert_eq!(r.code, 1, "{}", r.stderr);
    }
}

#[test]
fn a_head_on_vessel_is_in_the_report_the_csv_and_the_exit_code() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "head-on.toml", HEAD_ON);
    let r = run_in(
        dir.path(),
        &[
            "plan",
            "head-on.toml",
            "-o",
            "report.json",
            "--csv",
            "route.csv",
        ],
    );
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
    let report = read_json(&dir.path().join("report.json"));
    check_traffic(&r, &report, 1);
    // The old fields are all there.
    for key in [
        "status",
        "steps",
        "path_length_nm",
        "points",
        "safety_distance_nm",
    ] {
        assert!(report.get(key).is_some(), "{key}");
    }
    let csv = fs::read_to_string(dir.path().join("route.csv")).unwrap();
    let mut rows = csv.lines();
    assert_eq!(
        rows.next().unwrap(),
        "t_s,x_nm,y_nm,course_deg,v0_distance_nm,v0_dcpa_nm,v0_tcpa_s"
    );
    // At the start: 20 Nm apart, closing head-on at 24 kn, CPA 0 Nm in 3000 s.
    let first: Vec<f64> = rows
        .next()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(first.len(), 7);
    assert!((first[4] - 20.0).abs() < 1e-9, "{first:?}");
    assert!(first[5].abs() < 1e-9, "{first:?}");
    assert!((first[6] - 3000.0).abs() < 1e-6, "{first:?}");
    assert_eq!(rows.count(), report["points"].as_array().unwrap().len() - 1);
}

#[test]
fn without_vessels_nothing_changes() {
    let dir = tempfile::tempdir().unwrap();
    let text = HEAD_ON.split("[[vessels]]").next().unwrap();
    write(dir.path(), "open.toml", text);
    let r = run_in(
        dir.path(),
        &[
            "plan",
            "open.toml",
            "-o",
            "report.json",
            "--csv",
            "route.csv",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert!(!r.stdout.contains("encounters"), "{}", r.stdout);
    let report = read_json(&dir.path().join("report.json"));
    assert_eq!(report["encounters"], serde_json::json!([]));
    assert_eq!(report["vessel_breaches"], serde_json::json!([]));
    let csv = fs::read_to_string(dir.path().join("route.csv")).unwrap();
    assert_eq!(csv.lines().next(), Some("t_s,x_nm,y_nm,course_deg"));
}

#[test]
fn colregs_settings_are_read_and_bad_ones_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let good = format!("{HEAD_ON}[colregs]\nhorizon = 900\nmin_alteration = 35\n");
    write(dir.path(), "good.toml", &good);
    let r = run_in(dir.path(), &["plan", "good.toml", "-o", "report.json"]);
    assert!(r.code == 0 || r.code == 1, "{}", r.stderr);
    for (name, table, needles) in [
        (
            "neg.toml",
            "[colregs]\nhorizon = -5\n",
            &["neg.toml", "colregs.horizon = -5", "greater than 0"][..],
        ),
        (
            "wide.toml",
            "[colregs]\nhead_on_bearing = 100\n",
            &["colregs.head_on_bearing = 100", "90"][..],
        ),
        (
            "typo.toml",
            "[colregs]\nhorizn = 900\n",
            &["colregs.horizn", "did you mean 'horizon'"][..],
        ),
        (
            "type.toml",
            "[colregs]\nstand_on_act_range = \"two\"\n",
            &["colregs.stand_on_act_range", "expected a number"][..],
        ),
    ] {
        write(dir.path(), name, format!("{HEAD_ON}{table}"));
        let r = run_in(dir.path(), &["plan", name, "-o", "bad.json"]);
        assert_eq!(r.code, 2, "{name}: {}", r.stderr);
        let line = assert_one_line(&r);
        for n in needles {
            assert!(line.contains(n), "{name}: {line} lacks {n}");
        }
        assert!(!dir.path().join("bad.json").exists());
    }
    let json = r#"{"ship": {"position": [0, 0], "course": 0, "speed": 10},
        "goal": {"position": [0, 12]}, "colregs": {"min_alteration": 0}}"#;
    write(dir.path(), "bad.json.in", json);
    fs::rename(dir.path().join("bad.json.in"), dir.path().join("c.json")).unwrap();
    let r = run_in(dir.path(), &["plan", "c.json", "-o", "bad.json"]);
    assert_eq!(r.code, 2);
    let line = assert_one_line(&r);
    assert!(
        line.contains("c.json: colregs.min_alteration = 0"),
        "{line}"
    );
}

// ---- AIS ----

const SAMPLE_SCENARIO: &str = "ais/bergen-approach.toml";
const SAMPLE_NMEA: &str = "ais/bergen-approach.nmea";

fn plan_sample(dir: &Path, extra: &[&str]) -> Run {
    let mut args: Vec<String> = vec![
        "plan".into(),
        example(SAMPLE_SCENARIO).display().to_string(),
        "--ais".into(),
        example(SAMPLE_NMEA).display().to_string(),
        "-o".into(),
        "report.json".into(),
        "--csv".into(),
        "route.csv".into(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    run_in(dir, &args)
}

/// The CSV's header and first row.
fn first_row(dir: &Path) -> (Vec<String>, Vec<f64>) {
    let csv = fs::read_to_string(dir.join("route.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let row = lines
        .next()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    (header, row)
}

/// The bundled sample is what its scenario's comment says: every sentence that is meant to
/// be good has a checksum that matches (computed here, not by the reader), and exactly three
/// lines are broken.
#[test]
fn the_bundled_ais_sample_has_good_checksums_and_three_broken_lines() {
    let text = fs::read_to_string(example(SAMPLE_NMEA)).unwrap();
    let mut good = 0;
    let mut broken = 0;
    for line in text.lines() {
        let sentence = line.rsplit('\\').next().unwrap();
        let ok = sentence
            .strip_prefix('!')
            .and_then(|s| s.rsplit_once('*'))
            .is_some_and(|(body, hex)| {
                u8::from_str_radix(hex, 16) == Ok(body.bytes().fold(0, |a, b| a ^ b))
            });
        if ok { good += 1 } else { broken += 1 }
    }
    assert_eq!((good, broken), (6, 3), "{text}");
    let read = seafield_io::ais::read_ais(&text);
    assert_eq!((read.used, read.skipped), (6, 3), "{read:?}");
    let mmsis: Vec<u32> = read.targets.iter().map(|t| t.mmsi).collect();
    assert_eq!(mmsis, [257_000_001, 257_000_002, 257_999_999]);
    assert!(read.targets[2].own_vessel);
    assert_eq!(read.targets[0].name(), Some("NORDIC STAR"));
}

#[test]
fn ais_targets_join_the_plan_as_vessels() {
    let dir = tempfile::tempdir().unwrap();
    let r = plan_sample(dir.path(), &["--at", "2024-05-01T12:00:00Z"]);
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
    // The broken lines: counted on one line, not fatal.
    let skipped: Vec<&str> = r.stderr.lines().filter(|l| l.contains("skipped")).collect();
    assert_eq!(skipped.len(), 1, "{}", r.stderr);
    assert!(
        skipped[0].starts_with("seafield: warning: ")
            && skipped[0].contains("bergen-approach.nmea")
            && skipped[0].contains("skipped 3 of 9 lines"),
        "{}",
        skipped[0]
    );
    assert!(
        r.stdout
            .contains("2 targets as vessels[0] to [1] at 2024-05-01T12:00:00Z"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("own ship (AIVDO) left out"),
        "{}",
        r.stdout
    );
    let report = read_json(&dir.path().join("report.json"));
    check_traffic(&r, &report, 2);
    let (header, row) = first_row(dir.path());
    assert_eq!(header.len(), 6 + 2 * 3, "{header:?}");
    assert_eq!(header[6], "v0_distance_nm");
    assert_eq!(header[11], "v1_tcpa_s");
    // NORDIC STAR, reported at 60.2483 N 20 s before, southbound at 12 kn: about 14.87 Nm
    // north of own ship at 60 N, straight ahead (DCPA ~ 0).
    assert!((row[6] - 14.87).abs() < 0.02, "{row:?}");
    assert!(row[7] < 0.01, "{row:?}");

    // Ten minutes later she is 2 Nm further south.
    let later = tempfile::tempdir().unwrap();
    let r = plan_sample(later.path(), &["--at", "1714565400"]);
    assert!(
        r.stdout.contains("at 2024-05-01T12:10:00Z (--at)"),
        "{}",
        r.stdout
    );
    let (_, row10) = first_row(later.path());
    assert!((row[6] - row10[6] - 2.0).abs() < 0.01, "{row:?} {row10:?}");

    // Without --at: the latest report's time, 12:00:00.
    let default = tempfile::tempdir().unwrap();
    let r = plan_sample(default.path(), &[]);
    assert!(
        r.stdout.contains("at 2024-05-01T12:00:00Z (latest report)"),
        "{}",
        r.stdout
    );
    let (_, row0) = first_row(default.path());
    assert_eq!(row0, row);
}

#[test]
fn ais_needs_a_frame_a_readable_file_and_a_good_time() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "plane.toml", HEAD_ON);
    let nmea = example(SAMPLE_NMEA).display().to_string();
    let r = run_in(
        dir.path(),
        &["plan", "plane.toml", "--ais", &nmea, "-o", "report.json"],
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    let line = assert_one_line(&r);
    assert!(
        line.contains("plane.toml") && line.contains("[frame]"),
        "{line}"
    );
    assert!(!dir.path().join("report.json").exists());

    let scenario = example(SAMPLE_SCENARIO).display().to_string();
    let r = run_in(
        dir.path(),
        &[
            "plan",
            &scenario,
            "--ais",
            "missing.nmea",
            "-o",
            "report.json",
        ],
    );
    assert_eq!(r.code, 2);
    let line = assert_one_line(&r);
    assert!(line.contains("missing.nmea: cannot read"), "{line}");

    let r = run_in(
        dir.path(),
        &[
            "plan",
            &scenario,
            "--ais",
            &nmea,
            "--at",
            "noon",
            "-o",
            "report.json",
        ],
    );
    assert_eq!(r.code, 2);
    let line = assert_one_line(&r);
    assert!(line.contains("--at") && line.contains("\"noon\""), "{line}");

    let r = run_in(
        dir.path(),
        &["plan", &scenario, "--at", "1714565400", "-o", "report.json"],
    );
    assert_eq!(r.code, 2, "--at without --ais");
    assert!(assert_one_line(&r).contains("--ais"));

    // Reports without receive times cannot be dead-reckoned to a given time.
    let text = fs::read_to_string(example(SAMPLE_NMEA)).unwrap();
    let untimed: String = text
        .lines()
        .map(|l| format!("{}\n", l.rsplit('\\').next().unwrap()))
        .collect();
    write(dir.path(), "untimed.nmea", untimed);
    let r = run_in(
        dir.path(),
        &[
            "plan",
            &scenario,
            "--ais",
            "untimed.nmea",
            "--at",
            "1714565400",
            "-o",
            "report.json",
        ],
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    let line = assert_one_line(&r);
    assert!(
        line.contains("untimed.nmea") && line.contains("receive times"),
        "{line}"
    );
    // ...but without --at they are taken where last reported.
    let r = run_in(
        dir.path(),
        &[
            "plan",
            &scenario,
            "--ais",
            "untimed.nmea",
            "-o",
            "report.json",
        ],
    );
    assert!(r.code == 0 || r.code == 1, "{}", r.stderr);
    assert!(r.stdout.contains("where last reported"), "{}", r.stdout);

    // An output may not overwrite the AIS file.
    write(dir.path(), "copy.nmea", &text);
    let r = run_in(
        dir.path(),
        &["plan", &scenario, "--ais", "copy.nmea", "-o", "copy.nmea"],
    );
    assert_eq!(r.code, 2);
    assert!(assert_one_line(&r).contains("overwrite the AIS file"));
    assert_eq!(
        fs::read_to_string(dir.path().join("copy.nmea")).unwrap(),
        text
    );
}

#[test]
fn garbage_ais_input_is_never_fatal() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = example(SAMPLE_SCENARIO).display().to_string();
    let mut junk: Vec<u8> =
        b"!AIVDM,1,1,,A,13m62@@P1pPBCp0RNJt7\n\xff\xfe\x00binary\n$GPGGA,x*00\n".to_vec();
    junk.extend(std::iter::repeat_n(b'!', 5000));
    write(dir.path(), "junk.nmea", &junk);
    let r = run_in(
        dir.path(),
        &["plan", &scenario, "--ais", "junk.nmea", "-o", "report.json"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(
        r.stderr.lines().filter(|l| l.contains("skipped")).count(),
        1,
        "{}",
        r.stderr
    );
    assert!(r.stdout.contains("0 targets"), "{}", r.stdout);
}

#[test]
fn a_crowded_picture_names_only_the_dangerous_vessels_in_the_summary() {
    // The head-on vessel and twelve far to the east, on courses away: never dangerous.
    let mut text = HEAD_ON.to_owned();
    for k in 0..12 {
        text += &format!(
            "[[vessels]]\nposition = [{}, 5.0]\ncourse = 90.0\nspeed = 8.0\n",
            40.0 + 3.0 * k as f64
        );
    }
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "crowd.toml", &text);
    let r = run_in(dir.path(), &["plan", "crowd.toml", "-o", "report.json"]);
    let report = read_json(&dir.path().join("report.json"));
    check_traffic(&r, &report, 13);
    let line = r
        .stdout
        .lines()
        .find(|l| l.starts_with("  encounters: "))
        .expect("an encounters line");
    assert!(line.starts_with("  encounters: #0 head-on"), "{line}");
    assert!(line.ends_with(", 12 more never dangerous"), "{line}");
}

#[test]
fn a_crowded_picture_names_at_most_eight_dangerous_vessels_the_closest() {
    // The head-on vessel and 29 crossing from starboard, each timed to meet the ship on
    // its track (at (0, y) when it is there): many become dangerous.
    let mut text = HEAD_ON.to_owned();
    for k in 1..30 {
        let y = 1.0 + 0.35 * k as f64;
        text += &format!(
            "[[vessels]]\nposition = [{y}, {y}]\ncourse = 270.0\nspeed = 12.0\nradius = 0.1\n"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "line.toml", &text);
    let r = run_in(dir.path(), &["plan", "line.toml", "-o", "report.json"]);
    let report = read_json(&dir.path().join("report.json"));
    check_traffic(&r, &report, 30);
    let encounters = report["encounters"].as_array().unwrap();
    let mut dangerous: Vec<(f64, u64)> = encounters
        .iter()
        .filter(|e| e["encounter"] != "safe")
        .map(|e| {
            (
                e["dcpa_nm"].as_f64().unwrap(),
                e["vessel"].as_u64().unwrap(),
            )
        })
        .collect();
    assert!(dangerous.len() > 8, "{} dangerous", dangerous.len());
    let line = r
        .stdout
        .lines()
        .find(|l| l.starts_with("  encounters: "))
        .expect("an encounters line");
    let more = dangerous.len() - 8;
    assert!(
        line.contains(&format!(", {more} more dangerous (in the report), ")),
        "{line}"
    );
    assert!(line.ends_with(" more never dangerous"), "{line}");
    // The eight named are the closest, in the order of the vessels.
    dangerous.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut closest: Vec<u64> = dangerous[..8].iter().map(|d| d.1).collect();
    closest.sort_unstable();
    let named: Vec<u64> = line
        .split('#')
        .skip(1)
        .map(|w| w.split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(named, closest, "{line}");
}
