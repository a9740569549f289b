//! Runs the real `seafield generate` and `seafield bench` in temporary directories.

use std::collections::BTreeMap;
use std::ffi::OsStr;
use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::{Run, assert_one_line, read_json, run_in};

const CATEGORIES: [&str; 10] = [
    "circle-field",
    "u-trap",
    "v-trap",
    "channel",
    "enclosed",
    "offset-gap",
    "bend-channel",
    "bay",
    "boundary-start",
    "dense-field",
];

/// The categories proven on the grid, with default planner settings (safety 1 Nm); the
/// planner is required to answer them all right.
const GRID_PROVEN: [&str; 5] = ["circle-field", "u-trap", "v-trap", "channel", "enclosed"];

/// Every grid-proven category of the bench JSON `v` answered right: every feasible
/// scenario reached, every infeasible one reported unreachable.
fn grid_proven_all_right(v: &Value) {
    for c in v["categories"].as_array().unwrap() {
        if !GRID_PROVEN.contains(&c["category"].as_str().unwrap()) {
            continue;
        }
        assert_eq!(n(&c["reached"]), n(&c["feasible"]), "{c}");
        assert_eq!(n(&c["unreachable_reported"]), n(&c["infeasible"]), "{c}");
    }
}

/// The files of `dir`, sorted by name.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

fn names(paths: &[PathBuf]) -> Vec<String> {
    paths
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect()
}

fn n(v: &Value) -> u64 {
    v.as_u64().unwrap_or_else(|| panic!("not a count: {v}"))
}

/// Runs `generate --random N --seed S --out DIR` plus `extra` in `dir`, expecting success.
fn generate(dir: &Path, n: u64, seed: u64, out: &str, extra: &[&str]) -> Run {
    let (n, seed) = (n.to_string(), seed.to_string());
    let mut args = vec!["generate", "--random", &n, "--seed", &seed, "--out", out];
    args.extend_from_slice(extra);
    let r = run_in(dir, &args);
    assert_eq!(r.code, 0, "generate failed: {}", r.stderr);
    r
}

/// The checks every bench JSON must pass whatever the planner does: the counts add up,
/// every route keeps the safety distance, no infeasible scenario is claimed reached, and
/// the exit code says whether every feasible one was reached.
fn check_bench(r: &Run, v: &Value, scenarios: u64) {
    assert!(r.code == 0 || r.code == 1, "exit {}: {}", r.code, r.stderr);
    assert_eq!(n(&v["scenarios"]), scenarios);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len() as u64, scenarios);
    let total = &v["total"];
    assert_eq!(n(&total["scenarios"]), scenarios);
    assert_eq!(n(&total["safety_violations"]), 0, "{}", r.stdout);
    assert_eq!(n(&total["wrong_claims"]), 0, "{}", r.stdout);
    assert_eq!(
        n(&total["feasible"]) + n(&total["infeasible"]) + n(&total["unknown"]),
        scenarios
    );
    let by_category: u64 = v["categories"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| n(&c["scenarios"]))
        .sum();
    assert_eq!(by_category, scenarios);
    let not_reached = rows
        .iter()
        .filter(|r| r["feasibility"] == "feasible" && r["status"] != "reached")
        .count() as u64;
    assert_eq!(n(&total["not_reached_feasible"]), not_reached);
    assert_eq!(n(&total["reached"]) + not_reached, n(&total["feasible"]));
    for row in rows {
        assert_eq!(row["safety_violation"], false, "{row}");
        assert!(row["plan_time_us"].as_f64().unwrap() > 0.0, "{row}");
        let c = row["checked_min_clearance_nm"].as_f64().unwrap();
        if GRID_PROVEN.contains(&row["category"].as_str().unwrap()) {
            assert!(c >= 1.0 - 1e-9, "{row}");
        }
        let m = row["min_clearance_nm"].as_f64().unwrap();
        assert!(
            (c - m).abs() < 1e-6,
            "metrics and the check disagree: {row}"
        );
        // The shortest safe length is that of the guide, which goes round polygons
        // circumscribing the inflated circles: a route can be a little shorter.
        if let Some(ratio) = row["length_ratio"].as_f64() {
            assert_eq!(row["status"], "reached", "{row}");
            assert!(ratio > 0.99, "{row}");
        }
    }
    let passed = not_reached == 0;
    assert_eq!(v["passed"], passed);
    assert_eq!(r.code, if passed { 0 } else { 1 }, "{}", r.stderr);
    if passed {
        assert!(r.stderr.is_empty(), "{}", r.stderr);
    } else {
        let line = assert_one_line(r);
        assert!(line.contains("not reached"), "{line}");
    }
    // The table: a header, one line per category, a rule and the total.
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert!(lines[0].starts_with("category") && lines[0].contains("violations"));
    let categories = v["categories"].as_array().unwrap().len();
    assert!(lines[categories + 1].starts_with("----"), "{}", r.stdout);
    assert!(lines[categories + 2].starts_with("total"), "{}", r.stdout);
    assert!(r.stdout.contains("plans/s"), "{}", r.stdout);
}

#[test]
fn generate_writes_scenarios_that_plan_accepts_with_their_ground_truth() {
    let dir = tempfile::tempdir().unwrap();
    let r = generate(dir.path(), 10, 3, "tmp", &[]);
    let paths = files(&dir.path().join("tmp"));
    let got = names(&paths);
    assert_eq!(got.len(), 10, "{got:?}");
    for i in 0..10 {
        let want = format!("{}-{i}.toml", CATEGORIES[i % 10]);
        assert!(got.contains(&want), "{want} not in {got:?}");
    }
    for c in CATEGORIES {
        let line = r
            .stdout
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{c} ")))
            .unwrap_or_else(|| panic!("no line for {c}: {}", r.stdout));
        let truth = if c == "enclosed" {
            "infeasible"
        } else {
            "feasible"
        };
        assert!(
            line.split_whitespace().eq([c, "1", truth]),
            "{line:?} in {}",
            r.stdout
        );
    }
    for p in &paths {
        let text = fs::read_to_string(p).unwrap();
        let name = text.lines().next().unwrap();
        let enclosed = p
            .file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("enclosed");
        let truth = if enclosed {
            "(infeasible)\""
        } else {
            "(feasible)\""
        };
        assert!(
            name.starts_with("name = \"") && name.ends_with(truth),
            "{name}"
        );
        let out = dir.path().join("report.json");
        let r = run_in(
            dir.path(),
            &[
                OsStr::new("plan"),
                p.as_os_str(),
                OsStr::new("-o"),
                out.as_os_str(),
            ],
        );
        assert!(
            r.code == 0 || r.code == 1,
            "plan refused {}: {}",
            p.display(),
            r.stderr
        );
        let report = read_json(&out);
        assert!(report["status"].is_string());
    }
}

#[test]
fn json_files_are_accepted_too() {
    let dir = tempfile::tempdir().unwrap();
    generate(dir.path(), 5, 8, "j", &["--json"]);
    let paths = files(&dir.path().join("j"));
    assert_eq!(paths.len(), 5);
    for p in &paths {
        assert_eq!(p.extension().unwrap(), "json");
        let v = read_json(p);
        assert!(v["name"].as_str().unwrap().ends_with("feasible)"), "{v}");
        let r = run_in(
            dir.path(),
            &[
                OsStr::new("plan"),
                p.as_os_str(),
                OsStr::new("-o"),
                OsStr::new("r.json"),
            ],
        );
        assert!(
            r.code == 0 || r.code == 1,
            "plan refused {}: {}",
            p.display(),
            r.stderr
        );
    }
    let r = run_in(dir.path(), &["bench", "j", "--json", "b.json"]);
    check_bench(&r, &read_json(&dir.path().join("b.json")), 5);
}

#[test]
fn the_same_seed_gives_the_same_files_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    generate(dir.path(), 10, 3, "a", &[]);
    generate(dir.path(), 10, 3, "b", &[]);
    generate(dir.path(), 10, 4, "c", &[]);
    let (a, b, c) = (
        files(&dir.path().join("a")),
        files(&dir.path().join("b")),
        files(&dir.path().join("c")),
    );
    assert_eq!(names(&a), names(&b));
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(
            fs::read(x).unwrap(),
            fs::read(y).unwrap(),
            "{}",
            x.display()
        );
    }
    let differ = a
        .iter()
        .zip(&c)
        .filter(|(x, y)| fs::read(x).unwrap() != fs::read(y).unwrap())
        .count();
    assert_eq!(differ, 10, "another seed gives other scenarios");
    // A single category takes the seeds S, S + 1, ...: its name says which.
    generate(dir.path(), 2, 12, "u", &["--category", "u-trap"]);
    let u = files(&dir.path().join("u"));
    assert_eq!(names(&u), ["u-trap-0.toml", "u-trap-1.toml"]);
    let first = fs::read_to_string(&u[1]).unwrap();
    assert!(
        first.starts_with("name = \"u-trap #13 (feasible)\"\n"),
        "{first}"
    );
}

#[test]
fn bench_of_a_generated_folder_checks_every_scenario() {
    let dir = tempfile::tempdir().unwrap();
    generate(dir.path(), 10, 3, "tmp", &[]);
    let r = run_in(dir.path(), &["bench", "tmp", "--json", "out.json"]);
    let v = read_json(&dir.path().join("out.json"));
    check_bench(&r, &v, 10);
    assert_eq!(n(&v["total"]["feasible"]), 9);
    assert_eq!(n(&v["total"]["infeasible"]), 1);
    let cats: BTreeMap<String, u64> = v["categories"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["category"].as_str().unwrap().to_owned(),
                n(&c["scenarios"]),
            )
        })
        .collect();
    assert_eq!(
        cats,
        CATEGORIES.iter().map(|c| ((*c).to_owned(), 1)).collect()
    );
    for row in v["rows"].as_array().unwrap() {
        assert_eq!(row["truth_source"], "name", "{row}");
        assert!(row["file"].as_str().unwrap().starts_with("tmp"), "{row}");
    }
    // The output file is not read as a scenario on the next run.
    let r = run_in(dir.path(), &["bench", ".", "--json", "out.json"]);
    check_bench(&r, &read_json(&dir.path().join("out.json")), 10);
    // But a scenario is never taken for one and overwritten: in the folder, or alone.
    let victim = dir.path().join("tmp/channel-3.toml");
    let before = std::fs::read(&victim).unwrap();
    for args in [
        &["bench", "tmp", "--json", "tmp/channel-3.toml"][..],
        &[
            "bench",
            "tmp/channel-3.toml",
            "--json",
            "./tmp/channel-3.toml",
        ],
    ] {
        let r = run_in(dir.path(), args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(
            assert_one_line(&r).contains("would overwrite"),
            "{}",
            r.stderr
        );
        assert_eq!(std::fs::read(&victim).unwrap(), before);
    }
}

/// Planning the generated scenarios directly and from their files gives the same routes:
/// the files hold the scenarios exactly.
#[test]
fn files_and_generated_scenarios_plan_the_same() {
    let dir = tempfile::tempdir().unwrap();
    generate(dir.path(), 10, 3, "tmp", &[]);
    let a = run_in(dir.path(), &["bench", "tmp", "--json", "a.json"]);
    let b = run_in(
        dir.path(),
        &["bench", "--random", "10", "--seed", "3", "--json", "b.json"],
    );
    let (ra, rb) = (a, b);
    let (a, b) = (
        read_json(&dir.path().join("a.json")),
        read_json(&dir.path().join("b.json")),
    );
    check_bench(&ra, &a, 10);
    check_bench(&rb, &b, 10);
    let key = |r: &Value| {
        let name = r["name"].as_str().unwrap();
        let name = name.rsplit_once(" (").map_or(name, |(n, _)| n).to_owned();
        (
            name,
            r["status"].to_string(),
            r["steps"].to_string(),
            r["length_nm"].to_string(),
        )
    };
    let mut ra: Vec<_> = a["rows"].as_array().unwrap().iter().map(key).collect();
    let mut rb: Vec<_> = b["rows"].as_array().unwrap().iter().map(key).collect();
    ra.sort();
    rb.sort();
    assert_eq!(ra, rb);
    assert_eq!(a["total"]["reached"], b["total"]["reached"]);
}

#[test]
fn bench_of_random_scenarios_writes_every_row() {
    let dir = tempfile::tempdir().unwrap();
    let r = run_in(
        dir.path(),
        &[
            "bench",
            "--random",
            "30",
            "--seed",
            "1",
            "--json",
            "out.json",
            "--threads",
            "2",
        ],
    );
    let v = read_json(&dir.path().join("out.json"));
    check_bench(&r, &v, 30);
    assert_eq!(n(&v["threads"]), 2);
    assert_eq!(n(&v["source"]["random"]), 30);
    assert_eq!(n(&v["total"]["feasible"]), 27);
    assert_eq!(n(&v["total"]["infeasible"]), 3);
    for c in v["categories"].as_array().unwrap() {
        assert_eq!(n(&c["scenarios"]), 3, "{c}");
    }
    for (i, row) in v["rows"].as_array().unwrap().iter().enumerate() {
        assert_eq!(n(&row["index"]), i as u64);
        assert_eq!(row["category"], CATEGORIES[i % 10]);
        assert_eq!(row["truth_source"], "generator");
        for key in [
            "seed",
            "feasibility",
            "status",
            "steps",
            "length_nm",
            "min_clearance_nm",
            "max_course_change_deg",
            "escapes",
            "plan_time_us",
        ] {
            assert!(!row[key].is_null(), "{key} in {row}");
        }
    }
    assert!(v["plans_per_s"].as_f64().unwrap() > 0.0);
}

/// The acceptance test of the planner itself on the grid-proven categories: every feasible
/// scenario reached, every enclosed one reported unreachable. (The witnessed categories
/// of issue 6 are not required yet: the planner does not reach them all.)
#[test]
fn every_grid_proven_scenario_is_answered_right() {
    let dir = tempfile::tempdir().unwrap();
    let r = run_in(
        dir.path(),
        &[
            "bench", "--random", "50", "--seed", "1", "--json", "out.json",
        ],
    );
    let v = read_json(&dir.path().join("out.json"));
    check_bench(&r, &v, 50);
    grid_proven_all_right(&v);
    generate(dir.path(), 10, 3, "tmp", &[]);
    let r = run_in(dir.path(), &["bench", "tmp", "--json", "tmp.json"]);
    let v = read_json(&dir.path().join("tmp.json"));
    check_bench(&r, &v, 10);
    grid_proven_all_right(&v);
}

/// The witnessed categories run alone with --category, each scenario with its witness's
/// settings: none has a safety violation or a wrong claim whatever the planner reaches.
#[test]
fn witnessed_categories_run_alone() {
    let dir = tempfile::tempdir().unwrap();
    for c in &CATEGORIES[5..] {
        let json = format!("{c}.json");
        let r = run_in(
            dir.path(),
            &["bench", "--random", "2", "--category", c, "--json", &json],
        );
        let v = read_json(&dir.path().join(&json));
        check_bench(&r, &v, 2);
        assert_eq!(v["categories"].as_array().unwrap().len(), 1);
        assert_eq!(v["categories"][0]["category"], *c);
        assert_eq!(n(&v["total"]["feasible"]), 2);
    }
}

#[test]
fn one_category_and_one_thread() {
    let dir = tempfile::tempdir().unwrap();
    let r = run_in(
        dir.path(),
        &[
            "bench",
            "--random",
            "4",
            "--category",
            "enclosed",
            "--threads",
            "1",
            "--json",
            "e.json",
        ],
    );
    let v = read_json(&dir.path().join("e.json"));
    check_bench(&r, &v, 4);
    assert_eq!(n(&v["threads"]), 1);
    assert_eq!(v["categories"].as_array().unwrap().len(), 1);
    assert_eq!(v["categories"][0]["category"], "enclosed");
    assert_eq!(n(&v["total"]["infeasible"]), 4);
    // Files filtered by category.
    generate(dir.path(), 10, 5, "tmp", &[]);
    let r = run_in(
        dir.path(),
        &["bench", "tmp", "--category", "u-trap", "--json", "u.json"],
    );
    check_bench(&r, &read_json(&dir.path().join("u.json")), 1);
}

#[test]
fn files_without_ground_truth_get_it_from_the_grid() {
    let dir = tempfile::tempdir().unwrap();
    let paper = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/paper");
    let r = run_in(
        dir.path(),
        &[
            OsStr::new("bench"),
            paper.as_os_str(),
            OsStr::new("--json"),
            OsStr::new("p.json"),
        ],
    );
    let v = read_json(&dir.path().join("p.json"));
    check_bench(&r, &v, 4);
    assert_eq!(v["categories"][0]["category"], "situation");
    for row in v["rows"].as_array().unwrap() {
        assert_eq!(row["truth_source"], "grid", "{row}");
        assert_eq!(row["feasibility"], "feasible", "{row}");
    }
}

#[test]
fn a_folder_with_a_bad_file_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    generate(dir.path(), 3, 1, "tmp", &[]);
    fs::write(
        dir.path().join("tmp").join("u-trap-99.toml"),
        "[ship]\nposition = [0, 0]\ncourse = 0\nspeed = -3\n[goal]\nposition = [0, 12]\n",
    )
    .unwrap();
    let r = run_in(dir.path(), &["bench", "tmp", "--json", "out.json"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let line = assert_one_line(&r);
    let file = Path::new("tmp").join("u-trap-99.toml");
    assert!(
        line.starts_with(&format!("seafield: {}: ship.speed = -3", file.display())),
        "{line}"
    );
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(!dir.path().join("out.json").exists());
}

#[test]
fn bad_arguments_exit_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    generate(dir.path(), 2, 1, "tmp", &[]);
    fs::create_dir(dir.path().join("empty")).unwrap();
    for (args, needle) in [
        (&["bench"][..], "--random"),
        (&["bench", "tmp", "--random", "3"], "cannot be used"),
        (&["bench", "tmp", "--seed", "3"], "--seed"),
        (
            &["bench", "--random", "3", "--category", "nope"],
            "unknown category 'nope'",
        ),
        (
            &["bench", "tmp", "--category", "nope"],
            "no scenario files of category 'nope'",
        ),
        (&["bench", "missing"], "missing: cannot read"),
        (&["bench", "empty"], "no scenario files"),
        (&["bench", "--random", "0"], "--random"),
        (&["bench", "--random", "2", "--threads", "0"], "--threads"),
        (
            &["bench", "--random", "2", "--json", "no/such/dir/out.json"],
            "does not exist",
        ),
        (&["generate", "--random", "2"], "--out"),
        (
            &[
                "generate",
                "--random",
                "2",
                "--out",
                "x",
                "--category",
                "nope",
            ],
            "nope",
        ),
        (
            &[
                "generate",
                "--random",
                "2",
                "--out",
                "tmp/circle-field-0.toml",
            ],
            "cannot create",
        ),
    ] {
        let r = run_in(dir.path(), args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        let line = assert_one_line(&r);
        assert!(line.contains(needle), "{args:?}: {line}");
        assert!(r.stdout.is_empty(), "{args:?}: {}", r.stdout);
    }
}

#[test]
fn the_help_explains_categories_columns_and_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    for cmd in ["generate", "bench"] {
        let r = run_in(dir.path(), &[cmd, "--help"]);
        assert_eq!(r.code, 0);
        for c in CATEGORIES {
            assert!(r.stdout.contains(c), "{cmd} --help lacks {c}");
        }
        assert!(r.stdout.contains("Exit codes:"), "{cmd}");
    }
    let r = run_in(dir.path(), &["bench", "--help"]);
    for column in [
        "violations",
        "unreachable",
        "wrong claims",
        "missed",
        "ratio mean",
        "turn worst",
        "ms/plan",
        "plans/s",
    ] {
        assert!(r.stdout.contains(column), "bench --help lacks {column}");
    }
    let r = run_in(dir.path(), &["--help"]);
    assert!(r.stdout.contains("generate") && r.stdout.contains("bench"));
}

#[test]
fn escape_override_compares_strategies() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("none.json");
    // Plain potential fields (no escape) get stuck in traps but never claim a wrong answer.
    let r = run_in(
        dir.path(),
        &[
            "bench",
            "--random",
            "10",
            "--seed",
            "1",
            "--category",
            "u-trap",
            "--escape",
            "none",
            "--json",
            json.to_str().unwrap(),
        ],
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(assert_one_line(&r).contains("stuck"), "{}", r.stderr);
    let v = read_json(&json);
    assert!(v.to_string().contains("\"stuck\""));
    // The default strategy reaches all of them.
    let r = run_in(
        dir.path(),
        &[
            "bench",
            "--random",
            "10",
            "--seed",
            "1",
            "--category",
            "u-trap",
            "--escape",
            "guide",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = run_in(dir.path(), &["bench", "--random", "2", "--escape", "bogus"]);
    assert_eq!(r.code, 2);
    assert!(assert_one_line(&r).contains("bogus"));
}

/// Runs `bench --encounters N --seed S --json FILE` plus `extra` in `dir`: the run and the
/// JSON.
fn bench_encounters(dir: &Path, n: u64, seed: u64, extra: &[&str]) -> (Run, Value) {
    let json = dir.join(format!("encounters-{n}-{seed}.json"));
    let (n_s, seed_s) = (n.to_string(), seed.to_string());
    let mut args = vec![
        "bench",
        "--encounters",
        &n_s,
        "--seed",
        &seed_s,
        "--json",
        json.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let r = run_in(dir, &args);
    assert!(r.code == 0 || r.code == 1, "exit {}: {}", r.code, r.stderr);
    let v = read_json(&json);
    (r, v)
}

/// The encounter figures add up and agree with the rows, whatever the planner does: every
/// row has its vessels checked, the closed-form closest approach is never above the
/// sampled one, the counts are those of the rows, compliance is absent while the planner
/// gives no reports, and the exit code says whether any vessel was too close.
#[test]
fn encounter_bench_checks_every_vessel() {
    let dir = tempfile::tempdir().unwrap();
    let (r, v) = bench_encounters(dir.path(), 20, 1, &[]);
    println!("{}", r.stdout);
    assert_eq!(v["source"]["encounters"], 20);
    assert_eq!(v["source"]["seed"], 1);
    assert_eq!(n(&v["scenarios"]), 20);
    assert_eq!(n(&v["total"]["safety_violations"]), 0, "{}", r.stdout);
    assert_eq!(n(&v["total"]["feasible"]), 20);
    assert!(r.stdout.contains("\nencounters "), "{}", r.stdout);
    assert!(r.stdout.contains("dcpa median"), "{}", r.stdout);
    let rows = v["rows"].as_array().unwrap();
    let (mut violations, mut breached, mut vessels) = (0, 0, 0);
    for row in rows {
        assert_eq!(row["safety_violation"], false, "{row}");
        let t = &row["traffic"];
        let per = t["per_vessel"].as_array().unwrap();
        assert_eq!(per.len() as u64, n(&t["vessels"]), "{row}");
        assert!(!per.is_empty(), "{row}");
        vessels += per.len() as u64;
        let mut any = false;
        for p in per {
            let (dcpa, sampled) = (
                p["dcpa_nm"].as_f64().unwrap(),
                p["sampled_min_nm"].as_f64().unwrap(),
            );
            assert!(dcpa <= sampled + 1e-9, "closed form above sampling: {p}");
            // 32 samples a step of at most 20 + 20 kn relative motion over 30 s: the
            // sampling is within 0.003 Nm of the minimum.
            assert!(
                sampled - dcpa < 0.01,
                "sampling far from the closed form: {p}"
            );
            let required = p["required_nm"].as_f64().unwrap();
            assert_eq!(p["violation"], dcpa < required - 1e-9, "{p}");
            assert!(p["intended"].is_string(), "{p}");
            any |= p["violation"] == true;
        }
        assert_eq!(t["violation"], any, "{row}");
        violations += u64::from(any);
        breached += u64::from(n(&t["vessel_breaches"]) > 0);
        if t["reported"] == false {
            assert!(per.iter().all(|p| p["compliance"].is_null()), "{row}");
        }
    }
    let total = &v["total"]["traffic"];
    assert_eq!(n(&total["scenarios"]), 20);
    assert_eq!(n(&total["vessels"]), vessels);
    assert_eq!(n(&total["violations"]), violations);
    assert_eq!(n(&total["breached_scenarios"]), breached);
    if n(&total["reported_scenarios"]) == 0 {
        assert!(total["compliance"].is_null());
        assert!(r.stdout.contains('–'), "{}", r.stdout);
    }
    let by_category: u64 = v["categories"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| n(&c["traffic"]["scenarios"]))
        .sum();
    assert_eq!(by_category, 20);
    let failed = violations > 0 || breached > 0 || n(&v["total"]["not_reached_feasible"]) > 0;
    assert_eq!(r.code, i32::from(failed), "{}", r.stderr);
    if violations > 0 {
        assert!(r.stdout.contains("--encounters 1"), "{}", r.stdout);
        assert!(
            assert_one_line(&r).contains("vessel violation"),
            "{}",
            r.stderr
        );
    }
}

/// The planner keeps the safety distance from every vessel in generated encounters.
#[test]
fn encounter_bench_has_no_vessel_violations() {
    let dir = tempfile::tempdir().unwrap();
    let (r, v) = bench_encounters(dir.path(), 20, 1, &[]);
    println!("{}", r.stdout);
    assert_eq!(n(&v["total"]["traffic"]["violations"]), 0, "{}", r.stdout);
    assert_eq!(
        n(&v["total"]["traffic"]["breached_scenarios"]),
        0,
        "{}",
        r.stdout
    );
}

/// Generated encounter files plan as the generated encounters do, and one category alone
/// gives only that category; the static bench's JSON has no traffic fields.
#[test]
fn encounter_files_and_categories() {
    let dir = tempfile::tempdir().unwrap();
    let r = run_in(
        dir.path(),
        &[
            "generate",
            "--encounters",
            "14",
            "--seed",
            "3",
            "--out",
            "enc",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("three-ship+obstacles"), "{}", r.stdout);
    let listed = names(&files(&dir.path().join("enc")));
    assert!(
        listed.contains(&"head-on+obstacles-1.toml".to_owned()),
        "{listed:?}"
    );
    let json = dir.path().join("files.json");
    let r = run_in(
        dir.path(),
        &["bench", "enc", "--json", json.to_str().unwrap()],
    );
    assert!(r.code == 0 || r.code == 1, "{}", r.stderr);
    let from_files = read_json(&json);
    let (_, generated) = bench_encounters(dir.path(), 14, 3, &[]);
    let key = |v: &Value| -> BTreeMap<String, (Value, Value)> {
        v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                let name = r["name"].as_str().unwrap();
                let name = name.trim_end_matches(" (feasible)").to_owned();
                let dcpas: Vec<Value> = r["traffic"]["per_vessel"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|p| p["dcpa_nm"].clone())
                    .collect();
                (name, (r["steps"].clone(), Value::from(dcpas)))
            })
            .collect()
    };
    assert_eq!(key(&from_files), key(&generated));

    let (_, one) = bench_encounters(dir.path(), 4, 9, &["--category", "overtaking+obstacles"]);
    let cats = one["categories"].as_array().unwrap();
    assert_eq!(cats.len(), 1);
    assert_eq!(cats[0]["category"], "overtaking+obstacles");
    for (args, needle) in [
        (
            &["bench", "--encounters", "2", "--category", "u-trap"][..],
            "unknown encounter category 'u-trap'",
        ),
        (
            &["bench", "--encounters", "2", "--random", "2"],
            "cannot be used",
        ),
        (&["bench", "--encounters", "0"], "--encounters"),
        (
            &[
                "generate",
                "--encounters",
                "2",
                "--out",
                "x",
                "--category",
                "u-trap",
            ],
            "not an encounter category",
        ),
    ] {
        let r = run_in(dir.path(), args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(
            assert_one_line(&r).contains(needle),
            "{args:?}: {}",
            r.stderr
        );
    }

    let static_json = dir.path().join("static.json");
    let r = run_in(
        dir.path(),
        &[
            "bench",
            "--random",
            "3",
            "--json",
            static_json.to_str().unwrap(),
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stdout.contains("\nencounters "), "{}", r.stdout);
    let text = fs::read_to_string(&static_json).unwrap();
    assert!(!text.contains("traffic"), "{text}");
}
