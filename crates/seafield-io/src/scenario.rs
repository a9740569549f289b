//! Reading scenarios from TOML or JSON.

use std::fmt;
use std::path::Path;

use seafield::frame::{self as geo, MAX_RADIUS_NM};
use seafield::model::{DEFAULT_GOAL_RADIUS_NM, fmt_num};
use seafield::traffic::colregs::ColregsConfig;
use seafield::{
    Circle, EscapeStrategy, Frame, FramedScenario, Goal, Obstacle, PlannerConfig, Polygon,
    Polyline, RepulsionFrom, Scenario, Ship, ValidationError, Vec2, Vessel,
};
use serde::Deserialize;
use serde::de::{self, MapAccess, SeqAccess, Visitor};

use crate::batched;
use crate::chart::{Chart, ChartError, ChartOptions, ChartRegion, read_chart};
use crate::error::{ScenarioError, ScenarioErrorKind as Kind};
use crate::schema::{self, CIRCLE_KEYS, LINE_KEYS, Node, POLYGON_KEYS};
use crate::text::{join_lines, suggest};

/// The syntax of a scenario file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// TOML, the default.
    #[default]
    Toml,
    /// JSON, with the same keys and nesting as the TOML form.
    Json,
}

impl Format {
    /// JSON for a file name ending in `.json` (any case), TOML for anything else.
    pub fn from_path(path: &Path) -> Format {
        match path.extension() {
            Some(e) if e.eq_ignore_ascii_case("json") => Format::Json,
            _ => Format::Toml,
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Toml => "TOML",
            Format::Json => "JSON",
        })
    }
}

// The raw file structure. Every key is optional here so that a missing key is reported by
// `build` with its path; unknown keys and wrong types make the typed parse fail, and then
// `schema::find_problem` says where. Keep in step with the tables in `schema.rs`.

#[derive(Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScenario {
    name: Option<String>,
    frame: Option<RawFrame>,
    ship: Option<RawShip>,
    goal: Option<RawGoal>,
    planner: Option<RawPlanner>,
    pub(crate) obstacles: Option<Vec<RawObstacle>>,
    vessels: Option<Vec<RawVessel>>,
    colregs: Option<RawColregs>,
    charts: Option<Vec<String>>,
    chart_margin: Option<f64>,
}

#[derive(Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFrame {
    origin: Option<RawPoint>,
}

/// A position as written: `[x, y]` (Nm in the local plane) or `{ lat, lon }` (degrees).
#[derive(Debug, PartialEq)]
pub(crate) enum RawPoint {
    /// `[x, y]`: the valid count, held without an allocation (a coast has 10⁶ of them).
    Pair(f64, f64),
    /// Any other count of numbers, to be refused with the count.
    Xy(Vec<f64>),
    Geo {
        lat: Option<f64>,
        lon: Option<f64>,
    },
}

impl RawPoint {
    /// The point of the numbers of `[..]`: a [`RawPoint::Pair`] when there are two.
    pub(crate) fn of_numbers(v: Vec<f64>) -> RawPoint {
        match *v {
            [x, y] => RawPoint::Pair(x, y),
            _ => RawPoint::Xy(v),
        }
    }
}

impl<'de> Deserialize<'de> for RawPoint {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawPoint;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("[x, y] or { lat, lon }")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RawPoint, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(RawPoint::of_numbers(v))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawPoint, A::Error> {
                let (mut lat, mut lon) = (None, None);
                while let Some(k) = map.next_key::<String>()? {
                    let slot = match k.as_str() {
                        "lat" => &mut lat,
                        "lon" => &mut lon,
                        _ => return Err(de::Error::unknown_field(&k, &["lat", "lon"])),
                    };
                    if slot.is_some() {
                        return Err(de::Error::custom(format!("duplicate key '{k}'")));
                    }
                    *slot = map.next_value::<Option<f64>>()?;
                }
                Ok(RawPoint::Geo { lat, lon })
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawShip {
    position: Option<RawPoint>,
    course: Option<f64>,
    speed: Option<f64>,
    max_turn_rate: Option<f64>,
    draught: Option<f64>,
}

#[derive(Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGoal {
    position: Option<RawPoint>,
    radius: Option<f64>,
}

#[derive(Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPlanner {
    attraction: Option<f64>,
    repulsion: Option<f64>,
    detection_range: Option<f64>,
    safety_distance: Option<f64>,
    time_step: Option<f64>,
    max_steps: Option<u64>,
    escape: Option<String>,
    follow_guide: Option<bool>,
    repulsion_from: Option<String>,
    circulation: Option<f64>,
    seed: Option<u64>,
    under_keel_clearance: Option<f64>,
}

#[derive(Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    pub(crate) kind: Option<String>,
    pub(crate) center: Option<RawPoint>,
    pub(crate) radius: Option<f64>,
    pub(crate) vertices: Option<Vec<RawPoint>>,
    pub(crate) holes: Option<Vec<Vec<RawPoint>>>,
    pub(crate) points: Option<Vec<RawPoint>>,
}

#[derive(Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawVessel {
    position: Option<RawPoint>,
    course: Option<f64>,
    speed: Option<f64>,
    radius: Option<f64>,
}

#[derive(Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawColregs {
    head_on_bearing: Option<f64>,
    head_on_course: Option<f64>,
    overtaking_abaft_beam: Option<f64>,
    min_alteration: Option<f64>,
    horizon: Option<f64>,
    stand_on_act_tcpa: Option<f64>,
    stand_on_act_range: Option<f64>,
}

/// A scenario file as read: what to plan with, and its geographic frame when it has one.
///
/// # Units
/// Nm in the local plane, degrees for latitudes and longitudes.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioFile {
    /// What to plan with. For a file with a `[frame]`, the same as `framed.planned`: the
    /// safety distance, circle and vessel radii and detection range are multiplied by
    /// `1 + scale_error` ([`Frame::for_planning`]) so that the route keeps the written
    /// safety distance on the Earth.
    pub scenario: Scenario,
    /// The frame and the scenario as written, for a file with a `[frame]`.
    pub framed: Option<FramedScenario>,
    /// The charts: the files the scenario names, how to read them, and what was loaded.
    pub charts: ChartSet,
}

/// A scenario's charts ([`crate::chart`]).
///
/// # Units
/// Nm, metres for depths.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChartSet {
    /// The files of the scenario's `charts` key, as written (relative to the scenario
    /// file). [`read_scenario_file`] loads them; the `parse_*` functions, which have no
    /// file, only list them.
    pub files: Vec<String>,
    /// `chart_margin`, `ship.draught` and `planner.under_keel_clearance`.
    pub options: ChartOptions,
    /// The region charts were loaded within, once one was.
    pub region: Option<ChartRegion>,
    /// Each chart loaded, in order.
    pub loaded: Vec<LoadedChart>,
    /// The index in the scenario's obstacles of the first of the four strips that fence
    /// the region in ([`ChartRegion::fence`]), once a chart was loaded.
    pub fence_first: Option<usize>,
}

/// One chart as loaded into a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedChart {
    /// The file, as given (joined to the scenario's folder for `charts`).
    pub file: String,
    /// The index in the scenario's obstacles of the chart's first obstacle.
    pub first_obstacle: usize,
    /// The chart's hazards within the region and what was left out.
    pub chart: Chart,
}

impl ChartSet {
    /// The chart and feature an obstacle came from: `(file, feature index)`.
    pub fn source_of(&self, obstacle: usize) -> Option<(&str, usize)> {
        if self.fence_first.is_some_and(|f| obstacle >= f) {
            return None;
        }
        self.loaded.iter().find_map(|l| {
            let k = obstacle.checked_sub(l.first_obstacle)?;
            l.chart.feature_of.get(k).map(|&f| (l.file.as_str(), f))
        })
    }
}

impl ScenarioFile {
    /// The same scenario with `extra` vessels after its own (AIS targets, say), given in
    /// the local plane as written, i.e. on the Earth's scale for a file with a `[frame]`:
    /// there the planned scenario is made again ([`Frame::for_planning`]), since the
    /// vessels widen the extent of the scale error, and their radii are inflated like the
    /// file's. Validated as a file is.
    ///
    /// # Errors
    /// A vessel the planner cannot use ([`Scenario::validate`]), named
    /// `vessels[k]` with `k` counting on after the file's vessels.
    pub fn with_vessels(self, extra: Vec<Vessel>) -> Result<ScenarioFile, ScenarioError> {
        let checked = |s: &Scenario| {
            s.validate()
                .map_err(|e| ScenarioError::new(Kind::Invalid(e)))
        };
        match self.framed {
            None => {
                let mut scenario = self.scenario;
                scenario.vessels.extend(extra);
                checked(&scenario)?;
                Ok(ScenarioFile {
                    scenario,
                    framed: None,
                    charts: self.charts,
                })
            }
            Some(f) => {
                let mut earth = f.earth;
                earth.vessels.extend(extra);
                checked(&earth)?;
                let framed = f.frame.for_planning(earth);
                checked(&framed.planned)?;
                Ok(ScenarioFile {
                    scenario: framed.planned.clone(),
                    framed: Some(framed),
                    charts: self.charts,
                })
            }
        }
    }

    /// The same scenario with the hazards of the charts in `files` after its obstacles
    /// (and after those of charts loaded before), within the region about its start and
    /// goal widened by `chart_margin` ([`crate::chart`]); the planned scenario is made
    /// again and validated, as a file is.
    ///
    /// # Errors
    /// A scenario without a `[frame]`, a chart that cannot be read ([`ChartError`]), a
    /// start or goal inside a chart's land, or too close to it (the message names the
    /// chart and the feature), or inside a hole of a chart's polygon (holes are filled).
    pub fn with_charts(self, files: &[String]) -> Result<ScenarioFile, ScenarioError> {
        self.with_charts_from(files, |file, frame, region, opts| {
            read_chart(Path::new(file), frame, region, opts)
        })
    }

    /// As [`ScenarioFile::with_charts`], each chart of `files` made by `load` from its
    /// name, the frame, the region and the options instead of read from a file: a server
    /// that holds its charts' text in memory passes [`crate::chart::parse_chart`].
    ///
    /// # Errors
    /// As [`ScenarioFile::with_charts`], with `load`'s errors for reading a chart.
    pub fn with_charts_from(
        self,
        files: &[String],
        mut load: impl FnMut(&str, &Frame, &ChartRegion, &ChartOptions) -> Result<Chart, ChartError>,
    ) -> Result<ScenarioFile, ScenarioError> {
        if files.is_empty() {
            return Ok(self);
        }
        let Some(framed) = self.framed else {
            return Err(ScenarioError::new(Kind::Chart(ChartError::Document {
                file: files[0].clone(),
                message: "a chart needs a geographic scenario, with a [frame] (origin = { lat, lon }), to place it in".into(),
            })));
        };
        let mut charts = self.charts;
        let mut earth = framed.earth;
        let region = *charts.region.get_or_insert_with(|| {
            ChartRegion::about(
                &[earth.ship.position, earth.goal.position],
                charts.options.margin_nm,
            )
        });
        // The fence goes after every chart's hazards.
        if let Some(f) = charts.fence_first.take() {
            earth.obstacles.truncate(f);
        }
        let safety = earth.planner.safety_distance_nm;
        if charts.options.margin_nm <= safety {
            return Err(ScenarioError::new(Kind::Invalid(ValidationError {
                field: "chart_margin".into(),
                value: fmt_num(charts.options.margin_nm),
                problem: format!(
                    "must be greater than planner.safety_distance ({} Nm): the start and goal keep it from the charts' region's border",
                    fmt_num(safety)
                ),
            })));
        }
        for file in files {
            let chart = load(file, &framed.frame, &region, &charts.options)
                .map_err(|e| ScenarioError::new(Kind::Chart(e)))?;
            let first_obstacle = earth.obstacles.len();
            earth.obstacles.extend(chart.obstacles.iter().cloned());
            charts.loaded.push(LoadedChart {
                file: file.clone(),
                first_obstacle,
                chart,
            });
        }
        charts.fence_first = Some(earth.obstacles.len());
        earth
            .obstacles
            .extend(region.fence().into_iter().map(Obstacle::Polygon));
        let named =
            |e: ValidationError| ScenarioError::new(Kind::Invalid(name_sources(e, &charts)));
        earth.validate().map_err(named)?;
        let framed = planned_in(&framed.frame, earth).map_err(named)?;
        Ok(ScenarioFile {
            scenario: framed.planned.clone(),
            framed: Some(framed),
            charts,
        })
    }
}

/// `scenario` as it is planned in `frame` (keep-away lengths inflated by the frame's scale
/// error), validated again: an error says what the safety distance became.
fn planned_in(frame: &Frame, scenario: Scenario) -> Result<FramedScenario, ValidationError> {
    let framed = frame.for_planning(scenario);
    framed.planned.validate().map_err(|e| ValidationError {
        problem: format!(
            "{} (with the frame's scale error, the safety distance is planned as {} Nm)",
            e.problem, framed.planned.planner.safety_distance_nm
        ),
        ..e
    })?;
    Ok(framed)
}

/// `e` with every `obstacles[k]` that came from a chart followed by its file and feature.
fn name_sources(mut e: ValidationError, charts: &ChartSet) -> ValidationError {
    let mut out = String::new();
    let mut rest = e.problem.as_str();
    while let Some(i) = rest.find("obstacles[") {
        let (head, tail) = rest.split_at(i + "obstacles[".len());
        out.push_str(head);
        let end = tail.find(']').unwrap_or(tail.len());
        let index = tail[..end].parse::<usize>().ok();
        out.push_str(&tail[..end.min(tail.len())]);
        rest = &tail[end..];
        if let Some(']') = rest.chars().next() {
            out.push(']');
            rest = &rest[1..];
            if let Some((file, f)) = index.and_then(|k| charts.source_of(k)) {
                out.push_str(&format!(" (features[{f}] of {file})"));
            } else if index.is_some_and(|k| charts.fence_first.is_some_and(|f| k >= f)) {
                out.push_str(" (the border of the charts' region, chart_margin)");
            }
        }
    }
    out.push_str(rest);
    e.problem = out;
    e
}

/// Parses a scenario from text and validates it. For a file with a `[frame]`, this is the
/// scenario to plan with ([`ScenarioFile::scenario`]); [`parse_scenario_file`] also gives
/// the frame.
///
/// # Errors
/// Empty or binary text, a syntax error, an unknown key, a value of the wrong type, a
/// missing table or key, a position without two components, a latitude or longitude out of
/// range or without a `[frame]`, a position farther than [`MAX_RADIUS_NM`] from the
/// frame's origin, or a value that [`Scenario::validate`] refuses (NaN and infinities
/// included). The error has no file name; [`read_scenario`] adds it.
pub fn parse_scenario(text: &str, format: Format) -> Result<Scenario, ScenarioError> {
    parse_scenario_file(text, format).map(|f| f.scenario)
}

/// Parses a scenario from text and validates it, with its frame when it has one.
///
/// # Errors
/// As [`parse_scenario`].
pub fn parse_scenario_file(text: &str, format: Format) -> Result<ScenarioFile, ScenarioError> {
    parse(text, format).map_err(ScenarioError::new)
}

/// Parses a scenario from raw bytes, which must be UTF-8 text (a leading byte-order mark is
/// ignored), and validates it.
///
/// # Errors
/// As [`parse_scenario`], and binary data or text that is not UTF-8.
pub fn parse_scenario_bytes(bytes: &[u8], format: Format) -> Result<Scenario, ScenarioError> {
    parse_scenario_file_bytes(bytes, format).map(|f| f.scenario)
}

/// As [`parse_scenario_bytes`], with the frame when the scenario has one.
///
/// # Errors
/// As [`parse_scenario_bytes`].
pub fn parse_scenario_file_bytes(
    bytes: &[u8],
    format: Format,
) -> Result<ScenarioFile, ScenarioError> {
    let text = decode(bytes).map_err(ScenarioError::new)?;
    parse_scenario_file(text, format)
}

/// Reads and validates a scenario file: JSON when the name ends in `.json`, TOML otherwise.
///
/// # Errors
/// As [`parse_scenario_bytes`], and a file that cannot be read; every error names the file.
pub fn read_scenario(path: &Path) -> Result<Scenario, ScenarioError> {
    read_scenario_file(path).map(|f| f.scenario)
}

/// As [`read_scenario`], with the frame when the scenario has one.
///
/// # Errors
/// As [`read_scenario`].
pub fn read_scenario_file(path: &Path) -> Result<ScenarioFile, ScenarioError> {
    read_scenario_file_with(path, None)
}

/// [`read_scenario_file`], with the charts loaded `chart_margin_nm` beyond the start–goal
/// rectangle when it is given, instead of the file's `chart_margin` (`seafield plan
/// --chart-margin`).
///
/// # Errors
/// As [`read_scenario_file`].
pub fn read_scenario_file_with(
    path: &Path,
    chart_margin_nm: Option<f64>,
) -> Result<ScenarioFile, ScenarioError> {
    let bytes = crate::read_input(path)
        .map_err(|error| ScenarioError::new(Kind::Read { error }).with_path(path))?;
    let mut file = parse_scenario_file_bytes(&bytes, Format::from_path(path))
        .map_err(|e| e.with_path(path))?;
    if let Some(m) = chart_margin_nm {
        file.charts.options.margin_nm = m;
    }
    // The scenario's charts, relative to its folder.
    let dir = path.parent().unwrap_or(Path::new(""));
    let files: Vec<String> = file
        .charts
        .files
        .iter()
        .map(|f| dir.join(f).display().to_string())
        .collect();
    file.with_charts(&files).map_err(|e| e.with_path(path))
}

/// The text of a file, or why it is not text.
fn decode(bytes: &[u8]) -> Result<&str, Kind> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let head = &bytes[..bytes.len().min(8192)];
    if head.contains(&0) {
        return Err(Kind::Binary);
    }
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(s),
        Err(e) => {
            // Mostly control or non-ASCII bytes: binary. A few: text in another encoding.
            let odd = head
                .iter()
                .filter(|&&b| b >= 0x80 || (b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r' | 0x0c)))
                .count();
            if odd * 10 > head.len() {
                return Err(Kind::Binary);
            }
            let good = &bytes[..e.valid_up_to()];
            let line = 1 + good.iter().filter(|&&b| b == b'\n').count();
            let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let column =
                1 + std::str::from_utf8(&good[line_start..]).map_or(0, |s| s.chars().count());
            Err(Kind::NotUtf8 { line, column })
        }
    }
}

fn parse(text: &str, format: Format) -> Result<ScenarioFile, Kind> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.contains('\0') {
        return Err(Kind::Binary);
    }
    if text.trim().is_empty() {
        return Err(Kind::Empty);
    }
    let batched = match format {
        Format::Toml => batched::parse_toml(text),
        _ => None,
    };
    if let Some(raw) = batched {
        return build(raw, format);
    }
    let raw = match format {
        Format::Toml => toml::from_str::<RawScenario>(text).map_err(|e| diagnose_toml(text, &e))?,
        Format::Json => {
            serde_json::from_str::<RawScenario>(text).map_err(|e| diagnose_json(text, &e))?
        }
    };
    build(raw, format).map_err(|e| match (format, &e) {
        // The typed parse reads `null` as an absent key: say which it was.
        (Format::Json, Kind::MissingKey { path }) => null_required(text, path).unwrap_or(e),
        (Format::Json, Kind::MissingTable { name, .. }) => null_required(text, name).unwrap_or(e),
        _ => e,
    })
}

/// The error for the required key at `path` of a JSON document when it is `null`.
fn null_required(text: &str, path: &str) -> Option<Kind> {
    let value = serde_json::from_str::<serde_json::Value>(text).ok()?;
    schema::null_required(&Node::from(value), path, Format::Json)
}

/// Why the typed TOML parse failed: a syntax error, or the first key or value that does not
/// fit the format.
fn diagnose_toml(text: &str, typed: &toml::de::Error) -> Kind {
    match toml::from_str::<toml::Table>(text) {
        Err(e) => {
            let (line, column) = e.span().map_or((0, 0), |s| line_column(text, s.start));
            let mut message = join_lines(e.message());
            if message == "duplicate key" {
                // Name the key: the span covers it.
                if let Some(k) = e
                    .span()
                    .and_then(|s| text.get(s))
                    .filter(|k| k.len() <= 100 && !k.contains('\n'))
                {
                    message = format!(
                        "duplicate key '{}'",
                        crate::text::key(k.trim_matches(['"', '\'']))
                    );
                }
            }
            Kind::Syntax {
                format: Format::Toml,
                line,
                column,
                message,
            }
        }
        Ok(table) => schema::find_problem(&Node::from(table), Format::Toml).unwrap_or_else(|| {
            let at = typed.span().map(|s| line_column(text, s.start));
            Kind::Other(match at {
                Some((l, c)) => format!("line {l}, column {c}: {}", join_lines(typed.message())),
                None => join_lines(typed.message()),
            })
        }),
    }
}

fn diagnose_json(text: &str, typed: &serde_json::Error) -> Kind {
    match serde_json::from_str::<serde_json::Value>(text) {
        Err(e) => Kind::Syntax {
            format: Format::Json,
            line: e.line(),
            column: e.column(),
            message: json_message(&e),
        },
        Ok(value) => schema::find_problem(&Node::from(value), Format::Json).unwrap_or_else(|| {
            Kind::Other(format!(
                "line {}, column {}: {}",
                typed.line(),
                typed.column(),
                json_message(typed)
            ))
        }),
    }
}

/// serde_json's message without its " at line L column C" tail.
fn json_message(e: &serde_json::Error) -> String {
    let s = e.to_string();
    let s = match s.rfind(" at line ") {
        Some(i) if e.line() > 0 => &s[..i],
        _ => &s,
    };
    join_lines(s)
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = 1 + before.bytes().filter(|&b| b == b'\n').count();
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, 1 + before[start..].chars().count())
}

fn required<T>(v: Option<T>, path: impl FnOnce() -> String) -> Result<T, Kind> {
    v.ok_or_else(|| Kind::MissingKey { path: path() })
}

fn point(v: &[f64], path: impl Fn() -> String) -> Result<Vec2, Kind> {
    match *v {
        [x, y] => Ok(Vec2::new(x, y)),
        _ => Err(Kind::WrongLength {
            path: path(),
            found: v.len(),
        }),
    }
}

fn name<T: Copy>(
    value: &str,
    path: &str,
    what: &'static str,
    all: &[(T, &'static str)],
) -> Result<T, Kind> {
    if let Some((t, _)) = all.iter().find(|(_, n)| *n == value) {
        return Ok(*t);
    }
    let names: Vec<&'static str> = all.iter().map(|(_, n)| *n).collect();
    Err(unknown_name(value, path, what, names))
}

fn unknown_name(value: &str, path: &str, what: &'static str, names: Vec<&'static str>) -> Kind {
    Kind::UnknownName {
        path: path.to_owned(),
        value: value.to_owned(),
        what,
        suggestion: suggest(value, &names),
        expected: names,
    }
}

/// How positions are read: in the plane only, or in a frame.
#[derive(Clone, Copy)]
struct Positions {
    frame: Option<Frame>,
    format: Format,
}

impl Positions {
    /// The local position of `raw`, the value at `path`.
    fn read(&self, raw: &RawPoint, path: impl Fn() -> String) -> Result<Vec2, Kind> {
        let p = match raw {
            &RawPoint::Pair(x, y) => Vec2::new(x, y),
            RawPoint::Xy(v) => point(v, &path)?,
            RawPoint::Geo { lat, lon } => {
                let Some(frame) = self.frame else {
                    let needs = match self.format {
                        Format::Toml => "needs a [frame] with an origin",
                        Format::Json => "needs a \"frame\" object with an origin",
                    };
                    return Err(Kind::Invalid(ValidationError {
                        field: path(),
                        value: self.show(*lat, *lon),
                        problem: format!(
                            "a latitude/longitude position {needs} (frame.origin = {{ lat, lon }})"
                        ),
                    }));
                };
                let lat = required(*lat, || format!("{}.lat", path()))?;
                let lon = required(*lon, || format!("{}.lon", path()))?;
                geo::check_lat(&format!("{}.lat", path()), lat).map_err(Kind::Invalid)?;
                geo::check_lon(&format!("{}.lon", path()), lon).map_err(Kind::Invalid)?;
                frame.to_local(lat, lon)
            }
        };
        if self.frame.is_some() {
            let r = p.x.hypot(p.y);
            if r.is_finite() && r > MAX_RADIUS_NM {
                return Err(Kind::Invalid(ValidationError {
                    field: path(),
                    value: self.show_raw(raw),
                    problem: format!(
                        "{} Nm from the frame's origin; at most {} Nm",
                        fmt_num((r * 10.0).round() / 10.0),
                        fmt_num(MAX_RADIUS_NM)
                    ),
                }));
            }
        }
        Ok(p)
    }

    fn show(&self, lat: Option<f64>, lon: Option<f64>) -> String {
        let n = |v: Option<f64>| v.map_or_else(|| "?".to_owned(), fmt_num);
        match self.format {
            Format::Toml => format!("{{ lat = {}, lon = {} }}", n(lat), n(lon)),
            Format::Json => format!("{{\"lat\": {}, \"lon\": {}}}", n(lat), n(lon)),
        }
    }

    fn show_raw(&self, raw: &RawPoint) -> String {
        match raw {
            &RawPoint::Pair(x, y) => format!("[{}, {}]", fmt_num(x), fmt_num(y)),
            RawPoint::Xy(v) => {
                let v: Vec<String> = v.iter().map(|&x| fmt_num(x)).collect();
                format!("[{}]", v.join(", "))
            }
            RawPoint::Geo { lat, lon } => self.show(*lat, *lon),
        }
    }
}

fn build_frame(raw: Option<RawFrame>, format: Format) -> Result<Option<Frame>, Kind> {
    let Some(f) = raw else { return Ok(None) };
    let origin = required(f.origin, || "frame.origin".into())?;
    match origin {
        RawPoint::Geo { lat, lon } => {
            let lat = required(lat, || "frame.origin.lat".into())?;
            let lon = required(lon, || "frame.origin.lon".into())?;
            Frame::new(lat, lon).map(Some).map_err(Kind::Invalid)
        }
        xy @ (RawPoint::Pair(..) | RawPoint::Xy(_)) => Err(Kind::Invalid(ValidationError {
            field: "frame.origin".into(),
            value: Positions {
                frame: None,
                format,
            }
            .show_raw(&xy),
            problem: "must be a latitude and longitude, { lat = .., lon = .. } (degrees)".into(),
        })),
    }
}

fn build(raw: RawScenario, format: Format) -> Result<ScenarioFile, Kind> {
    let frame = build_frame(raw.frame, format)?;
    let at = Positions { frame, format };
    let s = raw.ship.ok_or(Kind::MissingTable {
        name: "ship",
        format,
    })?;
    let charts = build_charts(
        raw.charts,
        raw.chart_margin,
        s.draught,
        raw.planner.as_ref().and_then(|p| p.under_keel_clearance),
    )?;
    let ship = Ship {
        position: at.read(&required(s.position, || "ship.position".into())?, || {
            "ship.position".into()
        })?,
        course_deg: required(s.course, || "ship.course".into())?,
        speed_kn: required(s.speed, || "ship.speed".into())?,
        max_turn_rate_deg_per_min: s.max_turn_rate,
    };
    let g = raw.goal.ok_or(Kind::MissingTable {
        name: "goal",
        format,
    })?;
    let goal = Goal {
        position: at.read(&required(g.position, || "goal.position".into())?, || {
            "goal.position".into()
        })?,
        radius_nm: g.radius.unwrap_or(DEFAULT_GOAL_RADIUS_NM),
    };
    let planner = build_planner(raw.planner)?;
    let obstacles = raw
        .obstacles
        .unwrap_or_default()
        .into_iter()
        .enumerate()
        .map(|(i, o)| build_obstacle(i, o, &at))
        .collect::<Result<Vec<_>, _>>()?;
    let vessels = raw
        .vessels
        .unwrap_or_default()
        .into_iter()
        .enumerate()
        .map(|(i, v)| {
            let p = |k: &str| format!("vessels[{i}].{k}");
            Ok(Vessel {
                position: at.read(&required(v.position, || p("position"))?, || p("position"))?,
                course_deg: required(v.course, || p("course"))?,
                speed_kn: required(v.speed, || p("speed"))?,
                radius_nm: v.radius.unwrap_or(0.0),
            })
        })
        .collect::<Result<Vec<_>, Kind>>()?;
    let scenario = Scenario {
        name: raw.name,
        ship,
        goal,
        obstacles,
        vessels,
        colregs: build_colregs(raw.colregs),
        planner,
    };
    // The values as written first, so that errors quote them; then, in a frame, what the
    // planner will be given (the start and goal keep the inflated safety distance).
    scenario.validate().map_err(Kind::Invalid)?;
    let Some(frame) = frame else {
        return Ok(ScenarioFile {
            scenario,
            framed: None,
            charts,
        });
    };
    let framed = planned_in(&frame, scenario).map_err(Kind::Invalid)?;
    Ok(ScenarioFile {
        scenario: framed.planned.clone(),
        framed: Some(framed),
        charts,
    })
}

/// The chart keys: `charts`, `chart_margin` (> 0 Nm), `ship.draught` and
/// `planner.under_keel_clearance` (>= 0 m).
fn build_charts(
    files: Option<Vec<String>>,
    margin: Option<f64>,
    draught: Option<f64>,
    ukc: Option<f64>,
) -> Result<ChartSet, Kind> {
    let bad = |field: &str, v: f64, problem: &str| {
        Kind::Invalid(ValidationError {
            field: field.into(),
            value: fmt_num(v),
            problem: problem.into(),
        })
    };
    let mut options = ChartOptions::default();
    if let Some(m) = margin {
        if !(m.is_finite() && m > 0.0 && m <= MAX_RADIUS_NM) {
            return Err(bad(
                "chart_margin",
                m,
                &format!(
                    "must be greater than 0 and at most {} Nm",
                    fmt_num(MAX_RADIUS_NM)
                ),
            ));
        }
        options.margin_nm = m;
    }
    for (field, v, slot) in [
        ("ship.draught", draught, &mut options.draught_m),
        ("planner.under_keel_clearance", ukc, &mut None),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(field, v, "must be a number of metres >= 0"));
            }
            *slot = Some(v);
        }
    }
    if let Some(u) = ukc {
        options.under_keel_clearance_m = u;
    }
    let files = files.unwrap_or_default();
    if let Some(k) = files.iter().position(|f| f.trim().is_empty()) {
        return Err(Kind::Invalid(ValidationError {
            field: format!("charts[{k}]"),
            value: format!("{:?}", files[k]),
            problem: "must name a GeoJSON file".into(),
        }));
    }
    Ok(ChartSet {
        files,
        options,
        region: None,
        loaded: Vec::new(),
        fence_first: None,
    })
}

fn build_planner(raw: Option<RawPlanner>) -> Result<PlannerConfig, Kind> {
    // Start from the defaults so that settings without a key keep them.
    let mut c = PlannerConfig::default();
    let Some(p) = raw else { return Ok(c) };
    let set = |slot: &mut f64, v: Option<f64>| {
        if let Some(v) = v {
            *slot = v;
        }
    };
    set(&mut c.attraction, p.attraction);
    set(&mut c.repulsion, p.repulsion);
    set(&mut c.detection_range_nm, p.detection_range);
    set(&mut c.safety_distance_nm, p.safety_distance);
    set(&mut c.time_step_s, p.time_step);
    set(&mut c.circulation, p.circulation);
    if let Some(n) = p.max_steps {
        c.max_steps = usize::try_from(n).map_err(|_| {
            Kind::Invalid(ValidationError {
                field: "planner.max_steps".into(),
                value: n.to_string(),
                problem: "is too large".into(),
            })
        })?;
    }
    if let Some(e) = p.escape {
        c.escape = name(
            &e,
            "planner.escape",
            "escape strategy",
            &EscapeStrategy::ALL,
        )?;
    }
    if let Some(b) = p.follow_guide {
        c.follow_guide = b;
    }
    if let Some(r) = p.repulsion_from {
        c.repulsion_from = name(
            &r,
            "planner.repulsion_from",
            "repulsion origin",
            &RepulsionFrom::ALL,
        )?;
    }
    if let Some(s) = p.seed {
        c.seed = s;
    }
    Ok(c)
}

/// The `[colregs]` settings: every key optional, the rest from
/// [`ColregsConfig::default`]. Values are checked by [`Scenario::validate`], which names
/// them `colregs.<key>` as written.
fn build_colregs(raw: Option<RawColregs>) -> ColregsConfig {
    let mut c = ColregsConfig::default();
    let Some(r) = raw else { return c };
    for (slot, v) in [
        (&mut c.head_on_bearing_deg, r.head_on_bearing),
        (&mut c.head_on_course_deg, r.head_on_course),
        (&mut c.overtaking_abaft_beam_deg, r.overtaking_abaft_beam),
        (&mut c.min_alteration_deg, r.min_alteration),
        (&mut c.horizon_s, r.horizon),
        (&mut c.stand_on_act_tcpa_s, r.stand_on_act_tcpa),
        (&mut c.stand_on_act_range_nm, r.stand_on_act_range),
    ] {
        if let Some(v) = v {
            *slot = v;
        }
    }
    c
}

fn build_obstacle(i: usize, o: RawObstacle, at: &Positions) -> Result<Obstacle, Kind> {
    let p = |k: &str| format!("obstacles[{i}].{k}");
    let kind = required(o.kind, || p("kind"))?;
    let not_for = |key: &str, kind: &'static str, allowed: &[&'static str]| Kind::KeyNotForKind {
        path: p(key),
        kind,
        allowed: allowed.to_vec(),
    };
    match kind.as_str() {
        "circle" => {
            for (key, present) in [
                ("vertices", o.vertices.is_some()),
                ("holes", o.holes.is_some()),
                ("points", o.points.is_some()),
            ] {
                if present {
                    return Err(not_for(key, "circle", CIRCLE_KEYS));
                }
            }
            let center = at.read(&required(o.center, || p("center"))?, || p("center"))?;
            let radius_nm = required(o.radius, || p("radius"))?;
            Ok(Obstacle::Circle(Circle { center, radius_nm }))
        }
        "polygon" => {
            if o.center.is_some() {
                return Err(not_for("center", "polygon", POLYGON_KEYS));
            }
            if o.radius.is_some() {
                return Err(not_for("radius", "polygon", POLYGON_KEYS));
            }
            if o.points.is_some() {
                return Err(not_for("points", "polygon", POLYGON_KEYS));
            }
            let vertices = required(o.vertices, || p("vertices"))?
                .iter()
                .enumerate()
                .map(|(j, v)| at.read(v, || format!("obstacles[{i}].vertices[{j}]")))
                .collect::<Result<Vec<_>, _>>()?;
            match o.holes {
                None => Ok(Obstacle::Polygon(Polygon::new(vertices))),
                Some(holes) => {
                    let holes = holes
                        .iter()
                        .enumerate()
                        .map(|(h, ring)| {
                            ring.iter()
                                .enumerate()
                                .map(|(j, v)| {
                                    at.read(v, || format!("obstacles[{i}].holes[{h}][{j}]"))
                                })
                                .collect::<Result<Vec<_>, _>>()
                        })
                        .collect::<Result<Vec<_>, _>>()?;
                    Ok(Obstacle::Polygon(Polygon::with_holes(vertices, holes)))
                }
            }
        }
        "line" => {
            for (key, present) in [
                ("center", o.center.is_some()),
                ("radius", o.radius.is_some()),
                ("vertices", o.vertices.is_some()),
                ("holes", o.holes.is_some()),
            ] {
                if present {
                    return Err(not_for(key, "line", LINE_KEYS));
                }
            }
            let points = required(o.points, || p("points"))?
                .iter()
                .enumerate()
                .map(|(j, v)| at.read(v, || format!("obstacles[{i}].points[{j}]")))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Obstacle::Line(Polyline::new(points)))
        }
        other => Err(unknown_name(
            other,
            &p("kind"),
            "obstacle kind",
            vec!["circle", "polygon", "line"],
        )),
    }
}

#[cfg(test)]
#[path = "scenario_tests.rs"]
mod tests;
