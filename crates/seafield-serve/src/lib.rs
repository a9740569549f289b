//! # seafield-serve
//!
//! seafield in the browser: [`router`] is an [`axum`] application that serves a page (plain
//! HTML, CSS and JavaScript embedded in the binary, drawn in SVG; nothing is fetched from
//! elsewhere) on which a user drags the start, the goal, obstacles and vessels and watches
//! the route re-planned, and the JSON API the page uses, open to any client:
//!
//! | route | body | answer |
//! |---|---|---|
//! | `GET /` , `/app.js`, `/style.css` | | the page |
//! | `GET /api/scenario` | | `{scenario, name, charts, limits}`: the scenario the page opens with |
//! | `POST /api/plan` | a scenario (the keys of a `.json` scenario file) | the report (the keys of `seafield plan`'s REPORT.json) |
//! | `POST /api/field` | `{scenario, min: [x, y], max: [x, y], cells}` | the potential on a grid |
//! | `POST /api/chart` | a scenario | the served charts' hazards loaded for it, and their region |
//! | `POST /api/project` | `{origin: {lat, lon}, to_local: [[lat, lon]], to_geo: [[x, y]]}` | the points in the other system |
//! | `POST /api/export/{toml,gpx,rtz,geojson}` | a scenario | the scenario as TOML, or the planned route as a file |
//!
//! Errors answer `{"error": "one line", "field": "ship.speed" | null}`: 400 for an invalid
//! request (the message of `seafield plan` without the file name), 413 for a body over
//! [`ServeOptions::body_limit_bytes`], 503 when no plan could start within the time limit,
//! 504 when a plan took longer, 404 for an unknown route.
//!
//! # Robustness
//! - Nothing is read from the file system: the scenario and charts are given to
//!   [`AppState::new`] as values; a request that names charts (`charts`) is refused.
//! - Bodies are limited ([`ServeOptions::body_limit_bytes`]); a request scenario is bounded
//!   in steps, obstacles, vertices and vessels ([`ServeOptions`]).
//! - Plans run on blocking threads, at most [`ServeOptions::max_concurrent_plans`] at once;
//!   a request waits at most [`ServeOptions::plan_time_limit`] in all, then is answered 503
//!   (not started) or 504 (not finished). The planner has no cancellation: a plan that timed
//!   out runs on to its end (bounded by the caps above) and holds its slot until then.
//!
//! # Units
//! Nm in the scenario's plane (x east, y north), degrees for latitudes and longitudes.

mod api;
mod assets;
mod error;
mod field;

use std::sync::Arc;
use std::time::Duration;

use seafield::Vec2;
use seafield::model::fmt_num;
use seafield_io::chart::{ChartError, ChartOptions, ChartRegion, parse_chart};
use seafield_io::{ScenarioError, ScenarioFile, scenario_to_json};
use serde_json::{Value, json};
use tokio::sync::Semaphore;

pub use error::ServeError;

/// The server's limits. Every request is held to them; [`AppState::new`] widens the caps
/// to admit the scenario it is given.
///
/// # Units
/// Bytes, seconds (as [`Duration`]), counts.
#[derive(Clone, Debug, PartialEq)]
pub struct ServeOptions {
    /// The largest request body; a larger one is answered 413. Default 2 MiB.
    pub body_limit_bytes: usize,
    /// How long a request may wait for a plan, queueing included: 503 when the plan did
    /// not start in time, 504 when it did not finish. Default 10 s.
    pub plan_time_limit: Duration,
    /// Plans (and field samplings, exports) that run at once; more wait. Default: the
    /// number of cores.
    pub max_concurrent_plans: usize,
    /// The most `planner.max_steps` a request may ask for. Default 20 000 (the planner's
    /// default).
    pub max_steps: usize,
    /// The most obstacles a request scenario may hold (the served charts' hazards are not
    /// counted). Default 2 000.
    pub max_obstacles: usize,
    /// The most polygon and line vertices, holes included, in a request's obstacles.
    /// Default 50 000.
    pub max_vertices: usize,
    /// The most vessels in a request. Default 50.
    pub max_vessels: usize,
    /// The most cells `POST /api/field` samples. Default 40 000 (200 × 200).
    pub max_field_cells: usize,
    /// The most points `POST /api/project` converts. Default 20 000.
    pub max_project_points: usize,
}

impl Default for ServeOptions {
    fn default() -> Self {
        ServeOptions {
            body_limit_bytes: 2 << 20,
            plan_time_limit: Duration::from_secs(10),
            max_concurrent_plans: std::thread::available_parallelism().map_or(2, |n| n.get()),
            max_steps: 20_000,
            max_obstacles: 2_000,
            max_vertices: 50_000,
            max_vessels: 50,
            max_field_cells: 40_000,
            max_project_points: 20_000,
        }
    }
}

/// A chart the server attaches to every plan of a geographic scenario: its name (for
/// messages) and its GeoJSON text, read once by the caller.
#[derive(Clone, Debug, PartialEq)]
pub struct ServedChart {
    /// The file it came from, as given.
    pub name: String,
    /// Its text, GeoJSON ([`seafield_io::chart`]).
    pub text: String,
}

/// What the server serves: the scenario the page opens with, the charts and the limits.
/// Cheap to clone (shared).
#[derive(Clone, Debug)]
pub struct AppState {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    options: ServeOptions,
    /// The opening scenario as a JSON document in the format of a scenario file.
    scenario: Value,
    name: String,
    charts: Vec<ServedChart>,
    permits: Arc<Semaphore>,
}

impl AppState {
    /// The state of a server that opens with `scenario` (as parsed: its `charts` are not
    /// loaded; pass them, read, in `charts`, after any given on the command line) and
    /// attaches `charts` to every plan. `name` names the scenario on the page. The caps of
    /// `options` are raised to admit `scenario`.
    ///
    /// # Errors
    /// A chart that cannot be used with `scenario` (or at all), as `seafield plan` says it.
    pub fn new(
        scenario: &ScenarioFile,
        name: &str,
        charts: Vec<ServedChart>,
        mut options: ServeOptions,
    ) -> Result<AppState, ScenarioError> {
        let earth = earth(scenario);
        let size = api::Size::of(earth);
        options.max_obstacles = options.max_obstacles.max(size.obstacles);
        options.max_vertices = options.max_vertices.max(size.vertices);
        options.max_vessels = options.max_vessels.max(size.vessels);
        options.max_steps = options.max_steps.max(earth.planner.max_steps);
        let document = scenario_document(scenario);
        options.body_limit_bytes = options
            .body_limit_bytes
            .max(2 * document.to_string().len() + 4096);
        let permits = Arc::new(Semaphore::new(options.max_concurrent_plans.max(1)));
        let state = AppState {
            inner: Arc::new(Inner {
                options,
                scenario: document,
                name: name.to_owned(),
                charts,
                permits,
            }),
        };
        // The charts are checked once, now, with the opening scenario.
        state.with_charts(scenario.clone())?;
        Ok(state)
    }

    /// The limits in force.
    pub fn options(&self) -> &ServeOptions {
        &self.inner.options
    }

    /// The opening scenario as a JSON document (what `GET /api/scenario` answers as
    /// `scenario`).
    pub fn scenario(&self) -> &Value {
        &self.inner.scenario
    }

    /// `file` with the served charts' hazards, as [`ScenarioFile::with_charts`] adds a
    /// file's.
    fn with_charts(&self, file: ScenarioFile) -> Result<ScenarioFile, ScenarioError> {
        let names: Vec<String> = self.inner.charts.iter().map(|c| c.name.clone()).collect();
        let load =
            |name: &str, frame: &seafield::Frame, region: &ChartRegion, opts: &ChartOptions| {
                let chart = self.inner.charts.iter().find(|c| c.name == name);
                match chart {
                    Some(c) => parse_chart(&c.text, &c.name, frame, region, opts),
                    None => Err(ChartError::Read {
                        file: name.to_owned(),
                        message: "not a served chart".into(),
                    }),
                }
            };
        file.with_charts_from(&names, load)
    }
}

/// The application: the page and the API over `state` (see the crate's documentation),
/// with the body limit of [`ServeOptions::body_limit_bytes`].
pub fn router(state: AppState) -> axum::Router {
    api::routes(state)
}

/// Serves [`router`] on `listener` until the process ends.
///
/// # Errors
/// An error of the listener.
pub async fn serve(listener: tokio::net::TcpListener, state: AppState) -> std::io::Result<()> {
    axum::serve(listener, router(state)).await
}

/// The scenario as written (for a geographic one, on the Earth's scale).
fn earth(file: &ScenarioFile) -> &seafield::Scenario {
    file.framed.as_ref().map_or(&file.scenario, |f| &f.earth)
}

/// `file` as a JSON scenario document that reads back as the same scenario: the plane
/// scenario ([`scenario_to_json`], positions as `[x, y]` Nm), with its `frame`, and the
/// chart options (`chart_margin`, `ship.draught`, `planner.under_keel_clearance`) when set.
pub fn scenario_document(file: &ScenarioFile) -> Value {
    let mut doc: Value = serde_json::from_str(&scenario_to_json(earth(file))).unwrap_or(json!({}));
    if let Some(f) = &file.framed {
        doc["frame"] =
            json!({"origin": {"lat": f.frame.origin_lat_deg, "lon": f.frame.origin_lon_deg}});
    }
    let o = &file.charts.options;
    if o.margin_nm != ChartOptions::default().margin_nm {
        doc["chart_margin"] = json!(o.margin_nm);
    }
    if let Some(d) = o.draught_m {
        doc["ship"]["draught"] = json!(d);
    }
    if o.under_keel_clearance_m != 0.0 {
        doc["planner"]["under_keel_clearance"] = json!(o.under_keel_clearance_m);
    }
    doc
}

/// A chart's hazards in the plane, as the JSON obstacles of a scenario file.
fn obstacles_json(scenario: &seafield::Scenario, obstacles: &[seafield::Obstacle]) -> Value {
    let only = seafield::Scenario {
        obstacles: obstacles.to_vec(),
        vessels: Vec::new(),
        ..scenario.clone()
    };
    let doc: Value = serde_json::from_str(&scenario_to_json(&only)).unwrap_or(json!({}));
    doc.get("obstacles").cloned().unwrap_or(json!([]))
}

/// `[x, y]`.
fn xy(p: Vec2) -> Value {
    json!([p.x, p.y])
}

/// A count for messages.
fn count(n: usize) -> String {
    fmt_num(n as f64)
}

/// What the served charts gave for one scenario: for `POST /api/chart`.
fn chart_answer(file: &ScenarioFile) -> Value {
    let (Some(region), Some(fence)) = (file.charts.region, file.charts.fence_first) else {
        return json!({"obstacles": [], "region": null});
    };
    let first = file
        .charts
        .loaded
        .first()
        .map_or(fence, |l| l.first_obstacle);
    let e = earth(file);
    json!({
        "obstacles": obstacles_json(e, &e.obstacles[first..fence]),
        "region": {"min": xy(region.min), "max": xy(region.max)},
    })
}

/// The scenario the server opens with when none is given: the paper's situation 4 (the
/// U-shaped trap), `examples/paper/situation-4.toml`.
pub const BUNDLED_SCENARIO: &str = include_str!("../../../examples/paper/situation-4.toml");

/// The name of [`BUNDLED_SCENARIO`] on the page.
pub const BUNDLED_SCENARIO_NAME: &str = "examples/paper/situation-4.toml (bundled)";
