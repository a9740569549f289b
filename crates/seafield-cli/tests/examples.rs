//! The bundled examples, planned by the real binary, with the routes checked against the
//! scenario files independently of the planner's own bookkeeping.

use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::{read_json, run_in};

fn example(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(rel)
}

/// Plans `rel`; returns the exit code, stderr and the report.
fn plan(rel: &str) -> (i32, String, Value) {
    let dir = tempfile::tempdir().unwrap();
    let file = example(rel);
    let r = run_in(
        dir.path(),
        &[
            Path::new("plan"),
            &file,
            Path::new("--output"),
            Path::new("report.json"),
        ],
    );
    (r.code, r.stderr, read_json(&dir.path().join("report.json")))
}

/// Smallest clearance of the report's route to the scenario's obstacles, brute force.
fn route_clearance(rel: &str, report: &Value) -> f64 {
    let scenario = seafield_io::read_scenario(&example(rel)).unwrap();
    let pts: Vec<seafield::Vec2> = report["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| seafield::Vec2::new(p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap()))
        .collect();
    pts.windows(2)
        .flat_map(|w| {
            scenario
                .obstacles
                .iter()
                .map(move |o| o.segment_clearance_nm(w[0], w[1]))
        })
        .fold(f64::INFINITY, f64::min)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn the_papers_four_situations_are_planned_safely_and_short() {
    for n in 1..=4 {
        let rel = format!("paper/situation-{n}.toml");
        let (code, stderr, r) = plan(&rel);
        assert_eq!(code, 0, "{rel}: {stderr}");
        assert_eq!(r["status"], "reached");
        let c = route_clearance(&rel, &r);
        assert!(c >= 1.0 - 1e-9, "{rel}: clearance {c}");
        assert!(
            (f(&r["min_clearance_nm"]) - c).abs() < 1e-9,
            "{rel}: reported {} vs {c}",
            r["min_clearance_nm"]
        );
        assert!(
            f(&r["length_ratio"]) <= 1.1,
            "{rel}: ratio {}",
            r["length_ratio"]
        );
        let first = &r["points"][0];
        assert_eq!(
            (f(&first["t"]), f(&first["x"]), f(&first["y"])),
            (0.0, 0.0, 0.0)
        );
        let last = r["points"].as_array().unwrap().last().unwrap().clone();
        let goal_y = if n == 4 { 14.0 } else { 12.0 };
        assert!(
            f(&last["x"]).hypot(f(&last["y"]) - goal_y) <= 0.2 + 1e-9,
            "{rel}"
        );
    }
}

#[test]
fn the_u_trap_of_situation_4_is_escaped_and_the_escape_reported() {
    let (_, _, r) = plan("paper/situation-4.toml");
    assert!(r["escapes"].as_u64().unwrap() >= 1);
    let e = &r["escape_points"][0];
    assert_eq!(e["strategy"], "guide");
    assert!(e["x"].is_f64() && e["y"].is_f64());
}

#[test]
fn a_passage_just_wider_than_twice_the_safety_distance_is_used() {
    for rel in [
        "traps/narrow-passage.toml",
        "traps/narrow-passage-turn-limited.toml",
    ] {
        let (code, stderr, r) = plan(rel);
        assert_eq!(code, 0, "{rel}: {stderr}");
        let c = route_clearance(rel, &r);
        // Through the 2.1 Nm passage: 1.05 Nm from both sides at best; round the 30 Nm
        // coasts it would be much longer.
        assert!((1.0 - 1e-9..=1.051).contains(&c), "{rel}: clearance {c}");
        assert!(
            f(&r["path_length_nm"]) < 14.0,
            "{rel}: length {}",
            r["path_length_nm"]
        );
    }
}

#[test]
fn an_enclosed_goal_is_reported_unreachable_with_exit_1() {
    let (code, stderr, r) = plan("traps/enclosed-goal.toml");
    assert_eq!(code, 1);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("unreachable"), "{stderr}");
    assert_eq!(r["status"], "unreachable");
    assert!(
        r["reason"].as_str().unwrap().contains("barrier"),
        "{}",
        r["reason"]
    );
    assert!(route_clearance("traps/enclosed-goal.toml", &r) >= 1.0 - 1e-9);
}
