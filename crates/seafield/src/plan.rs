//! What a plan returns: the trajectory and how it ended.

use std::fmt;

use crate::geometry::Vec2;
use crate::model::EscapeStrategy;

/// One position of the planned route.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryPoint {
    /// Time since the start, s.
    pub t_s: f64,
    /// Position, Nm.
    pub position: Vec2,
    /// Course steered on the way to this point (the initial course at t = 0), degrees true.
    pub course_deg: f64,
}

/// How a plan ended. Not reaching the goal is a result, not an error.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The ship came within the goal radius d1.
    Reached,
    /// The field stalled and the escape strategy could not get out.
    Stuck {
        /// Why the planner gave up.
        reason: StuckReason,
    },
    /// `max_steps` steps were taken without reaching the goal.
    StepLimit,
    /// No safe route exists: the global guide proved it.
    Unreachable {
        /// Why (enclosed goal, passage too narrow, a vessel at anchor on the goal).
        reason: UnreachableReason,
    },
}

/// Why the planner gave up on a route that may exist ([`Outcome::Stuck`]).
///
/// A value, not a sentence, so that callers match on it; [`fmt::Display`] gives the
/// sentence that reports print.
#[derive(Clone, Debug, PartialEq)]
pub enum StuckReason {
    /// No admissible course keeps the safety distance from where the ship is, and no
    /// manoeuvre gets it out.
    NoCourse {
        /// Where the ship was, Nm.
        at: Vec2,
        /// The ship has a turn-rate limit: only courses within it were tried.
        turn_limited: bool,
    },
    /// The ship stalled a third time near the same place while following the global
    /// guide, and no manoeuvre got it past.
    GuideStalled {
        /// Where it stalled the third time, Nm.
        near: Vec2,
        /// The ship has a turn-rate limit, then the likely cause (the passage may need
        /// sharper turns); without one, no admissible course made progress along the guide.
        turn_limited: bool,
    },
    /// A safe route exists but the escapes allowed ran out without progress.
    EscapesExhausted {
        /// How many escapes were allowed ([`crate::PlannerOptions::max_escapes`]).
        escapes: usize,
        /// The strategy they used.
        strategy: EscapeStrategy,
    },
    /// The field stalled with [`EscapeStrategy::None`]: plain potential fields stop in a
    /// local minimum even though a safe route exists.
    NoEscape,
}

impl fmt::Display for StuckReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StuckReason::NoCourse { at, turn_limited } => {
                let within = if *turn_limited {
                    " within the turn limit"
                } else {
                    ""
                };
                write!(
                    f,
                    "no course{within} keeps the safety distance at ({:.3}, {:.3}) Nm",
                    at.x, at.y
                )
            }
            StuckReason::GuideStalled { near, turn_limited } => {
                let why = if *turn_limited {
                    "the turn-rate limit may be too tight for the passage"
                } else {
                    "no admissible course makes progress along it"
                };
                write!(
                    f,
                    "stalled three times following the global guide near ({:.3}, {:.3}) Nm: {why}",
                    near.x, near.y
                )
            }
            StuckReason::EscapesExhausted { escapes, strategy } => write!(
                f,
                "still no progress after {escapes} escapes with strategy \"{}\"",
                strategy.name()
            ),
            StuckReason::NoEscape => f.write_str(
                "the potential field stalled in a local minimum and escape = \"none\" (a safe route exists)",
            ),
        }
    }
}

/// Which end of a guide query a reason is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Endpoint {
    /// The start of the path (the ship's position when re-planning).
    Start,
    /// The goal.
    Goal,
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

/// Why no safe route exists ([`Outcome::Unreachable`], [`crate::guide::GuidePath::Unreachable`]).
///
/// A value, not a sentence, so that callers match on it and the planner can restate a
/// proof for another clearance; [`fmt::Display`] gives the sentence that reports print.
#[derive(Clone, Debug, PartialEq)]
pub enum UnreachableReason {
    /// The guide was asked for a clearance that is not a finite number >= 0.
    InvalidClearance {
        /// The clearance asked for, Nm.
        clearance_nm: f64,
    },
    /// An obstacle has a non-finite coordinate, so nothing can be proved about it.
    NonFiniteObstacle {
        /// Index of the first such obstacle.
        index: usize,
    },
    /// The start or the goal has a non-finite coordinate.
    NonFiniteEnd {
        /// Which one.
        end: Endpoint,
        /// Its position as given, Nm.
        at: Vec2,
    },
    /// The start or the goal is itself closer to an obstacle than the clearance.
    EndTooClose {
        /// Which one.
        end: Endpoint,
        /// Its position, Nm.
        at: Vec2,
        /// Its distance from the nearest obstacle, Nm.
        distance_nm: f64,
        /// The clearance it lacks, Nm.
        clearance_nm: f64,
    },
    /// The obstacles inflated by the clearance form a closed barrier around the start or
    /// the goal (the guide's separation test).
    Separated {
        /// The clearance, Nm: every gap in the barrier is narrower than twice it.
        clearance_nm: f64,
    },
    /// The guide's search found no path: every gap is narrower than twice the clearance,
    /// up to the guide's tolerance.
    NoGap {
        /// The clearance, Nm.
        clearance_nm: f64,
        /// How much wider than twice the clearance a gap may be and still be missed, Nm.
        tolerance_nm: f64,
    },
    /// A vessel that is not under way keeps the whole goal disk within its distance.
    GoalCoveredByVessel {
        /// Index into the scenario's vessels.
        vessel: usize,
        /// The safety distance, Nm.
        safety_nm: f64,
        /// The vessel's radius, Nm.
        radius_nm: f64,
    },
    /// The planner had no guide to ask (no clearance level at all).
    NoGuide,
}

impl UnreachableReason {
    /// The same proof stated for `clearance_nm`: the planner proves unreachability a
    /// hair inside the safety distance, which covers the safety distance itself.
    pub(crate) fn restate_clearance(&mut self, clearance_nm: f64) {
        match self {
            UnreachableReason::EndTooClose {
                clearance_nm: c, ..
            }
            | UnreachableReason::Separated { clearance_nm: c }
            | UnreachableReason::NoGap {
                clearance_nm: c, ..
            } => *c = clearance_nm,
            _ => {}
        }
    }
}

impl fmt::Display for UnreachableReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnreachableReason::InvalidClearance { clearance_nm } => write!(
                f,
                "the clearance {clearance_nm} Nm is not a finite number >= 0"
            ),
            UnreachableReason::NonFiniteObstacle { index } => {
                write!(f, "obstacles[{index}] has non-finite coordinates")
            }
            UnreachableReason::NonFiniteEnd { end, at } => {
                write!(f, "the {end} [{}, {}] is not finite", at.x, at.y)
            }
            UnreachableReason::EndTooClose {
                end,
                at,
                distance_nm,
                clearance_nm,
            } => write!(
                f,
                "the {end} [{}, {}] is {distance_nm:.3} Nm from the nearest obstacle, closer than the clearance ({clearance_nm} Nm)",
                at.x, at.y
            ),
            UnreachableReason::Separated { clearance_nm } => write!(
                f,
                "start and goal are separated: the obstacles inflated by the clearance ({clearance_nm} Nm) form a closed \
                 barrier around one of them, and every gap in it is narrower than {} Nm",
                2.0 * clearance_nm
            ),
            UnreachableReason::NoGap {
                clearance_nm,
                tolerance_nm,
            } => write!(
                f,
                "no safe path found: the obstacles leave no gap wider than 2 × clearance ({} Nm) by more than the \
                 guide's tolerance (about {tolerance_nm:.1e} Nm)",
                2.0 * clearance_nm
            ),
            UnreachableReason::GoalCoveredByVessel {
                vessel,
                safety_nm,
                radius_nm,
            } => write!(
                f,
                "the goal lies within the safety distance ({} Nm) plus the radius ({} Nm) of vessels[{vessel}], which is not under way",
                crate::model::fmt_num(*safety_nm),
                crate::model::fmt_num(*radius_nm)
            ),
            UnreachableReason::NoGuide => f.write_str("no guide"),
        }
    }
}

impl Outcome {
    /// The status word used in reports: `reached`, `stuck`, `step_limit`, `unreachable`.
    pub fn status(&self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Stuck { .. } => "stuck",
            Outcome::StepLimit => "step_limit",
            Outcome::Unreachable { .. } => "unreachable",
        }
    }
    /// True for [`Outcome::Reached`].
    pub fn is_reached(&self) -> bool {
        matches!(self, Outcome::Reached)
    }
    /// The reason for a stuck or unreachable outcome, in the words reports print. Match
    /// on [`Outcome::Stuck`] or [`Outcome::Unreachable`] to tell reasons apart.
    pub fn reason(&self) -> Option<String> {
        match self {
            Outcome::Stuck { reason } => Some(reason.to_string()),
            Outcome::Unreachable { reason } => Some(reason.to_string()),
            _ => None,
        }
    }
}

/// A stall the planner detected and the escape it started there.
#[derive(Clone, Debug, PartialEq)]
pub struct Escape {
    /// Index of the trajectory point where the stall was detected.
    pub step: usize,
    /// Where the ship was, Nm.
    pub position: Vec2,
    /// The strategy used.
    pub strategy: EscapeStrategy,
}

/// A planned route.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// How it ended.
    pub outcome: Outcome,
    /// Positions from the start (t = 0) to the last one.
    pub points: Vec<TrajectoryPoint>,
    /// Every escape from a stall, in order.
    pub escapes: Vec<Escape>,
    /// The shortest safe polyline from the start to the goal around the obstacles
    /// inflated by the safety distance (the global guide), when it was computed: the
    /// planner computes it on a stall or with `follow_guide`;
    /// [`crate::Planner::fill_guide`] adds it on demand.
    pub guide: Option<Vec<Vec2>>,
    /// One entry per scenario vessel, in order: the encounter as the route sailed it.
    pub encounters: Vec<crate::traffic::compliance::EncounterReport>,
    /// Every step that could not keep the safety distance from a vessel, in order; empty
    /// when the distance was kept at every moment.
    pub vessel_breaches: Vec<VesselBreach>,
}

impl Plan {
    /// Number of steps taken (points minus the start).
    pub fn steps(&self) -> usize {
        self.points.len().saturating_sub(1)
    }
    /// Length of the guide polyline, Nm, when a guide was computed.
    pub fn guide_length_nm(&self) -> Option<f64> {
        self.guide
            .as_ref()
            .map(|g| g.windows(2).map(|w| w[0].distance(w[1])).sum())
    }
}

/// A moment where no admissible step kept the safety distance from a vessel: the planner
/// took the step that kept the largest distance (see [`crate::planner`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VesselBreach {
    /// Index into the scenario's vessels.
    pub vessel: usize,
    /// Start of the step, s.
    pub t_s: f64,
    /// The least distance between the ships over the step, Nm, centre to centre.
    pub distance_nm: f64,
    /// What was required: the safety distance plus the vessel's radius, Nm.
    pub required_nm: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stuck_reasons_read_as_before() {
        let at = Vec2::new(1.23456, -7.0);
        let cases = [
            (
                StuckReason::NoCourse {
                    at,
                    turn_limited: false,
                },
                "no course keeps the safety distance at (1.235, -7.000) Nm",
            ),
            (
                StuckReason::NoCourse {
                    at,
                    turn_limited: true,
                },
                "no course within the turn limit keeps the safety distance at (1.235, -7.000) Nm",
            ),
            (
                StuckReason::GuideStalled {
                    near: at,
                    turn_limited: false,
                },
                "stalled three times following the global guide near (1.235, -7.000) Nm: \
                 no admissible course makes progress along it",
            ),
            (
                StuckReason::GuideStalled {
                    near: at,
                    turn_limited: true,
                },
                "stalled three times following the global guide near (1.235, -7.000) Nm: \
                 the turn-rate limit may be too tight for the passage",
            ),
            (
                StuckReason::EscapesExhausted {
                    escapes: 12,
                    strategy: EscapeStrategy::WallFollow,
                },
                "still no progress after 12 escapes with strategy \"wall-follow\"",
            ),
            (
                StuckReason::EscapesExhausted {
                    escapes: 3,
                    strategy: EscapeStrategy::Random,
                },
                "still no progress after 3 escapes with strategy \"random\"",
            ),
            (
                StuckReason::NoEscape,
                "the potential field stalled in a local minimum and escape = \"none\" \
                 (a safe route exists)",
            ),
        ];
        for (reason, text) in cases {
            assert_eq!(reason.to_string(), text, "{reason:?}");
        }
    }

    #[test]
    fn unreachable_reasons_read_as_before() {
        let cases = [
            (
                UnreachableReason::InvalidClearance {
                    clearance_nm: f64::NAN,
                },
                "the clearance NaN Nm is not a finite number >= 0",
            ),
            (
                UnreachableReason::InvalidClearance { clearance_nm: -1.0 },
                "the clearance -1 Nm is not a finite number >= 0",
            ),
            (
                UnreachableReason::NonFiniteObstacle { index: 3 },
                "obstacles[3] has non-finite coordinates",
            ),
            (
                UnreachableReason::NonFiniteEnd {
                    end: Endpoint::Goal,
                    at: Vec2::new(f64::INFINITY, 2.5),
                },
                "the goal [inf, 2.5] is not finite",
            ),
            (
                UnreachableReason::EndTooClose {
                    end: Endpoint::Start,
                    at: Vec2::new(1.5, 0.0),
                    distance_nm: 0.5,
                    clearance_nm: 1.0,
                },
                "the start [1.5, 0] is 0.500 Nm from the nearest obstacle, closer than the \
                 clearance (1 Nm)",
            ),
            (
                UnreachableReason::Separated { clearance_nm: 0.5 },
                "start and goal are separated: the obstacles inflated by the clearance (0.5 Nm) \
                 form a closed barrier around one of them, and every gap in it is narrower than \
                 1 Nm",
            ),
            (
                UnreachableReason::NoGap {
                    clearance_nm: 1.0,
                    tolerance_nm: 4.2e-5,
                },
                "no safe path found: the obstacles leave no gap wider than 2 × clearance (2 Nm) \
                 by more than the guide's tolerance (about 4.2e-5 Nm)",
            ),
            (
                UnreachableReason::GoalCoveredByVessel {
                    vessel: 0,
                    safety_nm: 1.0,
                    radius_nm: 0.5,
                },
                "the goal lies within the safety distance (1 Nm) plus the radius (0.5 Nm) of \
                 vessels[0], which is not under way",
            ),
            (
                // Tiny numbers in exponent form, as a user would write them.
                UnreachableReason::GoalCoveredByVessel {
                    vessel: 2,
                    safety_nm: 1e-7,
                    radius_nm: 5e-8,
                },
                "the goal lies within the safety distance (1e-7 Nm) plus the radius (5e-8 Nm) of \
                 vessels[2], which is not under way",
            ),
            (UnreachableReason::NoGuide, "no guide"),
        ];
        for (reason, text) in cases {
            assert_eq!(reason.to_string(), text, "{reason:?}");
        }
    }

    #[test]
    fn a_proof_restated_for_the_safety_distance_names_it() {
        // The planner's narrowest guide works at a hair less than the safety distance.
        let mut r = UnreachableReason::Separated {
            clearance_nm: 0.998,
        };
        r.restate_clearance(1.0);
        assert_eq!(r, UnreachableReason::Separated { clearance_nm: 1.0 });
        assert!(r.to_string().contains("(1 Nm)") && r.to_string().ends_with("than 2 Nm"));
        let mut r = UnreachableReason::NoGap {
            clearance_nm: 0.998,
            tolerance_nm: 1e-4,
        };
        r.restate_clearance(1.0);
        assert_eq!(
            r,
            UnreachableReason::NoGap {
                clearance_nm: 1.0,
                tolerance_nm: 1e-4
            }
        );
        // Reasons that name no clearance are left alone.
        let mut r = UnreachableReason::NonFiniteObstacle { index: 1 };
        r.restate_clearance(1.0);
        assert_eq!(r, UnreachableReason::NonFiniteObstacle { index: 1 });
    }

    #[test]
    fn the_outcome_gives_its_reason_in_words() {
        let stuck = Outcome::Stuck {
            reason: StuckReason::NoEscape,
        };
        assert_eq!(stuck.status(), "stuck");
        assert_eq!(stuck.reason(), Some(StuckReason::NoEscape.to_string()));
        let unreachable = Outcome::Unreachable {
            reason: UnreachableReason::NoGuide,
        };
        assert_eq!(unreachable.reason().as_deref(), Some("no guide"));
        assert_eq!(Outcome::Reached.reason(), None);
        assert_eq!(Outcome::StepLimit.reason(), None);
    }
}
