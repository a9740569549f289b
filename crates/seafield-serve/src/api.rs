//! The routes and their handlers: a request is checked (limits, no charts named), then its
//! work runs on a blocking thread under the plan semaphore and the time limit.

use axum::Json;
use axum::Router;
use axum::body::Bytes;
use axum::extract::{DefaultBodyLimit, Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use seafield::{Frame, Obstacle, Scenario, Vec2};
use seafield_io::export::{ExportRoute, route_legs, write_geojson, write_gpx, write_rtz};
use seafield_io::{Format, Planned, ScenarioFile, parse_scenario_file_bytes, plan_report};
use serde::Deserialize;
use serde_json::value::RawValue;
use serde_json::{Value, json};
use tokio::time::{Instant, timeout_at};

use crate::assets::{APP_JS, INDEX_HTML, STYLE_CSS, asset};
use crate::error::ServeError;
use crate::{AppState, chart_answer, count, earth, field};

/// Every route, with the body limit.
pub(crate) fn routes(state: AppState) -> Router {
    let limit = state.options().body_limit_bytes;
    Router::new()
        .route(
            "/",
            get(|| async { asset("text/html; charset=utf-8", INDEX_HTML) }),
        )
        .route(
            "/app.js",
            get(|| async { asset("text/javascript; charset=utf-8", APP_JS) }),
        )
        .route(
            "/style.css",
            get(|| async { asset("text/css; charset=utf-8", STYLE_CSS) }),
        )
        .route("/api/scenario", get(opening))
        .route("/api/plan", post(plan))
        .route("/api/field", post(field_grid))
        .route("/api/chart", post(chart))
        .route("/api/project", post(project))
        .route("/api/export/{what}", post(export))
        .fallback(|| async {
            (
                StatusCode::NOT_FOUND,
                Json(json!({"error": "no such route (see the README's API)", "field": null})),
            )
        })
        .layer(DefaultBodyLimit::max(limit))
        .with_state(state)
}

/// The size of a scenario, for the caps.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Size {
    pub(crate) obstacles: usize,
    pub(crate) vertices: usize,
    pub(crate) vessels: usize,
}

impl Size {
    pub(crate) fn of(s: &Scenario) -> Size {
        let vertices = s
            .obstacles
            .iter()
            .map(|o| match o {
                Obstacle::Circle(_) => 0,
                Obstacle::Polygon(p) => {
                    p.vertices().len() + p.holes().iter().map(|h| h.vertices().len()).sum::<usize>()
                }
                Obstacle::Line(l) => l.points().len(),
            })
            .sum();
        Size {
            obstacles: s.obstacles.len(),
            vertices,
            vessels: s.vessels.len(),
        }
    }
}

impl AppState {
    /// A request's scenario, parsed and checked against the limits, with the served charts
    /// added: what to plan.
    fn request_scenario(&self, bytes: &[u8]) -> Result<ScenarioFile, ServeError> {
        let file = parse_scenario_file_bytes(bytes, Format::Json)?;
        if !file.charts.files.is_empty() {
            return Err(ServeError::at(
                "charts",
                "charts: a request cannot name chart files; the server adds the charts it was started with (seafield serve --chart)".into(),
            ));
        }
        let o = self.options();
        let e = earth(&file);
        let size = Size::of(e);
        let over = |field: &str, what: &str, n: usize, most: usize| {
            ServeError::at(
                field,
                format!(
                    "{field}: {} {what}, more than the server's limit of {}",
                    count(n),
                    count(most)
                ),
            )
        };
        if size.obstacles > o.max_obstacles {
            return Err(over(
                "obstacles",
                "obstacles",
                size.obstacles,
                o.max_obstacles,
            ));
        }
        if size.vertices > o.max_vertices {
            return Err(over("obstacles", "vertices", size.vertices, o.max_vertices));
        }
        if size.vessels > o.max_vessels {
            return Err(over("vessels", "vessels", size.vessels, o.max_vessels));
        }
        if e.planner.max_steps > o.max_steps {
            return Err(ServeError::at(
                "planner.max_steps",
                format!(
                    "planner.max_steps = {}: more than the server's limit of {}",
                    e.planner.max_steps, o.max_steps
                ),
            ));
        }
        Ok(self.with_charts(file)?)
    }

    /// Runs `work` on a blocking thread once a slot is free, all within the time limit.
    async fn run<T: Send + 'static>(
        &self,
        work: impl FnOnce() -> Result<T, ServeError> + Send + 'static,
    ) -> Result<T, ServeError> {
        let limit = self.options().plan_time_limit;
        let deadline = Instant::now() + limit;
        let permits = self.inner.permits.clone();
        let permit = timeout_at(deadline, permits.acquire_owned())
            .await
            .map_err(|_| ServeError::Busy(limit))?
            .map_err(|e| ServeError::Internal(e.to_string()))?;
        let handle = tokio::task::spawn_blocking(move || {
            // The slot is held until the work is done, even after the answer timed out.
            let _permit = permit;
            work()
        });
        match timeout_at(deadline, handle).await {
            Err(_) => Err(ServeError::TimedOut(limit)),
            Ok(Err(e)) => Err(ServeError::Internal(panic_message(e))),
            Ok(Ok(result)) => result,
        }
    }

    /// Parses, checks and plans a request's scenario on a blocking thread.
    async fn planned(&self, body: Bytes) -> Result<(ScenarioFile, Planned), ServeError> {
        let state = self.clone();
        self.run(move || {
            let file = state.request_scenario(&body)?;
            let planned = plan_report(&file.scenario, file.framed.as_ref())?;
            Ok((file, planned))
        })
        .await
    }
}

/// 200 with `value` as JSON, or the error's answer.
fn json_answer<T: serde::Serialize>(value: Result<T, ServeError>) -> Response {
    match value {
        Ok(v) => Json(v).into_response(),
        Err(e) => e.into_response(),
    }
}

fn panic_message(e: tokio::task::JoinError) -> String {
    if !e.is_panic() {
        return e.to_string();
    }
    let payload = e.into_panic();
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a plan panicked".into())
}

/// `GET /api/scenario`.
async fn opening(State(state): State<AppState>) -> Json<Value> {
    let o = state.options();
    let charts: Vec<&str> = state.inner.charts.iter().map(|c| c.name.as_str()).collect();
    Json(json!({
        "scenario": state.scenario(),
        "name": state.inner.name,
        "charts": charts,
        "limits": {
            "body_limit_bytes": o.body_limit_bytes,
            "plan_time_limit_s": o.plan_time_limit.as_secs_f64(),
            "max_concurrent_plans": o.max_concurrent_plans,
            "max_steps": o.max_steps,
            "max_obstacles": o.max_obstacles,
            "max_vertices": o.max_vertices,
            "max_vessels": o.max_vessels,
            "max_field_cells": o.max_field_cells,
            "max_project_points": o.max_project_points,
        },
    }))
}

/// `POST /api/plan`: the report.
async fn plan(State(state): State<AppState>, body: Bytes) -> Response {
    json_answer(state.planned(body).await.map(|(_, planned)| planned.report))
}

/// `POST /api/chart`: the served charts' hazards for a scenario (they depend on its start
/// and goal), in the plane, and the region they were loaded in.
async fn chart(State(state): State<AppState>, body: Bytes) -> Response {
    let s = state.clone();
    let answer = state
        .run(move || Ok(chart_answer(&s.request_scenario(&body)?)))
        .await;
    json_answer(answer)
}

#[derive(Deserialize)]
struct FieldRequest {
    scenario: Box<RawValue>,
    min: [f64; 2],
    max: [f64; 2],
    cells: Option<usize>,
}

/// `POST /api/field`: the potential sampled over a box.
async fn field_grid(State(state): State<AppState>, body: Bytes) -> Response {
    let s = state.clone();
    let answer = state
        .run(move || {
            let req: FieldRequest =
                serde_json::from_slice(&body).map_err(|e| ServeError::Invalid {
                    message: format!(
                        "not a field request ({{scenario, min: [x, y], max: [x, y], cells}}): {e}"
                    ),
                    field: None,
                })?;
            let file = s.request_scenario(req.scenario.get().as_bytes())?;
            let cells = req.cells.unwrap_or(80).min(s.options().max_field_cells);
            let (min, max) = (
                Vec2::new(req.min[0], req.min[1]),
                Vec2::new(req.max[0], req.max[1]),
            );
            field::sample(&file.scenario, min, max, cells)
        })
        .await;
    json_answer(answer)
}

#[derive(Deserialize)]
struct ProjectRequest {
    origin: Origin,
    #[serde(default)]
    to_local: Vec<[f64; 2]>,
    #[serde(default)]
    to_geo: Vec<[f64; 2]>,
}

#[derive(Deserialize)]
struct Origin {
    lat: f64,
    lon: f64,
}

/// `POST /api/project`: latitudes and longitudes to the frame's plane and back (the page's
/// graticule).
async fn project(State(state): State<AppState>, body: Bytes) -> Response {
    let answer = (|| {
        let req: ProjectRequest = serde_json::from_slice(&body).map_err(|e| ServeError::Invalid {
            message: format!(
                "not a projection request ({{origin: {{lat, lon}}, to_local: [[lat, lon]], to_geo: [[x, y]]}}): {e}"
            ),
            field: None,
        })?;
        let n = req.to_local.len() + req.to_geo.len();
        let most = state.options().max_project_points;
        if n > most {
            return Err(ServeError::Invalid {
                message: format!(
                    "{} points, more than the server's limit of {}",
                    count(n),
                    count(most)
                ),
                field: None,
            });
        }
        let frame = Frame::new(req.origin.lat, req.origin.lon)?;
        let local: Vec<Value> = req
            .to_local
            .iter()
            .map(|&[lat, lon]| {
                let p = frame.to_local(lat, lon);
                json!([p.x, p.y])
            })
            .collect();
        let geo: Vec<Value> = req
            .to_geo
            .iter()
            .map(|&[x, y]| {
                let (lat, lon) = frame.to_geo(Vec2::new(x, y));
                json!([lat, lon])
            })
            .collect();
        Ok(json!({"to_local": local, "to_geo": geo}))
    })();
    json_answer(answer)
}

/// `POST /api/export/{toml,gpx,rtz,geojson}`: the scenario as TOML, or the planned route.
async fn export(State(state): State<AppState>, Path(what): Path<String>, body: Bytes) -> Response {
    let (content_type, ext) = match what.as_str() {
        "toml" => ("application/toml", "toml"),
        "gpx" => ("application/gpx+xml", "gpx"),
        "rtz" => ("application/xml", "rtz"),
        "geojson" => ("application/geo+json", "geojson"),
        _ => {
            return ServeError::Invalid {
                message: format!("cannot export '{what}': one of toml, gpx, rtz, geojson"),
                field: None,
            }
            .into_response();
        }
    };
    let text = if what == "toml" {
        let s = state.clone();
        state.run(move || scenario_toml(&s, &body)).await
    } else {
        state
            .planned(body)
            .await
            .and_then(|(file, planned)| route_file(&what, &file, &planned))
    };
    match text {
        Ok((name, text)) => {
            let file = format!("{}.{ext}", file_stem(&name));
            (
                [
                    (header::CONTENT_TYPE, content_type.to_owned()),
                    (
                        header::CONTENT_DISPOSITION,
                        format!("attachment; filename=\"{file}\""),
                    ),
                ],
                text,
            )
                .into_response()
        }
        Err(e) => e.into_response(),
    }
}

/// A name as a file name: letters, digits, `-` and `_`; `scenario` when nothing is left.
fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    let s = s.trim_matches('-').to_owned();
    if s.is_empty() { "scenario".into() } else { s }
}

/// The request's scenario (checked) as a TOML scenario file with the same keys.
fn scenario_toml(state: &AppState, body: &[u8]) -> Result<(String, String), ServeError> {
    let file = state.request_scenario(body)?;
    let doc: Value =
        serde_json::from_slice(body).map_err(|e| ServeError::Internal(e.to_string()))?;
    let text =
        toml::to_string(&without_nulls(doc)).map_err(|e| ServeError::Internal(e.to_string()))?;
    let name = earth(&file)
        .name
        .clone()
        .unwrap_or_else(|| "scenario".into());
    Ok((name, text))
}

/// `v` without `null` members (TOML has no null; in a scenario null is an absent key).
fn without_nulls(v: Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.into_iter()
                .filter(|(_, v)| !v.is_null())
                .map(|(k, v)| (k, without_nulls(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.into_iter().map(without_nulls).collect()),
        v => v,
    }
}

/// The planned route as GPX, RTZ or GeoJSON, for a scenario with a frame.
fn route_file(
    what: &str,
    file: &ScenarioFile,
    planned: &Planned,
) -> Result<(String, String), ServeError> {
    let Some(framed) = &file.framed else {
        return Err(ServeError::at(
            "frame",
            format!(
                "{what} needs a geographic scenario, with a frame (origin = {{ lat, lon }}), to give latitudes and longitudes"
            ),
        ));
    };
    let legs = route_legs(&file.scenario, framed.frame, &planned.plan.points);
    if legs.positions.len() < 2 && what != "geojson" {
        return Err(ServeError::Invalid {
            message: format!(
                "cannot write the route: the plan has {} point(s), a route needs 2",
                legs.positions.len()
            ),
            field: None,
        });
    }
    let name = earth(file).name.clone().unwrap_or_else(|| "route".into());
    let route = ExportRoute {
        name: name.clone(),
        status: planned.plan.outcome.status(),
        frame: framed.frame,
        track: &planned.plan.points,
        waypoints: &legs.positions,
        length_nm: planned.metrics.path_length_nm,
        duration_s: planned.metrics.duration_s,
        start_time_s: 0.0,
    };
    let mut out = Vec::new();
    let written = match what {
        "gpx" => write_gpx(&mut out, &route),
        "rtz" => write_rtz(&mut out, &route),
        _ => write_geojson(&mut out, &route),
    };
    written.map_err(|e| ServeError::Internal(e.to_string()))?;
    let text = String::from_utf8(out).map_err(|e| ServeError::Internal(e.to_string()))?;
    Ok((name, text))
}
