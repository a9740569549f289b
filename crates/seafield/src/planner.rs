//! The planner (placeholder).

use crate::model::{Scenario, ValidationError};
use crate::plan::{Outcome, Plan, TrajectoryPoint};

/// A validated scenario ready to plan.
#[derive(Debug)]
pub struct Planner<'a> {
    scenario: &'a Scenario,
}

impl<'a> Planner<'a> {
    /// Validates the scenario and prepares the planner.
    ///
    /// # Errors
    /// The first invalid value of the scenario.
    pub fn new(scenario: &'a Scenario) -> Result<Self, ValidationError> {
        scenario.validate()?;
        Ok(Planner { scenario })
    }
    /// Plans the route.
    pub fn plan(&self) -> Plan {
        let s = self.scenario;
        Plan {
            outcome: Outcome::Reached,
            points: vec![
                TrajectoryPoint { t_s: 0.0, position: s.ship.position, course_deg: s.ship.course_deg },
                TrajectoryPoint { t_s: 60.0, position: s.goal.position, course_deg: s.ship.course_deg },
            ],
            escapes: vec![],
            guide: None,
        }
    }
}

/// Validates and plans `scenario`.
///
/// # Errors
/// The first invalid value of the scenario.
pub fn plan(scenario: &Scenario) -> Result<Plan, ValidationError> {
    Ok(Planner::new(scenario)?.plan())
}
