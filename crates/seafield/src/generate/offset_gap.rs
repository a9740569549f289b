//! [`Category::OffsetGap`](super::Category::OffsetGap): a wall across the track with one gap
//! barely wider than twice the safety distance, off the straight line.

use super::design::{Design, loose_course, turn_radius_nm};
use super::witness::filleted;
use super::{Rng, circle, safety, v};
use crate::geometry::Vec2;
use crate::model::{DEFAULT_GOAL_RADIUS_NM, PlannerConfig};
use crate::obstacle::{Obstacle, Polygon};

/// A wall with one gap, in the track frame.
pub(super) struct GapWall {
    pub obstacles: Vec<Obstacle>,
    /// On the gap's perpendicular bisector, before the wall (start side) and after it.
    pub before: Vec2,
    pub after: Vec2,
}

/// Log-uniform in [lo, hi).
pub(super) fn log_range(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    rng.range(lo.ln(), hi.ln()).exp()
}

/// The wall through `(xw, 0)` along the direction turned `tilt_rad` from +y, its gap's
/// midpoint `off` Nm to the left of the track (measured square to it), free width
/// 2·`s` + `excess`. Each side of the gap is a circle (radius 0.3–1 Nm) continued by a chain
/// of such circles or a polygon, or (one side at most) the flat end of a polygon 0.3–2 Nm
/// thick. The sides reach `reach.0` (right, −u) and `reach.1` (left, +u) from the gap's
/// midpoint along the wall. `lead` is how far the bisector's waypoints are beyond the
/// wall's thickness and the safety distance.
pub(super) fn gap_wall(
    rng: &mut Rng,
    s: f64,
    (xw, tilt_rad): (f64, f64),
    off: f64,
    excess: f64,
    reach: (f64, f64),
    lead: (f64, f64),
) -> GapWall {
    let w = v(-tilt_rad.sin(), tilt_rad.cos());
    let n = v(tilt_rad.cos(), tilt_rad.sin());
    let m = v(xw, 0.0) + w * (off / tilt_rad.cos());
    let at = |u: f64, vv: f64| m + w * u + n * vv;
    let half = (2.0 * s + excess) / 2.0;
    let rect = |u0: f64, u1: f64, h: f64| {
        Obstacle::Polygon(Polygon::new(vec![
            at(u0, -h),
            at(u1, -h),
            at(u1, h),
            at(u0, h),
        ]))
    };
    let polygon_end = if rng.chance(0.4) {
        Some(rng.sign())
    } else {
        None
    };
    let mut obstacles = Vec::new();
    let mut thick: f64 = 0.0;
    for (sign, far) in [(-1.0, reach.0), (1.0, reach.1)] {
        if polygon_end == Some(sign) {
            let t = rng.range(0.3, 2.0);
            thick = thick.max(t / 2.0);
            obstacles.push(rect(sign * half, sign * far, t / 2.0));
            continue;
        }
        let r = rng.range(0.3, 1.0);
        thick = thick.max(r);
        let c0 = half + r;
        obstacles.push(circle(at(sign * c0, 0.0), r));
        if rng.chance(0.5) {
            let spacing = 1.2 * r;
            let count = ((far - c0) / spacing).ceil().max(1.0) as usize;
            for k in 1..=count {
                obstacles.push(circle(at(sign * (c0 + k as f64 * spacing), 0.0), r));
            }
        } else {
            obstacles.push(rect(sign * c0, sign * far.max(c0 + 0.5), 0.8 * r));
        }
    }
    GapWall {
        obstacles,
        before: at(0.0, -(thick + s + lead.0)),
        after: at(0.0, thick + s + lead.1),
    }
}

/// Two walls (one each side of the gap) reaching 15–30 Nm beyond the track, or (half of
/// them) 3–6 Nm beyond the goal and closed round it by a U-shaped polygon; the ship may
/// turn at will (a quarter: 30–90°/min, with the route's corners rounded at 1.05 times the
/// tightest turn).
pub(super) fn offset_gap(rng: &mut Rng) -> Option<Design> {
    let s = safety();
    let length = rng.range(10.0, 25.0);
    let goal = v(length, 0.0);
    let xw = length * rng.range(0.35, 0.65);
    let tilt = rng.range(-30.0, 30.0).to_radians();
    let off = rng.sign() * rng.range(0.0, 10.0);
    let excess = log_range(rng, 1e-7 * s, 0.5);
    let lead = (rng.range(1.0, 3.0), rng.range(1.0, 3.0));
    let closed = rng.chance(0.5);
    let (w, n) = (v(-tilt.sin(), tilt.cos()), v(tilt.cos(), tilt.sin()));
    let m = v(xw, 0.0) + w * (off / tilt.cos());
    let (gu, gv) = ((goal - m).dot(w), (goal - m).dot(n));
    // The track crosses the wall at u = −off / cos(tilt) from the gap.
    let cross = -off / tilt.cos();
    let (reach, box_) = if closed {
        let (u1, u2) = (
            (-gu).max(0.0) + rng.range(3.0, 6.0),
            gu.max(0.0) + rng.range(3.0, 6.0),
        );
        let arm = rng.range(0.5, 1.5);
        ((u1 + arm / 2.0, u2 + arm / 2.0), Some((u1, u2, arm)))
    } else {
        (
            (
                (-cross).max(0.0) + rng.range(15.0, 30.0),
                cross.max(0.0) + rng.range(15.0, 30.0),
            ),
            None,
        )
    };
    let wall = gap_wall(rng, s, (xw, tilt), off, excess, reach, lead);
    let mut obstacles = wall.obstacles;
    if let Some((u1, u2, arm)) = box_ {
        let depth = gv.max(wall.after.distance(m)) + rng.range(2.0, 5.0);
        let at = |u: f64, vv: f64| m + w * u + n * vv;
        // Down to the wall's axis less its thickness, so that arms and wall overlap.
        let c = 1.0;
        obstacles.push(Obstacle::Polygon(Polygon::new(vec![
            at(-u1 - arm, -c),
            at(-u1, -c),
            at(-u1, depth),
            at(u2, depth),
            at(u2, -c),
            at(u2 + arm, -c),
            at(u2 + arm, depth + arm),
            at(-u1 - arm, depth + arm),
        ])));
    }
    let speed_kn = rng.range(8.0, 16.0);
    let planner = PlannerConfig::default();
    let points = [Vec2::ZERO, wall.before, wall.after, goal];
    let (rate, radius, course) = if rng.chance(0.25) {
        let rate = rng.range(30.0, 90.0);
        let radius = 1.05 * turn_radius_nm(speed_kn, planner.time_step_s, rate);
        (Some(rate), radius, wall.before.normalized()?)
    } else {
        (None, 0.0, loose_course(rng, goal))
    };
    Some(Design {
        scale: 1.0,
        goal,
        goal_radius_nm: DEFAULT_GOAL_RADIUS_NM,
        obstacles,
        path: filleted(&points, radius)?,
        course,
        speed_kn,
        max_turn_rate_deg_per_min: rate,
        planner,
        boundary_excess_nm: None,
    })
}
