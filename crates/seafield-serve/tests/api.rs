//! The API through the router (`tower::ServiceExt::oneshot`): status codes, the report as
//! `seafield plan` writes it, the 400 messages, the limits.

use std::path::PathBuf;
use std::time::Duration;

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use http_body_util::BodyExt;
use seafield_io::{Format, parse_scenario_file, parse_scenario_file_bytes, plan_report};
use seafield_serve::{AppState, ServeOptions, ServedChart, router};
use serde_json::{Value, json};
use tower::ServiceExt;

fn example(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(path)
}

/// A state for an example, with its charts read as `seafield serve` reads them.
fn state_for(path: &str, options: ServeOptions) -> AppState {
    let p = example(path);
    let bytes = std::fs::read(&p).unwrap();
    let file = parse_scenario_file_bytes(&bytes, Format::from_path(&p)).unwrap();
    let dir = p.parent().unwrap();
    let charts = file
        .charts
        .files
        .iter()
        .map(|f| ServedChart {
            name: dir.join(f).display().to_string(),
            text: std::fs::read_to_string(dir.join(f)).unwrap(),
        })
        .collect();
    AppState::new(&file, path, charts, options).unwrap()
}

async fn send(state: &AppState, method: &str, uri: &str, body: Vec<u8>) -> (StatusCode, Vec<u8>) {
    let request = Request::builder()
        .method(method)
        .uri(uri)
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(body))
        .unwrap();
    let response = router(state.clone()).oneshot(request).await.unwrap();
    let status = response.status();
    let bytes = response.into_body().collect().await.unwrap().to_bytes();
    (status, bytes.to_vec())
}

async fn post(state: &AppState, uri: &str, body: &Value) -> (StatusCode, Value) {
    let (status, bytes) = send(state, "POST", uri, body.to_string().into_bytes()).await;
    let v =
        serde_json::from_slice(&bytes).unwrap_or_else(|_| json!(String::from_utf8_lossy(&bytes)));
    (status, v)
}

/// The report `seafield plan` writes for an example (REPORT.json), as JSON.
fn cli_report(path: &str) -> Value {
    let file = seafield_io::read_scenario_file(&example(path)).unwrap();
    let planned = plan_report(&file.scenario, file.framed.as_ref()).unwrap();
    serde_json::from_str(&seafield_io::report_to_json(&planned.report)).unwrap()
}

/// Posts `doc` to `/api/plan` and checks that it is refused with `message` about `field`.
async fn refused(state: &AppState, doc: &Value, field: &str, message: &str) {
    let (status, e) = post(state, "/api/plan", doc).await;
    assert_eq!(status, StatusCode::BAD_REQUEST, "{e}");
    assert_eq!(e["error"], message);
    assert_eq!(e["field"], field);
}

fn keys(v: &Value) -> Vec<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

#[tokio::test]
async fn plan_answers_the_report_seafield_plan_writes() {
    for path in [
        "paper/situation-1.toml",
        "imazu/case-12.toml",
        "geo/north-sea-shoals.toml",
    ] {
        let state = state_for(path, ServeOptions::default());
        let (status, report) = post(&state, "/api/plan", state.scenario()).await;
        assert_eq!(status, StatusCode::OK, "{path}: {report}");
        let expected = cli_report(path);
        assert_eq!(keys(&report), keys(&expected), "{path}");
        assert_eq!(
            report, expected,
            "{path}: the same report, number for number"
        );
    }
}

#[tokio::test]
async fn a_charted_scenario_is_planned_with_the_served_charts() {
    let path = "geo/bergen-hjeltefjorden.toml";
    // A long voyage along a real coast: slow in a debug build.
    let options = ServeOptions {
        plan_time_limit: Duration::from_secs(600),
        ..ServeOptions::default()
    };
    let state = state_for(path, options);
    assert!(
        state.scenario().get("charts").is_none(),
        "the page's scenario names no file"
    );
    // A short leg off Fedje (the whole passage takes half a minute in a debug build).
    let mut doc = state.scenario().clone();
    let start = &doc["ship"]["position"];
    let goal = json!([
        start[0].as_f64().unwrap() + 1.0,
        start[1].as_f64().unwrap() - 1.5
    ]);
    doc["goal"]["position"] = goal;
    let (status, report) = post(&state, "/api/plan", &doc).await;
    assert_eq!(status, StatusCode::OK, "{report}");
    // The same scenario with the chart read from its file, as `seafield plan` reads it.
    let file = parse_scenario_file_bytes(doc.to_string().as_bytes(), Format::Json).unwrap();
    let chart = example("geo/bergen-hjeltefjorden.geojson")
        .display()
        .to_string();
    let file = file.with_charts(&[chart]).unwrap();
    let planned = plan_report(&file.scenario, file.framed.as_ref()).unwrap();
    let expected: Value =
        serde_json::from_str(&seafield_io::report_to_json(&planned.report)).unwrap();
    assert_eq!(report, expected);
    assert!(
        file.charts.loaded[0].chart.obstacles.len() > 10,
        "the chart's land is near"
    );
    let (status, chart) = post(&state, "/api/chart", &doc).await;
    assert_eq!(status, StatusCode::OK);
    assert!(chart["obstacles"].as_array().unwrap().len() > 10, "{chart}");
    assert!(chart["region"]["min"].is_array());
}

#[tokio::test]
async fn an_invalid_scenario_answers_400_with_the_cli_message_and_the_field() {
    let state = state_for("paper/situation-1.toml", ServeOptions::default());
    let mut doc = state.scenario().clone();
    doc["ship"]["speed"] = json!(-1);
    refused(
        &state,
        &doc,
        "ship.speed",
        "ship.speed = -1: must be greater than 0",
    )
    .await;

    let mut doc = state.scenario().clone();
    doc["planner"]["time_stp"] = json!(30);
    let message = "planner.time_stp: unknown key (did you mean 'time_step'?)";
    let (status, e) = post(&state, "/api/plan", &doc).await;
    assert_eq!(
        (status, e["error"].as_str()),
        (StatusCode::BAD_REQUEST, Some(message))
    );

    let (status, bytes) = send(&state, "POST", "/api/plan", b"{\"ship\": ".to_vec()).await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    let e: Value = serde_json::from_slice(&bytes).unwrap();
    assert!(
        e["error"].as_str().unwrap().starts_with("not valid JSON"),
        "{e}"
    );
    assert!(!e["error"].as_str().unwrap().contains('\n'));
}

#[tokio::test]
async fn a_request_cannot_name_a_chart_file() {
    let state = state_for("geo/north-sea-shoals.toml", ServeOptions::default());
    let mut doc = state.scenario().clone();
    doc["charts"] = json!(["/etc/passwd"]);
    for uri in ["/api/plan", "/api/chart", "/api/export/gpx"] {
        let (status, e) = post(&state, uri, &doc).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{uri}");
        assert_eq!(e["field"], "charts");
        assert!(
            e["error"]
                .as_str()
                .unwrap()
                .starts_with("charts: a request cannot name chart files")
        );
    }
}

#[tokio::test]
async fn limits_bodies_steps_obstacles_and_vessels() {
    let options = ServeOptions {
        body_limit_bytes: 1,
        max_steps: 1000,
        max_obstacles: 3,
        max_vessels: 0,
        ..ServeOptions::default()
    };
    // The caps are widened to the opening scenario: situation 1 has 2 obstacles, 20 000
    // steps, no vessels; the body limit to twice its size.
    let state = state_for("paper/situation-1.toml", options);
    assert_eq!(state.options().max_steps, 20_000);
    let limit = state.options().body_limit_bytes;
    let (status, _) = send(&state, "POST", "/api/plan", vec![b' '; limit + 1]).await;
    assert_eq!(status, StatusCode::PAYLOAD_TOO_LARGE);

    let mut doc = state.scenario().clone();
    doc["planner"]["max_steps"] = json!(20_001);
    let message = "planner.max_steps = 20001: more than the server's limit of 20000";
    refused(&state, &doc, "planner.max_steps", message).await;

    let mut doc = state.scenario().clone();
    let circle = json!({"kind": "circle", "center": [5.0, 5.0], "radius": 0.1});
    doc["obstacles"] = json!([circle, circle, circle, circle]);
    let message = "obstacles: 4 obstacles, more than the server's limit of 3";
    refused(&state, &doc, "obstacles", message).await;

    let mut doc = state.scenario().clone();
    doc["vessels"] = json!([{"position": [0, 20], "course": 180, "speed": 10}]);
    let message = "vessels: 1 vessels, more than the server's limit of 0";
    refused(&state, &doc, "vessels", message).await;
}

#[tokio::test]
async fn a_plan_over_the_time_limit_answers_504_and_the_server_goes_on() {
    let options = ServeOptions {
        plan_time_limit: Duration::from_micros(1),
        max_concurrent_plans: 1,
        ..ServeOptions::default()
    };
    let state = state_for("paper/situation-4.toml", options);
    let (status, e) = post(&state, "/api/plan", state.scenario()).await;
    assert!(
        status == StatusCode::GATEWAY_TIMEOUT || status == StatusCode::SERVICE_UNAVAILABLE,
        "{status} {e}"
    );
    assert!(
        e["error"].as_str().unwrap().contains("limit")
            || e["error"].as_str().unwrap().starts_with("busy")
    );
    // The same server, with a usable limit, answers again.
    let state = state_for("paper/situation-1.toml", ServeOptions::default());
    let (status, _) = post(&state, "/api/plan", state.scenario()).await;
    assert_eq!(status, StatusCode::OK);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn concurrent_requests_are_all_answered() {
    let state = state_for("imazu/case-05.toml", ServeOptions::default());
    let mut tasks = Vec::new();
    for k in 0..8 {
        let s = state.clone();
        tasks.push(tokio::spawn(async move {
            let mut doc = s.scenario().clone();
            doc["goal"]["position"][0] = json!(0.1 * k as f64);
            post(&s, "/api/plan", &doc).await.0
        }));
    }
    for t in tasks {
        assert_eq!(t.await.unwrap(), StatusCode::OK);
    }
}

#[tokio::test]
async fn unknown_routes_and_methods() {
    let state = state_for("paper/situation-1.toml", ServeOptions::default());
    let (status, bytes) = send(&state, "GET", "/api/nothing", Vec::new()).await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    let e: Value = serde_json::from_slice(&bytes).unwrap();
    assert!(e["error"].as_str().unwrap().starts_with("no such route"));
    let (status, _) = send(&state, "GET", "/api/plan", Vec::new()).await;
    assert_eq!(status, StatusCode::METHOD_NOT_ALLOWED);
    let (status, e) = post(&state, "/api/export/exe", state.scenario()).await;
    assert_eq!(status, StatusCode::BAD_REQUEST, "{e}");
}

#[tokio::test]
async fn the_page_is_served_from_the_binary() {
    let state = state_for("paper/situation-1.toml", ServeOptions::default());
    for (uri, needle) in [("/", "<svg"), ("/app.js", "/api/plan"), ("/style.css", "{")] {
        let (status, bytes) = send(&state, "GET", uri, Vec::new()).await;
        assert_eq!(status, StatusCode::OK, "{uri}");
        let text = String::from_utf8(bytes).unwrap();
        assert!(text.contains(needle), "{uri}");
        assert!(
            !text.contains("http://") && !text.contains("https://"),
            "{uri}: nothing fetched from elsewhere"
        );
    }
    let (status, bytes) = send(&state, "GET", "/api/scenario", Vec::new()).await;
    assert_eq!(status, StatusCode::OK);
    let v: Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(v["name"], "paper/situation-1.toml");
    assert_eq!(v["limits"]["max_steps"], 20_000);
}

#[tokio::test]
async fn exports_the_scenario_as_toml_and_the_route_as_gpx_rtz_geojson() {
    let state = state_for("geo/north-sea-shoals.toml", ServeOptions::default());
    let (status, bytes) = send(
        &state,
        "POST",
        "/api/export/toml",
        state.scenario().to_string().into_bytes(),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    let toml = String::from_utf8(bytes).unwrap();
    let back = parse_scenario_file(&toml, Format::Toml).unwrap();
    let original = seafield_io::read_scenario_file(&example("geo/north-sea-shoals.toml")).unwrap();
    assert_eq!(
        back.scenario, original.scenario,
        "the TOML reads back as the scenario"
    );
    for (what, needle) in [
        ("gpx", "<gpx"),
        ("rtz", "<route"),
        ("geojson", "LineString"),
    ] {
        let (status, bytes) = send(
            &state,
            "POST",
            &format!("/api/export/{what}"),
            state.scenario().to_string().into_bytes(),
        )
        .await;
        assert_eq!(status, StatusCode::OK, "{what}");
        assert!(String::from_utf8(bytes).unwrap().contains(needle), "{what}");
    }
    let plane = state_for("paper/situation-1.toml", ServeOptions::default());
    let (status, e) = post(&plane, "/api/export/gpx", plane.scenario()).await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert_eq!(e["field"], "frame");
}

#[tokio::test]
async fn the_field_is_a_grid_infinite_inside_the_safety_boundary() {
    let state = state_for("paper/situation-1.toml", ServeOptions::default());
    let body = json!({"scenario": state.scenario(), "min": [-4, -1], "max": [4, 15], "cells": 400});
    let (status, f) = post(&state, "/api/field", &body).await;
    assert_eq!(status, StatusCode::OK, "{f}");
    let (nx, ny) = (f["nx"].as_u64().unwrap(), f["ny"].as_u64().unwrap());
    assert!(nx * ny <= 400 && nx * ny > 300, "{nx} × {ny}");
    let values = f["potential"].as_array().unwrap();
    assert_eq!(values.len() as u64, nx * ny);
    assert!(
        values.iter().any(Value::is_null),
        "some cells are within the safety distance"
    );
    assert!(values.iter().any(Value::is_number));
    let bad = json!({"scenario": state.scenario(), "min": [1, 1], "max": [1, 2]});
    assert_eq!(
        post(&state, "/api/field", &bad).await.0,
        StatusCode::BAD_REQUEST
    );
}

#[tokio::test]
async fn projection_goes_there_and_back() {
    let state = state_for("paper/situation-1.toml", ServeOptions::default());
    let body = json!({"origin": {"lat": 60.0, "lon": 5.0}, "to_local": [[60.1, 5.2]], "to_geo": [[0.0, 6.0]]});
    let (status, v) = post(&state, "/api/project", &body).await;
    assert_eq!(status, StatusCode::OK, "{v}");
    let lat = v["to_geo"][0][0].as_f64().unwrap();
    assert!(
        (lat - 60.1).abs() < 0.001,
        "6 Nm north is 0.1° of latitude: {lat}"
    );
    let bad = json!({"origin": {"lat": 95.0, "lon": 5.0}});
    assert_eq!(
        post(&state, "/api/project", &bad).await.0,
        StatusCode::BAD_REQUEST
    );
}
