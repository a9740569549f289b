//! Other ships: building blocks for avoiding moving vessels under the collision
//! regulations (COLREGs).
//!
//! - [`cpa`]: closest point of approach of two ships on straight lines (TCPA, DCPA), and
//!   the least distance over a time interval or a planner step.
//!
//! Nothing here reads a file or knows the planner; it is used by it.
//!
//! # Units
//! Nm (x east, y north), knots, seconds, degrees true.

pub mod cpa;
