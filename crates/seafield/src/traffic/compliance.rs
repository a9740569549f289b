//! How the own ship's route behaved towards each vessel, judged from the route itself
//! (not from what the planner intended): the encounter and own role when it first became
//! dangerous, the first alteration of course, the closest approach achieved, and whether
//! that complies with the collision regulations (rules 8 and 13–17).
//!
//! # How the route is read
//! [`evaluate`] knows nothing of the planner's intentions: it sees the points, the
//! scenario's vessels (constant course and speed) and the settings. Between consecutive
//! points own ship moves straight at constant velocity; after the last point nothing is
//! extrapolated. For each vessel:
//!
//! - **Closest approach**: the least centre-to-centre distance at every moment of the route
//!   ([`closest_on_step`] over each step), and when (the earliest such moment).
//! - **Onset**: the first point where [`assess`] finds the encounter dangerous with the
//!   required distance (safety distance + the vessel's radius), with own heading either
//!   the course she *arrived* on (the picture before anything is steered there) or the
//!   course of the step *leaving* it (what is steered from there; the last point has only
//!   the first). The arriving course is tried first and its picture wins when both are
//!   dangerous. The leaving course alone would miss the prompt reaction: a ship that
//!   alters at the very point where the danger appears, and so removes it on her new
//!   course, would show no encounter at all. The leaving course alone catches a turn
//!   *into* danger at the point it is made. The encounter, role and governing rule are
//!   those of the dangerous picture at the onset; being overtaken is governed by rule 17
//!   (stand-on), like crossing with the other to port. When only the leaving course is
//!   dangerous, the turn steered at the onset point caused the danger and is not counted
//!   as the alteration that answers it.
//! - **Alterations**: a step *turns* when its course differs from the previous step's by
//!   more than [`TURN_STEP_DEG`]. An alteration begins at the point before its first
//!   turning step and runs over the following steps that turn the same way, bridging at
//!   most one step at a time that turns by no more than [`TURN_STEP_DEG`] (a turn-limited
//!   ship turns a little every step, and rounding can leave a near-zero step in the middle;
//!   a ship without a limit turns in one step). Its size is the sum of its steps' turns.
//!   Turns for static obstacles count too: the judge cannot tell them apart.
//! - **End of the encounter**: the first point after the onset where, on the course she
//!   arrived on (before anything steered there), own ship is no longer closing (TCPA ≤ 0);
//!   or the end of the route. An alteration counts for the encounter only if it began
//!   before that point, so that the turn back to the route after passing is not taken for
//!   the avoiding action.
//!
//! # The checks
//! - Rule 8(d), every vessel: the least distance must not be below the required distance
//!   (by more than 1e-9 of it, rounding). One [`Breach::TooClose`] per stretch of time spent
//!   below it, at the moment the stretch began, with the stretch's least distance.
//! - Give-way (head-on, crossing with the other to starboard, overtaking): rule 16, some
//!   alteration before the encounter ended ([`Breach::NoAction`]), begun no later than the
//!   moment the stand-on ship may act alone ([`Breach::LateAction`]): on the straight lines
//!   of the onset's dangerous picture (what she would see if own ship did nothing) TCPA ≤
//!   [`ColregsConfig::stand_on_act_tcpa_s`] or range ≤
//!   [`ColregsConfig::stand_on_act_range_nm`]; rule 8(b), at least
//!   [`ColregsConfig::min_alteration_deg`] less [`SIZE_TOLERANCE_DEG`]
//!   ([`Breach::SmallAlteration`]); rules 14(a) and 15, to starboard
//!   ([`Breach::AlteredToPort`], not for overtaking, which may pass either side); rule 15,
//!   not crossing the other's track ahead of her between the onset and the closest
//!   approach ([`Breach::CrossedAhead`]).
//! - Stand-on (crossing with the other to port, being overtaken): rule 17(a)(i), no
//!   *significant* alteration (more than a third of
//!   [`ColregsConfig::min_alteration_deg`]: smaller ones are course keeping, not an action
//!   the other could read) before the rule 17(a)(ii) trigger, the first point from the
//!   onset where, on the course she arrived on, TCPA ≤
//!   [`ColregsConfig::stand_on_act_tcpa_s`] or range ≤
//!   [`ColregsConfig::stand_on_act_range_nm`], or where holding on a step longer would
//!   leave no alteration that keeps the other clear with a straight run clear of the
//!   coast (rule 17(b): beside a coast the moment comes sooner; the coast's test is the
//!   planner's, [`evaluate_in`]) ([`Breach::StandOnAlteredEarly`]); rule
//!   17(c), crossing only, the first significant alteration from the trigger to the end of
//!   the encounter not to port ([`Breach::AlteredToPort`]).
//!
//! Breaches are listed by the time they happened ([`Breach::NoAction`] at the end of the
//! encounter, alterations at their start); none is [`Compliance::Complied`], and a vessel
//! that was never dangerous nor too close is [`Compliance::NotApplicable`].
//!
//! # Units
//! Seconds since the start, Nm, degrees.

use super::colregs::{ColregsConfig, Encounter, Role, Rule, ShipState, assess};
use super::cpa::{Approach, Mover, closest_on_step, closest_to_route, cpa};
use crate::geometry::Vec2;
use crate::model::{Scenario, Vessel};
use crate::plan::TrajectoryPoint;
use crate::planner::TrafficParams;
use crate::units::{SECONDS_PER_HOUR, course_to_unit, turn_deg};

/// A step turns (takes part in an alteration) when its course differs from the previous
/// step's by more than this, degrees: below it is rounding and course keeping.
pub const TURN_STEP_DEG: f64 = 0.5;

/// An alteration is "readily apparent" (rule 8(b)) when it is at least
/// [`ColregsConfig::min_alteration_deg`] less this, degrees: one step's worth of the turn
/// detection's resolution.
pub const SIZE_TOLERANCE_DEG: f64 = 0.5;

/// The side of an alteration of course.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// To port (course decreasing).
    Port,
    /// To starboard (course increasing).
    Starboard,
}

impl Side {
    /// `port` or `starboard`, as in reports.
    pub fn name(self) -> &'static str {
        match self {
            Side::Port => "port",
            Side::Starboard => "starboard",
        }
    }
}

/// An alteration of course: consecutive steps turning the same way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alteration {
    /// When it began (the time of the point before its first turning step), s.
    pub t_s: f64,
    /// Which way.
    pub side: Side,
    /// The course change it adds up to, degrees (> 0).
    pub size_deg: f64,
}

/// One way the route did not keep the rules with one vessel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Breach {
    /// The route came closer than the safety distance plus the vessel's radius.
    TooClose {
        /// When, s.
        t_s: f64,
        /// Distance between the ships, Nm.
        distance_nm: f64,
        /// What was required, Nm.
        required_nm: f64,
    },
    /// Give-way (rule 16): no alteration while the encounter was dangerous.
    NoAction,
    /// Give-way (rule 16): the first alteration came after the time the stand-on ship may
    /// act alone (rule 17(a)(ii)'s trigger), s.
    LateAction {
        /// When the first alteration began, s.
        t_s: f64,
    },
    /// Rule 8(b): the first alteration was smaller than readily apparent.
    SmallAlteration {
        /// Its size, degrees.
        size_deg: f64,
        /// The least that counts as readily apparent, degrees.
        min_deg: f64,
    },
    /// Rule 14(a) / 15 / 17(c): altered to port where the rule says starboard (head-on,
    /// give-way crossing, stand-on acting for a crossing ship on the port side).
    AlteredToPort {
        /// When the alteration began, s.
        t_s: f64,
        /// Which rule it broke: [`Rule::HeadOn`] (14(a)), [`Rule::Crossing`] (15, give-way)
        /// or [`Rule::StandOn`] (17(c)). The breach alone must say it, so that
        /// [`Breach::describe`] can cite the rule without the encounter.
        rule: Rule,
        /// Whether, when the alteration began, some alteration to starboard (of the sizes
        /// the planner tries) would have kept every vessel at the safety distance, in open
        /// water: when none would, keeping clear came first, and the report says so.
        starboard_open: bool,
    },
    /// Rule 15: own ship crossed ahead of the ship she gave way to.
    CrossedAhead {
        /// When own ship crossed the other's track, s.
        t_s: f64,
    },
    /// Rule 17(a)(i): the stand-on ship altered before the other's inaction made it
    /// apparent that she must (rule 17(a)(ii)'s trigger).
    StandOnAlteredEarly {
        /// When, s.
        t_s: f64,
        /// The duty to another vessel the alteration answered, if any: the rules
        /// conflicted, and that one came first.
        conflict: Option<Conflict>,
    },
}

/// A duty to another vessel that an alteration answered while it broke a rule towards
/// this one: with several vessels the rules can conflict, and keeping clear comes first
/// (rule 2(b)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Conflict {
    /// Own ship was giving way to this vessel then (the alteration fell within that
    /// encounter, from its onset, or the start of the alteration that answered it, to its
    /// closest approach).
    GivingWayTo(usize),
    /// Own ship stood on for this vessel and the alteration was her action alone under
    /// rule 17(a)(ii)/(b), taken at that encounter's trigger (its first alteration, and
    /// not an early one).
    ActingAloneFor(usize),
}

/// Whether the behaviour towards one vessel complied with the rules.
#[derive(Clone, Debug, PartialEq)]
pub enum Compliance {
    /// The encounter never became dangerous: no rule applied.
    NotApplicable,
    /// Every rule that applied was kept.
    Complied,
    /// The rules that were not kept, first what broke first.
    Breached(Vec<Breach>),
}

/// The encounter with one vessel, from the route.
#[derive(Clone, Debug, PartialEq)]
pub struct EncounterReport {
    /// Index into the scenario's vessels.
    pub vessel: usize,
    /// The class when it first became dangerous ([`Encounter::Safe`] when it never did).
    pub encounter: Encounter,
    /// Own ship's role then.
    pub role: Option<Role>,
    /// The rule that governs own ship's conduct: 14 head-on, 15 crossing give-way / 17
    /// crossing stand-on, 13 overtaking / 17 being overtaken.
    pub rule: Option<Rule>,
    /// When it first became dangerous, s.
    pub dangerous_from_s: Option<f64>,
    /// The first alteration of course after that.
    pub first_alteration: Option<Alteration>,
    /// The least distance between the ships over the whole route (every moment, not only
    /// the points), Nm, centre to centre.
    pub dcpa_nm: f64,
    /// When it happened, s.
    pub tcpa_s: f64,
    /// Whether the rules were kept.
    pub compliance: Compliance,
}

impl Breach {
    /// The number of the rule broken: 8 (action to avoid collision: safe distance,
    /// readily apparent), 14, 15, 16 or 17.
    pub fn rule(&self) -> u8 {
        match self {
            Breach::TooClose { .. } | Breach::SmallAlteration { .. } => 8,
            Breach::NoAction | Breach::LateAction { .. } => 16,
            Breach::AlteredToPort { rule, .. } => rule.number(),
            Breach::CrossedAhead { .. } => 15,
            Breach::StandOnAlteredEarly { .. } => 17,
        }
    }

    /// The rule with its paragraph, as cited: `8(d)`, `8(b)`, `14(a)`, `15`, `16`,
    /// `17(a)(i)`, `17(c)`.
    pub fn citation(&self) -> &'static str {
        match self {
            Breach::TooClose { .. } => "8(d)",
            Breach::SmallAlteration { .. } => "8(b)",
            Breach::NoAction | Breach::LateAction { .. } => "16",
            Breach::AlteredToPort { rule, .. } => match rule {
                Rule::HeadOn => "14(a)",
                Rule::StandOn => "17(c)",
                _ => "15",
            },
            Breach::CrossedAhead { .. } => "15",
            Breach::StandOnAlteredEarly { .. } => "17(a)(i)",
        }
    }

    /// One line for a human: the rule and what the route did, e.g.
    /// `rule 14(a): altered to port at t=420 s`.
    pub fn describe(&self) -> String {
        let what = match *self {
            Breach::TooClose {
                t_s,
                distance_nm,
                required_nm,
            } => format!(
                "came within the required {required_nm:.3} Nm at t={t_s:.0} s \
                 (least {distance_nm:.3} Nm)"
            ),
            Breach::NoAction => "give-way vessel took no action".to_string(),
            Breach::LateAction { t_s } => {
                format!("first alteration at t={t_s:.0} s, after the stand-on vessel may act alone")
            }
            Breach::SmallAlteration { size_deg, min_deg } => format!(
                "alteration of {size_deg:.1}° is not readily apparent (at least {min_deg:.1}°)"
            ),
            Breach::AlteredToPort {
                t_s,
                starboard_open,
                ..
            } => {
                if starboard_open {
                    format!("altered to port at t={t_s:.0} s")
                } else {
                    format!(
                        "altered to port at t={t_s:.0} s (no alteration to starboard would have \
                         kept every vessel at the safety distance; keeping clear came first)"
                    )
                }
            }
            Breach::CrossedAhead { t_s } => {
                format!("crossed ahead of the stand-on vessel at t={t_s:.0} s")
            }
            Breach::StandOnAlteredEarly { t_s, conflict } => match conflict {
                None => format!(
                    "stand-on vessel altered course at t={t_s:.0} s, before she may act alone"
                ),
                Some(Conflict::GivingWayTo(j)) => format!(
                    "stand-on vessel altered course at t={t_s:.0} s, before she may act alone, \
                     to give way to vessels[{j}] (the rules conflict; keeping clear came first)"
                ),
                Some(Conflict::ActingAloneFor(j)) => format!(
                    "stand-on vessel altered course at t={t_s:.0} s, before she may act alone, \
                     acting alone for vessels[{j}] under rule 17(a)(ii) (the rules conflict; \
                     keeping clear came first)"
                ),
            },
        };
        format!("rule {}: {what}", self.citation())
    }
}

impl Breach {
    /// Whether the report explains the breach by a duty that came first: another
    /// vessel's rule ([`Conflict`]), or safety (no alteration to starboard would have
    /// kept every vessel at the safety distance).
    pub fn explained(&self) -> bool {
        match self {
            Breach::StandOnAlteredEarly { conflict, .. } => conflict.is_some(),
            Breach::AlteredToPort { starboard_open, .. } => !starboard_open,
            _ => false,
        }
    }
}

impl Compliance {
    /// True unless a rule was broken: [`Compliance::NotApplicable`] counts as complied.
    pub fn complied(&self) -> bool {
        !matches!(self, Compliance::Breached(_))
    }

    /// True when rules were broken and every breach is [`Breach::explained`]: the
    /// departures a conflict of rules or safety called for, and nothing else.
    pub fn explained(&self) -> bool {
        matches!(self, Compliance::Breached(list) if list.iter().all(Breach::explained))
    }

    /// `not_applicable`, `complied` or `breached`, as in reports.
    pub fn name(&self) -> &'static str {
        match self {
            Compliance::NotApplicable => "not_applicable",
            Compliance::Complied => "complied",
            Compliance::Breached(_) => "breached",
        }
    }
}

/// Judges the route `points` against each of `scenario.vessels`, in order, from the route
/// alone (see the module's documentation for what is checked and how).
///
/// Own speed is `scenario.ship.speed_kn`; `points[i].course_deg` is the course steered on
/// the way to point `i`. An empty route has no moments: every vessel is
/// [`Compliance::NotApplicable`] with an infinite `dcpa_nm` at `tcpa_s` 0.
///
/// # Units
/// As [`TrajectoryPoint`] and [`Scenario`]: seconds, Nm, degrees true, knots.
pub fn evaluate(points: &[TrajectoryPoint], scenario: &Scenario) -> Vec<EncounterReport> {
    evaluate_with(points, scenario, &TrafficParams::default())
}

/// [`evaluate`] reading danger and the stand-on look-ahead as a planner with these traffic
/// settings does (its `danger_margin`, `close_quarters`, `clear_margin` and alteration
/// sizes), so that the judge and the planner that sailed the route agree on when an
/// encounter began and when a stand-on ship had to act.
pub fn evaluate_with(
    points: &[TrajectoryPoint],
    scenario: &Scenario,
    traffic: &TrafficParams,
) -> Vec<EncounterReport> {
    let step_nm = scenario.ship.speed_kn * scenario.planner.time_step_s / SECONDS_PER_HOUR;
    let len = traffic.run_check_nm.max(step_nm);
    let safety = scenario.planner.safety_distance_nm;
    // Every obstacle, every time: this is for callers without the planner's index (the
    // planner passes its own test to [`evaluate_in`]).
    let coast = |p: Vec2, course_deg: f64| {
        let q = p + course_to_unit(course_deg) * len;
        scenario
            .obstacles
            .iter()
            .all(|o| o.segment_clearance_nm(p, q) >= safety)
    };
    evaluate_in(points, scenario, traffic, &coast)
}

/// [`evaluate_with`] with the coast's test given: `run_clear(p, course_deg)` says whether a
/// straight run from `p` on that course (of [`TrafficParams::run_check_nm`]) keeps the
/// safety distance from the static obstacles — the planner's own test of an alteration's
/// course. Rule 17(a)(ii)'s trigger weighs it: a stand-on ship beside a coast has fewer
/// alterations left, so the moment she must act (rule 17(b)) comes sooner there.
pub fn evaluate_in(
    points: &[TrajectoryPoint],
    scenario: &Scenario,
    traffic: &TrafficParams,
    run_clear: &dyn Fn(Vec2, f64) -> bool,
) -> Vec<EncounterReport> {
    let mut reports: Vec<EncounterReport> = scenario
        .vessels
        .iter()
        .enumerate()
        .map(|(k, v)| Judge::new(points, scenario, v, *traffic, run_clear).report(k))
        .collect();
    // A stand-on ship that altered early while she had to give way to another ship, or
    // acted alone for another she stood on for, kept one rule by breaking the other: say
    // which.
    let giving_way: Vec<(usize, f64, f64)> = reports
        .iter()
        .filter(|r| r.role == Some(Role::GiveWay))
        .filter_map(|r| {
            // From the onset, or from the alteration that answered it when that began at
            // the point before (an alteration starts at the point before its first turn).
            let from = r.dangerous_from_s?;
            let from = r.first_alteration.map_or(from, |a| a.t_s.min(from));
            Some((r.vessel, from, r.tcpa_s))
        })
        .collect();
    let acting_alone: Vec<(usize, f64)> = reports
        .iter()
        .filter(|r| r.role == Some(Role::StandOn))
        .filter(|r| match &r.compliance {
            Compliance::Breached(list) => !list
                .iter()
                .any(|b| matches!(b, Breach::StandOnAlteredEarly { .. })),
            _ => true,
        })
        .filter_map(|r| r.first_alteration.map(|a| (r.vessel, a.t_s)))
        .collect();
    for r in &mut reports {
        if let Compliance::Breached(list) = &mut r.compliance {
            for b in list.iter_mut() {
                if let Breach::StandOnAlteredEarly { t_s, conflict } = b {
                    let t = *t_s;
                    *conflict = giving_way
                        .iter()
                        .find(|&&(j, from, until)| j != r.vessel && from <= t && t <= until)
                        .map(|&(j, ..)| Conflict::GivingWayTo(j))
                        .or_else(|| {
                            acting_alone
                                .iter()
                                .find(|&&(j, at)| j != r.vessel && at == t)
                                .map(|&(j, _)| Conflict::ActingAloneFor(j))
                        });
                }
            }
        }
    }
    reports
}

/// One vessel against the route.
struct Judge<'a> {
    points: &'a [TrajectoryPoint],
    /// The rules as they apply to this ship ([`super::colregs::for_ship`]: the planner's
    /// own reading of rule 17(a)(ii) for a turn-limited ship).
    cfg: ColregsConfig,
    vessel: &'a Vessel,
    mover: Mover,
    speed_kn: f64,
    required_nm: f64,
    /// How own ship moves, for the rule 17(a)(ii) look-ahead.
    motion: super::manoeuvre::Motion,
    /// Every vessel of the scenario (the look-ahead weighs them all), and the safety
    /// distance, Nm.
    all: &'a [Vessel],
    safety_nm: f64,
    /// The planner's traffic settings the judge reads danger with.
    traffic: TrafficParams,
    /// Whether a straight run from a point on a course keeps clear of the coast
    /// ([`evaluate_in`]).
    run_clear: &'a dyn Fn(Vec2, f64) -> bool,
}

impl<'a> Judge<'a> {
    fn new(
        points: &'a [TrajectoryPoint],
        scenario: &'a Scenario,
        vessel: &'a Vessel,
        traffic: TrafficParams,
        run_clear: &'a dyn Fn(Vec2, f64) -> bool,
    ) -> Self {
        Judge {
            run_clear,
            points,
            cfg: super::colregs::for_ship(
                &scenario.colregs,
                scenario.ship.max_turn_rate_deg_per_min,
            ),
            vessel,
            mover: Mover::from_vessel(vessel),
            speed_kn: scenario.ship.speed_kn,
            required_nm: scenario.planner.safety_distance_nm + vessel.radius_nm,
            all: &scenario.vessels,
            traffic,
            safety_nm: scenario.planner.safety_distance_nm,
            motion: super::manoeuvre::Motion {
                speed_kn: scenario.ship.speed_kn,
                step_s: scenario.planner.time_step_s,
                max_turn_deg: scenario
                    .ship
                    .max_turn_rate_deg_per_min
                    .map(|r| r * scenario.planner.time_step_s / 60.0)
                    .filter(|&d| d < 180.0),
            },
        }
    }

    fn report(&self, k: usize) -> EncounterReport {
        let mut report = EncounterReport {
            vessel: k,
            encounter: Encounter::Safe,
            role: None,
            rule: None,
            dangerous_from_s: None,
            first_alteration: None,
            dcpa_nm: f64::INFINITY,
            tcpa_s: 0.0,
            compliance: Compliance::NotApplicable,
        };
        if self.points.is_empty() {
            return report;
        }
        let closest = self.closest_from(0);
        report.dcpa_nm = closest.distance_nm;
        report.tcpa_s = closest.time_s;
        let mut breaches: Vec<(f64, Breach)> = self
            .too_close()
            .into_iter()
            .map(|b| match b {
                Breach::TooClose { t_s, .. } => (t_s, b),
                _ => unreachable!("too_close gives TooClose only"),
            })
            .collect();
        let onset = (0..self.points.len()).find_map(|i| {
            let other = self.vessel_at(self.points[i].t_s);
            [(self.own_arriving(i), i), (self.own_leaving(i), i + 1)]
                .into_iter()
                .find_map(|(own, from)| {
                    // Danger as the planner reads it ([`crate::planner::TrafficParams`]):
                    // a little before the bare distance is at stake, and at close
                    // quarters whatever the TCPA. Judged more narrowly, a ship that acted
                    // at once would show no encounter at all.
                    let tp = self.traffic;
                    let near = (other.position - own.position).norm()
                        < self.required_nm * tp.close_quarters;
                    let cfg = ColregsConfig {
                        horizon_s: if near {
                            f64::INFINITY
                        } else {
                            self.cfg.horizon_s
                        },
                        ..self.cfg
                    };
                    let danger = self.required_nm * (1.0 + tp.danger_margin);
                    // The closest approach alone first: bearings only for a danger.
                    let c = cpa(&own.mover(), &other.mover());
                    if !(c.dcpa_nm < danger && c.tcpa_s > 0.0 && c.tcpa_s < cfg.horizon_s) {
                        return None;
                    }
                    let a = assess(&own, &other, danger, &cfg);
                    a.dangerous.then_some((i, a.encounter, own, from))
                })
        });
        if let Some((i, encounter, own, from)) = onset {
            // Found on the leaving course, the turn steered at the onset point made the
            // danger: it is not the answer to it, so alterations are looked for after it.
            let alterations = alterations_from(self.points, from);
            report.encounter = encounter;
            report.role = encounter.role();
            report.rule = governing_rule(encounter);
            report.dangerous_from_s = Some(self.points[i].t_s);
            report.first_alteration = alterations.first().copied();
            match encounter.role() {
                Some(Role::GiveWay) => {
                    self.give_way(i, &own, encounter, &alterations, &mut breaches)
                }
                Some(Role::StandOn) => self.stand_on(i, encounter, &alterations, &mut breaches),
                // Dangerous needs TCPA > 0, i.e. closing, which is never Safe.
                None => {}
            }
        }
        // Stable: breaches at the same moment keep the order they were checked in.
        breaches.sort_by(|a, b| a.0.total_cmp(&b.0));
        report.compliance = if !breaches.is_empty() {
            Compliance::Breached(breaches.into_iter().map(|(_, b)| b).collect())
        } else if onset.is_some() {
            Compliance::Complied
        } else {
            Compliance::NotApplicable
        };
        report
    }

    /// Rules 16, 8(b), 14(a) and 15 for a give-way ship whose danger began at point `i`.
    fn give_way(
        &self,
        i: usize,
        own: &ShipState,
        encounter: Encounter,
        alterations: &[Alteration],
        breaches: &mut Vec<(f64, Breach)>,
    ) {
        let end_s = self.encounter_end_s(i);
        match alterations.first().filter(|a| a.t_s < end_s) {
            None => breaches.push((end_s, Breach::NoAction)),
            Some(a) => {
                let trigger_s = self.give_way_deadline_s(i, own);
                if a.t_s > trigger_s + 1e-9 * trigger_s.abs().max(1.0) {
                    breaches.push((a.t_s, Breach::LateAction { t_s: a.t_s }));
                }
                if a.size_deg < self.cfg.min_alteration_deg - SIZE_TOLERANCE_DEG {
                    breaches.push((
                        a.t_s,
                        Breach::SmallAlteration {
                            size_deg: a.size_deg,
                            min_deg: self.cfg.min_alteration_deg,
                        },
                    ));
                }
                let rule = match encounter {
                    Encounter::HeadOn => Some(Rule::HeadOn),
                    Encounter::CrossingGiveWay => Some(Rule::Crossing),
                    _ => None,
                };
                if let (Some(rule), Side::Port) = (rule, a.side) {
                    let starboard_open = self.starboard_open(a.t_s);
                    breaches.push((
                        a.t_s,
                        Breach::AlteredToPort {
                            t_s: a.t_s,
                            rule,
                            starboard_open,
                        },
                    ));
                }
            }
        }
        if encounter == Encounter::CrossingGiveWay {
            let until_s = self.closest_from(i).time_s;
            if let Some(t_s) = self.crossed_ahead_s(i, until_s) {
                breaches.push((t_s, Breach::CrossedAhead { t_s }));
            }
        }
    }

    /// Rules 17(a)(i) and 17(c) for a stand-on ship whose danger began at point `i`.
    fn stand_on(
        &self,
        i: usize,
        encounter: Encounter,
        alterations: &[Alteration],
        breaches: &mut Vec<(f64, Breach)>,
    ) {
        let sides = match encounter {
            Encounter::CrossingStandOn => super::manoeuvre::Sides::Starboard,
            _ => super::manoeuvre::Sides::Either,
        };
        let trigger_s = self.stand_on_trigger_s(i, sides);
        let end_s = self.encounter_end_s(i);
        let least = self.cfg.min_alteration_deg / 3.0;
        let mut significant = alterations.iter().filter(|a| a.size_deg > least);
        if let Some(a) = significant.clone().find(|a| a.t_s < trigger_s) {
            breaches.push((
                a.t_s,
                Breach::StandOnAlteredEarly {
                    t_s: a.t_s,
                    conflict: None,
                },
            ));
        }
        if encounter == Encounter::CrossingStandOn
            && let Some(a) = significant.find(|a| a.t_s >= trigger_s && a.t_s < end_s)
            && a.side == Side::Port
        {
            let b = Breach::AlteredToPort {
                t_s: a.t_s,
                rule: Rule::StandOn,
                starboard_open: self.starboard_open(a.t_s),
            };
            breaches.push((a.t_s, b));
        }
    }

    /// Own ship at point `i`, heading the course steered from there.
    fn own_leaving(&self, i: usize) -> ShipState {
        let course_deg = self.points.get(i + 1).unwrap_or(&self.points[i]).course_deg;
        self.own_on(i, course_deg)
    }

    /// Whether own ship, at the point of the route at `t_s` on the course she arrived on,
    /// had an alteration to starboard (from the readily apparent size to the planner's
    /// largest, in its look-ahead's increments) that would have kept every vessel at the
    /// safety distance within the horizon, in open water.
    fn starboard_open(&self, t_s: f64) -> bool {
        let Some(i) = self.points.iter().position(|p| p.t_s >= t_s) else {
            return true;
        };
        let own = self.own_arriving(i);
        let bare: Vec<(Mover, f64)> = self
            .everyone_at(self.points[i].t_s)
            .into_iter()
            .zip(self.all)
            .map(|((m, _), v)| (m, self.safety_nm + v.radius_nm))
            .collect();
        let super::manoeuvre::Alterations {
            min_deg: min,
            max_deg: max,
            increment_deg: increment,
            ..
        } = self.traffic.alterations(
            self.cfg.min_alteration_deg,
            super::manoeuvre::Sides::Starboard,
        );
        let mut d = min;
        while d <= max + 1e-9 {
            let c = crate::units::normalize_course_deg(own.course_deg + d);
            let clear = bare.iter().all(|(m, required)| {
                super::manoeuvre::keeps_clear(
                    own.position,
                    own.course_deg,
                    c,
                    &self.motion,
                    m,
                    self.cfg.horizon_s,
                    *required,
                )
            });
            if clear {
                return true;
            }
            d += increment.max(1e-3);
        }
        false
    }

    /// Own ship at point `i`, heading the course she arrived on.
    fn own_arriving(&self, i: usize) -> ShipState {
        self.own_on(i, self.points[i].course_deg)
    }

    fn own_on(&self, i: usize, course_deg: f64) -> ShipState {
        ShipState {
            position: self.points[i].position,
            course_deg,
            speed_kn: self.speed_kn,
        }
    }

    fn vessel_at(&self, t_s: f64) -> ShipState {
        ShipState {
            position: self.mover.at(t_s),
            course_deg: self.vessel.course_deg,
            speed_kn: self.vessel.speed_kn,
        }
    }

    /// Every vessel of the scenario as of `t_s`, with the planner's clear distance from it:
    /// a stand-on ship must act when no alteration would keep all of them clear.
    fn everyone_at(&self, t_s: f64) -> Vec<(Mover, f64)> {
        let tp = &self.traffic;
        self.all
            .iter()
            .map(|v| {
                let m = Mover::from_vessel(v);
                let moved = Mover {
                    position: m.at(t_s),
                    velocity_kn: m.velocity_kn,
                };
                (
                    moved,
                    (self.safety_nm + v.radius_nm) * (1.0 + tp.clear_margin),
                )
            })
            .collect()
    }

    /// The vessel's straight line with its clock restarted at `t_s`.
    fn vessel_mover_at(&self, t_s: f64) -> Mover {
        Mover {
            position: self.mover.at(t_s),
            velocity_kn: self.mover.velocity_kn,
        }
    }

    /// The least distance from point `from` to the end of the route, and when (the
    /// earliest moment of it).
    fn closest_from(&self, from: usize) -> Approach {
        closest_to_route(&self.points[from..], &self.mover).expect("from is a point of the route")
    }

    /// One [`Breach::TooClose`] per stretch of time below the required distance.
    fn too_close(&self) -> Vec<Breach> {
        let req = self.required_nm;
        let limit = req - 1e-9 * req;
        let mut out = Vec::new();
        // (start of the stretch, least distance in it)
        let mut stretch: Option<(f64, f64)> = None;
        let mut close = |stretch: &mut Option<(f64, f64)>| {
            if let Some((t_s, distance_nm)) = stretch.take() {
                out.push(Breach::TooClose {
                    t_s,
                    distance_nm,
                    required_nm: req,
                });
            }
        };
        let p0 = &self.points[0];
        let d0 = p0.position.distance(self.mover.at(p0.t_s));
        if d0 < limit {
            stretch = Some((p0.t_s, d0));
        }
        for w in self.points.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let m = closest_on_step(a.position, b.position, a.t_s, b.t_s, &self.mover);
            if m.distance_nm < limit {
                match &mut stretch {
                    Some((_, least)) => *least = least.min(m.distance_nm),
                    None => {
                        // Below the limit inside the step but not at its start: the
                        // distance falls through the limit once (it is convex in t).
                        let (r, rel_w) = self.relative_on_step(a, b);
                        let tau = first_within(r, rel_w, limit).unwrap_or(0.0);
                        let t_s = (a.t_s + tau).min(m.time_s);
                        stretch = Some((t_s, m.distance_nm));
                    }
                }
            }
            let d_end = b.position.distance(self.mover.at(b.t_s));
            if d_end >= limit {
                close(&mut stretch);
            }
        }
        close(&mut stretch);
        out
    }

    /// The vessel relative to own ship at the start of the step `a → b`, and its relative
    /// velocity over the step, Nm and Nm/s.
    fn relative_on_step(&self, a: &TrajectoryPoint, b: &TrajectoryPoint) -> (Vec2, Vec2) {
        let r = self.mover.at(a.t_s) - a.position;
        let duration = b.t_s - a.t_s;
        let own_w = if duration > 0.0 {
            (b.position - a.position) * (1.0 / duration)
        } else {
            Vec2::ZERO
        };
        (r, self.mover.velocity_kn * (1.0 / SECONDS_PER_HOUR) - own_w)
    }

    /// The first point after the onset `i` where own ship, on the course she arrived on,
    /// is no longer closing; the end of the route when there is none.
    fn encounter_end_s(&self, i: usize) -> f64 {
        let n = self.points.len();
        (i + 1..n)
            .find(|&j| {
                let other = self.vessel_mover_at(self.points[j].t_s);
                cpa(&self.own_arriving(j).mover(), &other).tcpa_s <= 0.0
            })
            .map_or(self.points[n - 1].t_s, |j| self.points[j].t_s)
    }

    /// The moment the stand-on ship may act alone had own ship kept the course `own` found
    /// dangerous at the onset `i`: on the onset's straight lines, TCPA ≤ the rule 17 time
    /// or range ≤ the rule 17 range.
    fn give_way_deadline_s(&self, i: usize, own: &ShipState) -> f64 {
        let t0 = self.points[i].t_s;
        let own = own.mover();
        let other = self.vessel_mover_at(t0);
        let by_time = cpa(&own, &other).tcpa_s - self.cfg.stand_on_act_tcpa_s;
        let r = other.position - own.position;
        let w = (other.velocity_kn - own.velocity_kn) * (1.0 / SECONDS_PER_HOUR);
        let by_range = first_within(r, w, self.cfg.stand_on_act_range_nm);
        t0 + by_range.map_or(by_time, |t| t.min(by_time)).max(0.0)
    }

    /// Rule 17(a)(ii)'s trigger: the first point from the onset `i` where, on the course she
    /// arrived on, TCPA ≤ the rule 17 time or range ≤ the rule 17 range (opening ships,
    /// TCPA ≤ 0, included: the encounter is over), or where holding course one more step
    /// would leave her no alteration to the `sides` she may then take (starboard only for
    /// a crossing ship on the port side, rule 17(c)) that keeps the other at the planner's
    /// clear distance and whose straight run keeps clear of the coast
    /// ([`super::manoeuvre::can_wait_a_step`]: it is then apparent that she
    /// must act); infinite when there is none.
    fn stand_on_trigger_s(&self, i: usize, sides: super::manoeuvre::Sides) -> f64 {
        let tp = self.traffic;
        (i..self.points.len())
            .find(|&j| {
                let p = &self.points[j];
                let other = self.vessel_mover_at(p.t_s);
                let own = self.own_arriving(j);
                let c = cpa(&own.mover(), &other);
                c.tcpa_s <= self.cfg.stand_on_act_tcpa_s
                    || p.position.distance(other.position) <= self.cfg.stand_on_act_range_nm
                    || !super::manoeuvre::can_wait_a_step(
                        p.position,
                        own.course_deg,
                        &self.motion,
                        &self.everyone_at(p.t_s),
                        self.cfg.horizon_s,
                        tp.alterations(self.cfg.min_alteration_deg, sides),
                        // The alterations the coast leaves open, as the planner weighs
                        // them: beside a coast she must act sooner.
                        |c| (self.run_clear)(p.position, c),
                    )
            })
            .map_or(f64::INFINITY, |j| self.points[j].t_s)
    }

    /// The first moment from point `from` up to `until_s` at which own ship crosses the
    /// vessel's track line ahead of her. The side of the line, `cross(d, own − vessel)`
    /// with `d` the vessel's direction, is linear in time over a step (the vessel moves
    /// along `d`), so the crossing is where it changes sign, in closed form.
    fn crossed_ahead_s(&self, from: usize, until_s: f64) -> Option<f64> {
        let d = course_to_unit(self.vessel.course_deg);
        let side = |p: &TrajectoryPoint| d.cross(p.position - self.mover.at(p.t_s));
        for w in self.points[from..].windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if a.t_s > until_s {
                break;
            }
            let (s0, s1) = (side(a), side(b));
            if !((s0 < 0.0 && s1 >= 0.0) || (s0 > 0.0 && s1 <= 0.0)) {
                continue;
            }
            let f = s0 / (s0 - s1);
            let t_s = a.t_s + f * (b.t_s - a.t_s);
            if t_s > until_s {
                break;
            }
            let own = a.position + (b.position - a.position) * f;
            if d.dot(own - self.mover.at(t_s)) > 0.0 {
                return Some(t_s);
            }
        }
        None
    }
}

/// The rule that governs own ship's conduct in `encounter`: 14 head-on, 15 crossing
/// give-way, 13 overtaking; 17 for both stand-on cases (crossing with the other to port and
/// being overtaken), since rule 17 is what tells her what to do.
fn governing_rule(encounter: Encounter) -> Option<Rule> {
    match encounter {
        Encounter::Safe => None,
        Encounter::HeadOn => Some(Rule::HeadOn),
        Encounter::CrossingGiveWay => Some(Rule::Crossing),
        Encounter::CrossingStandOn | Encounter::BeingOvertaken => Some(Rule::StandOn),
        Encounter::Overtaking => Some(Rule::Overtaking),
    }
}

/// The first τ ≥ 0 at which `|r + w·τ| ≤ radius`, if any (the smaller root of the
/// quadratic, in the form that does not cancel).
fn first_within(r: Vec2, w: Vec2, radius: f64) -> Option<f64> {
    let c = r.norm_2() - radius * radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let a = w.norm_2();
    let b = r.dot(w);
    let disc = b * b - a * c;
    if a == 0.0 || b >= 0.0 || disc < 0.0 {
        return None;
    }
    Some(c / (-b + disc.sqrt()))
}

/// Every alteration of course from point `from` on (see the module's documentation).
fn alterations_from(points: &[TrajectoryPoint], from: usize) -> Vec<Alteration> {
    let n = points.len();
    let turn = |j: usize| turn_deg(points[j - 1].course_deg, points[j].course_deg);
    let mut out = Vec::new();
    let mut j = from + 1;
    while j < n {
        let first = turn(j);
        if first.abs() <= TURN_STEP_DEG {
            j += 1;
            continue;
        }
        let sign = first.signum();
        let mut start = j;
        let mut sum = first;
        // A turn already under way when the search starts (a turn-limited ship turning for
        // another ship, or a danger seen a little earlier than here) is one alteration.
        if out.is_empty() && start == from + 1 {
            while start > 1 && turn(start - 1) * sign > TURN_STEP_DEG {
                start -= 1;
                sum += turn(start);
            }
        }
        j += 1;
        loop {
            if j < n && turn(j) * sign > TURN_STEP_DEG {
                sum += turn(j);
                j += 1;
            } else if j + 1 < n
                && turn(j).abs() <= TURN_STEP_DEG
                && turn(j + 1) * sign > TURN_STEP_DEG
            {
                sum += turn(j) + turn(j + 1);
                j += 2;
            } else {
                break;
            }
        }
        out.push(Alteration {
            t_s: points[start - 1].t_s,
            side: if sign > 0.0 {
                Side::Starboard
            } else {
                Side::Port
            },
            size_deg: sum.abs(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Goal, PlannerConfig, Ship};
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngSeed};

    /// Points every 30 s.
    const DT: f64 = 30.0;
    /// Own speed, knots: 1/12 Nm a step.
    const SPEED: f64 = 10.0;
    /// Safety distance 1 Nm (the default) + vessel radius 0.1 Nm.
    const REQUIRED: f64 = 1.1;

    fn scenario(vessels: Vec<Vessel>) -> Scenario {
        Scenario {
            name: None,
            ship: Ship {
                position: Vec2::ZERO,
                course_deg: 0.0,
                speed_kn: SPEED,
                max_turn_rate_deg_per_min: None,
            },
            goal: Goal {
                position: Vec2::new(0.0, 30.0),
                radius_nm: 0.2,
            },
            obstacles: vec![],
            vessels,
            colregs: Default::default(),
            planner: PlannerConfig::default(),
        }
    }

    fn vessel(x: f64, y: f64, course_deg: f64, speed_kn: f64) -> Vessel {
        Vessel {
            position: Vec2::new(x, y),
            course_deg,
            speed_kn,
            radius_nm: 0.1,
        }
    }

    /// A route from the origin: `courses[0]` is the initial course, `courses[k]` the course
    /// of step k (steered from point k − 1), at [`SPEED`] every [`DT`].
    fn route(courses: &[f64]) -> Vec<TrajectoryPoint> {
        let mut p = Vec2::ZERO;
        let mut out = vec![TrajectoryPoint {
            t_s: 0.0,
            position: p,
            course_deg: courses[0],
        }];
        for (k, &c) in courses.iter().enumerate().skip(1) {
            p += course_to_unit(c) * (SPEED * DT / 3600.0);
            out.push(TrajectoryPoint {
                t_s: k as f64 * DT,
                position: p,
                course_deg: c,
            });
        }
        out
    }

    /// On `c0` from the start, steering `c1` from the point at `turn_s`, until `end_s`.
    fn turned(c0: f64, turn_s: f64, c1: f64, end_s: f64) -> Vec<TrajectoryPoint> {
        let n = (end_s / DT).round() as usize;
        let courses: Vec<f64> = (0..=n)
            .map(|k| {
                if k >= 1 && (k - 1) as f64 * DT >= turn_s {
                    c1
                } else {
                    c0
                }
            })
            .collect();
        route(&courses)
    }

    fn one(points: &[TrajectoryPoint], v: Vessel) -> EncounterReport {
        let mut r = evaluate(points, &scenario(vec![v]));
        assert_eq!(r.len(), 1);
        r.remove(0)
    }

    #[test]
    fn a_port_turn_with_no_way_to_starboard_says_keeping_clear_came_first() {
        // Crossing from starboard, 1.25 Nm on the beam, converging on 330° at own speed:
        // every alteration to starboard of 30°-150° passes within the required 1.1 Nm
        // (30°: onto its line, 0 Nm; 120°: 0.88 Nm; 150°: 1.08 Nm, by hand), so the
        // turn away to port at once is what keeps clear.
        let v = vessel(1.25, 0.0, 330.0, SPEED);
        let r = one(&turned(0.0, 0.0, 315.0, 2400.0), v);
        assert_eq!(r.encounter, Encounter::CrossingGiveWay);
        let b = breaches(&r);
        assert_eq!(
            b,
            vec![Breach::AlteredToPort {
                t_s: 0.0,
                rule: Rule::Crossing,
                starboard_open: false,
            }],
            "{b:?}"
        );
        // The same vessel 3 Nm off: a turn to starboard would have kept clear.
        let far = vessel(3.0, 0.5, 330.0, SPEED);
        let b = breaches(&one(&turned(0.0, 0.0, 315.0, 2400.0), far));
        assert!(
            b.iter().any(|b| matches!(
                b,
                Breach::AlteredToPort {
                    starboard_open: true,
                    ..
                }
            )),
            "{b:?}"
        );
    }

    fn breaches(r: &EncounterReport) -> Vec<Breach> {
        match &r.compliance {
            Compliance::Breached(b) => b.clone(),
            _ => vec![],
        }
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    // Head-on: the other 0.3 Nm east of own track, 8.05 Nm north, southbound at 10 kn.
    // TCPA at t = 0 is 8.05 Nm / 20 kn = 1449 s, so TCPA < 1200 s (dangerous) from t > 249 s:
    // the first point is t = 270 s. The stand-on ship may act once TCPA ≤ 360 s
    // (t = 1089 s) or range ≤ 2 Nm (t ≈ 1093 s): the deadline is 1089 s.
    fn head_on_vessel() -> Vessel {
        vessel(0.3, 8.05, 180.0, 10.0)
    }

    #[test]
    fn head_on_timely_starboard_turn_complies() {
        let r = one(&turned(0.0, 300.0, 35.0, 1800.0), head_on_vessel());
        assert_eq!(r.vessel, 0);
        assert_eq!(r.encounter, Encounter::HeadOn);
        assert_eq!(r.role, Some(Role::GiveWay));
        assert_eq!(r.rule, Some(Rule::HeadOn));
        assert_eq!(r.dangerous_from_s, Some(270.0));
        let a = r.first_alteration.unwrap();
        assert_eq!(a.t_s, 300.0);
        assert_eq!(a.side, Side::Starboard);
        assert!(close(a.size_deg, 35.0, 1e-9), "{a:?}");
        assert_eq!(r.compliance, Compliance::Complied);
        assert!(r.compliance.complied());
        assert_eq!(r.compliance.name(), "complied");
        // After the turn both go straight: from (0, 5/6) at 300 s, relative position
        // (0.3, 6.3833), relative velocity (−10 sin 35°, −10 − 10 cos 35°) kn:
        // DCPA = 1.63339 Nm (sampled independently: 1.633390).
        assert!(close(r.dcpa_nm, 1.633390, 2e-6), "{}", r.dcpa_nm);
        assert!(close(r.tcpa_s, 1466.0, 1.0), "{}", r.tcpa_s);
    }

    #[test]
    fn prompt_reaction_at_the_onset_point_counts() {
        // Turning at 270 s, the very point where the danger appears on the course she
        // arrived on: on her new course it is not dangerous there, yet it is her answer.
        let r = one(&turned(0.0, 270.0, 35.0, 1800.0), head_on_vessel());
        assert_eq!(r.encounter, Encounter::HeadOn);
        assert_eq!(r.dangerous_from_s, Some(270.0));
        assert_eq!(r.first_alteration.map(|a| a.t_s), Some(270.0));
        assert_eq!(r.compliance, Compliance::Complied);
    }

    #[test]
    fn a_turn_into_danger_is_not_the_answer_to_it() {
        // Eastbound for 300 s to (5/6, 0), then north: the other, southbound 0.3 Nm east of
        // the new track, is dangerous only on the course steered from 300 s (TCPA 1110 s,
        // DCPA 0.3 Nm); on the eastbound course DCPA is 4.15 Nm. The 90° port turn that made
        // the head-on is not an alteration to port in it: none follows, so no action.
        let v = vessel(5.0 / 6.0 + 0.3, 7.0, 180.0, 10.0);
        let r = one(&turned(90.0, 300.0, 0.0, 1800.0), v);
        assert_eq!(r.encounter, Encounter::HeadOn);
        assert_eq!(r.dangerous_from_s, Some(300.0));
        assert_eq!(r.first_alteration, None);
        let b = breaches(&r);
        assert!(matches!(b[0], Breach::TooClose { .. }), "{b:?}");
        assert_eq!(b[1..], [Breach::NoAction]);
    }

    #[test]
    fn head_on_port_turn_breaks_rule_14() {
        let r = one(&turned(0.0, 300.0, -35.0, 1800.0), head_on_vessel());
        assert_eq!(r.encounter, Encounter::HeadOn);
        let a = r.first_alteration.unwrap();
        assert_eq!((a.t_s, a.side), (300.0, Side::Port));
        assert!(close(a.size_deg, 35.0, 1e-9));
        let want = Breach::AlteredToPort {
            t_s: 300.0,
            rule: Rule::HeadOn,
            starboard_open: true,
        };
        assert_eq!(breaches(&r), vec![want]);
        assert_eq!(want.rule(), 14);
        assert_eq!(want.describe(), "rule 14(a): altered to port at t=300 s");
        assert!(!r.compliance.complied());
        assert_eq!(r.compliance.name(), "breached");
        assert!(close(r.dcpa_nm, 2.205620, 2e-6), "{}", r.dcpa_nm);
    }

    #[test]
    fn head_on_without_action_is_too_close_and_no_action() {
        let r = one(&turned(0.0, 0.0, 0.0, 1800.0), head_on_vessel());
        assert_eq!(r.encounter, Encounter::HeadOn);
        assert_eq!(r.first_alteration, None);
        // They pass 0.3 Nm apart at 8.05 / 20 h = 1449 s.
        assert!(close(r.dcpa_nm, 0.3, 1e-12), "{}", r.dcpa_nm);
        assert!(close(r.tcpa_s, 1449.0, 1e-6), "{}", r.tcpa_s);
        let b = breaches(&r);
        assert_eq!(b.len(), 2, "{b:?}");
        // Below 1.1 Nm once the along-track gap is √(1.1² − 0.3²) = 1.058301 Nm:
        // t = (8.05 − 1.058301) · 180 = 1258.506 s.
        match b[0] {
            Breach::TooClose {
                t_s,
                distance_nm,
                required_nm,
            } => {
                assert!(close(t_s, 1258.5058, 1e-3), "{t_s}");
                assert!(close(distance_nm, 0.3, 1e-12));
                assert!(close(required_nm, REQUIRED, 1e-12));
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(b[1], Breach::NoAction);
        assert_eq!(b[0].rule(), 8);
        assert_eq!(
            b[0].describe(),
            "rule 8(d): came within the required 1.100 Nm at t=1259 s (least 0.300 Nm)"
        );
        assert_eq!(b[1].describe(), "rule 16: give-way vessel took no action");
    }

    #[test]
    fn head_on_late_and_small_alterations() {
        // 35° at 1110 s: after the 1089 s deadline.
        let r = one(&turned(0.0, 1110.0, 35.0, 1800.0), head_on_vessel());
        let b = breaches(&r);
        assert_eq!(b[0], Breach::LateAction { t_s: 1110.0 }, "{b:?}");
        assert!(matches!(b[1], Breach::TooClose { .. }), "{b:?}");
        assert_eq!(b.len(), 2);
        // 1080 s is still in time.
        let r = one(&turned(0.0, 1080.0, 35.0, 1800.0), head_on_vessel());
        assert!(
            !breaches(&r)
                .iter()
                .any(|b| matches!(b, Breach::LateAction { .. }))
        );
        // 10° at 300 s: not readily apparent, and not enough.
        let r = one(&turned(0.0, 300.0, 10.0, 1800.0), head_on_vessel());
        let b = breaches(&r);
        match b[0] {
            Breach::SmallAlteration { size_deg, min_deg } => {
                assert!(close(size_deg, 10.0, 1e-9));
                assert_eq!(min_deg, 30.0);
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(b[1], Breach::TooClose { .. }), "{b:?}");
        // 29.6° is within the 0.5° tolerance of 30°.
        let r = one(&turned(0.0, 300.0, 29.6, 1800.0), head_on_vessel());
        assert!(
            !breaches(&r)
                .iter()
                .any(|b| matches!(b, Breach::SmallAlteration { .. })),
            "{r:?}"
        );
    }

    // Crossing: the other 4.1 Nm east and north, westbound at 10 kn, on collision course
    // with own ship at (0, 4.1) at t = 1476 s; dangerous from t > 276 s, the point 300 s.
    fn crossing_from_starboard() -> Vessel {
        vessel(4.1, 4.1, 270.0, 10.0)
    }

    #[test]
    fn crossing_give_way_turning_to_starboard_passes_astern_and_complies() {
        let points = turned(0.0, 300.0, 60.0, 3000.0);
        let r = one(&points, crossing_from_starboard());
        assert_eq!(r.encounter, Encounter::CrossingGiveWay);
        assert_eq!(r.role, Some(Role::GiveWay));
        assert_eq!(r.rule, Some(Rule::Crossing));
        assert_eq!(r.dangerous_from_s, Some(300.0));
        let a = r.first_alteration.unwrap();
        assert_eq!((a.t_s, a.side), (300.0, Side::Starboard));
        assert!(close(a.size_deg, 60.0, 1e-9));
        assert_eq!(r.compliance, Compliance::Complied, "{r:?}");
        // From (0, 5/6) at 300 s on 060°: DCPA 2.309882 Nm (sampled).
        assert!(close(r.dcpa_nm, 2.309882, 2e-6), "{}", r.dcpa_nm);
        // She does cross the other's track (y = 4.1) within the route, at 2652 s, but
        // astern: 5.66 Nm east of the westbound vessel at −3.27.
        let s = scenario(vec![crossing_from_starboard()]);
        let open = |_: Vec2, _: f64| true;
        let j = Judge::new(&points, &s, &s.vessels[0], TrafficParams::default(), &open);
        assert_eq!(j.crossed_ahead_s(0, f64::INFINITY), None);
        assert!(points.last().unwrap().position.y > 4.1);
    }

    #[test]
    fn crossing_ahead_is_a_breach_of_rule_15() {
        // The other's track 3.6 Nm north: straight on, own ship crosses it at 1296 s,
        // 0.5 Nm ahead of the vessel (at x = 4.1 − 1296/360 = 0.5); DCPA 0.5/√2.
        let v = vessel(4.1, 3.6, 270.0, 10.0);
        let r = one(&turned(0.0, 0.0, 0.0, 2400.0), v.clone());
        assert_eq!(r.encounter, Encounter::CrossingGiveWay);
        assert_eq!(r.dangerous_from_s, Some(210.0), "TCPA at t = 0 is 1386 s");
        assert!(close(r.dcpa_nm, 0.5 / 2f64.sqrt(), 1e-9), "{}", r.dcpa_nm);
        assert!(close(r.tcpa_s, 1386.0, 1e-6), "{}", r.tcpa_s);
        let b = breaches(&r);
        assert_eq!(b.len(), 3, "{b:?}");
        assert!(matches!(b[0], Breach::TooClose { .. }));
        match b[1] {
            Breach::CrossedAhead { t_s } => assert!(close(t_s, 1296.0, 1e-6), "{t_s}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(b[2], Breach::NoAction);
        // Turning 40° to port at the onset keeps her clear (1.91 Nm) but she crosses the
        // track at 1627.67 s, 2.11 Nm ahead of the vessel, before the CPA (≈ 2007 s).
        let r = one(&turned(0.0, 210.0, 320.0, 2400.0), v);
        assert!(close(r.dcpa_nm, 1.912284, 2e-6), "{}", r.dcpa_nm);
        let b = breaches(&r);
        assert_eq!(
            b[0],
            Breach::AlteredToPort {
                t_s: 210.0,
                rule: Rule::Crossing,
                starboard_open: true,
            }
        );
        match b[1] {
            Breach::CrossedAhead { t_s } => assert!(close(t_s, 1627.6723, 1e-3), "{t_s}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(b.len(), 2, "{b:?}");
        assert_eq!(
            b[1].describe(),
            "rule 15: crossed ahead of the stand-on vessel at t=1628 s"
        );
    }

    // Stand-on crossing: the other 4.1 Nm west and north, eastbound at 10 kn, collision at
    // (0, 4.1) at 1476 s; dangerous from 300 s. Rule 17(a)(ii)'s trigger: range
    // √2 · (4.1 − t/360) ≤ 2 from t ≥ 966.9 s, so the point 990 s (TCPA there 486 s).
    fn crossing_from_port() -> Vessel {
        vessel(-4.1, 4.1, 90.0, 10.0)
    }

    #[test]
    fn stand_on_keeping_course_until_the_trigger_then_starboard_complies() {
        let r = one(&turned(0.0, 990.0, 90.0, 2400.0), crossing_from_port());
        assert_eq!(r.encounter, Encounter::CrossingStandOn);
        assert_eq!(r.role, Some(Role::StandOn));
        assert_eq!(r.rule, Some(Rule::StandOn));
        assert_eq!(r.dangerous_from_s, Some(300.0));
        let a = r.first_alteration.unwrap();
        assert_eq!((a.t_s, a.side), (990.0, Side::Starboard));
        assert!(close(a.size_deg, 90.0, 1e-9));
        assert_eq!(r.compliance, Compliance::Complied, "{r:?}");
        // Then both go east at 10 kn, 1.35 Nm apart each way.
        assert!(close(r.dcpa_nm, 1.35 * 2f64.sqrt(), 1e-9), "{}", r.dcpa_nm);
        let s = scenario(vec![crossing_from_port()]);
        let points = turned(0.0, 990.0, 90.0, 2400.0);
        let open = |_: Vec2, _: f64| true;
        let j = Judge::new(&points, &s, &s.vessels[0], TrafficParams::default(), &open);
        assert_eq!(
            j.stand_on_trigger_s(10, super::super::manoeuvre::Sides::Starboard),
            990.0
        );
    }

    #[test]
    fn stand_on_that_never_acts_is_only_too_close() {
        let r = one(&turned(0.0, 0.0, 0.0, 2400.0), crossing_from_port());
        let b = breaches(&r);
        assert_eq!(b.len(), 1, "{b:?}");
        assert!(matches!(b[0], Breach::TooClose { .. }));
        assert!(close(r.dcpa_nm, 0.0, 1e-9));
        assert!(close(r.tcpa_s, 1476.0, 1e-6));
    }

    #[test]
    fn stand_on_turning_early_or_to_port() {
        let r = one(&turned(0.0, 600.0, 90.0, 2400.0), crossing_from_port());
        let want = Breach::StandOnAlteredEarly {
            t_s: 600.0,
            conflict: None,
        };
        assert_eq!(breaches(&r), vec![want]);
        assert_eq!(want.rule(), 17);
        assert_eq!(
            want.describe(),
            "rule 17(a)(i): stand-on vessel altered course at t=600 s, before she may act alone"
        );
        // 8° early is course keeping, not an action (less than 30°/3).
        let r = one(&turned(0.0, 600.0, 8.0, 2400.0), crossing_from_port());
        assert!(
            !breaches(&r)
                .iter()
                .any(|b| matches!(b, Breach::StandOnAlteredEarly { .. })),
            "{r:?}"
        );
        // At the trigger but to port, towards the other's stern: rule 17(c). They pass
        // 4.1 − 2.75 = 1.35 Nm apart on opposite courses.
        let r = one(&turned(0.0, 990.0, 270.0, 2400.0), crossing_from_port());
        assert_eq!(
            breaches(&r),
            vec![Breach::AlteredToPort {
                t_s: 990.0,
                rule: Rule::StandOn,
                starboard_open: true,
            }]
        );
        assert!(close(r.dcpa_nm, 1.35, 1e-9), "{}", r.dcpa_nm);
    }

    /// Beside a coast that leaves her no alteration, a stand-on ship must act at once
    /// (rule 17(b)): the same turn at 600 s that is early in open water is not early there.
    #[test]
    fn the_coast_brings_the_stand_on_trigger_sooner() {
        let points = turned(0.0, 600.0, 90.0, 2400.0);
        let s = scenario(vec![crossing_from_port()]);
        let tp = TrafficParams::default();
        let open = evaluate_in(&points, &s, &tp, &|_, _| true);
        assert_eq!(open, evaluate(&points, &s));
        assert!(matches!(
            breaches(&open[0])[..],
            [Breach::StandOnAlteredEarly { t_s: 600.0, .. }]
        ));
        let boxed = evaluate_in(&points, &s, &tp, &|_, _| false);
        assert_eq!(boxed[0].compliance, Compliance::Complied, "{:?}", boxed[0]);
        let j = Judge::new(&points, &s, &s.vessels[0], tp, &|_, _| false);
        // From the onset (the point at 300 s), every point is the last chance.
        assert_eq!(
            j.stand_on_trigger_s(10, super::super::manoeuvre::Sides::Starboard),
            300.0
        );
    }

    #[test]
    fn a_vessel_that_never_comes_near_is_not_applicable() {
        // 20 Nm east and north, heading 045° at 10 kn: opening from the start (relative
        // velocity (7.07, −2.93) kn has a positive dot with (20, 20)), so the closest
        // approach is the start.
        let far = || vessel(20.0, 20.0, 45.0, 10.0);
        let r = one(&turned(0.0, 0.0, 0.0, 1800.0), far());
        assert_eq!(r.encounter, Encounter::Safe);
        assert_eq!(r.role, None);
        assert_eq!(r.rule, None);
        assert_eq!(r.dangerous_from_s, None);
        assert_eq!(r.first_alteration, None);
        assert_eq!(r.compliance, Compliance::NotApplicable);
        assert!(r.compliance.complied());
        assert_eq!(r.compliance.name(), "not_applicable");
        assert!(close(r.dcpa_nm, 800f64.sqrt(), 1e-9));
        assert_eq!(r.tcpa_s, 0.0);
        // One report per vessel, in order; an empty route judges nothing.
        let s = scenario(vec![head_on_vessel(), far()]);
        let rs = evaluate(&turned(0.0, 300.0, 35.0, 1800.0), &s);
        assert_eq!(rs.iter().map(|r| r.vessel).collect::<Vec<_>>(), vec![0, 1]);
        assert_eq!(rs[0].encounter, Encounter::HeadOn);
        assert_eq!(rs[1].encounter, Encounter::Safe);
        let empty = evaluate(&[], &s);
        assert_eq!(empty.len(), 2);
        assert!(
            empty
                .iter()
                .all(|r| r.compliance == Compliance::NotApplicable)
        );
        assert!(empty.iter().all(|r| r.dcpa_nm == f64::INFINITY));
    }

    #[test]
    fn each_stretch_too_close_is_one_breach() {
        // A stopped vessel at (0.5, 2); own ship north along x = 0 to (0, 4) at 1440 s,
        // then back south. Below 1.1 Nm while |y − 2| < √(1.21 − 0.25) = 0.979796: from
        // y = 1.020204 (t = 367.27 s) and again from y = 2.979796 on the way back
        // (t = 1440 + 1.020204 · 360 = 1807.27 s), least 0.5 Nm both times.
        let mut courses = vec![0.0; 49];
        courses.extend(std::iter::repeat_n(180.0, 48));
        let r = one(&route(&courses), vessel(0.5, 2.0, 0.0, 0.0));
        let too_close: Vec<(f64, f64)> = breaches(&r)
            .iter()
            .filter_map(|b| match *b {
                Breach::TooClose {
                    t_s, distance_nm, ..
                } => Some((t_s, distance_nm)),
                _ => None,
            })
            .collect();
        assert_eq!(too_close.len(), 2, "{too_close:?}");
        assert!(close(too_close[0].0, 367.2735, 1e-3), "{too_close:?}");
        assert!(close(too_close[1].0, 1807.2735, 1e-3), "{too_close:?}");
        assert!(too_close.iter().all(|&(_, d)| close(d, 0.5, 1e-9)));
        // Two equal minima in exact arithmetic (720 s and 2160 s): rounding picks one.
        assert!(close(r.dcpa_nm, 0.5, 1e-9));
        assert!(
            close(r.tcpa_s, 720.0, 1e-6) || close(r.tcpa_s, 2160.0, 1e-6),
            "{}",
            r.tcpa_s
        );
    }

    #[test]
    fn alterations_join_even_turns_and_bridge_one_quiet_step() {
        // A turn-limited starboard turn of 10 steps of 1.5°, one step of 0.2° in the
        // middle: one alteration of 15.2° from the point at t = 60 s.
        let mut c = vec![0.0, 0.0, 0.0];
        let mut course = 0.0;
        for k in 0..11 {
            course += if k == 5 { 0.2 } else { 1.5 };
            c.push(course);
        }
        c.extend([course; 3]);
        // Then two quiet steps split a second one (2 × 1°); then 5° to port.
        course += 1.0;
        c.push(course);
        c.push(course + 0.3);
        c.push(course + 0.6);
        course += 1.6;
        c.push(course);
        c.push(course - 5.0);
        let a = alterations_from(&route(&c), 0);
        assert_eq!(a.len(), 4, "{a:?}");
        assert_eq!((a[0].t_s, a[0].side), (60.0, Side::Starboard));
        assert!(close(a[0].size_deg, 15.2, 1e-9), "{a:?}");
        assert_eq!((a[1].side, a[2].side), (Side::Starboard, Side::Starboard));
        assert!(close(a[1].size_deg, 1.0, 1e-9) && close(a[2].size_deg, 1.0, 1e-9));
        assert_eq!(a[1].t_s, 16.0 * DT);
        assert_eq!(a[2].t_s, 19.0 * DT);
        assert_eq!(a[3].side, Side::Port);
        assert!(close(a[3].size_deg, 5.0, 1e-9));
        // Across north: 350° → 10° is a 20° starboard turn.
        let a = alterations_from(&route(&[350.0, 350.0, 10.0, 10.0]), 0);
        assert_eq!(a.len(), 1);
        assert_eq!((a[0].t_s, a[0].side), (30.0, Side::Starboard));
        assert!(close(a[0].size_deg, 20.0, 1e-9));
        // From a later point, earlier turns are not seen.
        assert!(alterations_from(&route(&[0.0, 10.0, 10.0, 10.0]), 1).is_empty());
    }

    #[test]
    fn names() {
        assert_eq!(Encounter::CrossingGiveWay.name(), "crossing_give_way");
        assert_eq!(Encounter::HeadOn.name(), "head_on");
        assert_eq!(Role::GiveWay.name(), "give_way");
        assert_eq!(Role::StandOn.name(), "stand_on");
        let b = Breach::AlteredToPort {
            t_s: 420.0,
            rule: Rule::StandOn,
            starboard_open: true,
        };
        assert_eq!(b.rule(), 17);
        assert_eq!(b.describe(), "rule 17(c): altered to port at t=420 s");
        let boxed_in = Breach::AlteredToPort {
            t_s: 420.0,
            rule: Rule::StandOn,
            starboard_open: false,
        };
        assert_eq!(
            boxed_in.describe(),
            "rule 17(c): altered to port at t=420 s (no alteration to starboard would have \
             kept every vessel at the safety distance; keeping clear came first)"
        );
    }

    /// Independent oracle for the closest approach: own ship interpolated between the
    /// points, sampled densely on each step and refined by golden section around the best
    /// sample (the distance is convex within a step).
    fn sampled_closest(points: &[TrajectoryPoint], m: &Mover) -> (f64, f64) {
        let mut best = (f64::INFINITY, 0.0);
        for w in points.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let len = b.t_s - a.t_s;
            let dist = |t: f64| {
                let f = (t - a.t_s) / len;
                (a.position + (b.position - a.position) * f).distance(m.at(t))
            };
            let n = 200;
            let h = len / n as f64;
            let mut local = (f64::INFINITY, a.t_s);
            for i in 0..=n {
                let t = if i == n { b.t_s } else { a.t_s + h * i as f64 };
                let d = dist(t);
                if d < local.0 {
                    local = (d, t);
                }
            }
            let (mut lo, mut hi) = ((local.1 - h).max(a.t_s), (local.1 + h).min(b.t_s));
            let g = (5f64.sqrt() - 1.0) / 2.0;
            for _ in 0..100 {
                let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
                if dist(x1) < dist(x2) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            let t = (lo + hi) / 2.0;
            let d = dist(t).min(local.0);
            if d < best.0 {
                best = (d, t);
            }
        }
        best
    }

    fn seeded(cases: u32) -> Config {
        Config {
            cases,
            rng_seed: RngSeed::Fixed(0xc0_1e65),
            failure_persistence: None,
            ..Config::default()
        }
    }

    proptest! {
        #![proptest_config(seeded(200))]

        #[test]
        fn dcpa_matches_dense_sampling(
            c0 in 0.0..360.0f64,
            turns in prop::collection::vec(-20.0..20.0f64, 5..60),
            vx in -8.0..8.0f64, vy in -8.0..8.0f64,
            vc in 0.0..360.0f64, vs in 0.0..25.0f64,
        ) {
            let mut courses = vec![c0];
            for t in &turns {
                let last = *courses.last().unwrap();
                courses.push(last + t);
            }
            let points = route(&courses);
            let v = vessel(vx, vy, vc, vs);
            let m = Mover::from_vessel(&v);
            let r = one(&points, v);
            let (d_s, _) = sampled_closest(&points, &m);
            prop_assert!(r.dcpa_nm <= d_s + 1e-9, "{} > sampled {}", r.dcpa_nm, d_s);
            prop_assert!(r.dcpa_nm >= d_s - 1e-7, "{} << sampled {}", r.dcpa_nm, d_s);
            // The reported time is a moment of the route at that distance.
            let t_end = points.last().unwrap().t_s;
            prop_assert!(r.tcpa_s >= 0.0 && r.tcpa_s <= t_end);
            let k = ((r.tcpa_s / DT).floor() as usize).min(points.len() - 2);
            let (a, b) = (&points[k], &points[k + 1]);
            let f = (r.tcpa_s - a.t_s) / DT;
            let own = a.position + (b.position - a.position) * f;
            prop_assert!((own.distance(m.at(r.tcpa_s)) - r.dcpa_nm).abs() < 1e-9);
            // And the report never panics into an inconsistent verdict.
            let too_close = r.dcpa_nm < REQUIRED * (1.0 - 1e-9);
            let has_too_close = breaches(&r).iter().any(|b| matches!(b, Breach::TooClose { .. }));
            prop_assert_eq!(too_close, has_too_close);
        }
    }
}
