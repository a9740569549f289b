//! Route metrics computed from the trajectory and the obstacles alone, independently of
//! the planner's bookkeeping.
//!
//! # Units
//! Nm, s, degrees.

use crate::geometry::Vec2;
use crate::index::ObstacleIndex;
use crate::obstacle::Obstacle;
use crate::plan::TrajectoryPoint;
use crate::units::turn_deg;

/// The closest approach of a route to any obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinClearance {
    /// Smallest clearance over every point and segment of the route, Nm.
    pub clearance_nm: f64,
    /// Index of the obstacle it belongs to.
    pub obstacle: usize,
    /// Index of the route segment (from point `segment` to `segment + 1`), or of the point
    /// for a route of one point.
    pub segment: usize,
}

/// Summary figures of a route.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RouteMetrics {
    /// Number of steps (points minus one).
    pub steps: usize,
    /// Time from the first to the last point, s.
    pub duration_s: f64,
    /// Sum of segment lengths, Nm.
    pub path_length_nm: f64,
    /// Closest approach to an obstacle; `None` without obstacles.
    pub min_clearance: Option<MinClearance>,
    /// Largest change of course between consecutive steps (the first against the initial
    /// course), degrees.
    pub max_course_change_deg: f64,
}

/// Measures a route against the obstacles.
pub fn evaluate(points: &[TrajectoryPoint], obstacles: &[Obstacle]) -> RouteMetrics {
    evaluate_with(points, &ObstacleIndex::new(obstacles))
}

/// [`evaluate`] through an index already built over the obstacles (the planner's own,
/// [`crate::Planner::index`]): a chart of a million vertices is indexed once.
pub fn evaluate_with(points: &[TrajectoryPoint], index: &ObstacleIndex<'_>) -> RouteMetrics {
    let pos: Vec<Vec2> = points.iter().map(|p| p.position).collect();
    let min_clearance = index
        .polyline_nearest(&pos)
        .map(|(c, segment)| MinClearance {
            clearance_nm: c.clearance_nm,
            obstacle: c.obstacle,
            segment,
        });
    let max_course_change_deg = points
        .windows(2)
        .map(|w| turn_deg(w[0].course_deg, w[1].course_deg).abs())
        .fold(0.0, f64::max);
    RouteMetrics {
        steps: points.len().saturating_sub(1),
        duration_s: match (points.first(), points.last()) {
            (Some(a), Some(b)) => b.t_s - a.t_s,
            _ => 0.0,
        },
        // `+ 0.0`: an empty float sum is −0.0, which a report would print as "-0.0".
        path_length_nm: pos.windows(2).map(|w| w[0].distance(w[1])).sum::<f64>() + 0.0,
        min_clearance,
        max_course_change_deg,
    }
}

/// How much longer a route is than the shortest safe path: (route length + the distance
/// left from its end to the goal) / the shortest safe length. The route stops within d1 of
/// the goal while the shortest path runs to the goal itself, hence the distance left.
/// `None` when the shortest length is not positive or the plan did not reach the goal.
pub fn length_ratio(plan: &crate::plan::Plan, goal: Vec2) -> Option<f64> {
    if !plan.outcome.is_reached() {
        return None;
    }
    let shortest = plan.guide_length_nm().filter(|&s| s > 0.0)?;
    Some(length_to_goal_nm(&plan.points, goal) / shortest)
}

/// The route's length plus the distance left from its end to `goal`, Nm: the length of a
/// path from the start to the goal itself that follows the route.
pub fn length_to_goal_nm(points: &[TrajectoryPoint], goal: Vec2) -> f64 {
    let length: f64 = points
        .windows(2)
        .map(|w| w[0].position.distance(w[1].position))
        .sum();
    length + points.last().map_or(0.0, |e| e.position.distance(goal))
}

/// A step's course change counts towards chattering above this, degrees.
pub const CHATTER_TURN_DEG: f64 = 5.0;

/// Steps that *chatter*: the step's course change and the next one's both exceed
/// [`CHATTER_TURN_DEG`] and have opposite signs (the route wobbles from side to side, which
/// no autopilot could follow). The first step's change is against the initial course.
pub fn chattering_steps(points: &[TrajectoryPoint]) -> usize {
    let turns: Vec<f64> = points
        .windows(2)
        .map(|w| turn_deg(w[0].course_deg, w[1].course_deg))
        .collect();
    turns.windows(2).filter(|t| chatters(t[0], t[1])).count()
}

/// Whether a step that turns by `next` degrees after one that turned by `last` chatters:
/// both exceed [`CHATTER_TURN_DEG`] and they have opposite signs.
pub fn chatters(last: f64, next: f64) -> bool {
    last.abs() > CHATTER_TURN_DEG && next.abs() > CHATTER_TURN_DEG && last.signum() != next.signum()
}

/// The route's total turning: the sum of the absolute course changes between its steps
/// (the first step's against the initial course is left out: it is the start's, not the
/// route's), degrees.
pub fn total_turning_deg(points: &[TrajectoryPoint]) -> f64 {
    points
        .windows(2)
        .skip(1)
        .map(|w| turn_deg(w[0].course_deg, w[1].course_deg).abs())
        .sum::<f64>()
        + 0.0
}

/// The route's total turning from its start: the sum of the absolute course changes of all
/// its steps, the first one's against the initial course included, degrees.
///
/// [`total_turning_deg`] leaves the first step out, but a turn-limited ship spreads the
/// turn from its initial course onto the way to the goal over several steps, so that
/// measure charges a route with all but the first of them while a path's
/// ([`polyline_turning_deg`]) has none. Measured from the start, against
/// [`reference_turning_deg`] (the same initial turn added to the path's), both sides count
/// it: the initial course is given, and every route must turn away from it.
pub fn turning_from_start_deg(points: &[TrajectoryPoint]) -> f64 {
    points
        .windows(2)
        .map(|w| turn_deg(w[0].course_deg, w[1].course_deg).abs())
        .sum::<f64>()
        + 0.0
}

/// The total turning of a path from a start on `initial_course_deg`: the turn from that
/// course onto its first leg of positive length, plus [`polyline_turning_deg`], degrees
/// (the reference of [`turning_from_start_deg`]).
pub fn reference_turning_deg(initial_course_deg: f64, path: &[Vec2]) -> f64 {
    let first = path
        .windows(2)
        .map(|w| w[1] - w[0])
        .find(|d| d.norm() > 0.0);
    let initial = first.map_or(0.0, |d| {
        turn_deg(initial_course_deg, crate::units::unit_to_course_deg(d)).abs()
    });
    initial + polyline_turning_deg(path)
}

/// The total turning of a polyline (e.g. the shortest safe path): the sum of the absolute
/// turns at its inner vertices, degrees. Zero-length legs are skipped.
pub fn polyline_turning_deg(path: &[Vec2]) -> f64 {
    let legs: Vec<Vec2> = path
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| d.norm() > 0.0)
        .collect();
    legs.windows(2)
        .map(|d| d[0].cross(d[1]).atan2(d[0].dot(d[1])).abs().to_degrees())
        .sum::<f64>()
        + 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Circle;

    #[test]
    fn metrics_of_a_dogleg_past_a_circle() {
        let pt = |t: f64, x: f64, y: f64, c: f64| TrajectoryPoint {
            t_s: t,
            position: Vec2::new(x, y),
            course_deg: c,
        };
        let route = [
            pt(0.0, 0.0, 0.0, 0.0),
            pt(60.0, 0.0, 3.0, 0.0),
            pt(120.0, 4.0, 6.0, 53.13),
        ];
        let obstacles = [Obstacle::Circle(Circle {
            center: Vec2::new(2.0, 1.0),
            radius_nm: 0.5,
        })];
        let m = evaluate(&route, &obstacles);
        assert_eq!(m.steps, 2);
        assert_eq!(m.duration_s, 120.0);
        assert!((m.path_length_nm - 8.0).abs() < 1e-12);
        let c = m.min_clearance.unwrap();
        assert!((c.clearance_nm - 1.5).abs() < 1e-12);
        assert_eq!((c.obstacle, c.segment), (0, 0));
        assert!((m.max_course_change_deg - 53.13).abs() < 1e-12);
    }

    #[test]
    fn chattering_is_alternation_above_five_degrees() {
        let route = |courses: &[f64]| -> Vec<TrajectoryPoint> {
            courses
                .iter()
                .enumerate()
                .map(|(i, &c)| TrajectoryPoint {
                    t_s: 30.0 * i as f64,
                    position: Vec2::new(0.0, i as f64),
                    course_deg: c,
                })
                .collect()
        };
        // +10, −20, +20, −10: three alternations above 5°.
        assert_eq!(chattering_steps(&route(&[0.0, 10.0, 350.0, 10.0, 0.0])), 3);
        // An even turn, and small wobbles of 4°: none.
        assert_eq!(chattering_steps(&route(&[0.0, 10.0, 20.0, 30.0])), 0);
        assert_eq!(chattering_steps(&route(&[0.0, 4.0, 0.0, 4.0, 0.0])), 0);
        // A turn out and, later, back: no chattering, 60° of turning.
        let out_back = route(&[0.0, 0.0, 30.0, 30.0, 30.0, 0.0]);
        assert_eq!(chattering_steps(&out_back), 0);
        assert!((total_turning_deg(&out_back) - 60.0).abs() < 1e-12);
        // Across north: 350 → 10 is +20, not −340.
        assert!((total_turning_deg(&route(&[0.0, 350.0, 10.0])) - 20.0).abs() < 1e-12);
    }

    #[test]
    fn a_polyline_turns_at_its_inner_vertices() {
        let l = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
        ];
        assert!((polyline_turning_deg(&l) - 180.0).abs() < 1e-9);
        assert_eq!(polyline_turning_deg(&l[..2]), 0.0);
        // From a start heading east: 90° onto the first leg (north), then 180°.
        assert!((reference_turning_deg(90.0, &l) - 270.0).abs() < 1e-9);
        assert!((reference_turning_deg(0.0, &l) - 180.0).abs() < 1e-9);
    }

    #[test]
    fn turning_from_start_counts_the_first_step() {
        let pt = |i: f64, c: f64| TrajectoryPoint {
            t_s: 30.0 * i,
            position: Vec2::new(0.0, i),
            course_deg: c,
        };
        // Initial course 0, then 20, 40, 40: 40° from the start, 20° after the first step.
        let route = [pt(0.0, 0.0), pt(1.0, 20.0), pt(2.0, 40.0), pt(3.0, 40.0)];
        assert!((turning_from_start_deg(&route) - 40.0).abs() < 1e-12);
        assert!((total_turning_deg(&route) - 20.0).abs() < 1e-12);
    }
}
