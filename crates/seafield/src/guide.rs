//! The global guide: the shortest safe path around obstacles inflated by the safety
//! distance (placeholder: straight line until the visibility graph lands).

use crate::geometry::Vec2;
use crate::obstacle::Obstacle;

/// The answer of the global guide.
#[derive(Clone, Debug, PartialEq)]
pub enum GuidePath {
    /// A safe polyline from start to goal, Nm.
    Path(Vec<Vec2>),
    /// No safe path exists.
    Unreachable {
        /// Why, in words.
        reason: String,
    },
}

/// Shortest path from `start` to `goal` keeping at least `clearance_nm` from every obstacle.
pub fn shortest_safe_path(_obstacles: &[Obstacle], start: Vec2, goal: Vec2, _clearance_nm: f64) -> GuidePath {
    GuidePath::Path(vec![start, goal])
}
