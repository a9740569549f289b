//! [`Category::BendChannel`](super::Category::BendChannel): a closed channel with one bend,
//! for a turn-limited ship.

use super::design::{Design, turn_rate_for_radius};
use super::offset_gap::log_range;
use super::witness::filleted;
use super::{Rng, safety, v};
use crate::geometry::Vec2;
use crate::model::{DEFAULT_GOAL_RADIUS_NM, PlannerConfig};
use crate::obstacle::{Obstacle, Polygon};

/// The polyline `p` offset by `d` to its left (negative: right), corners mitred.
pub(super) fn offset3(p: [Vec2; 3], d: f64) -> Option<[Vec2; 3]> {
    let n0 = (p[1] - p[0]).normalized()?.perp();
    let n1 = (p[2] - p[1]).normalized()?.perp();
    let m = (n0 + n1).normalized()?;
    Some([p[0] + n0 * d, p[1] + m * (d / m.dot(n0)), p[2] + n1 * d])
}

/// A rectangle across the direction `dir` at `at`: `along` long (from `at` onwards along
/// `dir`), `half` to each side.
fn cap(at: Vec2, dir: Vec2, along: f64, half: f64) -> Obstacle {
    let n = dir.perp();
    Obstacle::Polygon(Polygon::new(vec![
        at - n * half,
        at + dir * along - n * half,
        at + dir * along + n * half,
        at + n * half,
    ]))
}

/// The ship (8–16 kn, default time step) has a tightest turn of radius R = 0.3–1.5 Nm; the
/// channel turns by 30–120° to either side, its free width (width − 2·safety) log-uniform
/// in 1.2·R–4 Nm; its banks are polygons (the outer one 1–3 Nm thick, the inner one the
/// triangle inside the bend) and both ends are closed by caps, so the bend is the only
/// way. The start is 1.3–3 Nm from the first cap heading along the channel, the goal
/// 1.3–3 Nm before the second; each leg runs 1–8 Nm beyond the rounding of the bend. The
/// route follows the centre line, the bend rounded at a radius from 1.05·R up to 0.9 of
/// the largest that keeps the safety distance from the inner corner.
pub(super) fn bend_channel(rng: &mut Rng) -> Option<Design> {
    let s = safety();
    let planner = PlannerConfig::default();
    let speed_kn = rng.range(8.0, 16.0);
    let r_turn = rng.range(0.3, 1.5);
    let rate = turn_rate_for_radius(speed_kn, planner.time_step_s, r_turn);
    let bend = rng.range(30.0, 120.0).to_radians();
    let side = rng.sign();
    let free = log_range(rng, 1.2 * r_turn, 4.0f64.max(1.3 * r_turn));
    let hw = s + free / 2.0;
    // The inner bank's corner is hw / cos(bend/2) from the centre line's corner; a rounding
    // of radius ρ comes ρ·(1/cos − 1) towards it.
    let cos = (bend / 2.0).cos();
    let largest = (hw - s * cos) / (1.0 - cos);
    let (lo, hi) = (1.05 * r_turn, (0.9 * largest).min(3.0 * r_turn));
    if hi < lo {
        return None;
    }
    let radius = rng.range(lo, hi);
    let tangent = radius * (bend / 2.0).tan();
    let (e1, e2) = (rng.range(1.3, 3.0), rng.range(1.3, 3.0));
    let l1 = tangent + rng.range(1.0, 8.0);
    let l2 = tangent + rng.range(1.0, 8.0);
    let d2 = v((side * bend).cos(), (side * bend).sin());
    let corner = v(l1, 0.0);
    let goal = corner + d2 * l2;
    let (thick, cap_t) = (rng.range(1.0, 3.0), rng.range(0.5, 1.0));
    let centre = [
        v(-e1 - cap_t / 2.0, 0.0),
        corner,
        corner + d2 * (l2 + e2 + cap_t / 2.0),
    ];
    // The inner bank is on the side the channel turns to.
    let inner = offset3(centre, side * hw)?;
    let outer = offset3(centre, -side * hw)?;
    let far = offset3(centre, -side * (hw + thick))?;
    let mut outer_ring = outer.to_vec();
    outer_ring.extend(far.iter().rev());
    let obstacles = vec![
        Obstacle::Polygon(Polygon::new(inner.to_vec())),
        Obstacle::Polygon(Polygon::new(outer_ring)),
        cap(v(-e1, 0.0), v(-1.0, 0.0), cap_t, hw + thick),
        cap(corner + d2 * (l2 + e2), d2, cap_t, hw + thick),
    ];
    Some(Design {
        scale: 1.0,
        goal,
        goal_radius_nm: DEFAULT_GOAL_RADIUS_NM,
        obstacles,
        path: filleted(&[Vec2::ZERO, corner, goal], radius)?,
        course: v(1.0, 0.0),
        speed_kn,
        max_turn_rate_deg_per_min: Some(rate),
        planner,
        boundary_excess_nm: None,
    })
}
