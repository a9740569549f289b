//! `seafield bench`: plans many scenarios in parallel and checks every result against a
//! ground truth and an independent safety check.

use std::collections::BTreeMap;
use std::fs;
use std::io::{self, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use seafield::generate::encounters::{
    EncounterCategory, class_name, generate_encounter, generate_encounter_mixed,
};
use seafield::generate::{Category, Feasibility, feasibility_by_grid};
use seafield::{Obstacle, Plan, Scenario, TrajectoryPoint};
use serde::Serialize;

use crate::generate::{CATEGORIES_HELP, category, category_position, generated};
use crate::{same_file, say, shown};

mod traffic;

/// Cell side, Nm, of the grid that decides the ground truth of a file whose name does not
/// give it.
const TRUTH_CELL_NM: f64 = 0.05;

/// A route point may come this much below the safety distance (rounding) before the
/// independent check counts a violation, Nm; for a safety distance below 1 Nm, this
/// fraction of it (the micro-scale generated scenarios have 1e-6 Nm).
const SAFETY_TOLERANCE_NM: f64 = 1e-9;

/// Scenarios planned between two evaluation passes: bounds the plans held in memory.
const CHUNK: usize = 512;

/// Failing cases listed in the text output, per kind.
const LISTED: usize = 10;

pub const BENCH_LONG_ABOUT: &str = "\
Plans many scenarios in parallel and checks every result: against the ground truth of
whether a safe route exists, and with an independent safety check of the route.

The scenarios are every .toml and .json file under PATH (a directory, searched
recursively, or one file), or N generated ones (--random N, as 'seafield generate' makes
them, without writing files), or N generated encounters with other vessels (--encounters
N, the fourteen encounter categories below in turn). A file's category is its name's prefix before a final
'-<number>' (u-trap-12.toml: u-trap), or else the name of its folder; its ground truth is
the '(feasible)' or '(infeasible)' at the end of its scenario name, as 'seafield generate'
writes it, or else a proof on a grid of 0.05 Nm cells (which may be undecided: 'unknown').
Every file is read and validated before planning starts.

Each scenario is planned on its own (seafield plan's planner), timed around the planning
alone. The route is then measured, and checked by brute force: for every segment of the
route the smallest clearance to every obstacle must be at least the safety distance (less
1e-9 Nm for rounding, or 1e-9 of it when it is below 1 Nm); a segment below it is a safety
violation.

Scenarios with other vessels are also checked against them, independently of the
planner: the route is sampled 32 times per step, and the closest approach to each vessel
is computed in closed form per step; coming closer than the safety distance plus the
vessel's radius at any moment is a vessel violation. The planner's own records (steps
that could not keep the distance, and its compliance reports under the collision
regulations, when it gives them) are counted too.

Prints a table on stdout, one row per category and a total (and, when any scenario has
vessels, a second table for the encounters); a progress bar on stderr when stderr is a
terminal.";

const BENCH_AFTER_HELP: &str = "\
Columns:
  scenarios     scenarios of the category
  feasible      scenarios with a safe route (ground truth)
  reached       feasible ones whose plan reached the goal, and their share of feasible
  violations    routes with a segment closer to an obstacle than the safety distance
                (independent check; must be 0)
  unreachable   infeasible ones the planner reported 'unreachable', of all infeasible
  wrong claims  infeasible ones whose plan claims 'reached' (must be 0)
  missed        feasible ones not reached, with their statuses (stuck, step_limit,
                unreachable)
  unknown       scenarios whose ground truth the grid could not decide (shown only when
                there are any; they count in no other check)
  ratio mean, ratio worst
                (route length + distance left to the goal) / shortest safe length, over
                the reached ones; the shortest safe length is the planner's global guide,
                which goes round polygons circumscribing the inflated circles, so a ratio
                can be slightly below 1
  turn mean, turn worst
                largest course change between consecutive steps, degrees, over the
                reached ones
  chatter       chattering steps over the reached routes: a step whose course change
                and the next one's both exceed 5 degrees with opposite signs (target 0)
  turning ×     the reached routes' total turning (sum of course changes after the
                first step) over their shortest safe paths' (sum of turns at the
                vertices), summed over the category (target at most 1.5)
  from start    the same with the turn from the initial course counted on both sides:
                every step's course change of the route (the first one's against the
                initial course too) over the shortest safe path's turns plus the turn
                from the initial course onto its first leg (a turn-limited ship spreads
                that turn over several steps, which 'turning ×' charges to the route
                alone)
  ms/plan       mean planning time per scenario, milliseconds

Encounter table (scenarios with vessels only):
  scenarios     scenarios with vessels; vessels: how many vessels in them
  violations    scenarios whose route came closer to a vessel than the safety distance
                plus its radius at some moment (independent check; must be 0)
  breaches      scenarios where the planner recorded steps that could not keep that
                distance (plan.vessel_breaches; must be 0), with the steps
  reached       scenarios whose plan reached the goal, and their share
  head-on, crossing give-way, crossing stand-on, overtaking, overtaken
                the planner's compliance reports by class (the class when the encounter
                first became dangerous): % complied of the dangerous encounters
                (complied/dangerous); '-' when none of the class was dangerous; '–' when
                the planner gave no reports at all. The line under the table counts,
                of those not complied, the ones whose every breach another vessel's
                rule or safety called for (the report's 'explained')
  dcpa min, dcpa p10, dcpa median
                closest approach to each vessel over the route, Nm, centre to centre:
                least, 10th percentile and median (nearest rank) over every vessel
  margin min    least (distance - (safety + radius)) over every vessel and moment, Nm
  plans/s       1 / mean planning time: one thread's rate
Generated encounter categories (--encounters; seeded, see 'seafield generate --help'):
  head-on, crossing-give-way, crossing-stand-on, overtaking, being-overtaken (one target),
  two-ship, three-ship (mixes of those), each also with '+obstacles' (2-5 circles beside
  the track, the scenario proven statically feasible on the grid).

Then the throughput (plans/s): scenarios / wall time of the planning alone (without
generating, reading, measuring and checking), for the whole run and per thread; then the
failing scenarios, up to 10 of each kind, with how to get each one back.

--json FILE writes all of it: the settings, the throughput, the aggregates per category
and in total (the columns above), and one row per scenario (category, index and seed or
file, name, feasibility and where it came from, status, reason, steps, length_nm,
length_ratio, min_clearance_nm, checked_min_clearance_nm, safety_violation,
max_course_change_deg, chattering_steps, turning_deg, shortest_turning_deg,
turning_from_start_deg, shortest_turning_from_start_deg, escapes,
max_turn_rate_deg_per_min, plan_time_us, failure; with
vessels also traffic: vessels, violation, least_margin_nm, vessel_breaches, reported and
per_vessel, each with intended class, required_nm, dcpa_nm, tcpa_s, sampled_min_nm,
violation, class, role, compliance and breaches); the categories and the total have a
traffic aggregate too (the encounter table's columns).

Exit codes:
  0   no safety violation, no wrong claim, every feasible scenario reached, and no
      vessel violation or vessel breach
  1   otherwise; one line on stderr sums up the failures (the table and --json are
      still written)
  2   invalid arguments, no scenarios, a file that is not a valid scenario (named), or
      a --json FILE that cannot be written

Examples:
  seafield bench --random 2000 --seed 1
  seafield bench scenarios --json bench.json --threads 4
  seafield bench --random 500 --category u-trap
  seafield bench --encounters 1000 --seed 1
  seafield bench --encounters 100 --category crossing-give-way+obstacles";

/// Arguments of `seafield bench`.
#[derive(Args, Debug)]
#[command(after_help = format!("{CATEGORIES_HELP}\n\n{BENCH_AFTER_HELP}"))]
#[command(group = clap::ArgGroup::new("source").required(true).args(["path", "random", "encounters"]))]
#[command(group = clap::ArgGroup::new("generated").args(["random", "encounters"]))]
pub struct BenchArgs {
    /// Directory of scenario files (.toml, .json; searched recursively), or one file
    #[arg(value_name = "PATH")]
    pub path: Option<PathBuf>,
    /// Plan N generated scenarios instead (all ten categories in turn, or --category)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub random: Option<u64>,
    /// Plan N generated encounters with other vessels instead (all fourteen encounter
    /// categories in turn, or --category)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub encounters: Option<u64>,
    /// Seed of the generated scenarios (with --random or --encounters) [default: 1]
    #[arg(
        long,
        value_name = "S",
        requires = "generated",
        conflicts_with = "path"
    )]
    pub seed: Option<u64>,
    /// Only scenarios of this category (with --random: one of the ten below; with
    /// --encounters: one of the fourteen encounter categories)
    #[arg(long, value_name = "NAME")]
    pub category: Option<String>,
    /// Also write everything, with one row per scenario, as JSON to this file
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Number of threads [default: all cores]
    #[arg(long, value_name = "T", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Plan every scenario with this escape strategy instead of its own
    /// (guide, wall-follow, random, none): compares the paper's remedies
    #[arg(long, value_name = "NAME")]
    pub escape: Option<String>,
    /// Plan every scenario following the global guide from the start
    #[arg(long)]
    pub follow_guide: bool,
}

/// Where a scenario came from.
#[derive(Debug, Clone)]
enum Origin {
    Generated { index: u64, seed: u64 },
    File(PathBuf),
}

/// Where the ground truth came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
enum TruthSource {
    /// The generator's proof.
    Generator,
    /// The scenario's name, as `seafield generate` writes it.
    Name,
    /// A grid proof here.
    Grid,
    /// The grid could not decide.
    Unknown,
}

/// One scenario to plan.
struct Case {
    origin: Origin,
    category: String,
    truth: Option<Feasibility>,
    truth_source: TruthSource,
    scenario: Scenario,
    /// The class each vessel was generated for; empty for files and static scenarios.
    intended: Vec<&'static str>,
}

/// What went wrong with one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
enum Failure {
    SafetyViolation,
    VesselViolation,
    VesselBreach,
    WrongClaim,
    NotReached,
}

/// One scenario's result.
#[derive(Debug, Serialize)]
struct Row {
    category: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    index: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    file: Option<String>,
    name: Option<String>,
    /// `feasible`, `infeasible`, or `null` when unknown.
    feasibility: Option<&'static str>,
    truth_source: TruthSource,
    status: &'static str,
    reason: Option<String>,
    steps: usize,
    length_nm: f64,
    length_ratio: Option<f64>,
    /// From `seafield::metrics::evaluate`.
    min_clearance_nm: Option<f64>,
    /// From the brute-force check.
    checked_min_clearance_nm: Option<f64>,
    safety_violation: bool,
    max_course_change_deg: f64,
    /// Steps whose course change and the next one's both exceed 5° with opposite signs
    /// (`seafield::metrics::chattering_steps`).
    chattering_steps: usize,
    /// The route's total turning, degrees (`seafield::metrics::total_turning_deg`).
    turning_deg: f64,
    /// The shortest safe path's total turning, degrees, when it was computed.
    shortest_turning_deg: Option<f64>,
    /// The route's total turning from the start, the first step included, degrees
    /// (`seafield::metrics::turning_from_start_deg`).
    turning_from_start_deg: f64,
    /// The shortest safe path's, the turn from the initial course onto its first leg
    /// included (`seafield::metrics::reference_turning_deg`).
    shortest_turning_from_start_deg: Option<f64>,
    escapes: usize,
    /// The ship's turn-rate limit, degrees per minute; `null` for none.
    max_turn_rate_deg_per_min: Option<f64>,
    plan_time_us: f64,
    failure: Option<Failure>,
    /// Against the scenario's vessels; absent without vessels.
    #[serde(skip_serializing_if = "Option::is_none")]
    traffic: Option<traffic::TrafficRow>,
}

/// The figures of a category, or of all.
#[derive(Debug, Default, Serialize)]
struct Aggregate {
    category: String,
    scenarios: usize,
    feasible: usize,
    infeasible: usize,
    unknown: usize,
    /// Feasible and reached.
    reached: usize,
    /// `reached` as a percentage of `feasible`.
    reached_pct: Option<f64>,
    safety_violations: usize,
    /// Infeasible and reported `unreachable`.
    unreachable_reported: usize,
    /// Infeasible and `reached`.
    wrong_claims: usize,
    /// Feasible and not reached.
    not_reached_feasible: usize,
    /// Their statuses.
    not_reached_statuses: BTreeMap<&'static str, usize>,
    /// Unknown ground truth and reached.
    unknown_reached: usize,
    /// Reached, but without a length ratio: the planner found no shortest safe path.
    reached_without_ratio: usize,
    length_ratio_mean: Option<f64>,
    length_ratio_worst: Option<f64>,
    max_course_change_mean_deg: Option<f64>,
    max_course_change_worst_deg: Option<f64>,
    /// Chattering steps over the reached routes.
    chattering_steps: usize,
    /// The reached routes' total turning over their shortest safe paths' (sums), where
    /// both are known.
    turning_ratio: Option<f64>,
    /// The same from the start: the first step's turn in the route's, the turn from the
    /// initial course onto the path in the shortest safe path's.
    turning_from_start_ratio: Option<f64>,
    plan_time_mean_ms: Option<f64>,
    /// The encounter figures of the scenarios with vessels; absent when there are none.
    #[serde(skip_serializing_if = "Option::is_none")]
    traffic: Option<traffic::TrafficAggregate>,
}

/// The whole run, as `--json` writes it.
#[derive(Debug, Serialize)]
struct Summary<'a> {
    source: Source,
    category_filter: Option<&'a str>,
    threads: usize,
    scenarios: usize,
    planning_wall_s: f64,
    plans_per_s: f64,
    plans_per_s_per_thread: f64,
    safety_tolerance_nm: f64,
    truth_cell_nm: f64,
    passed: bool,
    total: &'a Aggregate,
    categories: &'a [Aggregate],
    rows: &'a [Row],
}

#[derive(Debug, Serialize)]
#[serde(untagged)]
enum Source {
    Random { random: u64, seed: u64 },
    Encounters { encounters: u64, seed: u64 },
    Path { path: String },
}

/// True for a name ending in `.toml` or `.json` (any case) that is not hidden.
pub fn is_scenario_file_name(p: &Path) -> bool {
    let hidden = p
        .file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.starts_with('.'));
    let ext = p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    !hidden && matches!(ext.as_deref(), Some("toml" | "json"))
}

/// Runs `seafield bench`.
pub fn bench_command(args: &BenchArgs) -> Result<u8> {
    let threads = match args.threads {
        Some(t) => usize::from(t),
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let seed = args.seed.unwrap_or(1);
    let random_category = match (&args.category, args.random) {
        (Some(name), Some(_)) => Some(category(name)?),
        _ => None,
    };
    let encounter_category = match (&args.category, args.encounters) {
        (Some(name), Some(_)) => Some(encounter_category(name)?),
        _ => None,
    };
    if let Some(p) = &args.json {
        seafield_io::check_writable(p)?;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the threads")?;

    let escape = match &args.escape {
        Some(name) => Some(seafield::EscapeStrategy::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = seafield::EscapeStrategy::ALL
                .iter()
                .map(|(_, n)| *n)
                .collect();
            anyhow::anyhow!(
                "--escape {name:?}: unknown strategy (one of: {})",
                names.join(", ")
            )
        })?),
        None => None,
    };
    let mut cases = pool.install(|| match (&args.path, args.random, args.encounters) {
        (_, Some(n), _) => Ok(random_cases(n, seed, random_category)),
        (_, None, Some(n)) => Ok(encounter_cases(n, seed, encounter_category)),
        (Some(path), None, None) => {
            file_cases(path, args.json.as_deref(), args.category.as_deref())
        }
        (None, None, None) => bail!("give a PATH of scenario files, --random N or --encounters N"),
    })?;
    for c in &mut cases {
        if let Some(e) = escape {
            c.scenario.planner.escape = e;
        }
        c.scenario.planner.follow_guide |= args.follow_guide;
    }
    if cases.is_empty() {
        bail!("no scenarios to plan");
    }

    let progress = if io::stderr().is_terminal() {
        let pb =
            ProgressBar::with_draw_target(Some(cases.len() as u64), ProgressDrawTarget::stderr());
        if let Ok(style) =
            ProgressStyle::with_template("planning {bar:40} {pos}/{len} [{elapsed}, eta {eta}]")
        {
            pb.set_style(style);
        }
        pb
    } else {
        ProgressBar::hidden()
    };
    let mut rows = Vec::with_capacity(cases.len());
    let mut wall = Duration::ZERO;
    for chunk in cases.chunks(CHUNK) {
        let start = Instant::now();
        let plans: Vec<(Result<Plan, seafield::ValidationError>, Duration)> = pool.install(|| {
            chunk
                .par_iter()
                .map(|c| {
                    let t = Instant::now();
                    let plan = seafield::plan(&c.scenario);
                    let elapsed = t.elapsed();
                    progress.inc(1);
                    (plan, elapsed)
                })
                .collect()
        });
        wall += start.elapsed();
        let evaluated: Vec<Result<Row>> = pool.install(|| {
            chunk
                .par_iter()
                .zip(plans)
                .map(|(c, (plan, time))| {
                    let invalid =
                        |e: seafield::ValidationError| anyhow!("{}: {e}", c.origin_text());
                    let mut plan = plan.map_err(invalid)?;
                    // The plan computes the shortest safe path only when it needs it; the
                    // length ratio needs it always (untimed).
                    seafield::Planner::new(&c.scenario)
                        .map_err(invalid)?
                        .fill_guide(&mut plan);
                    Ok(evaluate(c, &plan, time))
                })
                .collect()
        });
        for r in evaluated {
            rows.push(r?);
        }
    }
    progress.finish_and_clear();

    let categories = group(&rows);
    let total = aggregate("total", rows.iter());
    let secs = wall.as_secs_f64();
    let plans_per_s = if secs > 0.0 {
        rows.len() as f64 / secs
    } else {
        f64::INFINITY
    };
    let (vessel_violations, vessel_breaches) = total
        .traffic
        .as_ref()
        .map_or((0, 0), |t| (t.violations, t.breached_scenarios));
    let passed = total.safety_violations == 0
        && total.wrong_claims == 0
        && total.not_reached_feasible == 0
        && vessel_violations == 0
        && vessel_breaches == 0;

    let mut out = table(&categories, &total);
    if let Some(t) = &total.traffic {
        let with: Vec<(&str, &traffic::TrafficAggregate)> = categories
            .iter()
            .filter_map(|a| a.traffic.as_ref().map(|t| (a.category.as_str(), t)))
            .collect();
        out.push('\n');
        out += &traffic::table(&with, t);
        out += &traffic::explained_line(t);
    }
    out += &format!(
        "\nplanning: {} scenarios in {:.3} s on {threads} thread{}: {} plans/s ({} per thread)\n",
        rows.len(),
        secs,
        if threads == 1 { "" } else { "s" },
        rate(plans_per_s),
        rate(plans_per_s / threads as f64),
    );
    out += &failures(&rows);
    let _ = io::stdout().lock().write_all(out.as_bytes());

    if let Some(p) = &args.json {
        let source = match (args.random, args.encounters, &args.path) {
            (Some(n), _, _) => Source::Random { random: n, seed },
            (None, Some(n), _) => Source::Encounters {
                encounters: n,
                seed,
            },
            (None, None, path) => Source::Path {
                path: path.as_deref().map(shown).unwrap_or_default(),
            },
        };
        // Infinite throughput (no measurable time) would be null; keep it a number.
        let finite = |v: f64| if v.is_finite() { v } else { f64::MAX };
        let summary = Summary {
            source,
            category_filter: args.category.as_deref(),
            threads,
            scenarios: rows.len(),
            planning_wall_s: secs,
            plans_per_s: finite(plans_per_s),
            plans_per_s_per_thread: finite(plans_per_s / threads as f64),
            safety_tolerance_nm: SAFETY_TOLERANCE_NM,
            truth_cell_nm: TRUTH_CELL_NM,
            passed,
            total: &total,
            categories: &categories,
            rows: &rows,
        };
        seafield_io::write_atomic(p, |w| {
            serde_json::to_writer_pretty(&mut *w, &summary)?;
            w.write_all(b"\n")
        })?;
    }

    if passed {
        return Ok(0);
    }
    let mut parts = Vec::new();
    if total.not_reached_feasible > 0 {
        parts.push(format!(
            "{} of {} feasible scenarios not reached ({})",
            total.not_reached_feasible,
            total.feasible,
            statuses(&total.not_reached_statuses)
        ));
    }
    parts.push(count(
        total.safety_violations,
        "safety violation",
        "safety violations",
    ));
    parts.push(count(total.wrong_claims, "wrong claim", "wrong claims"));
    if total.traffic.is_some() {
        parts.push(count(
            vessel_violations,
            "vessel violation",
            "vessel violations",
        ));
        parts.push(format!(
            "{} with vessel breaches",
            count(vessel_breaches, "scenario", "scenarios")
        ));
    }
    say(&format!("bench failed: {}", parts.join(", ")));
    Ok(1)
}

impl Case {
    /// The scenario for messages: its file, or its category and seed.
    fn origin_text(&self) -> String {
        match &self.origin {
            Origin::File(p) => shown(p),
            Origin::Generated { index, seed } => {
                format!("generated scenario {index} ({} #{seed})", self.category)
            }
        }
    }
}

fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// A rate with about four significant digits.
fn rate(v: f64) -> String {
    if !v.is_finite() {
        "inf".into()
    } else if v >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

fn random_cases(n: u64, seed: u64, category: Option<Category>) -> Vec<Case> {
    (0..n)
        .into_par_iter()
        .map(|index| {
            let g = generated(index, seed, category);
            Case {
                origin: Origin::Generated {
                    index,
                    seed: g.seed,
                },
                category: g.category.name().to_owned(),
                truth: Some(g.feasibility),
                truth_source: TruthSource::Generator,
                scenario: g.scenario,
                intended: Vec::new(),
            }
        })
        .collect()
}

/// The encounter category of this name, or an error listing the names.
fn encounter_category(name: &str) -> Result<EncounterCategory> {
    EncounterCategory::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = EncounterCategory::ALL.map(EncounterCategory::name).to_vec();
        anyhow!(
            "unknown encounter category '{name}' (the encounter categories are {})",
            names.join(", ")
        )
    })
}

/// `n` generated encounters: the mixed sequence of `seed`, or `category` with the seeds
/// `seed`, `seed + 1`, ...
fn encounter_cases(n: u64, seed: u64, category: Option<EncounterCategory>) -> Vec<Case> {
    (0..n)
        .into_par_iter()
        .map(|index| {
            let g = match category {
                Some(c) => generate_encounter(c, seed.wrapping_add(index)),
                None => generate_encounter_mixed(index, seed),
            };
            Case {
                origin: Origin::Generated {
                    index,
                    seed: g.seed,
                },
                category: g.category.name().to_owned(),
                truth: Some(g.feasibility),
                truth_source: TruthSource::Generator,
                intended: g.targets.iter().map(|t| class_name(t.class)).collect(),
                scenario: g.scenario,
            }
        })
        .collect()
}

/// Whether `path` holds a report of `seafield bench --json` (its `source` and `rows`).
fn is_bench_json(path: &Path) -> bool {
    seafield_io::read_input(path)
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .is_some_and(|v| v.get("source").is_some() && v.get("rows").is_some_and(|r| r.is_array()))
}

/// Every scenario file under `path` (or `path` itself), sorted, read and validated; the
/// first file that fails ends the bench.
fn file_cases(path: &Path, skip: Option<&Path>, only: Option<&str>) -> Result<Vec<Case>> {
    let meta =
        fs::metadata(path).map_err(|e| anyhow!("{}: cannot read: {}", shown(path), io_text(&e)))?;
    let mut files = Vec::new();
    if meta.is_dir() {
        walk(path, &mut files)?;
        if let Some(skip) = skip {
            // The --json file may be an earlier run's inside the folder: it is left out.
            // A scenario under its name would be lost: refused.
            if let Some(f) = files.iter().find(|f| same_file(f, skip)) {
                if !is_bench_json(f) {
                    bail!(
                        "{}: --json would overwrite a scenario file (it is not a bench report)",
                        shown(skip)
                    );
                }
            }
            files.retain(|f| !same_file(f, skip));
        }
        if files.is_empty() {
            bail!("{}: no scenario files (.toml, .json) in it", shown(path));
        }
    } else {
        if skip.is_some_and(|s| same_file(path, s)) {
            bail!("{}: --json would overwrite the scenario file", shown(path));
        }
        files.push(path.to_owned());
    }
    files.sort_by_cached_key(|f| sort_key(f));
    let mut files: Vec<(PathBuf, String)> = files
        .into_iter()
        .map(|f| {
            let c = file_category(&f);
            (f, c)
        })
        .collect();
    if let Some(only) = only {
        files.retain(|(_, c)| c == only);
        if files.is_empty() {
            bail!("{}: no scenario files of category '{only}'", shown(path));
        }
    }
    let read: Vec<Result<Case>> = files
        .into_par_iter()
        .map(|(file, category)| {
            let scenario = seafield_io::read_scenario(&file)?;
            let (truth, truth_source) = match scenario.name.as_deref().and_then(truth_in_name) {
                Some(t) => (Some(t), TruthSource::Name),
                None => match feasibility_by_grid(&scenario, TRUTH_CELL_NM) {
                    Some(t) => (Some(t), TruthSource::Grid),
                    None => (None, TruthSource::Unknown),
                },
            };
            Ok(Case {
                origin: Origin::File(file),
                category,
                truth,
                truth_source,
                scenario,
                intended: Vec::new(),
            })
        })
        .collect();
    read.into_iter().collect()
}

pub fn io_text(e: &io::Error) -> String {
    let s = e.to_string();
    match s.rfind(" (os error ") {
        Some(i) if s.ends_with(')') => s[..i].to_owned(),
        _ => s,
    }
}

/// Collects the scenario files under `dir`; hidden entries are skipped, and symbolic links
/// to directories are not followed.
fn walk(dir: &Path, files: &mut Vec<PathBuf>) -> Result<()> {
    let entries =
        fs::read_dir(dir).map_err(|e| anyhow!("{}: cannot read: {}", shown(dir), io_text(&e)))?;
    for entry in entries {
        let entry = entry.map_err(|e| anyhow!("{}: cannot read: {}", shown(dir), io_text(&e)))?;
        let path = entry.path();
        let hidden = entry
            .file_name()
            .to_str()
            .is_some_and(|n| n.starts_with('.'));
        if hidden {
            continue;
        }
        let kind = entry
            .file_type()
            .map_err(|e| anyhow!("{}: cannot read: {}", shown(&path), io_text(&e)))?;
        if kind.is_dir() {
            walk(&path, files)?;
        } else if is_scenario_file_name(&path) && (kind.is_file() || path.is_file()) {
            files.push(path);
        }
    }
    Ok(())
}

/// The name's stem split at a final `-<number>`.
fn split_index(stem: &str) -> Option<(&str, u64)> {
    let (prefix, n) = stem.rsplit_once('-')?;
    if prefix.is_empty() || n.is_empty() || !n.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((prefix, n.parse().ok()?))
}

/// Files in order of folder, then prefix, then index as a number (u-trap-2 before
/// u-trap-10).
fn sort_key(p: &Path) -> (PathBuf, String, u64, String) {
    let stem = p
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = p
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let parent = p.parent().map(Path::to_owned).unwrap_or_default();
    match split_index(&stem) {
        Some((prefix, n)) => (parent, prefix.to_owned(), n, name),
        None => (parent, stem, 0, name),
    }
}

/// A file's category: the prefix before a final `-<number>` of its name, or else its
/// folder's name.
fn file_category(p: &Path) -> String {
    let stem = p
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if let Some((prefix, _)) = split_index(&stem) {
        return prefix.to_owned();
    }
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    let parent = fs::canonicalize(&parent).unwrap_or(parent);
    parent
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "(none)".into())
}

/// The ground truth at the end of a scenario name: `... (feasible)`, `... (infeasible)`.
fn truth_in_name(name: &str) -> Option<Feasibility> {
    let name = name.trim_end();
    if name.ends_with("(infeasible)") {
        Some(Feasibility::Infeasible)
    } else if name.ends_with("(feasible)") {
        Some(Feasibility::Feasible)
    } else {
        None
    }
}

/// The smallest clearance of the route to any obstacle by brute force, over every segment
/// (or the one point of a route without segments); `None` without obstacles or points.
fn checked_clearance(points: &[TrajectoryPoint], obstacles: &[Obstacle]) -> Option<f64> {
    if obstacles.is_empty() {
        return None;
    }
    let min_over =
        |f: &dyn Fn(&Obstacle) -> f64| obstacles.iter().map(f).fold(f64::INFINITY, f64::min);
    match points {
        [] => None,
        [p] => Some(min_over(&|o| o.clearance_nm(p.position))),
        _ => Some(
            points
                .windows(2)
                .map(|w| min_over(&|o| o.segment_clearance_nm(w[0].position, w[1].position)))
                .fold(f64::INFINITY, f64::min),
        ),
    }
}

fn evaluate(case: &Case, plan: &Plan, time: Duration) -> Row {
    let s = &case.scenario;
    let m = seafield::metrics::evaluate(&plan.points, &s.obstacles);
    let checked = checked_clearance(&plan.points, &s.obstacles);
    let safety = s.planner.safety_distance_nm;
    let tolerance = SAFETY_TOLERANCE_NM * safety.min(1.0);
    let violation = checked.is_some_and(|c| c < safety - tolerance);
    let reached = plan.outcome.is_reached();
    let traffic = traffic::evaluate(s, plan, &case.intended, tolerance);
    let failure = if violation {
        Some(Failure::SafetyViolation)
    } else if traffic.as_ref().is_some_and(|t| t.violation) {
        Some(Failure::VesselViolation)
    } else if traffic.as_ref().is_some_and(|t| t.vessel_breaches > 0) {
        Some(Failure::VesselBreach)
    } else if reached && case.truth == Some(Feasibility::Infeasible) {
        Some(Failure::WrongClaim)
    } else if !reached && case.truth == Some(Feasibility::Feasible) {
        Some(Failure::NotReached)
    } else {
        None
    };
    let (index, seed, file) = match &case.origin {
        Origin::Generated { index, seed } => (Some(*index), Some(*seed), None),
        Origin::File(p) => (None, None, Some(shown(p))),
    };
    Row {
        category: case.category.clone(),
        index,
        seed,
        file,
        name: s.name.clone(),
        feasibility: case.truth.map(Feasibility::name),
        truth_source: case.truth_source,
        status: plan.outcome.status(),
        reason: plan.outcome.reason(),
        steps: m.steps,
        length_nm: m.path_length_nm,
        length_ratio: seafield::metrics::length_ratio(plan, s.goal.position),
        min_clearance_nm: m.min_clearance.map(|c| c.clearance_nm),
        checked_min_clearance_nm: checked,
        safety_violation: violation,
        max_course_change_deg: m.max_course_change_deg,
        chattering_steps: seafield::metrics::chattering_steps(&plan.points),
        turning_deg: seafield::metrics::total_turning_deg(&plan.points),
        shortest_turning_deg: plan
            .guide
            .as_deref()
            .map(seafield::metrics::polyline_turning_deg),
        turning_from_start_deg: seafield::metrics::turning_from_start_deg(&plan.points),
        shortest_turning_from_start_deg: plan
            .guide
            .as_deref()
            .map(|g| seafield::metrics::reference_turning_deg(s.ship.course_deg, g)),
        escapes: plan.escapes.len(),
        max_turn_rate_deg_per_min: s.ship.max_turn_rate_deg_per_min,
        plan_time_us: time.as_secs_f64() * 1e6,
        failure,
        traffic,
    }
}

/// Known categories in the generator's order (the static ones, then the encounters), then
/// the others by name.
fn category_order(name: &str) -> (usize, String) {
    (
        category_position(name).unwrap_or(Category::ALL.len() + EncounterCategory::ALL.len()),
        name.to_owned(),
    )
}

fn group(rows: &[Row]) -> Vec<Aggregate> {
    let mut names: Vec<&str> = rows.iter().map(|r| r.category.as_str()).collect();
    names.sort_by_key(|n| category_order(n));
    names.dedup();
    names
        .into_iter()
        .map(|n| aggregate(n, rows.iter().filter(|r| r.category == n)))
        .collect()
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn worst(v: &[f64]) -> Option<f64> {
    v.iter().copied().reduce(f64::max)
}

/// Below this mean turning of the references, degrees per route, they are straight lines
/// (an encounter's start heads at its goal: its reference turns by rounding, 1e-14°) and
/// a ratio to them would mean nothing.
const MIN_REFERENCE_TURNING_DEG: f64 = 0.01;

/// The routes' total turning over their references', from (route's sum, reference's sum,
/// routes counted); `None` where the references are straight lines.
fn turning_ratio((route, reference, count): (f64, f64, usize)) -> Option<f64> {
    (count > 0 && reference > MIN_REFERENCE_TURNING_DEG * count as f64).then(|| route / reference)
}

fn aggregate<'a>(name: &str, rows: impl Iterator<Item = &'a Row> + Clone) -> Aggregate {
    let mut a = Aggregate {
        category: name.to_owned(),
        traffic: traffic::aggregate(rows.clone().filter_map(|r| {
            r.traffic
                .as_ref()
                .map(|t| (t, r.status == "reached", r.plan_time_us))
        })),
        ..Aggregate::default()
    };
    let (mut ratios, mut turns, mut times) = (Vec::new(), Vec::new(), Vec::new());
    // (route's, reference's, routes counted)
    let mut turning = (0.0, 0.0, 0usize);
    let mut from_start = (0.0, 0.0, 0usize);
    for r in rows {
        a.scenarios += 1;
        let reached = r.status == "reached";
        match r.feasibility {
            Some("feasible") => {
                a.feasible += 1;
                if reached {
                    a.reached += 1;
                } else {
                    a.not_reached_feasible += 1;
                    *a.not_reached_statuses.entry(r.status).or_insert(0) += 1;
                }
            }
            Some(_) => {
                a.infeasible += 1;
                if reached {
                    a.wrong_claims += 1;
                } else if r.status == "unreachable" {
                    a.unreachable_reported += 1;
                }
            }
            None => {
                a.unknown += 1;
                if reached {
                    a.unknown_reached += 1;
                }
            }
        }
        if r.safety_violation {
            a.safety_violations += 1;
        }
        if reached {
            match r.length_ratio {
                Some(ratio) => ratios.push(ratio),
                None => a.reached_without_ratio += 1,
            }
            turns.push(r.max_course_change_deg);
            a.chattering_steps += r.chattering_steps;
            if let Some(g) = r.shortest_turning_deg {
                turning.0 += r.turning_deg;
                turning.1 += g;
                turning.2 += 1;
            }
            if let Some(g) = r.shortest_turning_from_start_deg {
                from_start.0 += r.turning_from_start_deg;
                from_start.1 += g;
                from_start.2 += 1;
            }
        }
        times.push(r.plan_time_us / 1000.0);
    }
    a.reached_pct = (a.feasible > 0).then(|| 100.0 * a.reached as f64 / a.feasible as f64);
    a.length_ratio_mean = mean(&ratios);
    a.length_ratio_worst = worst(&ratios);
    a.max_course_change_mean_deg = mean(&turns);
    a.max_course_change_worst_deg = worst(&turns);
    a.turning_ratio = turning_ratio(turning);
    a.turning_from_start_ratio = turning_ratio(from_start);
    a.plan_time_mean_ms = mean(&times);
    a
}

fn statuses(s: &BTreeMap<&'static str, usize>) -> String {
    s.iter()
        .map(|(k, n)| format!("{n} {k}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.digits$}"))
}

/// The table: one row per category, a rule, the total.
fn table(categories: &[Aggregate], total: &Aggregate) -> String {
    let with_unknown = total.unknown > 0;
    let mut header = vec![
        "category",
        "scenarios",
        "feasible",
        "reached",
        "violations",
        "unreachable",
        "wrong claims",
        "missed",
    ];
    if with_unknown {
        header.push("unknown");
    }
    header.extend([
        "ratio mean",
        "ratio worst",
        "turn mean",
        "turn worst",
        "chatter",
        "turning ×",
        "from start",
        "ms/plan",
    ]);
    let line = |a: &Aggregate| {
        let mut cells = vec![
            a.category.clone(),
            a.scenarios.to_string(),
            a.feasible.to_string(),
            match a.reached_pct {
                Some(p) => format!("{} ({p:.1}%)", a.reached),
                None => "-".into(),
            },
            a.safety_violations.to_string(),
            if a.infeasible > 0 {
                format!("{}/{}", a.unreachable_reported, a.infeasible)
            } else {
                "-".into()
            },
            a.wrong_claims.to_string(),
            if a.not_reached_feasible > 0 {
                format!(
                    "{} ({})",
                    a.not_reached_feasible,
                    statuses(&a.not_reached_statuses)
                )
            } else {
                "0".into()
            },
        ];
        if with_unknown {
            cells.push(format!("{} ({} reached)", a.unknown, a.unknown_reached));
        }
        cells.extend([
            opt(a.length_ratio_mean, 3),
            opt(a.length_ratio_worst, 3),
            opt(a.max_course_change_mean_deg, 1),
            opt(a.max_course_change_worst_deg, 1),
            a.chattering_steps.to_string(),
            opt(a.turning_ratio, 2),
            opt(a.turning_from_start_ratio, 2),
            opt(a.plan_time_mean_ms, 2),
        ]);
        cells
    };
    let mut rows: Vec<Vec<String>> = vec![header.iter().map(|h| (*h).to_owned()).collect()];
    rows.extend(categories.iter().map(line));
    let body = rows.len();
    rows.push(line(total));
    render(&rows, body)
}

/// Renders table rows (the first the header): the first column left-aligned, the others
/// right-aligned, a rule before row `body` (the total).
fn render(rows: &[Vec<String>], body: usize) -> String {
    let columns = rows.first().map_or(0, Vec::len);
    let widths: Vec<usize> = (0..columns)
        .map(|i| rows.iter().map(|r| r[i].chars().count()).max().unwrap_or(0))
        .collect();
    let render = |r: &Vec<String>| {
        let cells: Vec<String> = r
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(i, (c, &w))| {
                if i == 0 {
                    format!("{c:<w$}")
                } else {
                    format!("{c:>w$}")
                }
            })
            .collect();
        cells.join("  ").trim_end().to_owned() + "\n"
    };
    let mut out = String::new();
    for (i, r) in rows.iter().enumerate() {
        if i == body {
            let width = widths.iter().sum::<usize>() + 2 * (widths.len() - 1);
            out += &"-".repeat(width);
            out.push('\n');
        }
        out += &render(r);
    }
    out
}

/// The failing scenarios, up to [`LISTED`] of each kind, and how to get them back.
fn failures(rows: &[Row]) -> String {
    let mut out = String::new();
    let mut generated = Hints::default();
    for (kind, title) in [
        (Failure::SafetyViolation, "safety violations"),
        (
            Failure::VesselViolation,
            "vessel violations (closer to a vessel than safety + its radius)",
        ),
        (
            Failure::VesselBreach,
            "vessel breaches (the planner could not keep the distance)",
        ),
        (
            Failure::WrongClaim,
            "wrong claims (reached on an infeasible scenario)",
        ),
        (Failure::NotReached, "feasible but not reached"),
    ] {
        let failing: Vec<&Row> = rows.iter().filter(|r| r.failure == Some(kind)).collect();
        if failing.is_empty() {
            continue;
        }
        out += &format!("\n{title} ({}):\n", failing.len());
        for r in failing.iter().take(LISTED) {
            let what = row_label(r, &mut generated);
            let mut detail = format!(
                "{} after {}, {}",
                r.status,
                count(r.steps, "step", "steps"),
                count(r.escapes, "escape", "escapes")
            );
            if let Some(rate) = r.max_turn_rate_deg_per_min {
                detail += &format!(", turn limit {rate:.0} deg/min");
            }
            if kind == Failure::SafetyViolation {
                if let Some(c) = r.checked_min_clearance_nm {
                    detail += &format!(", clearance {c:.6} Nm");
                }
            }
            if let Some(t) = &r.traffic {
                if matches!(kind, Failure::VesselViolation | Failure::VesselBreach) {
                    detail += &format!(
                        ", least margin {:.6} Nm, {}",
                        t.least_margin_nm,
                        count(t.vessel_breaches, "breach step", "breach steps")
                    );
                    for v in t.per_vessel.iter().filter(|v| v.violation) {
                        let class = v.intended.map(|c| format!(" ({c})")).unwrap_or_default();
                        detail += &format!(
                            "; vessel {}{class} at {:.4} Nm < {:.4} Nm, t = {:.0} s",
                            v.vessel,
                            v.dcpa_nm.min(v.sampled_min_nm),
                            v.required_nm,
                            v.tcpa_s
                        );
                    }
                }
            }
            if let Some(reason) = &r.reason {
                detail += &format!(": {reason}");
            }
            out += &format!("  {what}: {detail}\n");
        }
        if failing.len() > LISTED {
            out += &format!(
                "  ... and {} more (every scenario is in --json)\n",
                failing.len() - LISTED
            );
        }
    }
    let odd: Vec<&Row> = rows
        .iter()
        .filter(|r| r.status == "reached" && r.length_ratio.is_none())
        .collect();
    if !odd.is_empty() {
        out += &format!(
            "\nnote: reached, but the planner finds no shortest safe path from the start, so no \
             length ratio ({}):\n",
            odd.len()
        );
        for r in odd.iter().take(LISTED) {
            let what = row_label(r, &mut generated);
            out += &format!("  {what}\n");
        }
        if odd.len() > LISTED {
            out += &format!("  ... and {} more\n", odd.len() - LISTED);
        }
    }
    if generated.scenarios {
        out += "\nto get a generated one back as a file (CATEGORY #SEED in its name):\n  \
                seafield generate --category CATEGORY --seed SEED --random 1 --out DIR\n  \
                (writes DIR/CATEGORY-0.toml, for 'seafield plan')\n";
    }
    if generated.encounters {
        out += "\nto get a generated encounter back as a file (CATEGORY #SEED in its name):\n  \
                seafield generate --category CATEGORY --seed SEED --encounters 1 --out DIR\n  \
                (writes DIR/CATEGORY-0.toml, for 'seafield plan')\n";
    }
    out
}

/// Which hints on regenerating a scenario the listing needs.
#[derive(Default)]
struct Hints {
    /// A generated static scenario was listed.
    scenarios: bool,
    /// A generated encounter was listed.
    encounters: bool,
}

/// How a failing row is named: its file, or its generated name and index (which sets
/// the hint on regenerating it, for a static scenario or an encounter).
fn row_label(r: &Row, generated: &mut Hints) -> String {
    match (&r.file, r.index) {
        (Some(f), _) => f.clone(),
        (None, Some(index)) => {
            if r.traffic.is_some() {
                generated.encounters = true;
            } else {
                generated.scenarios = true;
            }
            format!("{} (index {index})", r.name.as_deref().unwrap_or("?"))
        }
        (None, None) => r.name.clone().unwrap_or_default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turning_ratio_needs_references_that_turn() {
        // Encounters' references are straight lines that turn by rounding only.
        assert_eq!(turning_ratio((3000.0, 71.0 * 1e-14, 71)), None);
        assert_eq!(turning_ratio((10.0, 0.0, 0)), None);
        assert_eq!(turning_ratio((90.0, 45.0, 2)), Some(2.0));
    }

    #[test]
    fn file_names_give_categories_and_order() {
        assert_eq!(split_index("u-trap-12"), Some(("u-trap", 12)));
        assert_eq!(split_index("circle-field-0"), Some(("circle-field", 0)));
        assert_eq!(split_index("situation-4"), Some(("situation", 4)));
        assert_eq!(split_index("u-trap"), None);
        assert_eq!(split_index("-3"), None);
        assert_eq!(split_index("x-1a"), None);
        assert_eq!(file_category(Path::new("a/b/u-trap-12.toml")), "u-trap");
        let mut v = vec![
            PathBuf::from("d/u-trap-10.toml"),
            PathBuf::from("d/u-trap-2.toml"),
            PathBuf::from("d/channel-3.json"),
        ];
        v.sort_by_cached_key(|f| sort_key(f));
        assert_eq!(
            v,
            [
                PathBuf::from("d/channel-3.json"),
                PathBuf::from("d/u-trap-2.toml"),
                PathBuf::from("d/u-trap-10.toml")
            ]
        );
        assert!(is_scenario_file_name(Path::new("a.TOML")));
        assert!(!is_scenario_file_name(Path::new(".a.toml")));
        assert!(!is_scenario_file_name(Path::new("a.toml.tmp")));
    }

    #[test]
    fn names_give_the_ground_truth() {
        assert_eq!(
            truth_in_name("u-trap #12 (feasible)"),
            Some(Feasibility::Feasible)
        );
        assert_eq!(
            truth_in_name("enclosed #1 (infeasible)"),
            Some(Feasibility::Infeasible)
        );
        assert_eq!(truth_in_name("Situation 4"), None);
    }

    #[test]
    fn the_independent_check_sees_a_segment_through_an_obstacle() {
        use seafield::{Circle, Vec2};
        let pt = |x: f64, y: f64| TrajectoryPoint {
            t_s: 0.0,
            position: Vec2::new(x, y),
            course_deg: 0.0,
        };
        let obstacles = [Obstacle::Circle(Circle {
            center: Vec2::new(0.0, 5.0),
            radius_nm: 0.5,
        })];
        // Both ends far from the circle, the segment through it.
        assert_eq!(
            checked_clearance(&[pt(0.0, 0.0), pt(0.0, 10.0)], &obstacles),
            Some(0.0)
        );
        let c = checked_clearance(&[pt(2.0, 0.0), pt(2.0, 10.0)], &obstacles).unwrap();
        assert!((c - 1.5).abs() < 1e-12);
        assert_eq!(checked_clearance(&[pt(0.0, 0.0)], &obstacles), Some(4.5));
        assert_eq!(checked_clearance(&[pt(0.0, 0.0)], &[]), None);
    }

    #[test]
    fn the_table_is_aligned() {
        let a = Aggregate {
            category: "u-trap".into(),
            scenarios: 10,
            feasible: 10,
            reached: 9,
            reached_pct: Some(90.0),
            not_reached_feasible: 1,
            not_reached_statuses: BTreeMap::from([("stuck", 1)]),
            ..Aggregate::default()
        };
        let t = table(std::slice::from_ref(&a), &a);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 4, "{t}");
        assert!(lines[1].starts_with("u-trap "), "{t}");
        assert!(
            lines[1].contains("9 (90.0%)") && lines[1].contains("1 (1 stuck)"),
            "{t}"
        );
        // Right-aligned columns end at the same place.
        let end = |l: &str, s: &str| l.find(s).map(|i| i + s.len());
        assert_eq!(end(lines[0], "reached"), end(lines[1], "9 (90.0%)"), "{t}");
    }
}
