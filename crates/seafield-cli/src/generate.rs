//! `seafield generate`: writes seeded random scenarios with their ground truth.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};
use clap::Args;
use rayon::prelude::*;
use seafield::generate::encounters::{
    EncounterCategory, GeneratedEncounter, generate_encounter, generate_encounter_mixed,
};
use seafield::generate::{Category, Feasibility, Generated, generate, generate_all_mixed};
use seafield_io::{scenario_to_json, scenario_to_toml, write_file_atomic};

use crate::say;

/// The categories as the help text describes them.
pub const CATEGORIES_HELP: &str = "\
Categories (every scenario validates). The first five: start and goal 10-25 Nm apart,
8-16 kn, a quarter with a turn-rate limit of 30-90 deg/min, default planner settings; the
ground truth is proven on a grid, independently of the planner:
  circle-field  5-40 circles (radius 0.1-1 Nm) within 6 Nm of the straight track, some
                dead on it                                                    feasible
  u-trap        a U-shaped trap 3-8 Nm across, open towards the start, across the track
                (a polygon or a chain of circles), plus up to 4 circles       feasible
  v-trap        a V-shaped trap (walls 3-8 Nm, apex 40-100 deg pointing at the goal),
                open towards the start, plus up to 4 circles                  feasible
  channel       a passage 2*safety + 0.45 to 2*safety + 3 Nm wide between islands or
                coasts that the track needs (a quarter: a harbour, the goal in a bay
                behind such a passage), plus up to 3 circles                  feasible
  enclosed      the goal enclosed 2.3-5 Nm away by a ring of circles, two C-shaped
                polygons, or a bay, with gaps narrower than 2*safety          infeasible
That ground truth is that of a ship that can turn on the spot: with a turn-rate limit, a
feasible scenario may have no route the ship can follow (a tight bend in a channel).
The other five (issue 6) are each proven feasible by a witness: a route built with the
scenario and checked independently, which the ship itself can sail (steps of V*dt, turns
within the turn-rate limit from its initial course, the safety distance kept everywhere):
  offset-gap    a wall across the track (circles and/or polygons) with one gap of
                2*safety + 1e-7*safety to 0.5 Nm, 0-10 Nm off the track; the walls reach
                15-30 Nm beyond it or close round the goal                    feasible
  bend-channel  a closed channel with one bend of 30-120 deg, free width 1.2*R to 4 Nm,
                for a ship whose tightest turn has radius R = 0.3-1.5 Nm      feasible
  bay           the goal at the end of a bay too narrow to turn in (free width
                0.2-1.9*R), in line with the approach of a turn-limited ship  feasible
  boundary-start  the start on the safety boundary of a circle or polygon (exactly, or
                1e-10-1e-6 Nm beyond), heading away or along it, then a field of
                circles; a fifth at a millionth of the scale, through a gap   feasible
  dense-field   1000-1500 circles, safety 0.1-0.15 Nm, a step of 1/12 to 1/2 of it,
                a route of 20-40 Nm weaving through                           feasible
Encounters with other vessels (--encounters N instead of --random N): own ship at 5-20 kn,
half of them turn-limited (10-40 deg/min), the goal straight ahead beyond the last
encounter; each target meets her 12-60 min ahead with a straight-line DCPA below 0.6 of
the safety distance (a real threat), starts at least safety + its radius + 3 Nm away,
and is of its class at the start by the collision regulations; together the targets
leave own ship a way out (a turn at her largest rate onto some course, then held, keeps
every one at safety + its radius at every moment; checked in open water):
  head-on, crossing-give-way, crossing-stand-on, overtaking (own ship faster),
  being-overtaken (the target faster)                       one target each
  two-ship, three-ship  two or three targets of those classes, drawn at random
and each of the seven with '+obstacles' (head-on+obstacles, ...): 2-5 circles beside the
track, clear of it, of the start, the goal and the targets' tracks; statically feasible
(proven on the grid).";

pub const GENERATE_LONG_ABOUT: &str = "\
Writes N seeded random scenarios, with a known answer, as scenario files in DIR.

Without --category the scenarios cycle through the ten categories (index % 10, in the
order below), each with a seed derived from --seed and its index; with --category they are
all of that category, with the seeds --seed, --seed + 1, ... The same arguments always give
the same files, byte for byte. --encounters N does the same with the fourteen encounter
categories (index % 14).

Each file is DIR/<category>-<index>.toml (or .json with --json), index 0 to N-1, in the
format 'seafield plan --help' describes, every setting written out. The ground truth is in
the scenario's name, e.g. \"u-trap #12 (feasible)\": the category and the seed, so that
'--category u-trap --seed 12 --random 1' writes the same scenario again, and whether a safe
route exists. 'seafield bench DIR' reads it from there. DIR is created if needed; files of
the same names are replaced (each only once its new content is complete).";

const GENERATE_AFTER_HELP: &str = "\
Output: one line per category with the number of files written and their ground truth.

Exit codes:
  0   every file was written
  2   invalid arguments, or DIR or a file that cannot be written

Examples:
  seafield generate --random 100 --seed 1 --out scenarios
  seafield generate --random 20 --category u-trap --seed 7 --out traps --json
  seafield generate --encounters 14 --seed 1 --out encounters";

/// Arguments of `seafield generate`.
#[derive(Args, Debug)]
#[command(after_help = format!("{CATEGORIES_HELP}\n\n{GENERATE_AFTER_HELP}"))]
#[command(group = clap::ArgGroup::new("count").required(true).args(["random", "encounters"]))]
pub struct GenerateArgs {
    /// Number of scenarios to write
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub random: Option<u64>,
    /// Number of encounters with other vessels to write instead
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub encounters: Option<u64>,
    /// Seed of the sequence
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Directory to write them to (created if needed)
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Only scenarios of this category (default: all ten, or with --encounters all
    /// fourteen encounter categories, in turn)
    #[arg(long, value_name = "NAME", value_parser = all_category_names())]
    pub category: Option<String>,
    /// Write JSON files instead of TOML
    #[arg(long)]
    pub json: bool,
}

/// The static and the encounter category names, for clap.
fn all_category_names() -> clap::builder::PossibleValuesParser {
    let mut names: Vec<&'static str> = Category::ALL.map(Category::name).to_vec();
    names.extend(EncounterCategory::ALL.map(EncounterCategory::name));
    clap::builder::PossibleValuesParser::new(names)
}

/// The category of this name, or an error listing the names.
pub fn category(name: &str) -> Result<Category> {
    Category::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Category::ALL.map(Category::name).to_vec();
        anyhow!(
            "unknown category '{name}' (the categories are {})",
            names.join(", ")
        )
    })
}

/// The `index`-th generated scenario: of the mixed sequence of `seed`, or of `category`
/// with seed `seed + index`.
pub fn generated(index: u64, seed: u64, category: Option<Category>) -> Generated {
    match category {
        Some(c) => generate(c, seed.wrapping_add(index)),
        None => generate_all_mixed(index, seed),
    }
}

/// The scenario name with its ground truth: `u-trap #12 (feasible)`.
pub fn name_with_truth(g: &Generated) -> String {
    let base = g
        .scenario
        .name
        .clone()
        .unwrap_or_else(|| format!("{} #{}", g.category.name(), g.seed));
    format!("{base} ({})", g.feasibility.name())
}

/// The encounter scenario name with its static ground truth: `head-on #3 (feasible)`.
fn encounter_name_with_truth(g: &GeneratedEncounter) -> String {
    let base = g
        .scenario
        .name
        .clone()
        .unwrap_or_else(|| format!("{} #{}", g.category.name(), g.seed));
    format!("{base} ({})", g.feasibility.name())
}

/// The `index`-th generated encounter: of the mixed sequence of `seed`, or of `category`
/// with seed `seed + index`; with its name, ground truth and scenario (named with it).
fn encounter_generated(
    index: u64,
    seed: u64,
    category: Option<EncounterCategory>,
) -> (String, Feasibility, seafield::Scenario) {
    let mut g = match category {
        Some(c) => generate_encounter(c, seed.wrapping_add(index)),
        None => generate_encounter_mixed(index, seed),
    };
    g.scenario.name = Some(encounter_name_with_truth(&g));
    (g.category.name().to_owned(), g.feasibility, g.scenario)
}

/// Position of a category name in the generator's (and the help's) order: the static ones,
/// then the encounters; `None` for a name the generator does not have.
pub(crate) fn category_position(name: &str) -> Option<usize> {
    Category::ALL
        .iter()
        .position(|c| c.name() == name)
        .or_else(|| {
            EncounterCategory::ALL
                .iter()
                .position(|c| c.name() == name)
                .map(|i| Category::ALL.len() + i)
        })
}

/// Runs `seafield generate`.
pub fn generate_command(args: &GenerateArgs) -> Result<u8> {
    let (n, encounters) = match (args.random, args.encounters) {
        (Some(n), _) => (n, None),
        (None, Some(n)) => (n, Some(n)),
        (None, None) => return Err(anyhow!("give --random N or --encounters N")),
    };
    let (category, encounter_category) = match (&args.category, encounters) {
        (None, _) => (None, None),
        (Some(name), None) => (Some(category(name)?), None),
        (Some(name), Some(_)) => (
            None,
            Some(
                EncounterCategory::from_name(name)
                    .ok_or_else(|| anyhow!("'{name}' is not an encounter category (see --help)"))?,
            ),
        ),
    };
    let dir = &args.out;
    fs::create_dir_all(dir).map_err(|e| {
        anyhow!(
            "{}: cannot create the directory: {}",
            crate::shown(dir),
            crate::bench::io_text(&e)
        )
    })?;
    let ext = if args.json { "json" } else { "toml" };
    let written: Vec<Result<(String, Feasibility, PathBuf)>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let (name, feasibility, scenario) = if encounters.is_some() {
                encounter_generated(i, args.seed, encounter_category)
            } else {
                let mut g = generated(i, args.seed, category);
                g.scenario.name = Some(name_with_truth(&g));
                (g.category.name().to_owned(), g.feasibility, g.scenario)
            };
            let text = if args.json {
                scenario_to_json(&scenario)
            } else {
                scenario_to_toml(&scenario)
            };
            let path = dir.join(format!("{name}-{i}.{ext}"));
            write_file_atomic(&path, text.as_bytes())?;
            Ok((name, feasibility, path))
        })
        .collect();
    let mut counts: Vec<(String, Feasibility, usize)> = Vec::new();
    let mut paths = Vec::with_capacity(written.len());
    for w in written {
        let (c, f, p) = w?;
        match counts.iter_mut().find(|(k, _, _)| *k == c) {
            Some(entry) => entry.2 += 1,
            None => counts.push((c, f, 1)),
        }
        paths.push(p);
    }
    counts.sort_by_key(|(c, _, _)| category_position(c).unwrap_or(usize::MAX));

    let others = other_scenario_files(dir, &paths);
    if others > 0 {
        let noun = if others == 1 { "file" } else { "files" };
        say(&format!(
            "warning: {} also holds {others} other scenario {noun}, which 'seafield bench' will read too",
            crate::shown(dir)
        ));
    }
    let format = if args.json { "JSON" } else { "TOML" };
    let mut out = format!(
        "wrote {} {format} scenarios to {} (seed {}):\n",
        n,
        crate::shown(dir),
        args.seed
    );
    let width = counts.iter().map(|(c, _, _)| c.len()).max().unwrap_or(0);
    let count_width = counts
        .iter()
        .map(|(_, _, n)| n.to_string().len())
        .max()
        .unwrap_or(0);
    for (c, f, n) in &counts {
        out += &format!("  {c:<width$}  {n:>count_width$}  {}\n", f.name());
    }
    let _ = io::stdout().lock().write_all(out.as_bytes());
    Ok(0)
}

/// How many `.toml`/`.json` files directly in `dir` are not among `written`.
fn other_scenario_files(dir: &Path, written: &[PathBuf]) -> usize {
    let Ok(entries) = fs::read_dir(dir) else {
        return 0;
    };
    let written: std::collections::HashSet<&std::ffi::OsStr> =
        written.iter().filter_map(|p| p.file_name()).collect();
    entries
        .filter_map(|e| e.ok())
        .filter(|e| {
            let name = e.file_name();
            crate::bench::is_scenario_file_name(Path::new(&name))
                && !written.contains(name.as_os_str())
        })
        .count()
}
