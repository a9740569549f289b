//! The plan of a scenario and its report, in one call: what `seafield plan` and
//! `seafield serve` both do between reading a scenario and writing what it gave.

use seafield::metrics::{self, RouteMetrics};
use seafield::{FramedScenario, Plan, Planner, Scenario, ValidationError};

use crate::Report;

/// What planning a scenario gave: the plan, its metrics and its report.
#[derive(Clone, Debug)]
pub struct Planned {
    /// The plan, with the guide's reference length filled in
    /// ([`Planner::fill_guide`]).
    pub plan: Plan,
    /// The route's metrics, clearances measured through the planner's obstacle index.
    pub metrics: RouteMetrics,
    /// The report, in the frame when there is one ([`Report::in_frame`]).
    pub report: Report,
}

/// Plans `scenario` (for a scenario read in a frame, `framed.planned`) and makes its report:
/// [`Planner::new`] → [`Planner::plan`] → [`Planner::fill_guide`] →
/// [`metrics::evaluate_with`] → [`Report::new`] (→ [`Report::in_frame`]).
///
/// # Errors
/// The first invalid value of the scenario ([`Scenario::validate`]).
pub fn plan_report(
    scenario: &Scenario,
    framed: Option<&FramedScenario>,
) -> Result<Planned, ValidationError> {
    let planner = Planner::new(scenario)?;
    let mut plan = planner.plan();
    // The shortest safe path is the report's reference length.
    planner.fill_guide(&mut plan);
    let metrics = metrics::evaluate_with(&plan.points, planner.index());
    let mut report = Report::new(scenario, &plan, &metrics);
    if let Some(f) = framed {
        report = report.in_frame(f);
    }
    Ok(Planned {
        plan,
        metrics,
        report,
    })
}
