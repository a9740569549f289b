//! [`Category::DenseField`](super::Category::DenseField): 1 000–1 500 circles and a small
//! safety distance, over a long route that has to weave through them.

use super::design::{Design, loose_course, scatter_clear};
use super::witness::filleted;
use super::{Rng, v};
use crate::geometry::Vec2;
use crate::model::PlannerConfig;

/// Safety distance 0.1–0.15 Nm, detection range 1.5 times it, a step (V·dt, 8–16 kn) of
/// 1/12 to 1/2 of it, goal radius equal to it; the ship turns at will. The goal is
/// 20–40 Nm away; the route is a polyline through points 1.5–3 Nm apart along the track,
/// up to 1.5 Nm off it, and 1 000–1 500 circles (radius 0.03–0.3 Nm) lie within 4 Nm of
/// the track, each keeping 0.3–1 times the safety distance plus a step beyond the safety
/// distance from the route (a corner's step cuts it by less than a step).
pub(super) fn dense_field(rng: &mut Rng) -> Option<Design> {
    let s = rng.range(0.1, 0.15);
    let planner = PlannerConfig {
        safety_distance_nm: s,
        detection_range_nm: 1.5 * s,
        ..PlannerConfig::default()
    };
    let speed_kn = rng.range(8.0, 16.0);
    let step = s * rng.range(1.0 / 12.0, 0.5);
    let planner = PlannerConfig {
        time_step_s: step * 3600.0 / speed_kn,
        ..planner
    };
    let length = rng.range(20.0, 40.0);
    let goal = v(length, 0.0);
    let mut points = vec![Vec2::ZERO];
    let mut x = rng.range(1.5, 3.0);
    while x < length - 1.5 {
        points.push(v(x, rng.range(-1.5, 1.5)));
        x += rng.range(1.5, 3.0);
    }
    points.push(goal);
    let path = filleted(&points, 0.0)?;
    let mut obstacles = Vec::new();
    let count = rng.int(1000, 1500);
    let keep = s + s * rng.range(0.3, 1.0) + step;
    scatter_clear(
        rng,
        &mut obstacles,
        &path,
        count,
        (v(-3.0, -4.0), v(length + 3.0, 4.0)),
        (0.03, 0.3),
        0.0,
        keep,
    );
    Some(Design {
        scale: 1.0,
        goal,
        goal_radius_nm: s,
        obstacles,
        path,
        course: loose_course(rng, goal),
        speed_kn,
        max_turn_rate_deg_per_min: None,
        planner,
        boundary_excess_nm: None,
    })
}
