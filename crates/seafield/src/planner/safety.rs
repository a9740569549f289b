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
        self.orbit_near(p, next_deg, side).is_none()
    }

    /// `None` when the orbit of [`Planner::orbit_safe`] keeps the safety distance (or the
    /// ship's turn is not limited), else a bound on its clearance
    /// ([`crate::index::ObstacleIndex::annulus_near_bound`]).
    fn orbit_near(&self, p: Vec2, next_deg: f64, side: f64) -> Option<f64> {
        let pl = self;
        let turn = pl.max_turn_deg?;
        let r = pl.orbit_radius_nm;
        let chord = course_to_unit(next_deg);
        // Centre on the turning side of the chord's perpendicular bisector.
        let left = chord.perp();
        let normal = if side > 0.0 { -left } else { left };
        let center =
            p + chord * (pl.step_nm / 2.0) + normal * (r * (turn.to_radians() / 2.0).cos());
        let inner = r * (turn.to_radians() / 2.0).cos();
        let min = pl.safety_nm() + pl.slack_nm;
        pl.index.annulus_near_bound(center, inner, r, min)
    }

    /// True when the state reached by a step on `course` keeps a safe orbit.
    ///
    /// Safe means: an orbit from here is clear, or the ship can hold its course for up to
    /// `Planner::straight_run` steps, each checked, to a point whose orbit is clear. The
    /// second lets a turn-limited ship pass a channel too narrow to turn in: a state with a
    /// run of k steps leads, one step straight on, to a state with a run of k − 1. A state
    /// from which a straight run, checked, arrives at the goal is safe too: a ship that
    /// has arrived need not turn, so it may sail into a bay too narrow to turn in.
    ///
    /// The run's orbits all have the same shape, each one step further on: an orbit that
    /// comes within `d` of an obstacle is followed by orbits within `d + k·step` of it, so
    /// the next `(min − d) / step` on that side cannot be clear and are not asked (in a
    /// channel too narrow to turn in, a run of 110 steps asks a dozen). The run's steps
    /// are checked as one segment, up to the point whose orbit is asked next.
    pub(super) fn state_safe(&self, to: Vec2, course_deg: f64) -> bool {
        let Some(turn) = self.max_turn_deg else {
            return true;
        };
        let min = self.safety_nm() + self.slack_nm;
        let step_nm = self.step_nm;
        let u = course_to_unit(course_deg);
        let at = |k: usize| to + u * (step_nm * k as f64);
        // The first step of the run at which each side's orbit may be clear.
        let mut next = [0usize; 2];
        let mut checked = 0;
        let mut first = true;
        loop {
            let k = next[0].min(next[1]);
            if k > self.straight_run {
                return false;
            }
            if k > checked {
                if !self.segment_safe(at(checked), at(k)) {
                    // Every orbit before `k` is known not to be clear, and the run stops
                    // short of `k`.
                    return false;
                }
                checked = k;
            }
            let p = at(k);
            for (s, side) in [(0, 1.0), (1, -1.0)] {
                if next[s] > k {
                    continue;
                }
                let Some(d) = self.orbit_near(p, course_deg + side * turn, side) else {
                    return true;
                };
                // Steps j with d + j·step < min (by a margin above rounding) are not clear.
                let skip = ((min - d) / step_nm - 1e-9).floor().max(0.0) as usize + 1;
                next[s] = k + skip;
            }
            if first {
                first = false;
                if self.arrives_straight(to, course_deg) {
                    return true;
                }
            }
        }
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
