//! `seafield`: plans a ship's safe trajectory with artificial potential fields.
//!
//! See `seafield --help`, `seafield plan --help`, `seafield generate --help` and
//! `seafield bench --help`.

mod ais;
mod bench;
mod charts;
mod check;
mod export;
mod generate;
mod plot;
mod serve;

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Result, anyhow, bail};
use clap::{Args, Parser, Subcommand};
use seafield::metrics::RouteMetrics;
use seafield::{FramedScenario, Plan, Scenario};
use seafield_io::{
    Planned, ReportEncounter, Staged, check_writable, plan_report, read_scenario_file_with,
    write_report, write_scenario_route_csv,
};

use crate::plot::PlotFormat;

/// Exit code: the goal was reached.
const EXIT_REACHED: u8 = 0;
/// Exit code: a plan was made but did not reach the goal.
const EXIT_NOT_REACHED: u8 = 1;
/// Exit code: invalid input, arguments, or an output that cannot be written.
const EXIT_INVALID: u8 = 2;
/// Exit code: an internal error (a bug).
const EXIT_INTERNAL: u8 = 70;

const ABOUT: &str = "Plans a ship's safe trajectory with artificial potential fields";

const LONG_ABOUT: &str = "\
Plans a ship's safe trajectory with artificial potential fields (APF), after Mielniczuk,
'A method of artificial potential fields for the determination of ship's safe trajectory':
the ship, at constant speed, steers each time step along the resultant of an attraction to
its goal and a repulsion from the obstacles within the detection range, keeping at least the
safety distance from every obstacle, until it is within the goal radius.

Units: nautical miles (Nm) on a local plane with x east and y north, knots, seconds, and
courses in degrees true (clockwise from north).";

const AFTER_HELP: &str = "\
Exit codes:
  0   the goal was reached
  1   a route was planned but did not reach the goal (stuck, step_limit, unreachable),
      or broke the safety distance from a vessel; the report is still written
  2   invalid scenario, invalid arguments, or an output file that cannot be written
  70  internal error (a bug; please report it)
Every failure prints one line on stderr starting with 'seafield: '.

'seafield generate' and 'seafield bench' have their own exit codes: see their --help.

Examples:
  seafield plan examples/paper/situation-1.toml --output report.json --plot route.svg
  seafield generate --random 100 --seed 1 --out scenarios
  seafield bench scenarios --json bench.json
  seafield bench --random 2000 --seed 1
  seafield serve examples/imazu/case-12.toml

Run 'seafield plan --help' for the scenario file format.";

const PLAN_LONG_ABOUT: &str = "\
Plans a route for the scenario in SCENARIO and writes a JSON report of it.

Reads and validates the scenario and checks that every output file can be written before
planning: nothing is written when the input is invalid, and an existing output file is only
replaced once its new content is complete. Prints a short summary on stdout.";

const PLAN_AFTER_HELP: &str = "\
Scenario file (TOML; JSON with the same keys when the name ends in .json):
  name = \"Situation 1\"               # optional
  [ship]
  position = [0.0, 0.0]              # [x, y] Nm (x east, y north)
  course = 0.0                       # degrees true
  speed = 10.0                       # knots, > 0
  max_turn_rate = 60.0               # optional, degrees per minute (default: unlimited)
  [goal]
  position = [0.0, 12.0]             # Nm
  radius = 0.2                       # optional, Nm: reached within this distance
                                     # (d1). The start must be at least safety_distance
                                     # from every obstacle; the goal must not be inside
                                     # one, and some point within d1 of it must be at
                                     # least safety_distance + 1e-9 Nm from every one (for
                                     # a single obstacle: goal clearance > safety - d1)
  [planner]                          # optional; these are the defaults
  attraction = 1.0                   # kp
  repulsion = 0.3                    # ko
  detection_range = 1.5              # Nm, must exceed safety_distance
  safety_distance = 1.0              # Nm, no route comes closer to an obstacle
  time_step = 30.0                   # s; the step speed × time_step must be at least
                                     # 1e-9 × the largest |coordinate| of the ship, goal
                                     # and obstacles (at least 1 Nm), at most 2e6 Nm
  max_steps = 20000
  escape = \"guide\"                   # guide, wall-follow, random, none
  follow_guide = false               # follow the shortest safe path from the start
  repulsion_from = \"safety-boundary\" # or \"obstacle\" (as in the paper)
  circulation = 1.0                  # >= 0; 0 is the paper's field
  seed = 1                           # for the random escape
  [[obstacles]]                      # any number
  kind = \"circle\"
  center = [0.3, 4.0]                # Nm
  radius = 0.3                       # Nm
  [[obstacles]]
  kind = \"polygon\"
  vertices = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]]   # Nm, open or closed ring; repeated
                                     # vertices are dropped, 3 distinct ones needed
  [[vessels]]                        # other ships: straight line, constant speed
  position = [0.0, 20.0]             # Nm at the start (t = 0)
  course = 180.0                     # degrees true
  speed = 12.0                       # knots
  radius = 0.1                       # optional, Nm (default 0)
  [colregs]                          # optional; these are the defaults
  head_on_bearing = 6.0              # degrees: head-on when each is within this of the
                                     # other's bow...
  head_on_course = 10.0              # ...and the courses within this of reciprocal
  overtaking_abaft_beam = 22.5       # degrees abaft the beam: overtaking (rule 13)
  min_alteration = 30.0              # degrees: a readily apparent alteration (rule 8)
  horizon = 1200.0                   # s: dangerous only with the CPA within this
  stand_on_act_tcpa = 360.0          # s: the stand-on ship may act (rule 17(a)(ii))...
  stand_on_act_range = 2.0           # Nm: ...or with the other this near
  [frame]                            # optional: a geographic scenario (WGS84)
  origin = { lat = 0.0, lon = 0.0 }  # degrees; then every position may also be written
                                     # { lat = .., lon = .. }, within 1000 Nm of it; the
                                     # plane is the azimuthal equidistant projection about
                                     # the origin, and the safety distance and radii are
                                     # planned × (1 + its scale error) to hold on the Earth

Report (JSON, nothing rounded; s, Nm, degrees):
  name, status (reached, stuck, step_limit, unreachable), reason, steps, duration_s,
  path_length_nm, min_clearance_nm, min_clearance_obstacle (0-based index),
  max_course_change_deg, escapes, escape_points [{step, x, y, strategy}],
  shortest_safe_length_nm, length_ratio, safety_distance_nm, goal_radius_nm,
  points [{t, x, y, course}]; with a [frame], points and escape points also have lat,
  lon (degrees) and frame {origin {lat, lon}, projection, extent_nm, scale_error,
  planned_safety_distance_nm}; the CSV gets lat_deg, lon_deg columns
  encounters [{vessel, encounter (head_on, crossing_give_way, crossing_stand_on,
  overtaking, being_overtaken, safe), role (give_way, stand_on, null), rule (13-17),
  dangerous_from_s, first_alteration {t_s, side, size_deg}, dcpa_nm, tcpa_s, compliance
  (complied, breached, not_applicable), breaches [reasons]}], one per vessel in order;
  vessel_breaches [{vessel, t_s, distance_nm, required_nm}]; the CSV gets, per vessel k,
  v{k}_distance_nm, v{k}_dcpa_nm, v{k}_tcpa_s (straight-line CPA from each point)

AIS (--ais FILE.nmea [--at TIME]), for a scenario with a [frame]:
  every target of the !AIVDM sentences (types 1, 2, 3, 18; names and sizes from 5, 24)
  becomes a vessel after the file's own, dead-reckoned on its COG at its SOG to --at:
  UTC as 2024-05-01T12:00:00Z, or UNIX seconds; default: the latest report's receive
  time (NMEA 4.0 tag blocks, c:). Reports without receive times are taken where they
  are. The radius covers the hull from AIS dimensions (0.1 Nm when none were sent).
  Own ship (!AIVDO) is left out; broken lines are skipped and counted on one line.
Charts (--chart FILE.geojson, repeatable; charts = [\"file.geojson\"] at the top level,
relative to the scenario), for a scenario with a [frame]:
  a GeoJSON FeatureCollection ([lon, lat]): Polygon, MultiPolygon are land; Point,
  MultiPoint are circles of radius_nm (default 0); lines are not yet supported. A feature
  with a depth (m: depth, DRVAL1 or VALSOU) is a hazard only when shallower than
  ship.draught + planner.under_keel_clearance (m, default 0). Only the region within
  chart_margin (Nm, default 10; --chart-margin overrides it) of the start-goal rectangle is
  loaded, and it is fenced in.
  Errors name the chart file and the feature: x.geojson: features[3]: ...
Errors name the file, the key (e.g. obstacles[2].radius, 0-based) and the bad value.

Output files (--output, --csv, --plot):
  - a regular file is replaced by a rename once its new content is complete, keeping its
    permissions (and owner, where allowed); on any error the old file is left as it was
  - a file with several hard links is rewritten in place, so all its names get the new
    content (its old content is put back if that fails)
  - a symbolic link is followed and kept: its target is replaced, or created when the
    link dangles (a relative link from the link's directory); a loop of links is an error
  - a character device (/dev/null) or a FIFO is written directly once the content is
    made; a FIFO is opened only then, and waits for a reader
  - a directory, a block device or a socket is refused (exit 2)

Exit codes:
  0   the goal was reached
  1   not reached (stuck, step_limit, unreachable), or a step broke the safety distance
      from a vessel (vessel_breaches); the report and other outputs are written
  2   invalid scenario, invalid arguments, or an output file that cannot be written
  70  internal error

Examples:
  seafield plan examples/paper/situation-1.toml --output report.json
  seafield plan examples/paper/situation-1.toml -o report.json --plot route.png --field --csv route.csv";

#[derive(Parser, Debug)]
#[command(name = "seafield", version, about = ABOUT, long_about = LONG_ABOUT, after_help = AFTER_HELP)]
#[command(
    propagate_version = true,
    subcommand_required = true,
    arg_required_else_help = false
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan a safe route for a scenario and write its report (and optionally a plot and CSV)
    #[command(long_about = PLAN_LONG_ABOUT, after_help = PLAN_AFTER_HELP)]
    Plan(PlanArgs),
    /// Write seeded random scenarios (ten categories) with their ground truth
    #[command(long_about = generate::GENERATE_LONG_ABOUT)]
    Generate(generate::GenerateArgs),
    /// Plan many scenarios in parallel and check them: reached, safe, unreachable when so
    #[command(long_about = bench::BENCH_LONG_ABOUT)]
    Bench(bench::BenchArgs),
    /// Check that every leg of a route (GPX, RTZ, GeoJSON, CSV) keeps a scenario's safety distance
    #[command(long_about = check::CHECK_LONG_ABOUT, after_help = check::CHECK_AFTER_HELP)]
    Check(check::CheckArgs),
    /// Plan in the browser: a local web server with an interactive page and a JSON API
    #[command(long_about = serve::SERVE_LONG_ABOUT)]
    Serve(serve::ServeArgs),
}

#[derive(Args, Debug)]
struct PlanArgs {
    /// Scenario file: TOML, or JSON when the name ends in .json
    #[arg(value_name = "SCENARIO")]
    scenario: PathBuf,
    /// Write the JSON report to this file
    #[arg(short, long, value_name = "REPORT.json")]
    output: PathBuf,
    /// Also draw the route; the format (SVG or PNG) follows the file's extension
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    plot: Option<PathBuf>,
    /// Shade the potential field in the plot (needs --plot)
    #[arg(long, requires = "plot")]
    field: bool,
    /// Also write the route as CSV: t_s,x_nm,y_nm,course_deg, one row per point
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Add the AIS targets of an NMEA file (!AIVDM) as vessels; the scenario needs a [frame]
    #[arg(long, value_name = "FILE.nmea")]
    ais: Option<PathBuf>,
    /// The plan's start time for --ais: UTC (2024-05-01T12:00:00Z) or UNIX seconds;
    /// default: the latest report's receive time
    #[arg(
        long,
        value_name = "TIME",
        requires = "ais",
        allow_hyphen_values = true
    )]
    at: Option<String>,
    /// Also write an animated SVG of the voyage: own ship and vessels moving over the figure
    #[arg(long, value_name = "FILE.svg")]
    animate: Option<PathBuf>,
    // ---- Export for charts and ECDIS (export.rs); the scenario needs a [frame] ----
    /// Also write the route as GeoJSON: the track and the legs as LineStrings (lon, lat)
    #[arg(long, value_name = "FILE.geojson")]
    geojson: Option<PathBuf>,
    /// Also write the route as GPX 1.1: the timed track, and the legs as a route (<rte>)
    #[arg(long, value_name = "FILE.gpx")]
    gpx: Option<PathBuf>,
    /// Also write the legs as an RTZ 1.1 route (IEC 61174), named after the file
    #[arg(long, value_name = "FILE.rtz")]
    rtz: Option<PathBuf>,
    /// The time of the track's start for --gpx and --geojson: UTC (2024-05-01T12:00:00Z)
    /// or UNIX seconds; default: --at when given, else 1970-01-01T00:00:00Z
    #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
    start_time: Option<String>,
    /// Add the hazards of a GeoJSON chart (land, shoals, rocks) after the scenario's own
    /// `charts`; repeatable; the scenario needs a [frame]
    #[arg(long = "chart", value_name = "FILE.geojson")]
    charts: Vec<PathBuf>,
    /// Load the charts this far beyond the start-goal rectangle, Nm, instead of the
    /// scenario's `chart_margin` (default 10)
    #[arg(long = "chart-margin", value_name = "NM", allow_hyphen_values = true)]
    chart_margin: Option<f64>,
}

fn main() -> ExitCode {
    install_panic_hook();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    let result = match cli.command {
        Command::Plan(args) => plan_command(&args),
        Command::Generate(args) => generate::generate_command(&args),
        Command::Bench(args) => bench::bench_command(&args),
        Command::Check(args) => check::check_command(&args),
        Command::Serve(args) => serve::serve_command(&args),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            say(&format!("{e:#}"));
            ExitCode::from(EXIT_INVALID)
        }
    }
}

/// Prints one line on stderr, prefixed with `seafield: `; a failing stderr is ignored.
fn say(line: &str) {
    let line: String = line
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    let _ = writeln!(io::stderr().lock(), "seafield: {line}");
}

/// Help and version go to stdout with exit 0; usage errors become one line and exit 2.
fn clap_exit(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            // A closed stdout is not an error.
            let _ = e.print();
            ExitCode::SUCCESS
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand | ErrorKind::MissingSubcommand => {
            say(
                "missing command: try 'seafield plan SCENARIO --output REPORT.json', 'seafield bench --random 100', or 'seafield --help'",
            );
            ExitCode::from(EXIT_INVALID)
        }
        _ => {
            say(&clap_line(&e.render().to_string()));
            ExitCode::from(EXIT_INVALID)
        }
    }
}

/// Clap's message (several paragraphs) as one line: the error, a "similar argument" tip,
/// and the help to read.
fn clap_line(text: &str) -> String {
    let mut message = String::new();
    let mut tips = Vec::new();
    let mut command = String::from("seafield");
    for para in text.split("\n\n") {
        let para = para
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join(" ");
        if let Some(m) = para.strip_prefix("error: ") {
            message = m.trim_end_matches(':').to_owned();
        } else if let Some(t) = para.strip_prefix("tip: ") {
            if t.contains("similar") {
                tips.push(t.to_owned());
            }
        } else if let Some(u) = para.strip_prefix("Usage: ") {
            let words: Vec<&str> = u
                .split_whitespace()
                .take_while(|w| !w.starts_with(['-', '<', '[']))
                .collect();
            if !words.is_empty() {
                command = words.join(" ");
            }
        }
    }
    if message.is_empty() {
        message = text
            .lines()
            .next()
            .unwrap_or("invalid arguments")
            .trim()
            .to_owned();
    }
    tips.push(format!("see '{command} --help'"));
    format!("{message} ({})", tips.join("; "))
}

fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let payload = info.payload();
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown error".into());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        say(&format!(
            "internal error: {msg}{at} (this is a bug; please report it)"
        ));
        std::process::exit(i32::from(EXIT_INTERNAL));
    }));
}

/// The file names as the user gave them, for messages.
fn shown(p: &Path) -> String {
    p.display().to_string()
}

/// The file a path names, for comparing paths that may not exist yet.
fn identity(p: &Path) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(p) {
        return c;
    }
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match (std::fs::canonicalize(dir), p.file_name()) {
        (Ok(d), Some(n)) => d.join(n),
        _ => p.to_owned(),
    }
}

/// Whether two paths name the same file: the same device and inode when both exist (a
/// hard link is the same file under another name), else the same path once resolved.
pub(crate) fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        use std::os::unix::fs::MetadataExt;
        return x.dev() == y.dev() && x.ino() == y.ino();
    }
    identity(a) == identity(b)
}

/// Checks before planning that no output overwrites an input (the scenario, its charts,
/// the AIS file) or another output, and that each can be written.
fn check_outputs(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<()> {
    for (i, (what, p)) in outputs.iter().enumerate() {
        if let Some((input, _)) = inputs.iter().find(|(_, q)| same_file(p, q)) {
            bail!("{}: the {what} would overwrite the {input}", shown(p));
        }
        if let Some((other, _)) = outputs[..i].iter().find(|(_, q)| same_file(p, q)) {
            bail!("{}: given both as the {other} and the {what}", shown(p));
        }
        check_writable(p)?;
    }
    Ok(())
}

/// Runs `seafield plan`: the exit code of a plan, or an error for invalid input (exit 2).
fn plan_command(args: &PlanArgs) -> Result<u8> {
    if let Some(m) = args.chart_margin {
        // As the file's chart_margin: the region must stay within the frame's reach.
        let most = seafield::frame::MAX_RADIUS_NM;
        if !(m.is_finite() && m > 0.0 && m <= most) {
            bail!("--chart-margin {m}: must be greater than 0 and at most {most} Nm");
        }
    }
    let read = read_scenario_file_with(&args.scenario, args.chart_margin)?;
    let file = shown(&args.scenario);
    let plot_format = match &args.plot {
        Some(p) => Some(PlotFormat::from_path(p).map_err(|m| anyhow!("{}: {m}", shown(p)))?),
        None => None,
    };
    if let Some(p) = &args.animate {
        plot::check_animation_path(p).map_err(|m| anyhow!("{}: {m}", shown(p)))?;
    }
    let mut outputs: Vec<(&str, &Path)> = vec![("report", &args.output)];
    if let Some(p) = &args.csv {
        outputs.push(("CSV file", p));
    }
    if let Some(p) = &args.plot {
        outputs.push(("plot", p));
    }
    if let Some(p) = &args.animate {
        outputs.push(("animation", p));
    }
    // Export (GeoJSON, GPX, RTZ): refused without a [frame], before anything is written.
    let exports = export::Exports::new(
        &args.scenario,
        &read,
        args.geojson.as_deref(),
        args.gpx.as_deref(),
        args.rtz.as_deref(),
        args.start_time.as_deref(),
        args.at.as_deref(),
    )?;
    if let Some(e) = &exports {
        outputs.extend(e.outputs());
    }
    let scenario_charts: Vec<PathBuf> = read
        .charts
        .loaded
        .iter()
        .map(|c| PathBuf::from(&c.file))
        .collect();
    let mut inputs: Vec<(&str, &Path)> = vec![("scenario file", &args.scenario)];
    inputs.extend(scenario_charts.iter().map(|p| ("chart", p.as_path())));
    inputs.extend(args.charts.iter().map(|p| ("chart", p.as_path())));
    inputs.extend(args.ais.iter().map(|p| ("AIS file", p.as_path())));
    check_outputs(&inputs, &outputs)?;
    let read = charts::add_charts(read, &args.charts)?;
    // AIS targets join the file's vessels before anything is planned (see ais.rs), once
    // the outputs are known to be writable.
    let (read, ais_added) = match &args.ais {
        Some(p) => {
            let (read, added) = ais::add_targets(&args.scenario, read, p, args.at.as_deref())?;
            if let Some(w) = &added.warning {
                say(w);
            }
            (read, Some(added))
        }
        None => (read, None),
    };
    // With a [frame], `scenario` is the planned one: keep-away lengths inflated by the
    // projection's scale error, so that the route keeps the written safety distance on the
    // Earth (seafield::Frame::for_planning).
    let chart_set = read.charts;
    let (scenario, framed) = (read.scenario, read.framed);

    let Planned {
        plan,
        metrics,
        report,
    } = plan_report(&scenario, framed.as_ref()).map_err(|e| anyhow!("{file}: {e}"))?;
    // Every output is made before any is put in place: one that cannot be made (a full
    // disk) leaves all the user's files as they were.
    let mut staged = Staged::new();
    staged.stage(&args.output, |w| write_report(w, &report))?;
    if let Some(p) = &args.csv {
        let frame = framed.as_ref().map(|f| &f.frame);
        staged.stage(p, |w| {
            write_scenario_route_csv(w, &plan.points, &scenario, frame)
        })?;
    }
    if let (Some(p), Some(format)) = (&args.plot, plot_format) {
        let title = scenario.name.clone().or_else(|| {
            args.scenario
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
        });
        let frame = framed.as_ref().map(|f| f.frame);
        let bytes = plot::render_plot(p, format, &scenario, &plan, args.field, title, frame)?;
        staged.stage_bytes(p, &bytes)?;
    }
    if let Some(p) = &args.animate {
        let bytes = plot::render_animation(p, &scenario, &args.scenario, &plan, args.field)?;
        staged.stage_bytes(p, &bytes)?;
    }
    // Export: the legs are made and checked here, then every file staged.
    let legs_line = match (&exports, &framed) {
        (Some(e), Some(f)) => {
            e.stage(&mut staged, &args.scenario, &scenario, f, &plan, &metrics)?
        }
        _ => String::new(),
    };
    staged.commit()?;

    // The summary is for people; a closed stdout (`| head`) is not an error.
    let mut text = summary(&file, &scenario, framed.as_ref(), &plan, &metrics, &outputs);
    text += &traffic_summary(&report.encounters, ais_added.as_ref());
    text += &legs_line;
    text += &charts::summary(&chart_set);
    let _ = io::stdout().lock().write_all(text.as_bytes());
    let breach = vessel_breach_line(&file, &plan);
    if let Some(line) = charts::outside_line(&file, &chart_set, &scenario, framed.as_ref(), &plan) {
        say(&line);
        return Ok(EXIT_NOT_REACHED);
    }
    if plan.outcome.is_reached() {
        if let Some(line) = breach {
            say(&line);
            return Ok(EXIT_NOT_REACHED);
        }
        return Ok(EXIT_REACHED);
    }
    let reason = match plan.outcome.reason() {
        Some(r) => r,
        None => format!(
            "the goal was not reached in {} steps (planner.max_steps)",
            scenario.planner.max_steps
        ),
    };
    // One line even when the vessels' safety distance was broken too.
    let also = breach
        .map(|b| format!("; also {}", b.trim_start_matches(&format!("{file}: "))))
        .unwrap_or_default();
    let hint = charts::unreachable_hint(&chart_set, &plan).unwrap_or_default();
    say(&format!(
        "{file}: not reached ({}): {reason}{hint}{also}",
        plan.outcome.status()
    ));
    Ok(EXIT_NOT_REACHED)
}

// ---- Vessels and AIS: the summary's encounters line, the breach line, the AIS input ----

/// Up to this many vessels, the summary names every one, dangerous or not; beyond it, at
/// most this many of the dangerous ones (those that came closest), the rest counted.
const MAX_QUIET_ENCOUNTERS_NAMED: usize = 8;

/// The summary's lines about other ships: the encounters, one word group per vessel
/// (`encounters: #0 head-on give-way complied (DCPA 1.21 Nm), ...`), and what the AIS
/// file added.
fn traffic_summary(encounters: &[ReportEncounter], ais: Option<&ais::AisAdded>) -> String {
    let mut s = String::new();
    if let Some(a) = ais {
        s += &a.line;
    }
    if !encounters.is_empty() {
        // A crowded picture (an AIS log) names only the vessels that became dangerous.
        let crowded = encounters.len() > MAX_QUIET_ENCOUNTERS_NAMED;
        let safe = seafield::traffic::colregs::Encounter::Safe.name();
        let quiet = |e: &&ReportEncounter| crowded && e.encounter == safe;
        let mut named: Vec<&ReportEncounter> = encounters.iter().filter(|e| !quiet(e)).collect();
        // 20 000 AIS targets at sea made 650 dangerous ones, a line of 37 000 characters:
        // a crowded picture names the closest, in the order of the vessels.
        let mut more = 0;
        if crowded && named.len() > MAX_QUIET_ENCOUNTERS_NAMED {
            more = named.len() - MAX_QUIET_ENCOUNTERS_NAMED;
            named.sort_by(|a, b| a.dcpa_nm.total_cmp(&b.dcpa_nm));
            named.truncate(MAX_QUIET_ENCOUNTERS_NAMED);
            named.sort_by_key(|e| e.vessel);
        }
        let mut words: Vec<String> = named.into_iter().map(ReportEncounter::summary).collect();
        if more > 0 {
            words.push(format!("{more} more dangerous (in the report)"));
        }
        let never = encounters.iter().filter(quiet).count();
        if never > 0 {
            words.push(format!("{never} more never dangerous"));
        }
        s += &format!("  encounters: {}\n", words.join(", "));
    }
    s
}

/// The stderr line for a plan that broke the safety distance from a vessel: the first
/// such step (vessel, time, distance), and how many there were.
fn vessel_breach_line(file: &str, plan: &Plan) -> Option<String> {
    let first = plan.vessel_breaches.first()?;
    let more = plan.vessel_breaches.len() - 1;
    let more = match more {
        0 => String::new(),
        1 => " (and 1 more step)".to_owned(),
        n => format!(" (and {n} more steps)"),
    };
    Some(format!(
        "{file}: safety distance from vessels[{}] broken at t = {} s ({}): {:.3} Nm apart, {:.3} Nm required{more}",
        first.vessel,
        seafield::model::fmt_num((first.t_s * 10.0).round() / 10.0),
        duration(first.t_s),
        first.distance_nm,
        first.required_nm
    ))
}

/// Seconds as `1 h 02 min 05 s`, `37 min 30 s`, `45 s`; under a second (a scenario at
/// a tiny scale) with three significant digits, `0.00417 s`.
fn duration(s: f64) -> String {
    if !s.is_finite() || s < 0.0 {
        return format!("{s} s");
    }
    if s > 0.0 && s < 0.5 {
        let decimals = (2.0 - s.log10().floor()).clamp(0.0, 20.0) as usize;
        return format!("{s:.decimals$} s");
    }
    let total = s.round() as u64;
    let (h, m, sec) = (total / 3600, total / 60 % 60, total % 60);
    match (h, m) {
        (0, 0) => format!("{sec} s"),
        (0, _) => format!("{m} min {sec:02} s"),
        _ => format!("{h} h {m:02} min {sec:02} s"),
    }
}

fn summary(
    file: &str,
    scenario: &Scenario,
    framed: Option<&FramedScenario>,
    plan: &Plan,
    m: &RouteMetrics,
    outputs: &[(&str, &Path)],
) -> String {
    let name = scenario
        .name
        .as_deref()
        .map(|n| format!(" ({n})"))
        .unwrap_or_default();
    let mut s = format!(
        "{file}{name}: {} in {} steps, {}\n",
        plan.outcome.status(),
        m.steps,
        duration(m.duration_s)
    );
    let safety = framed.map_or(scenario.planner.safety_distance_nm, |f| {
        f.earth.planner.safety_distance_nm
    });
    // Three decimals of the safety distance's own scale: a route in micrometres of a
    // Nm does not print as 0.000.
    let d = (3.0 - safety.log10().floor()).clamp(3.0, 17.0) as usize;
    s += &format!("  length {:.d$} Nm", m.path_length_nm);
    if let Some(g) = plan.guide_length_nm().filter(|&g| g > 0.0) {
        s += &format!(" (shortest safe {g:.d$} Nm)");
    }
    match m.min_clearance {
        Some(c) => {
            s += &format!(
                ", min clearance {:.d$} Nm to obstacles[{}] (safety distance {safety} Nm)\n",
                c.clearance_nm, c.obstacle
            )
        }
        None => s += ", no obstacles\n",
    }
    if let Some(f) = framed {
        s += &format!(
            "  frame {}, {}: scale error at most {:.2e} within {:.1} Nm; planned with a safety distance of {} Nm\n",
            f.frame.origin_lat_deg,
            f.frame.origin_lon_deg,
            f.scale_error,
            f.extent_nm,
            f.planned.planner.safety_distance_nm
        );
    }
    let files: Vec<String> = outputs.iter().map(|(_, p)| shown(p)).collect();
    s += &format!("  wrote {}\n", files.join(", "));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_naturally() {
        assert_eq!(duration(45.0), "45 s");
        assert_eq!(duration(2250.0), "37 min 30 s");
        assert_eq!(duration(3725.0), "1 h 02 min 05 s");
        assert_eq!(duration(0.00417), "0.00417 s");
        assert_eq!(duration(0.3), "0.300 s");
        assert_eq!(duration(0.0), "0 s");
    }

    #[test]
    fn clap_errors_become_one_line() {
        let e = Cli::try_parse_from(["seafield", "plan", "x.toml"]).unwrap_err();
        let line = clap_line(&e.render().to_string());
        assert!(!line.contains('\n'), "{line}");
        assert!(line.contains("--output"), "{line}");
        let e = Cli::try_parse_from(["seafield", "plan", "x.toml", "-o", "r.json", "--bogus"])
            .unwrap_err();
        let line = clap_line(&e.render().to_string());
        assert!(
            line.contains("--bogus") && line.contains("seafield plan --help"),
            "{line}"
        );
        let e =
            Cli::try_parse_from(["seafield", "plan", "x.toml", "--outptu", "r.json"]).unwrap_err();
        let line = clap_line(&e.render().to_string());
        assert_eq!(
            line,
            "unexpected argument '--outptu' found (a similar argument exists: '--output'; see 'seafield plan --help')"
        );
    }

    #[test]
    fn the_format_in_the_help_parses_and_shows_the_defaults() {
        let block: String = PLAN_AFTER_HELP
            .lines()
            .skip_while(|l| !l.starts_with("Scenario file"))
            .skip(1)
            .take_while(|l| !l.trim().is_empty())
            .map(|l| format!("{}\n", l.trim_start()))
            .collect();
        let file = seafield_io::parse_scenario_file(&block, seafield_io::Format::Toml).unwrap();
        // The block has a [frame]: its planner settings as written are the earth scenario's.
        let s = &file
            .framed
            .as_ref()
            .expect("the help shows a [frame]")
            .earth;
        assert_eq!(
            s.planner,
            seafield::PlannerConfig::default(),
            "update the defaults in the help"
        );
        assert_eq!(s.obstacles.len(), 2);
        assert_eq!(s.vessels.len(), 1);
        assert_eq!(
            s.colregs,
            seafield::traffic::colregs::ColregsConfig::default(),
            "update the [colregs] defaults in the help"
        );
    }

    #[test]
    fn a_vessel_breach_is_one_line_naming_the_vessel_time_and_distance() {
        let scenario = seafield_io::parse_scenario(
            "[ship]\nposition = [0, 0]\ncourse = 0\nspeed = 12\n[goal]\nposition = [0, 2]\n",
            seafield_io::Format::Toml,
        )
        .unwrap();
        let mut plan = seafield::plan(&scenario).unwrap();
        assert_eq!(vessel_breach_line("x.toml", &plan), None);
        let breach = seafield::VesselBreach {
            vessel: 1,
            t_s: 330.0,
            distance_nm: 0.4123,
            required_nm: 1.1,
        };
        plan.vessel_breaches = vec![breach];
        assert_eq!(
            vessel_breach_line("x.toml", &plan).unwrap(),
            "x.toml: safety distance from vessels[1] broken at t = 330 s (5 min 30 s): \
             0.412 Nm apart, 1.100 Nm required"
        );
        plan.vessel_breaches.push(breach);
        plan.vessel_breaches.push(breach);
        assert!(
            vessel_breach_line("x.toml", &plan)
                .unwrap()
                .ends_with("required (and 2 more steps)")
        );
    }

    #[test]
    fn the_cli_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
