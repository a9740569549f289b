//! The JSON report of a plan.

use std::io::{self, Read, Write};

use seafield::metrics::RouteMetrics;
use seafield::{Plan, Scenario};
use serde::{Deserialize, Serialize};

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
    /// Length of the global guide (shortest safe path), Nm, when one was computed.
    pub shortest_safe_length_nm: Option<f64>,
    /// (`path_length_nm` + distance left to the goal) / `shortest_safe_length_nm`, for a
    /// reached goal ([`seafield::metrics::length_ratio`]).
    pub length_ratio: Option<f64>,
    /// The safety distance the route had to keep, Nm.
    pub safety_distance_nm: f64,
    /// The goal radius d1, Nm.
    pub goal_radius_nm: f64,
    /// The route.
    pub points: Vec<ReportPoint>,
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
}

impl Report {
    /// The report of `plan` for `scenario`, with `metrics` from
    /// [`seafield::metrics::evaluate`] on the plan's points.
    pub fn new(scenario: &Scenario, plan: &Plan, metrics: &RouteMetrics) -> Report {
        let shortest = plan.guide_length_nm();
        Report {
            name: scenario.name.clone(),
            status: plan.outcome.status().to_owned(),
            reason: plan.outcome.reason().map(str::to_owned),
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
                })
                .collect(),
        }
    }
}

/// Writes `report` as pretty-printed JSON with a final newline.
///
/// # Errors
/// Any error of the writer.
pub fn write_report<W: Write>(mut writer: W, report: &Report) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut writer, report)?;
    writer.write_all(b"\n")?;
    writer.flush()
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
    use seafield::{Escape, EscapeStrategy, Outcome, TrajectoryPoint, Vec2};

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
                reason: "boxed in".into(),
            },
            points: vec![pt(0.0, 0.0), pt(300.0, 1.0)],
            escapes: vec![Escape {
                step: 1,
                position: Vec2::new(0.0, 1.0),
                strategy: EscapeStrategy::WallFollow,
            }],
            guide: Some(vec![Vec2::new(0.0, 0.0), Vec2::new(0.0, 2.0)]),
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
        assert_eq!(v["reason"], "boxed in");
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
}
