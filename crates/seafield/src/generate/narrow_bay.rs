//! [`Category::Bay`](super::Category::Bay): the goal at the end of a bay too narrow for a
//! turn-limited ship to turn in, into which it can sail straight.

use super::design::{Design, turn_rate_for_radius};
use super::witness::filleted;
use super::{Rng, safety, v};
use crate::geometry::Vec2;
use crate::model::{DEFAULT_GOAL_RADIUS_NM, PlannerConfig};
use crate::obstacle::{Obstacle, Polygon};

/// The ship (8–16 kn, default time step) has a tightest turn of radius R = 0.3–1.5 Nm. The
/// bay is a U-shaped polygon (walls 0.3–1.5 Nm thick) 2–6 Nm deep whose free width
/// (width − 2·safety) is 0.2–1.9 times R, below the 2·R a turn needs; its axis is parallel
/// to the track, 2 Nm or less to its side, the mouth 4–12 Nm ahead. The ship heads for a
/// point of the axis 1–4 Nm before the mouth (its initial course), turns onto the axis
/// there (rounded at 1.05–1.5 times R) and sails straight in to the goal, 1.05–1.5 times
/// the safety distance from the bay's end. Open water elsewhere.
pub(super) fn bay(rng: &mut Rng) -> Option<Design> {
    let s = safety();
    let planner = PlannerConfig::default();
    let speed_kn = rng.range(8.0, 16.0);
    let r_turn = rng.range(0.3, 1.5);
    let rate = turn_rate_for_radius(speed_kn, planner.time_step_s, r_turn);
    let radius = r_turn * rng.range(1.05, 1.5);
    let free = r_turn * rng.range(0.2, 1.9);
    let hw = s + free / 2.0;
    let depth = rng.range(2.0, 6.0);
    let t = rng.range(0.3, 1.5);
    let yo = rng.range(-2.0, 2.0);
    let entry = v(rng.range(3.0, 8.0), yo);
    let alpha = yo.atan2(entry.x).abs();
    let mouth = entry.x + radius * (alpha / 2.0).tan() + rng.range(1.0, 4.0);
    let end = mouth + depth;
    let goal = v(end - s * rng.range(1.05, 1.5), yo);
    let at = |x: f64, y: f64| v(x, yo + y);
    let obstacles = vec![Obstacle::Polygon(Polygon::new(vec![
        at(mouth, -hw - t),
        at(end + t, -hw - t),
        at(end + t, hw + t),
        at(mouth, hw + t),
        at(mouth, hw),
        at(end, hw),
        at(end, -hw),
        at(mouth, -hw),
    ]))];
    Some(Design {
        scale: 1.0,
        goal,
        goal_radius_nm: DEFAULT_GOAL_RADIUS_NM,
        obstacles,
        path: filleted(&[Vec2::ZERO, entry, goal], radius)?,
        course: entry.normalized()?,
        speed_kn,
        max_turn_rate_deg_per_min: Some(rate),
        planner,
        boundary_excess_nm: None,
    })
}
