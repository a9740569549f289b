//! Building blocks of every category's layout: the track frame, placed and turned frames,
//! circles and chains of them, and the placing of a layout at a random place and bearing.

use std::f64::consts::TAU;

use super::ENDPOINT_MARGIN_NM;
use super::rng::Rng;
use crate::geometry::Vec2;
use crate::model::{DEFAULT_GOAL_RADIUS_NM, Goal, PlannerConfig, Scenario, Ship};
use crate::obstacle::{Circle, Obstacle};
use crate::units::{normalize_course_deg, unit_to_course_deg};

/// Obstacles in the track frame: x along the straight track from the start (0, 0) to the
/// goal (`length`, 0), y to its left.
pub(super) struct Layout {
    pub(super) length: f64,
    pub(super) obstacles: Vec<Obstacle>,
}

/// A placed and turned frame: local (x, y) ↦ origin + x·dir + y·dir⊥.
#[derive(Clone, Copy)]
pub(super) struct Frame {
    pub(super) origin: Vec2,
    pub(super) dir: Vec2,
}

impl Frame {
    pub(super) fn new(origin: Vec2, angle_rad: f64) -> Self {
        Frame {
            origin,
            dir: Vec2::new(angle_rad.cos(), angle_rad.sin()),
        }
    }
    pub(super) fn map(&self, p: Vec2) -> Vec2 {
        self.origin + self.dir * p.x + self.dir.perp() * p.y
    }
}

pub(super) fn transform(obstacles: &[Obstacle], f: Frame) -> Vec<Obstacle> {
    obstacles
        .iter()
        .map(|o| match o {
            Obstacle::Circle(c) => Obstacle::Circle(Circle {
                center: f.map(c.center),
                radius_nm: c.radius_nm,
            }),
            Obstacle::Polygon(_) | Obstacle::Line(_) => o.map_points(|v| f.map(v)),
        })
        .collect()
}

pub(super) fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

pub(super) fn polar(r: f64, angle: f64) -> Vec2 {
    Vec2::new(r * angle.cos(), r * angle.sin())
}

pub(super) fn circle(center: Vec2, radius_nm: f64) -> Obstacle {
    Obstacle::Circle(Circle { center, radius_nm })
}

pub(super) fn safety() -> f64 {
    PlannerConfig::default().safety_distance_nm
}

/// The clearance start and goal keep, with a little to spare for rounding in the transforms.
pub(super) fn keep_off() -> f64 {
    safety() + ENDPOINT_MARGIN_NM + 0.05
}

/// Overlapping circles of radius `r` along a polyline, at most `spacing` apart.
pub(super) fn chain(points: &[Vec2], r: f64, spacing: f64) -> Vec<Obstacle> {
    let mut out = vec![circle(points[0], r)];
    for w in points.windows(2) {
        let n = (w[0].distance(w[1]) / spacing).ceil().max(1.0) as usize;
        for k in 1..=n {
            out.push(circle(w[0] + (w[1] - w[0]) * (k as f64 / n as f64), r));
        }
    }
    out
}

/// Smallest and largest x of the obstacles.
pub(super) fn x_extent(obstacles: &[Obstacle]) -> (f64, f64) {
    obstacles
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), o| {
            let (a, b) = o.bounds();
            (lo.min(a.x), hi.max(b.x))
        })
}

/// Places `local` (turned by `phi`, shifted `offset` to the left) across the track between
/// the start and the goal, each kept off by more than the endpoint clearance, on a track
/// as long as that allows within 10–25 Nm.
pub(super) fn between(rng: &mut Rng, local: &[Obstacle], phi: f64, offset: f64) -> Option<Layout> {
    let turned = transform(local, Frame::new(Vec2::ZERO, phi));
    let (a, b) = x_extent(&turned);
    let gap = keep_off() + 0.1;
    let shortest = (b - a + 2.0 * gap).max(10.0);
    if shortest > 25.0 {
        return None;
    }
    let length = rng.range(shortest, 25.0);
    let u0 = rng.range(gap - a, length - gap - b);
    Some(Layout {
        length,
        obstacles: transform(&turned, Frame::new(v(u0, offset), 0.0)),
    })
}

/// Adds `count` circles of radius 0.1–1 Nm along the track (within 6 Nm of it, or dead on
/// it with probability `on_track`), none too close to the start or the goal.
pub(super) fn scatter(rng: &mut Rng, layout: &mut Layout, count: usize, on_track: f64) {
    let goal = v(layout.length, 0.0);
    for _ in 0..count {
        for _ in 0..20 {
            let r = rng.range(0.1, 1.0);
            let across = if rng.chance(on_track) {
                0.0
            } else {
                rng.range(-6.0, 6.0)
            };
            let c = v(rng.range(0.0, layout.length), across);
            if c.norm() - r >= keep_off() && c.distance(goal) - r >= keep_off() {
                layout.obstacles.push(circle(c, r));
                break;
            }
        }
    }
}

/// Puts a layout at a random place and bearing and adds the ship, the goal and the default
/// planner settings; `None` if the result does not validate or an endpoint is too close.
pub(super) fn realize(rng: &mut Rng, layout: Layout, name: &str) -> Option<Scenario> {
    let track = Frame::new(
        v(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0)),
        rng.range(0.0, TAU),
    );
    let obstacles = transform(&layout.obstacles, track);
    let start = track.map(Vec2::ZERO);
    let goal = track.map(v(layout.length, 0.0));
    let course_deg = normalize_course_deg(unit_to_course_deg(track.dir) + rng.range(-60.0, 60.0));
    let speed_kn = rng.range(8.0, 16.0);
    let max_turn_rate_deg_per_min = if rng.chance(0.25) {
        Some(rng.range(30.0, 90.0))
    } else {
        None
    };
    let scenario = Scenario {
        name: Some(name.to_string()),
        ship: Ship {
            position: start,
            course_deg,
            speed_kn,
            max_turn_rate_deg_per_min,
        },
        goal: Goal {
            position: goal,
            radius_nm: DEFAULT_GOAL_RADIUS_NM,
        },
        obstacles,
        vessels: Vec::new(),
        colregs: Default::default(),
        planner: PlannerConfig::default(),
    };
    scenario.validate().ok()?;
    let need = scenario.planner.safety_distance_nm + ENDPOINT_MARGIN_NM;
    let clear = |p: Vec2| scenario.obstacles.iter().all(|o| o.clearance_nm(p) >= need);
    (clear(start) && clear(goal)).then_some(scenario)
}
