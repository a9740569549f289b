//! # seafield
//!
//! Plans a ship's safe trajectory with artificial potential fields (APF), after
//! Mielniczuk, *A method of artificial potential fields for the determination of ship's safe
//! trajectory*: the ship, at constant speed, steers each time step along the resultant of an
//! attraction to its goal (U = ½·kp·d²) and a Khatib repulsion from obstacles inside the
//! detection range (U = ½·ko·(1/ρ − 1/ρ0)²), and stops within d1 of the goal.
//!
//! This crate is the model, geometry, field, planner and metrics; it reads and writes no
//! files (see `seafield-io`) and draws nothing (see `seafield-plot`).
//!
//! # Guarantees
//! - No point or segment of a returned route comes closer than
//!   [`PlannerConfig::safety_distance_nm`] to any obstacle: every step is checked first.
//! - With a turn-rate limit, every state entered keeps room to turn (see [`planner`]).
//! - [`Outcome::Unreachable`] is only returned with a proof that no safe route exists
//!   ([`guide`]); when one exists, the default escape ([`EscapeStrategy::Guide`]) follows it.
//!
//! # Modules
//! [`model`] (scenario, settings, validation), [`frame`] (latitude/longitude ↔ the local
//! plane), [`geometry`], [`obstacle`], [`index`]
//! (R-tree), [`legs`] (a trajectory simplified to checked waypoints; any route's legs checked), [`field`] (forces, potential), [`guide`] (shortest safe path), [`planner`]
//! (the step loop), [`mod@plan`] (results), [`metrics`], [`generate`] (seeded test scenarios
//! with a proven ground truth), [`traffic`] (other ships: CPA, COLREGs encounters), [`units`].
//!
//! # Units
//! Nautical miles, knots, seconds, degrees. The local plane has x east and y north; courses
//! are degrees true, clockwise from north ([`units`] holds the only conversion).
//!
//! # Example
//! ```
//! use seafield::{plan, Circle, Goal, Obstacle, PlannerConfig, Scenario, Ship, Vec2};
//!
//! let scenario = Scenario {
//!     name: Some("one islet".into()),
//!     ship: Ship { position: Vec2::new(0.0, 0.0), course_deg: 0.0, speed_kn: 10.0,
//!                  max_turn_rate_deg_per_min: None },
//!     goal: Goal { position: Vec2::new(0.0, 12.0), radius_nm: 0.2 },
//!     obstacles: vec![Obstacle::Circle(Circle { center: Vec2::new(0.3, 6.0), radius_nm: 0.5 })],
//!     vessels: vec![],
//!     colregs: Default::default(),
//!     planner: PlannerConfig::default(),
//! };
//! let route = plan(&scenario)?;
//! assert!(route.outcome.is_reached());
//! let m = seafield::metrics::evaluate(&route.points, &scenario.obstacles);
//! assert!(m.min_clearance.unwrap().clearance_nm >= 1.0);
//! # Ok::<(), seafield::ValidationError>(())
//! ```

pub mod field;
pub mod frame;
pub mod generate;
pub mod geometry;
pub mod guide;
pub mod hazard;
pub mod index;
pub mod legs;
pub mod metrics;
pub mod model;
pub mod obstacle;
mod parallel;
pub mod plan;
pub mod planner;
pub mod traffic;
pub mod units;

pub use frame::{Frame, FramedScenario};
pub use geometry::Vec2;
pub use model::{
    EscapeStrategy, Goal, PlannerConfig, RepulsionFrom, Scenario, Ship, ValidationError, Vessel,
};
pub use obstacle::{Circle, Obstacle, Polygon, Polyline};
pub use plan::{
    Endpoint, Escape, Outcome, Plan, StuckReason, TrajectoryPoint, UnreachableReason, VesselBreach,
};
pub use planner::{Planner, PlannerOptions, TrafficParams, plan};
