//! Steering for other ships: each vessel's encounter is followed from the moment it becomes
//! dangerous until it is past and clear, and own ship acts as the collision regulations say.
//!
//! A vessel does not repel through the field: a repulsive force would choose the side of
//! the passing from geometry (the field turns to port for something dead ahead), where the
//! rules choose it. Instead, while an encounter is dangerous, the rules *override* the
//! course the field or the guide asks for, and every step is still checked against every
//! hazard, static or moving, at every moment ([`crate::hazard`]).
//!
//! Per vessel (its [`Phase`]):
//! - **Idle → dangerous.** Dangerous is the navigators' test ([`colregs::assess`]): the
//!   straight-line DCPA below the required distance (safety distance plus the vessel's
//!   radius, with [`TrafficParams::danger_margin`]) and 0 < TCPA < the horizon, with own
//!   ship on its present course or on the course the route asks for. The encounter is
//!   classified then and keeps its class until it is over.
//! - **Give way** (head-on, crossing from starboard, overtaking): at once, one alteration of
//!   at least [`crate::traffic::colregs::ColregsConfig::min_alteration_deg`], to starboard for head-on and crossing
//!   (never to port for a ship forward of the beam), either side when overtaking
//!   (starboard first), the smallest that makes every vessel pass at
//!   [`TrafficParams::clear_margin`] and, when crossing, passes astern of the other ship;
//!   the course is then held ([`Action`]), not adjusted step by step, and chosen again
//!   (from the same course, so on the same side) only when it no longer suits. For a
//!   crossing ship, a course that only opens the range does not suit while the route's
//!   own course is still a danger: she would have to come back across the other's bow.
//!
//! Every step is still checked against every vessel at every moment; when none keeps the
//! distance (a faster ship closing on a boxed-in own ship), the step that keeps the most
//! is taken and recorded ([`crate::plan::VesselBreach`]).
//! - **Stand on** (crossing from port, being overtaken): hold course (and speed, which is
//!   constant anyway) until rule 17(a)(ii)'s trigger (`stand_on_act_tcpa` or
//!   `stand_on_act_range` of [`crate::traffic::colregs::ColregsConfig`], the first made
//!   earlier for a turn-limited ship by [`crate::traffic::colregs::for_ship`]), then act
//!   alone as a give-way ship would, to starboard only for a crossing ship on the port side
//!   (rule 17(c)). An alteration must end the encounter: one that runs alongside the other
//!   ship is refused ([`TrafficParams::resolving_speed`]). For a crossing ship on her port
//!   side she does not turn to port towards it (back to the route included) while the two
//!   still close within the horizon.
//! - **Past and clear**: when the course the route asks for would now open the range, or
//!   pass at the clear distance without crossing ahead, the encounter is over and the route
//!   resumes.
//!
//! Several vessels: the alteration must suit all of them (safety first); the sides allowed
//! are those every acting encounter allows, starboard when they disagree, and starboard
//! while own ship stands on for a crossing ship on her port side.
//!
//! # Units
//! Nm, knots, seconds, degrees true.

use super::Steps;
use super::lookahead::Fan;
use crate::geometry::Vec2;
use crate::traffic::colregs::{self, Encounter, Role, ShipState};
use crate::traffic::cpa::{Mover, closest_in_interval, cpa};
use crate::traffic::manoeuvre::{self, Sides};
use crate::units::{course_to_unit, normalize_course_deg, turn_deg};

/// Tuning of the traffic steering. The rules' own thresholds are in
/// [`crate::traffic::colregs::ColregsConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrafficParams {
    /// An encounter is dangerous when its DCPA is below the required distance times
    /// `1 + danger_margin`: own ship acts a little before the bare distance is at stake,
    /// so that the steps' checks never have to refuse the course the rules ask for.
    pub danger_margin: f64,
    /// An alteration aims at a DCPA of the required distance times `1 + clear_margin`,
    /// and the route resumes only when its own course would pass at that distance: larger
    /// than [`TrafficParams::danger_margin`], so that resuming does not start a new
    /// encounter at once.
    pub clear_margin: f64,
    /// The largest alteration tried, degrees from the course altered from.
    pub max_alteration_deg: f64,
    /// Alterations are tried in increments of this, degrees.
    pub alteration_increment_deg: f64,
    /// The straight run along an alteration's course that must keep the safety distance
    /// from static obstacles, at most, Nm (a course into the coast is no way out).
    pub run_check_nm: f64,
    /// An alteration must leave a relative speed of at least this fraction of own speed to
    /// each ship acted for, so that the encounter ends.
    pub resolving_speed: f64,
    /// A vessel closer than this many times the required distance is dangerous whenever
    /// its DCPA is, however far off its TCPA: a ship converging slowly from alongside
    /// would otherwise be acted on only when it is too late to turn away.
    pub close_quarters: f64,
    /// The look-ahead's fan of ways out ([`super::lookahead`]): turns of 0, ±this, ±2×
    /// this … up to 180°, degrees.
    pub way_out_fan_deg: f64,
    /// The look-ahead follows a turn step by step when it takes at most this many steps,
    /// else in chords of the turning circle ([`TrafficParams::way_out_chord_deg`]).
    pub way_out_max_turn_steps: usize,
    /// The chords of a turn of more steps than that span at most this, degrees.
    pub way_out_chord_deg: f64,
    /// When the course asked for leaves no way out, this many courses across the turn
    /// limit are tried for one that does.
    pub way_out_scan: usize,
    /// How far ahead the look-ahead weighs vessels and follows a way out, s: longer than
    /// the rules' horizon, since a slow, turn-limited ship must keep room to turn before
    /// an encounter is dangerous by the rules.
    pub way_out_horizon_s: f64,
}

impl TrafficParams {
    /// The alterations tried by the stand-on look-ahead: from `min_alteration_deg` to
    /// [`TrafficParams::max_alteration_deg`], every two increments, to `sides`.
    pub fn alterations(&self, min_alteration_deg: f64, sides: Sides) -> manoeuvre::Alterations {
        manoeuvre::Alterations {
            min_deg: min_alteration_deg,
            max_deg: self.max_alteration_deg,
            increment_deg: 2.0 * self.alteration_increment_deg,
            sides,
        }
    }
}

impl Default for TrafficParams {
    fn default() -> Self {
        TrafficParams {
            danger_margin: 0.1,
            clear_margin: 0.3,
            max_alteration_deg: 150.0,
            alteration_increment_deg: 5.0,
            run_check_nm: 3.0,
            resolving_speed: 0.5,
            close_quarters: 3.0,
            way_out_fan_deg: 15.0,
            way_out_max_turn_steps: 64,
            way_out_chord_deg: 15.0,
            way_out_scan: 24,
            way_out_horizon_s: 2400.0,
        }
    }
}

/// Where one vessel's encounter stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Phase {
    /// Not dangerous (yet, or again after it was over).
    Idle,
    /// Own ship gives way: she acts.
    GiveWay,
    /// Own ship stands on, holding this course.
    StandOn { course_deg: f64 },
    /// Own ship stood on and now acts alone (rule 17(a)(ii)).
    StandOnActing,
}

/// One vessel's encounter.
#[derive(Clone, Copy, Debug)]
pub(super) struct Track {
    pub(super) phase: Phase,
    pub(super) encounter: Encounter,
    /// When the last encounter with this vessel ended, s: one that becomes dangerous again
    /// within the horizon is the same encounter, and keeps its class (the rules do not
    /// change with own ship's heading while the ships are still in sight).
    pub(super) ended_s: Option<f64>,
    /// Whether the route's own course is still a danger with this vessel (as of the
    /// present step): then an alteration that only opens the range does not end the
    /// encounter ([`Steps::alteration_suits`]).
    route_dangerous: bool,
}

/// The alteration in force: the course held while any encounter acts.
#[derive(Clone, Copy, Debug)]
pub(super) struct Action {
    /// The course own ship altered from, degrees true.
    base_deg: f64,
    /// The course held, degrees true.
    course_deg: f64,
}

/// Every vessel's encounter and the alteration in force.
#[derive(Clone, Debug, Default)]
pub(super) struct Traffic {
    pub(super) tracks: Vec<Track>,
    action: Option<Action>,
    /// The vessels' movers as of the present step (a buffer reused from step to step).
    movers: Vec<Mover>,
}

impl Traffic {
    pub(super) fn new(vessels: usize) -> Traffic {
        Traffic {
            tracks: vec![
                Track {
                    phase: Phase::Idle,
                    encounter: Encounter::Safe,
                    ended_s: None,
                    route_dangerous: false,
                };
                vessels
            ],
            action: None,
            movers: Vec::with_capacity(vessels),
        }
    }

    /// True while an encounter makes own ship act or stand on: progress towards the goal
    /// is then not expected, and a stall is no stall.
    pub(super) fn engaged(&self) -> bool {
        self.tracks.iter().any(|t| t.phase != Phase::Idle)
    }
}

/// The sides an encounter allows for the alteration once own ship acts.
fn sides_of(encounter: Encounter) -> Sides {
    match encounter {
        // Rules 14(a), 15, and 17(c): not to port for a vessel on own port side.
        Encounter::HeadOn | Encounter::CrossingGiveWay | Encounter::CrossingStandOn => {
            Sides::Starboard
        }
        _ => Sides::Either,
    }
}

/// Own ship on the straight line from `p` on `course_deg` would cross the track of `other`
/// ahead of it (rule 15: a give-way ship avoids crossing ahead), within `horizon_s` and
/// less than `within_nm` from it at that moment.
///
/// The range bound is what lets an encounter end: a ship that gave way and now runs
/// nearly parallel to the other's track, faster, crosses it ahead within the horizon
/// however far she has drawn ahead (the time to the track stays the same), so without it
/// the route could never resume (a give-way ship once held on for 2 776 Nm). Crossing the
/// track miles ahead is not the close-quarters situation rule 15 is about.
fn crosses_ahead(
    p: Vec2,
    course_deg: f64,
    speed_kn: f64,
    other: &Mover,
    horizon_s: f64,
    within_nm: f64,
) -> bool {
    let Some(w) = other.velocity_kn.normalized() else {
        return false;
    };
    let u = course_to_unit(course_deg) * speed_kn;
    let q = other.position;
    let rate = w.cross(u);
    if rate.abs() < 1e-12 {
        return false;
    }
    // cross(w, p + u·τ − q) = 0, τ in hours.
    let tau_h = -w.cross(p - q) / rate;
    if tau_h <= 0.0 || tau_h * 3600.0 > horizon_s {
        return false;
    }
    let own = p + u * tau_h;
    let vessel = q + other.velocity_kn * tau_h;
    w.dot(own - vessel) > 0.0 && (own - vessel).norm() < within_nm
}

impl Steps<'_, '_> {
    /// Follows every encounter one step and returns the course the rules ask for, if any
    /// (see the module's documentation); `None` lets the route's own course stand.
    pub(super) fn traffic_course(&mut self, intended_deg: f64) -> Option<f64> {
        let pl = self.planner;
        if pl.vessels.is_empty() {
            return None;
        }
        let s = pl.scenario;
        let cfg = &colregs::for_ship(&s.colregs, s.ship.max_turn_rate_deg_per_min);
        let tp = pl.options.traffic;
        let speed = s.ship.speed_kn;
        let here = self.position;
        let now = ShipState {
            position: here,
            course_deg: self.course_deg,
            speed_kn: speed,
        };
        let intended = ShipState {
            course_deg: intended_deg,
            ..now
        };
        // The movers as seen from now: position at t = 0 is where the vessel is now (in a
        // buffer kept from step to step: the loop does not allocate).
        let mut movers = std::mem::take(&mut self.traffic.movers);
        movers.clear();
        movers.extend(pl.vessels.iter().map(|v| Mover {
            position: v.mover.at(self.t_s),
            velocity_kn: v.mover.velocity_kn,
        }));
        let (own_now, own_intended) = (now.mover(), intended.mover());
        for (k, v) in pl.vessels.iter().enumerate() {
            let vs = &s.vessels[k];
            let other = ShipState {
                position: movers[k].position,
                course_deg: vs.course_deg,
                speed_kn: vs.speed_kn,
            };
            let required = pl.safety_nm() + v.radius_nm;
            let danger = required * (1.0 + tp.danger_margin);
            let clear = required * (1.0 + tp.clear_margin);
            let near = (other.position - here).norm() < required * tp.close_quarters;
            if self.traffic.tracks[k].phase == Phase::Idle {
                // The closest approach alone first: the bearings and the class only for a
                // danger (most vessels in range are not one).
                let horizon = if near { f64::INFINITY } else { cfg.horizon_s };
                let dangerous = |own: &Mover| {
                    let c = cpa(own, &movers[k]);
                    c.dcpa_nm < danger && c.tcpa_s > 0.0 && c.tcpa_s < horizon
                };
                if !dangerous(&own_now) && !dangerous(&own_intended) {
                    continue;
                }
            }
            let close_cfg = colregs::ColregsConfig {
                horizon_s: f64::INFINITY,
                ..*cfg
            };
            let cfg_k = if near { &close_cfg } else { cfg };
            let a_now = colregs::assess(&now, &other, danger, cfg_k);
            // Rule 17(a)(ii)/(b) as a look-ahead: standing on one more step would leave
            // no alteration that keeps the clear distance.
            let last_chance = matches!(self.traffic.tracks[k].phase, Phase::StandOn { .. })
                && a_now.dangerous
                && !a_now.stand_on_may_act
                && self.last_chance(&movers, sides_of(self.traffic.tracks[k].encounter));
            // Rule 17(c): for a crossing ship on her port side, a stand-on ship does not
            // turn to port towards it while the two still close (back to the route
            // included); she holds her course until the range opens (or the closest
            // approach is beyond the rules' horizon).
            let port_towards = self.traffic.tracks[k].encounter == Encounter::CrossingStandOn
                && turn_deg(self.course_deg, intended_deg)
                    < -crate::traffic::compliance::TURN_STEP_DEG
                && (0.0..cfg.horizon_s).contains(&cpa(&own_now, &movers[k]).tcpa_s);
            let track = &mut self.traffic.tracks[k];
            match track.phase {
                Phase::Idle => {
                    let a_int = colregs::assess(&intended, &other, danger, cfg_k);
                    let a = if a_now.dangerous { a_now } else { a_int };
                    if a.dangerous {
                        let again = track.ended_s.is_some_and(|t| self.t_s - t < cfg.horizon_s)
                            && track.encounter != Encounter::Safe;
                        if !again {
                            track.encounter = a.encounter;
                        }
                        track.phase = match track.encounter.role() {
                            Some(Role::GiveWay) => Phase::GiveWay,
                            Some(Role::StandOn) => Phase::StandOn {
                                course_deg: self.course_deg,
                            },
                            None => Phase::Idle,
                        };
                    }
                }
                Phase::StandOn { .. } => {
                    let a_int = colregs::assess(&intended, &other, danger, cfg_k);
                    if a_now.stand_on_may_act || last_chance {
                        track.phase = Phase::StandOnActing;
                    } else if !a_now.dangerous && !a_int.dangerous && !port_towards {
                        track.phase = Phase::Idle;
                        track.ended_s = Some(self.t_s);
                    }
                }
                Phase::GiveWay | Phase::StandOnActing => {
                    // Past and clear: the route's own course, and every course the ship
                    // turns through to get back to it, opens the range or passes at the
                    // clear distance without crossing ahead.
                    let crossing = track.encounter == Encounter::CrossingGiveWay;
                    let turn = turn_deg(self.course_deg, intended_deg);
                    let n = (turn.abs() / 15.0).ceil().max(1.0) as usize;
                    // Within the horizon the danger is read with (none at close
                    // quarters, here out to the clear margin beyond them): a course that
                    // passes clear only within a shorter one would be dangerous again at
                    // the next step, or the one after, once the ships are that near.
                    let quarters = required * tp.close_quarters * (1.0 + tp.clear_margin);
                    let near_clear = (other.position - here).norm() < quarters;
                    let horizon = if near_clear {
                        f64::INFINITY
                    } else {
                        cfg.horizon_s
                    };
                    // Crossing ahead counts at close quarters only (see `crosses_ahead`).
                    let ahead_nm = required * tp.close_quarters;
                    let clear_on = |c: f64| {
                        let own = Mover::from_course(here, c, speed);
                        let least = closest_in_interval(&own, &movers[k], 0.0, horizon);
                        cpa(&own, &movers[k]).tcpa_s <= 0.0
                            || (least.distance_nm >= clear
                                && !(crossing
                                    && crosses_ahead(
                                        here,
                                        c,
                                        speed,
                                        &movers[k],
                                        cfg.horizon_s,
                                        ahead_nm,
                                    )))
                    };
                    // Or over: the ships open on the course held, beyond close quarters,
                    // and the route's own course is no danger. Without this a held
                    // alteration keeps suiting (an opening ship passes clear) and the
                    // encounter lasts as long as some course back to the route does not
                    // pass at the clear margin.
                    track.route_dangerous = {
                        let c = cpa(&own_intended, &movers[k]);
                        c.dcpa_nm < danger && c.tcpa_s > 0.0 && c.tcpa_s < cfg.horizon_s
                    };
                    let opened = !near_clear
                        && cpa(&own_now, &movers[k]).tcpa_s <= 0.0
                        && !track.route_dangerous;
                    if !port_towards
                        && (opened
                            || (1..=n)
                                .all(|i| clear_on(self.course_deg + turn * i as f64 / n as f64)))
                    {
                        track.phase = Phase::Idle;
                        track.ended_s = Some(self.t_s);
                    }
                }
            }
        }
        let ruled = self.ruled_course(&movers);
        self.traffic.movers = movers;
        ruled
    }

    /// With no alteration in force, a stand-on ship goes back to the course she stood on
    /// with (after an alteration for another ship) — unless that is a turn to port while
    /// a crossing ship on her port side still closes (rule 17(c)): then she stands on
    /// with the course she has, when that course is itself no danger (a straight run
    /// clear of the coast, no vessel within its danger distance on it within the
    /// horizon). Turning back towards the ship made the danger anew, the next alteration
    /// turned her away again, and so on (Imazu 16: five alterations, 17.3 Nm for 12).
    /// Holding a course that was a danger ran a ship into another among islets.
    fn stand_on_without_turning_towards(&mut self, movers: &[Mover]) {
        let pl = self.planner;
        let present = self.course_deg;
        let own = Mover::from_course(self.position, present, pl.scenario.ship.speed_kn);
        let towards = |t: &Track, m: &Mover| {
            matches!(t.phase, Phase::StandOn { course_deg }
                if t.encounter == Encounter::CrossingStandOn
                    && turn_deg(present, course_deg) < -crate::traffic::compliance::TURN_STEP_DEG
                    && cpa(&own, m).tcpa_s > 0.0)
        };
        if !self
            .traffic
            .tracks
            .iter()
            .zip(movers)
            .any(|(t, m)| towards(t, m))
        {
            return;
        }
        let danger_margin = pl.options.traffic.danger_margin;
        let horizon_s = pl.scenario.colregs.horizon_s;
        let no_danger = self.run_is_clear(present)
            && pl.vessels.iter().zip(movers).all(|(v, m)| {
                let danger = (pl.safety_nm() + v.radius_nm) * (1.0 + danger_margin);
                closest_in_interval(&own, m, 0.0, horizon_s).distance_nm >= danger
            });
        if !no_danger {
            return;
        }
        for (t, m) in self.traffic.tracks.iter_mut().zip(movers) {
            if towards(t, m) {
                t.phase = Phase::StandOn {
                    course_deg: present,
                };
            }
        }
    }

    /// The course the encounters followed by [`Steps::traffic_course`] ask for: the
    /// alteration in force (chosen again when it no longer suits), else a stand-on course.
    fn ruled_course(&mut self, movers: &[Mover]) -> Option<f64> {
        let acting: Vec<usize> = (0..self.planner.vessels.len())
            .filter(|&k| {
                matches!(
                    self.traffic.tracks[k].phase,
                    Phase::GiveWay | Phase::StandOnActing
                )
            })
            .collect();
        if acting.is_empty() {
            self.traffic.action = None;
            self.stand_on_without_turning_towards(movers);
            return self.traffic.tracks.iter().find_map(|t| match t.phase {
                Phase::StandOn { course_deg } => Some(course_deg),
                _ => None,
            });
        }
        // Every course weighed below is weighed from here against the same vessels.
        let order = self.margin_order(movers);
        if let Some(a) = self.traffic.action {
            if self.alteration_suits(a.course_deg, movers, &acting, &order) {
                return Some(a.course_deg);
            }
        }
        let mut base = self.traffic.action.map_or(self.course_deg, |a| a.base_deg);
        let (mut course, suits) = self.choose_alteration(base, movers, &acting, &order);
        // None from the course first altered from suits any more: a second alteration,
        // from the course held now. Without it the least bad of the first ones is held,
        // which may be a course alongside the other ship at her speed (it keeps the
        // distance best) that never ends the encounter: a stand-on ship that turned 130°
        // to starboard onto a crossing ship's course ran beside her for 16 h.
        if !suits && self.traffic.action.is_some() {
            let (again, again_suits) =
                self.choose_alteration(self.course_deg, movers, &acting, &order);
            if again_suits {
                (base, course) = (self.course_deg, again);
            }
        }
        self.traffic.action = Some(Action {
            base_deg: base,
            course_deg: course,
        });
        Some(course)
    }

    /// A lower bound of vessel `k`'s term in [`Steps::alteration_margin_in`] from `from`,
    /// whatever the course ([`manoeuvre::least_distance_bound_nm`] less what she needs).
    fn margin_bound(&self, from: Vec2, movers: &[Mover], k: usize) -> f64 {
        let pl = self.planner;
        let horizon_s = pl.scenario.colregs.horizon_s;
        manoeuvre::least_distance_bound_nm(from, &pl.motion(), &movers[k], horizon_s)
            - self.clear_nm(k)
    }

    /// What vessel `k` needs in [`Steps::alteration_margin_in`], Nm.
    fn clear_nm(&self, k: usize) -> f64 {
        let pl = self.planner;
        (pl.safety_nm() + pl.vessels[k].radius_nm) * (1.0 + pl.options.traffic.clear_margin)
    }

    /// The vessels from here by their [`Steps::margin_bound`], lowest first: one list for
    /// the many courses that [`Steps::choose_alteration`] weighs from the same point.
    fn margin_order(&self, movers: &[Mover]) -> Vec<(f64, usize)> {
        let mut order: Vec<(f64, usize)> = (0..self.planner.vessels.len())
            .map(|k| (self.margin_bound(self.position, movers, k), k))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        order
    }

    /// The least distance within the horizon, over the closing vessels, of own ship turning
    /// from here onto `course_deg` (at her largest rate, step by step, when she has a
    /// limit) and holding it, minus what each needs (`1 + clear_margin` times the required
    /// distance): ≥ 0 when every one passes clear. Within the horizon, not at the CPA: a
    /// course that only slows the closing (shadowing the other ship) is no way out.
    ///
    /// The vessels are taken in the order of their bounds ([`Steps::margin_order`]), and
    /// only while a bound is below the worst margin so far: the rest cannot lower it (most
    /// of a crowded AIS picture is far away). The same value as over every vessel; with
    /// the bounds computed for every vessel at each course an alteration weighs, 20 000
    /// vessels took 57 s of a plan.
    fn alteration_margin_in(
        &self,
        course_deg: f64,
        movers: &[Mover],
        order: &[(f64, usize)],
    ) -> f64 {
        let pl = self.planner;
        let motion = pl.motion();
        let horizon_s = pl.scenario.colregs.horizon_s;
        let mut worst = f64::INFINITY;
        for &(bound, k) in order {
            // Not below (a NaN bound, last in the order, neither): none after it is.
            if bound < worst {
                let least = manoeuvre::least_distance_nm(
                    self.position,
                    self.course_deg,
                    course_deg,
                    &motion,
                    &movers[k],
                    horizon_s,
                );
                if let Some(least) = least {
                    worst = worst.min(least - self.clear_nm(k));
                }
            } else {
                break;
            }
        }
        worst
    }

    /// Whether a stand-on ship that holds her course one more step would then have no
    /// alteration (of the sizes [`Steps::choose_alteration`] tries, to the `sides` she may
    /// take) keeping every vessel at the clear distance in open water
    /// ([`manoeuvre::can_wait_a_step`], the judge's reading), or no way out among the
    /// alterations to those sides of at least the readily apparent size, coast and all
    /// ([`super::lookahead`]): then she must act now, whatever the trigger (rule 17(b)).
    fn last_chance(&mut self, movers: &[Mover], sides: Sides) -> bool {
        let pl = self.planner;
        let tp = pl.options.traffic;
        let s = pl.scenario;
        let others: Vec<(Mover, f64)> = pl
            .vessels
            .iter()
            .zip(movers)
            .map(|(v, m)| (*m, (pl.safety_nm() + v.radius_nm) * (1.0 + tp.clear_margin)))
            .collect();
        if !manoeuvre::can_wait_a_step(
            self.position,
            self.course_deg,
            &pl.motion(),
            &others,
            s.colregs.horizon_s,
            tp.alterations(s.colregs.min_alteration_deg, sides),
            |c| self.run_is_clear(c),
        ) {
            return true;
        }
        let ahead = self.position + course_to_unit(self.course_deg) * pl.step_nm;
        let t1 = self.t_s + s.planner.time_step_s;
        let fan = Fan {
            min_deg: s.colregs.min_alteration_deg,
            port: sides == Sides::Either,
        };
        self.gather_threats(self.position, self.t_s)
            && !self.has_way_out(ahead, self.course_deg, t1, fan)
    }

    /// Whether holding `course_deg` keeps every vessel clear, passes astern of the
    /// crossing ships own ship gives way to, and keeps a straight run clear of the static
    /// obstacles.
    ///
    /// The closest approach to each ship acted for must also come within the horizon, at a
    /// relative speed of at least [`TrafficParams::resolving_speed`]: a course that runs
    /// alongside the other ship keeps the distance but never ends the encounter.
    fn alteration_suits(
        &self,
        course_deg: f64,
        movers: &[Mover],
        acting: &[usize],
        order: &[(f64, usize)],
    ) -> bool {
        let s = self.planner.scenario;
        let own = Mover::from_course(self.position, course_deg, s.ship.speed_kn);
        let resolving = self.planner.options.traffic.resolving_speed * s.ship.speed_kn;
        acting.iter().all(|&k| {
            let c = cpa(&own, &movers[k]);
            // For a ship giving way to a crossing ship, a course that opens the range
            // while the route's own course is still a danger is one she must come back
            // across, ahead of the other ship or astern: it does not end the encounter
            // (one ran 100 Nm ahead of a slower crossing ship). Not asked of the other
            // classes: a stand-on ship acting alone may turn away (asked of her too, 9 of
            // 3 000 encounters ran out of steps), and an overtaking ship past the other
            // one opens the range until the route is clear (asked, one ran 200 Nm).
            let track = &self.traffic.tracks[k];
            let resolves = c.tcpa_s > 0.0
                || track.phase != Phase::GiveWay
                || track.encounter != Encounter::CrossingGiveWay
                || !track.route_dangerous;
            resolves && c.tcpa_s < s.colregs.horizon_s && c.relative_speed_kn >= resolving
        }) && self.alteration_margin_in(course_deg, movers, order) >= 0.0
            && !self.crosses_ahead_of_any(course_deg, movers, acting)
            && self.run_is_clear(course_deg)
    }

    fn crosses_ahead_of_any(&self, course_deg: f64, movers: &[Mover], acting: &[usize]) -> bool {
        let s = self.planner.scenario;
        acting.iter().any(|&k| {
            self.traffic.tracks[k].encounter == Encounter::CrossingGiveWay
                && crosses_ahead(
                    self.position,
                    course_deg,
                    s.ship.speed_kn,
                    &movers[k],
                    s.colregs.horizon_s,
                    // An alteration must not cross ahead at any range (rule 15).
                    f64::INFINITY,
                )
        })
    }

    /// A straight run on `course_deg` of [`TrafficParams::run_check_nm`] (at least a step)
    /// keeps the safety distance from every static obstacle.
    fn run_is_clear(&self, course_deg: f64) -> bool {
        self.run_from_is_clear(self.position, course_deg)
    }

    /// [`Steps::run_is_clear`] from `from`.
    fn run_from_is_clear(&self, from: Vec2, course_deg: f64) -> bool {
        let pl = self.planner;
        let len = pl.options.traffic.run_check_nm.max(pl.step_nm);
        let to = from + course_to_unit(course_deg) * len;
        pl.index
            .segment_nearest_below(from, to, pl.safety_nm() + pl.slack_nm)
            .is_none()
    }

    /// The turn onto `course_deg` as a turn-limited ship sails it (at the largest rate,
    /// step by step) keeps the safety distance from every static obstacle, and so does the
    /// straight run after it ([`Steps::run_is_clear`]).
    ///
    /// Only for choosing among alterations none of which suits: a turn-limited stand-on
    /// ship took 140° to starboard, its run clear from where she was, turned through a
    /// cluster of islets to the south, was forced to port by them across the other ship's
    /// bow, and broke her distance. Asked of every alteration, the turn made the rules
    /// kept less often (an alteration whose turn only grazes the coast does well, the
    /// steps' checks easing it round), with no fewer breaches in 155 000 encounters.
    fn turn_and_run_are_clear(&self, course_deg: f64) -> bool {
        let pl = self.planner;
        let bound = pl.safety_nm() + pl.slack_nm;
        let mut p = self.position;
        // The turn within the way-out horizon (beyond it, it does not decide this step).
        let horizon_s = pl.options.traffic.way_out_horizon_s;
        let motion = pl.motion();
        for (a, b) in manoeuvre::turn_steps_of(p, self.course_deg, course_deg, &motion, horizon_s) {
            if pl.index.segment_nearest_below(a, b, bound).is_some() {
                return false;
            }
            p = b;
        }
        self.run_from_is_clear(p, course_deg)
    }

    /// The smallest radius of the vessels acted for, Nm (`acting` is never empty here).
    fn least_radius_nm(&self, acting: &[usize]) -> f64 {
        acting
            .iter()
            .map(|&k| self.planner.vessels[k].radius_nm)
            .fold(f64::INFINITY, f64::min)
    }

    /// The alteration from `base_deg` the acting encounters call for: the smallest of at
    /// least [`crate::traffic::colregs::ColregsConfig::min_alteration_deg`], on the sides
    /// they allow, that suits every vessel ([`Steps::alteration_suits`]); when none does,
    /// the one that keeps the largest margin (safety before the rules), with a clear turn
    /// and run preferred ([`Steps::turn_and_run_are_clear`]). True with the course when it
    /// suits.
    fn choose_alteration(
        &self,
        base_deg: f64,
        movers: &[Mover],
        acting: &[usize],
        order: &[(f64, usize)],
    ) -> (f64, bool) {
        let pl = self.planner;
        let tp = pl.options.traffic;
        let cfg = &pl.scenario.colregs;
        // A crossing ship on the port side that own ship stands on for counts too: an
        // alteration to port for another ship would be one towards her (rule 17(c)).
        let starboard_only = acting
            .iter()
            .any(|&k| sides_of(self.traffic.tracks[k].encounter) == Sides::Starboard)
            || self.traffic.tracks.iter().any(|t| {
                matches!(t.phase, Phase::StandOn { .. })
                    && t.encounter == Encounter::CrossingStandOn
            });
        // The sides the rules allow first; then, safety before the rules, the other one,
        // but only when the allowed sides cannot even keep the bare required distance (the
        // report then says which rule was not kept).
        let passes: &[&[f64]] = if starboard_only {
            &[&[1.0], &[-1.0]]
        } else {
            &[&[1.0, -1.0]]
        };
        let bare = -tp.clear_margin * (pl.safety_nm() + self.least_radius_nm(acting));
        let mut best: Option<(bool, f64, f64)> = None;
        for (pass, signs) in passes.iter().enumerate() {
            if pass > 0 && best.is_some_and(|b| b.0 && b.1 >= bare) {
                break;
            }
            let mut d = cfg.min_alteration_deg;
            while d <= tp.max_alteration_deg + 1e-9 {
                for &sign in *signs {
                    let c = normalize_course_deg(base_deg + sign * d);
                    if self.alteration_suits(c, movers, acting, order) {
                        return (c, true);
                    }
                    let margin = self.alteration_margin_in(c, movers, order);
                    let key = (self.turn_and_run_are_clear(c), margin, c);
                    if best.is_none_or(|b| (key.0, key.1) > (b.0, b.1)) {
                        best = Some(key);
                    }
                }
                d += tp.alteration_increment_deg;
            }
        }
        (best.map_or(base_deg, |b| b.2), false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_ahead_is_told_from_crossing_astern() {
        // The other ship crosses from east to west 3 Nm north of own ship at 10 kn, now
        // 3 Nm east of own ship's track: it reaches own track after 18 min.
        let other = Mover::from_course(Vec2::new(3.0, 3.0), 270.0, 10.0);
        // Own ship north at 20 kn reaches the other's track in 9 min, ahead of it.
        let any = f64::INFINITY;
        assert!(crosses_ahead(Vec2::ZERO, 0.0, 20.0, &other, 3600.0, any));
        // At 5 kn it gets there in 36 min, after the other has passed: astern.
        assert!(!crosses_ahead(Vec2::ZERO, 0.0, 5.0, &other, 3600.0, any));
        // Sailing parallel to the other's track, it never crosses.
        assert!(!crosses_ahead(Vec2::ZERO, 270.0, 10.0, &other, 3600.0, any));
        // Beyond the horizon it does not count.
        assert!(!crosses_ahead(Vec2::ZERO, 0.0, 20.0, &other, 60.0, any));
        // At the crossing (9 min) the other is 1.5 Nm short of it: it counts within 2 Nm,
        // not within 1 Nm.
        assert!(crosses_ahead(Vec2::ZERO, 0.0, 20.0, &other, 3600.0, 2.0));
        assert!(!crosses_ahead(Vec2::ZERO, 0.0, 20.0, &other, 3600.0, 1.0));
    }
}
