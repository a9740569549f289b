//! [`Category::BoundaryStart`](super::Category::BoundaryStart): the start on the safety
//! boundary of an obstacle, then a field of obstacles; a fifth of them at a millionth of the
//! scale, through a gap.

use std::f64::consts::TAU;

use super::design::{Design, scatter_clear, turn_radius_nm};
use super::offset_gap::{gap_wall, log_range};
use super::witness::{Piece, filleted};
use super::{Rng, circle, polar, safety, v};
use crate::geometry::Vec2;
use crate::model::{DEFAULT_GOAL_RADIUS_NM, PlannerConfig};
use crate::obstacle::{Obstacle, Polygon};

/// The scale of the micro-scale variant.
pub(super) const MICRO_SCALE: f64 = 1e-6;

/// The start at the origin, on (or 1e-10–1e-6 Nm beyond, half of them) the safety boundary
/// of a circle (radius 0.1–1 Nm) or of the middle part of a rectangle's edge (0.5–3 Nm
/// edges), the outward normal at any bearing; the ship heads straight away from it or
/// (half of them) along the boundary. Half the ships turn at 30–90°/min at most: a route
/// rounded at 1.05–1.5 times the tightest turn, which a tangential start begins with a
/// turn of 20–90° away from the obstacle. The goal is 10–25 Nm away; the route weaves
/// through 1–3 points up to 2.5 Nm off the track, and 5–40 circles (radius 0.1–1 Nm,
/// within 6 Nm of the track, a quarter on it) keep 0.3 Nm beyond the safety distance from
/// it. The micro-scale variant (a fifth) scales every length, the time step and the
/// inverse turn rate by 1e-6, and instead of the weave passes a wall with a gap 2·safety
/// plus 1e-7·safety to 0.5 (unit-scale) Nm wide, with 0–10 circles.
pub(super) fn boundary_start(rng: &mut Rng) -> Option<Design> {
    let s = safety();
    let planner = PlannerConfig::default();
    let micro = rng.chance(0.2);
    let length = rng.range(10.0, 25.0);
    let goal = v(length, 0.0);
    let speed_kn = rng.range(8.0, 16.0);
    let rate = rng.chance(0.5).then(|| rng.range(30.0, 90.0));
    let radius = rate.map_or(0.0, |r| {
        turn_radius_nm(speed_kn, planner.time_step_s, r) * rng.range(1.05, 1.5)
    });
    let excess = if rng.chance(0.5) {
        0.0
    } else {
        log_range(rng, 1e-10, 1e-6)
    };
    let tangential = rng.chance(0.5);
    let out = polar(1.0, rng.range(0.0, TAU));
    let gap = s + excess;
    let first = if rng.chance(0.5) {
        let r = rng.range(0.1, 1.0);
        circle(out * -(r + gap), r)
    } else {
        let along = out.perp();
        let foot = out * -gap;
        let (ea, eb, depth) = (
            rng.range(0.2, 1.5),
            rng.range(0.2, 1.5),
            rng.range(0.3, 2.0),
        );
        Obstacle::Polygon(Polygon::new(vec![
            foot - along * ea,
            foot + along * eb,
            foot + along * eb - out * depth,
            foot - along * ea - out * depth,
        ]))
    };
    // The initial course, and where the route is when it has left the obstacle.
    let mut heading = out;
    if tangential {
        heading = out.perp();
        if heading.x < 0.0 {
            heading = heading * -1.0;
        }
    }
    let lead = rng.range(1.0, 2.0);
    let mut path = Vec::new();
    let (from, dir) = match (tangential, rate) {
        (true, Some(_)) => {
            let side = heading.cross(out).signum();
            let sweep = side * rng.range(20.0, 90.0).to_radians();
            let center = heading.perp() * (side * radius);
            let r0 = Vec2::ZERO - center;
            let arc = Piece::Arc {
                center,
                radius,
                from: r0.y.atan2(r0.x),
                sweep,
            };
            let (c, s_) = (sweep.cos(), sweep.sin());
            let turned = v(
                heading.x * c - heading.y * s_,
                heading.x * s_ + heading.y * c,
            );
            let end = center + polar(radius, r0.y.atan2(r0.x) + sweep);
            path.push(arc);
            (end, turned)
        }
        // Away from the obstacle at once (a ship that may turn at will turns there).
        _ => (Vec2::ZERO, out),
    };
    let mut points = vec![from, from + dir * lead];
    let mut obstacles = vec![first];
    let scale = if micro {
        let xw = length * rng.range(0.4, 0.6);
        let tilt = rng.range(-30.0, 30.0).to_radians();
        let off = rng.range(-3.0, 3.0);
        let wall_excess = log_range(rng, 1e-7 * s, 0.5);
        let reach = (rng.range(10.0, 20.0), rng.range(10.0, 20.0));
        let lead2 = (rng.range(1.0, 3.0), rng.range(1.0, 3.0));
        let wall = gap_wall(rng, s, (xw, tilt), off, wall_excess, reach, lead2);
        obstacles.extend(wall.obstacles);
        points.extend([wall.before, wall.after]);
        MICRO_SCALE
    } else {
        let k = rng.int(1, 3);
        for j in 1..=k {
            let x = length * j as f64 / (k + 1) as f64;
            if x > points.last()?.x + 1.0 {
                points.push(v(x, rng.range(-2.5, 2.5)));
            }
        }
        1.0
    };
    points.push(goal);
    path.extend(filleted(&points, radius)?);
    let count = if micro {
        rng.int(0, 10)
    } else {
        rng.int(5, 40)
    };
    scatter_clear(
        rng,
        &mut obstacles,
        &path,
        count,
        (v(0.0, -6.0), v(length, 6.0)),
        (0.1, 1.0),
        0.25,
        s + 0.3,
    );
    Some(Design {
        scale,
        goal,
        goal_radius_nm: DEFAULT_GOAL_RADIUS_NM,
        obstacles,
        path,
        course: heading,
        speed_kn,
        max_turn_rate_deg_per_min: rate,
        planner,
        boundary_excess_nm: Some(excess),
    })
}
