//! The JSON report of a plan.

use std::io::{self, Read, Write};

use seafield::metrics::RouteMetrics;
use seafield::{FramedScenario, Plan, Scenario};
use serde::{Deserialize, Serialize};

use crate::traffic::{ReportEncounter, ReportVesselBreach};

/// Everything a plan produced, as written to the JSON report. Nothing is rounded.
///
/// # Units
/// Nm, seconds, degrees true.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The scenario's name, if it has one.
    pub name: Option<String>,
    /// `reached`, `stuck`, `step_limit` or `unreachable` ([`seafield::Outcome::status`]).
    pub status: String,
    /// Why the goal was not reached, for `stuck` and `unreachable`.
    pub reason: Option<String>,
    /// Number of steps (points minus the start).
    pub steps: usize,
    /// Time from the start to the last point, s.
    pub duration_s: f64,
    /// Length of the route, Nm.
    pub path_length_nm: f64,
    /// Closest approach to any obstacle, Nm; `null` without obstacles.
    pub min_clearance_nm: Option<f64>,
    /// Index (0-based, as in the scenario) of the obstacle of the closest approach.
    pub min_clearance_obstacle: Option<usize>,
    /// Largest change of course between consecutive steps, degrees.
    pub max_course_change_deg: f64,
    /// Number of escapes from a stalled field.
    pub escapes: usize,
    /// Where each escape started.
    pub escape_points: Vec<EscapePoint>,
    /// Length of the global guide (shortest safe path), Nm, when one was computed; the
    /// route's own when it reached and is shorter (a gap narrower than the guide's finest
    /// graph: [`seafield::Planner::fill_guide`]).
    pub shortest_safe_length_nm: Option<f64>,
    /// (`path_length_nm` + distance left to the goal) / `shortest_safe_length_nm`, for a
    /// reached goal ([`seafield::metrics::length_ratio`]).
    pub length_ratio: Option<f64>,
    /// The safety distance the route had to keep, Nm (on the Earth, as written, for a
    /// scenario with a frame).
    pub safety_distance_nm: f64,
    /// The goal radius d1, Nm.
    pub goal_radius_nm: f64,
    /// One entry per scenario vessel, in order ([`seafield::Plan::encounters`]): the
    /// encounter, own role and rule, the first alteration, the closest approach and
    /// whether the rules were kept. Empty without vessels (and in reports written before
    /// vessels were evaluated).
    #[serde(default)]
    pub encounters: Vec<ReportEncounter>,
    /// Every step that could not keep the safety distance from a vessel, in order.
    #[serde(default)]
    pub vessel_breaches: Vec<ReportVesselBreach>,
    /// The geographic frame, for a scenario that has one; absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<ReportFrame>,
    /// The route.
    pub points: Vec<ReportPoint>,
}

/// The geographic frame of a report, and what planning in its plane took.
///
/// # Units
/// Degrees, Nm; `scale_error` is a ratio.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReportFrame {
    /// The origin (WGS84).
    pub origin: GeoPoint,
    /// `azimuthal-equidistant-wgs84`: x, y are the geodesic distance and azimuth from the
    /// origin ([`seafield::frame`]).
    pub projection: String,
    /// The radius about the origin within which clearances were kept
    /// ([`seafield::frame::keep_away_extent_nm`]), Nm.
    pub extent_nm: f64,
    /// The projection's largest scale error within `extent_nm`
    /// ([`seafield::Frame::max_scale_error`]).
    pub scale_error: f64,
    /// The safety distance the planner kept in the plane, `safety_distance_nm × (1 +
    /// scale_error)`, Nm; circle radii were inflated alike. `min_clearance_nm` is measured
    /// in the plane against the inflated obstacles.
    pub planned_safety_distance_nm: f64,
}

/// A latitude and longitude.
///
/// # Units
/// Degrees (WGS84).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeoPoint {
    /// Latitude, degrees north.
    pub lat: f64,
    /// Longitude, degrees east, in `[-180, 180)`.
    pub lon: f64,
}

/// One escape from a stall.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EscapePoint {
    /// Index of the route point where the stall was detected.
    pub step: usize,
    /// East, Nm.
    pub x: f64,
    /// North, Nm.
    pub y: f64,
    /// The escape strategy's name (`guide`, `wall-follow`, `random`, `none`).
    pub strategy: String,
    /// Latitude, degrees north, for a scenario with a frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lat: Option<f64>,
    /// Longitude, degrees east, for a scenario with a frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lon: Option<f64>,
}

/// One point of the route.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReportPoint {
    /// Time since the start, s.
    pub t: f64,
    /// East, Nm.
    pub x: f64,
    /// North, Nm.
    pub y: f64,
    /// Course steered to reach this point, degrees true.
    pub course: f64,
    /// Latitude, degrees north, for a scenario with a frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lat: Option<f64>,
    /// Longitude, degrees east, in `[-180, 180)`, for a scenario with a frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lon: Option<f64>,
}

impl Report {
    /// The report of `plan` for `scenario`, with `metrics` from
    /// [`seafield::metrics::evaluate`] on the plan's points.
    pub fn new(scenario: &Scenario, plan: &Plan, metrics: &RouteMetrics) -> Report {
        let shortest = plan.guide_length_nm();
        Report {
            name: scenario.name.clone(),
            status: plan.outcome.status().to_owned(),
            reason: plan.outcome.reason(),
            steps: metrics.steps,
            duration_s: metrics.duration_s,
            path_length_nm: metrics.path_length_nm,
            min_clearance_nm: metrics.min_clearance.map(|m| m.clearance_nm),
            min_clearance_obstacle: metrics.min_clearance.map(|m| m.obstacle),
            max_course_change_deg: metrics.max_course_change_deg,
            escapes: plan.escapes.len(),
            escape_points: plan
                .escapes
                .iter()
                .map(|e| EscapePoint {
                    step: e.step,
                    x: e.position.x,
                    y: e.position.y,
                    strategy: e.strategy.name().to_owned(),
                    lat: None,
                    lon: None,
                })
                .collect(),
            shortest_safe_length_nm: shortest,
            length_ratio: seafield::metrics::length_ratio(plan, scenario.goal.position),
            safety_distance_nm: scenario.planner.safety_distance_nm,
            goal_radius_nm: scenario.goal.radius_nm,
            points: plan
                .points
                .iter()
                .map(|p| ReportPoint {
                    t: p.t_s,
                    x: p.position.x,
                    y: p.position.y,
                    course: p.course_deg,
                    lat: None,
                    lon: None,
                })
                .collect(),
            encounters: plan.encounters.iter().map(ReportEncounter::new).collect(),
            vessel_breaches: plan.vessel_breaches.iter().map(Into::into).collect(),
            frame: None,
        }
    }

    /// The same report for a scenario read in a frame (`framed`, whose `planned` scenario
    /// was planned): every point gets its latitude and longitude, the report gets the
    /// frame, and `safety_distance_nm` is the one written in the file, kept on the Earth.
    pub fn in_frame(mut self, framed: &FramedScenario) -> Report {
        let f = framed.frame;
        let geo = |x: f64, y: f64| f.to_geo(seafield::Vec2::new(x, y));
        for p in &mut self.points {
            let (lat, lon) = geo(p.x, p.y);
            (p.lat, p.lon) = (Some(lat), Some(lon));
        }
        for e in &mut self.escape_points {
            let (lat, lon) = geo(e.x, e.y);
            (e.lat, e.lon) = (Some(lat), Some(lon));
        }
        self.safety_distance_nm = framed.earth.planner.safety_distance_nm;
        self.frame = Some(ReportFrame {
            origin: GeoPoint {
                lat: f.origin_lat_deg,
                lon: f.origin_lon_deg,
            },
            projection: PROJECTION.to_owned(),
            extent_nm: framed.extent_nm,
            scale_error: framed.scale_error,
            planned_safety_distance_nm: framed.planned.planner.safety_distance_nm,
        });
        self
    }
}

/// The name of the projection in [`ReportFrame::projection`].
pub const PROJECTION: &str = "azimuthal-equidistant-wgs84";

/// Writes `report` as pretty-printed JSON with a final newline.
///
/// # Errors
/// Any error of the writer.
pub fn write_report<W: Write>(mut writer: W, report: &Report) -> io::Result<()> {
    // Into memory first, then one write: serde_json writes a report of 9 000 points in
    // some 200 000 small pieces, each a call through `writer` (often a `&mut dyn Write`),
    // which cost more than the formatting itself.
    let mut buf = to_pretty_json(report)?;
    buf.push(b'\n');
    writer.write_all(&buf)?;
    writer.flush()
}

/// What `serde_json::to_vec_pretty` writes for `report`, the points written here: serde's
/// pretty printer spends some 2 000 instructions on each point (each key, colon and
/// indent a separate write), most of writing a long route's report.
fn to_pretty_json(report: &Report) -> serde_json::Result<Vec<u8>> {
    const EMPTY: &[u8] = b"\n  \"points\": []\n}";
    if report.points.is_empty() {
        return serde_json::to_vec_pretty(report);
    }
    let head = Report {
        points: Vec::new(),
        ..report.clone()
    };
    let mut buf = serde_json::to_vec_pretty(&head)?;
    if !buf.ends_with(EMPTY) {
        // Not the layout written below (the points no longer the last key?): all by serde.
        return serde_json::to_vec_pretty(report);
    }
    buf.truncate(buf.len() - 3);
    buf.reserve(report.points.len() * 120);
    let mut number = zmij::Buffer::new();
    // Each key with what goes before it, in one piece.
    let mut field = |buf: &mut Vec<u8>, key: &[u8], v: f64| {
        buf.extend_from_slice(key);
        // serde_json writes a float as zmij's shortest form, and a non-finite one as null.
        if v.is_finite() {
            buf.extend_from_slice(number.format_finite(v).as_bytes());
        } else {
            buf.extend_from_slice(b"null");
        }
    };
    for (i, p) in report.points.iter().enumerate() {
        buf.extend_from_slice(if i == 0 { b"\n    {" } else { b",\n    {" });
        field(&mut buf, b"\n      \"t\": ", p.t);
        field(&mut buf, b",\n      \"x\": ", p.x);
        field(&mut buf, b",\n      \"y\": ", p.y);
        field(&mut buf, b",\n      \"course\": ", p.course);
        if let Some(lat) = p.lat {
            field(&mut buf, b",\n      \"lat\": ", lat);
        }
        if let Some(lon) = p.lon {
            field(&mut buf, b",\n      \"lon\": ", lon);
        }
        buf.extend_from_slice(b"\n    }");
    }
    buf.extend_from_slice(b"\n  ]\n}");
    Ok(buf)
}

/// The report as pretty-printed JSON with a final newline.
pub fn report_to_json(report: &Report) -> String {
    let mut out = Vec::new();
    // Writing to a Vec cannot fail, and a report has no map with non-string keys.
    let _ = write_report(&mut out, report);
    String::from_utf8(out).unwrap_or_default()
}

/// Reads a report written by [`write_report`].
///
/// # Errors
/// Not JSON, or not a report; the message is serde_json's.
pub fn read_report<R: Read>(reader: R) -> Result<Report, serde_json::Error> {
    serde_json::from_reader(io::BufReader::new(reader))
}

#[cfg(test)]
mod tests {
    use super::*;
    use seafield::{Escape, EscapeStrategy, Outcome, StuckReason, TrajectoryPoint, Vec2};

    #[test]
    fn report_round_trips_and_has_every_field() {
        let scenario = crate::parse_scenario(
            "[ship]\nposition = [0, 0]\ncourse = 0\nspeed = 12\n[goal]\nposition = [0, 2]\n\
             [[obstacles]]\nkind = \"circle\"\ncenter = [3, 1]\nradius = 0.5\n",
            crate::Format::Toml,
        )
        .unwrap();
        let pt = |t: f64, y: f64| TrajectoryPoint {
            t_s: t,
            position: Vec2::new(0.0, y),
            course_deg: 0.0,
        };
        let plan = Plan {
            outcome: Outcome::Stuck {
                reason: StuckReason::NoCourse {
                    at: Vec2::new(0.0, 1.0),
                    turn_limited: false,
                },
            },
            points: vec![pt(0.0, 0.0), pt(300.0, 1.0)],
            escapes: vec![Escape {
                step: 1,
                position: Vec2::new(0.0, 1.0),
                strategy: EscapeStrategy::WallFollow,
            }],
            guide: Some(vec![Vec2::new(0.0, 0.0), Vec2::new(0.0, 2.0)]),
            encounters: vec![],
            vessel_breaches: vec![],
        };
        let metrics = seafield::metrics::evaluate(&plan.points, &scenario.obstacles);
        let report = Report::new(&scenario, &plan, &metrics);
        let json = report_to_json(&report);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        for key in [
            "name",
            "status",
            "reason",
            "steps",
            "duration_s",
            "path_length_nm",
            "min_clearance_nm",
            "min_clearance_obstacle",
            "max_course_change_deg",
            "escapes",
            "escape_points",
            "shortest_safe_length_nm",
            "length_ratio",
            "safety_distance_nm",
            "goal_radius_nm",
            "points",
        ] {
            assert!(v.get(key).is_some(), "{key} missing in {json}");
        }
        assert_eq!(v["status"], "stuck");
        assert_eq!(
            v["reason"],
            "no course keeps the safety distance at (0.000, 1.000) Nm"
        );
        assert_eq!(v["min_clearance_nm"], 2.5);
        assert_eq!(v["min_clearance_obstacle"], 0);
        assert_eq!(v["shortest_safe_length_nm"], 2.0);
        // Not reached: no length ratio.
        assert_eq!(v["length_ratio"], serde_json::Value::Null);
        assert_eq!(v["escape_points"][0]["strategy"], "wall-follow");
        assert_eq!(
            v["points"][1],
            serde_json::json!({"t": 300.0, "x": 0.0, "y": 1.0, "course": 0.0})
        );
        assert_eq!(read_report(json.as_bytes()).unwrap(), report);
    }

    #[test]
    fn encounters_and_vessel_breaches_are_reported_with_every_key() {
        use seafield::VesselBreach;
        use seafield::traffic::colregs::{Encounter, Rule};
        use seafield::traffic::compliance::{Breach, Compliance, EncounterReport};
        let scenario = crate::parse_scenario(
            "[ship]\nposition = [0, 0]\ncourse = 0\nspeed = 12\n[goal]\nposition = [0, 2]\n\
             [[vessels]]\nposition = [0, 5]\ncourse = 180\nspeed = 10\n",
            crate::Format::Toml,
        )
        .unwrap();
        let mut plan = seafield::plan(&scenario).unwrap();
        plan.encounters = vec![EncounterReport {
            vessel: 0,
            encounter: Encounter::HeadOn,
            role: Encounter::HeadOn.role(),
            rule: Some(Rule::HeadOn),
            dangerous_from_s: Some(0.0),
            first_alteration: None,
            dcpa_nm: 0.25,
            tcpa_s: 300.0,
            compliance: Compliance::Breached(vec![Breach::NoAction]),
        }];
        plan.vessel_breaches = vec![VesselBreach {
            vessel: 0,
            t_s: 270.0,
            distance_nm: 0.25,
            required_nm: 1.0,
        }];
        let metrics = seafield::metrics::evaluate(&plan.points, &scenario.obstacles);
        let report = Report::new(&scenario, &plan, &metrics);
        let json = report_to_json(&report);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let e = &v["encounters"][0];
        for key in [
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
        ] {
            assert!(e.get(key).is_some(), "{key} missing in {json}");
        }
        assert_eq!(e["encounter"], "head_on");
        assert_eq!(e["role"], "give_way");
        assert_eq!(e["rule"], 14);
        assert!(e["first_alteration"].is_null());
        assert_eq!(e["compliance"], "breached");
        assert_eq!(e["breaches"].as_array().unwrap().len(), 1);
        assert_eq!(
            v["vessel_breaches"],
            serde_json::json!([{"vessel": 0, "t_s": 270.0, "distance_nm": 0.25, "required_nm": 1.0}])
        );
        assert_eq!(read_report(json.as_bytes()).unwrap(), report);
        // A report written before vessels were reported still reads.
        let mut old: serde_json::Value = v.clone();
        let o = old.as_object_mut().unwrap();
        o.remove("encounters");
        o.remove("vessel_breaches");
        let back = read_report(old.to_string().as_bytes()).unwrap();
        assert!(back.encounters.is_empty() && back.vessel_breaches.is_empty());
    }

    #[test]
    fn without_obstacles_or_guide_the_optional_figures_are_null() {
        let scenario = crate::parse_scenario(
            "[ship]\nposition = [0, 0]\ncourse = 0\nspeed = 12\n[goal]\nposition = [0, 2]\n",
            crate::Format::Toml,
        )
        .unwrap();
        let plan = seafield::plan(&scenario).unwrap();
        let metrics = seafield::metrics::evaluate(&plan.points, &scenario.obstacles);
        let mut plan = plan;
        plan.guide = None;
        let v: serde_json::Value =
            serde_json::from_str(&report_to_json(&Report::new(&scenario, &plan, &metrics)))
                .unwrap();
        assert!(v["min_clearance_nm"].is_null());
        assert!(v["min_clearance_obstacle"].is_null());
        assert!(v["shortest_safe_length_nm"].is_null());
        assert!(v["length_ratio"].is_null());
        assert!(v["name"].is_null());
    }

    #[test]
    fn in_a_frame_every_point_has_latitude_and_longitude_and_the_report_its_frame() {
        let file = crate::parse_scenario_file(
            "[frame]\norigin = { lat = -33.9, lon = 151.3 }\n[ship]\nposition = [0, 0]\n\
             course = 0\nspeed = 12\n[goal]\nposition = { lat = -33.85, lon = 151.3 }\n\
             [[obstacles]]\nkind = \"circle\"\ncenter = [3, 1]\nradius = 0.5\n",
            crate::Format::Toml,
        )
        .unwrap();
        let framed = file.framed.as_ref().unwrap();
        let plan = seafield::plan(&file.scenario).unwrap();
        let metrics = seafield::metrics::evaluate(&plan.points, &file.scenario.obstacles);
        let planar = Report::new(&file.scenario, &plan, &metrics);
        let report = planar.clone().in_frame(framed);
        let v: serde_json::Value = serde_json::from_str(&report_to_json(&report)).unwrap();
        assert_eq!(
            v["frame"]["origin"],
            serde_json::json!({"lat": -33.9, "lon": 151.3})
        );
        assert_eq!(v["frame"]["projection"], PROJECTION);
        assert_eq!(v["frame"]["scale_error"], framed.scale_error);
        assert_eq!(v["frame"]["extent_nm"], framed.extent_nm);
        assert_eq!(v["safety_distance_nm"], 1.0);
        assert!(v["frame"]["planned_safety_distance_nm"].as_f64().unwrap() > 1.0);
        let points = v["points"].as_array().unwrap();
        assert_eq!(points.len(), plan.points.len());
        for (p, q) in points.iter().zip(&plan.points) {
            let (lat, lon) = framed.frame.to_geo(q.position);
            assert_eq!(
                (p["lat"].as_f64(), p["lon"].as_f64()),
                (Some(lat), Some(lon))
            );
        }
        assert_eq!(points[0]["lat"], -33.9);
        let last = points.last().unwrap();
        assert!((last["lat"].as_f64().unwrap() + 33.85).abs() < 0.2 / 60.0);
        assert_eq!(
            read_report(report_to_json(&report).as_bytes()).unwrap(),
            report
        );
        // Without the frame, no trace of one.
        let json = report_to_json(&planar);
        assert!(!json.contains("lat") && !json.contains("frame"), "{json}");
        // The points written by hand are byte for byte what serde_json writes: in the
        // plane, in the frame, odd numbers, no points at all.
        let mut odd = planar.clone();
        odd.points[1].x = f64::NAN;
        odd.points[1].y = -0.0;
        odd.points[1].course = 1e-300;
        odd.points[0].t = f64::INFINITY;
        odd.points[0].lat = Some(123456789.125);
        let mut none = planar.clone();
        none.points.clear();
        for r in [&planar, &report, &odd, &none] {
            assert_eq!(
                String::from_utf8(to_pretty_json(r).unwrap()).unwrap(),
                serde_json::to_string_pretty(r).unwrap()
            );
        }
    }
}
