//! The safety checks every step passes: clearance of a segment, of an orbit at the
//! tightest turn, and of a state (an orbit, a straight run to one, or to the goal).
//!
//! Each is a query of the obstacle index bounded by what it checks (a segment, an
//! annulus), so its cost is that of the primitives near it, however long the coast.
//!
//! # Units
//! Nm, degrees true.

use super::Planner;
use crate::geometry::Vec2;
use crate::units::course_to_unit;

impl Planner<'_> {
    /// True when segment `a`–`b`, from a point outside every obstacle, keeps the safety
    /// distance from every obstacle.
    pub(super) fn segment_safe(&self, a: Vec2, b: Vec2) -> bool {
        let min = self.safety_nm() + self.slack_nm;
        !self.index.segment_near(a, b, min)
    }

    /// True when the hardest-turn orbit through `p`, whose next chord has course
    /// `next_deg` and turns to `side` (+1 starboard, −1 port), keeps the safety distance.
    pub(super) fn orbit_safe(&self, p: Vec2, next_deg: f64, side: f64) -> bool {
        let pl = self;
        let Some(turn) = pl.max_turn_deg else {
            return true;
        };
        let r = pl.orbit_radius_nm;
        let chord = course_to_unit(next_deg);
        // Centre on the turning side of the chord's perpendicular bisector.
        let left = chord.perp();
        let normal = if side > 0.0 { -left } else { left };
        let center =
            p + chord * (pl.step_nm / 2.0) + normal * (r * (turn.to_radians() / 2.0).cos());
        let inner = r * (turn.to_radians() / 2.0).cos();
        let min = pl.safety_nm() + pl.slack_nm;
        !pl.index.annulus_near(center, inner, r, min)
    }

    /// True when the state reached by a step on `course` keeps a safe orbit.
    ///
    /// Safe means: an orbit from here is clear, or the ship can hold its course for up to
    /// `Planner::straight_run` steps, each checked, to a point whose orbit is clear. The
    /// second lets a turn-limited ship pass a channel too narrow to turn in: a state with a
    /// run of k steps leads, one step straight on, to a state with a run of k − 1. A state
    /// from which a straight run, checked, arrives at the goal is safe too: a ship that
    /// has arrived need not turn, so it may sail into a bay too narrow to turn in.
    pub(super) fn state_safe(&self, to: Vec2, course_deg: f64) -> bool {
        let Some(turn) = self.max_turn_deg else {
            return true;
        };
        let orbit = |p: Vec2| {
            self.orbit_safe(p, course_deg + turn, 1.0)
                || self.orbit_safe(p, course_deg - turn, -1.0)
        };
        if orbit(to) || self.arrives_straight(to, course_deg) {
            return true;
        }
        let step = course_to_unit(course_deg) * self.step_nm;
        let mut p = to;
        for _ in 0..self.straight_run {
            let q = p + step;
            if !self.segment_safe(p, q) {
                return false;
            }
            if orbit(q) {
                return true;
            }
            p = q;
        }
        false
    }

    /// True when holding `course_deg` from `from` puts a step's point within the goal's
    /// radius, and the run there keeps the safety distance from every obstacle (through
    /// the index: the run may be longer than the nearby set reaches).
    pub(super) fn arrives_straight(&self, from: Vec2, course_deg: f64) -> bool {
        let pl = self;
        let goal = &pl.scenario.goal;
        let u = course_to_unit(course_deg);
        let d = goal.position - from;
        let along = d.dot(u);
        let across_2 = (d.norm_2() - along * along).max(0.0);
        // Points one step apart come within half a step (along) of the closest approach.
        let half = pl.step_nm / 2.0;
        if along < 0.0 || across_2 + half * half > goal.radius_nm * goal.radius_nm {
            return false;
        }
        let end = from + u * (along + half);
        pl.index
            .segment_nearest_below(from, end, pl.safety_nm() + pl.slack_nm)
            .is_none()
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::Vec2;
    use crate::index::{Primitive, Shape};

    fn annulus_distance(q: &Primitive, center: Vec2, inner: f64, outer: f64) -> f64 {
        q.annulus_distance_nm(center, inner, outer)
    }

    #[test]
    fn annulus_distance_of_circles_and_edges() {
        let c = Primitive::new(
            0,
            Shape::Circle {
                center: Vec2::new(5.0, 0.0),
                radius_nm: 0.5,
            },
        );
        assert!((annulus_distance(&c, Vec2::ZERO, 1.0, 2.0) - 2.5).abs() < 1e-12);
        let inside = Primitive::new(
            0,
            Shape::Circle {
                center: Vec2::ZERO,
                radius_nm: 0.2,
            },
        );
        assert!((annulus_distance(&inside, Vec2::ZERO, 1.0, 2.0) - 0.8).abs() < 1e-12);
        let e = Primitive::new(
            0,
            Shape::Edge {
                a: Vec2::new(-3.0, 1.5),
                b: Vec2::new(3.0, 1.5),
            },
        );
        assert_eq!(annulus_distance(&e, Vec2::ZERO, 1.0, 2.0), 0.0);
    }
}
