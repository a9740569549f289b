//! The turn-rate invariant over a look-ahead horizon, for moving vessels.
//!
//! Against static obstacles a state is safe when the ship can keep circling from it
//! ([`super::safety`]). A vessel moves: circling where the ship is may be what lets it run
//! her down, and a step that keeps the distance now may leave no step that keeps it later
//! (a faster ship closing while a coast blocks the turn away). So, while a vessel could
//! come within its required distance within the horizon, a step is taken only into a
//! state with a **way out**: a manoeuvre — turn at the largest rate onto one of a fan of
//! courses, then hold it — that keeps the safety distance from the static obstacles and
//! from every such vessel until each of them is opening, and that ends in a state safe
//! against the static obstacles, where every vessel stays far enough off for the ship to
//! circle there for the rest of the horizon. A step
//! along a way out leaves the rest of it as a way out, so a ship that has one keeps one;
//! the step loop takes the course the rules or the route ask for when it keeps a way out,
//! else the nearest one that does, and only when none does the course it would have
//! taken anyway (the steps' own checks then record any breach).
//!
//! The look-ahead decides which step to take, not whether a step is safe: the turn is
//! followed step by step as the ship sails it (in chords of at most
//! [`TrafficParams::way_out_chord_deg`], with the sagitta added to the distances, when it
//! takes more than [`TrafficParams::way_out_max_turn_steps`] steps), and every step
//! actually taken is still checked exactly, over its whole length and time
//! ([`super::checks`]).
//!
//! # Units
//! Nm, knots, seconds, degrees true.

use super::Steps;
use super::traffic::TrafficParams;
use crate::geometry::Vec2;
use crate::hazard::Hazard;
use crate::traffic::cpa::{Mover, cpa};
use crate::units::{course_to_unit, distance_nm, normalize_course_deg};

/// The turns of the ways out from `course_deg`, smallest first, starboard (+) before
/// port: holding the course, then onto every course true that is a multiple of `fan_deg`,
/// either way round, turning at most 180° + `fan_deg`. The targets are courses true, not
/// turns from the present course, so that a way out, one step on, is still one of them
/// (the same target, a smaller turn): the invariant carries from step to step.
fn fan_turns(course_deg: f64, fan_deg: f64) -> impl Iterator<Item = f64> {
    let f = fan_deg.clamp(1.0, 90.0);
    let most = 180.0 + f;
    let first_sb = (course_deg / f).ceil() * f - course_deg;
    let first_port = course_deg - (course_deg / f).floor() * f;
    let n = (most / f).ceil() as usize + 1;
    std::iter::once(0.0).chain((0..n).flat_map(move |i| {
        let sb = first_sb + f * i as f64;
        let port = first_port + f * i as f64;
        [
            (sb > 1e-9 && sb <= most).then_some(sb),
            (port > 1e-9 && port <= most).then_some(-port),
        ]
        .into_iter()
        .flatten()
    }))
}

/// Which turns a way out may take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Fan {
    /// The smallest turn, degrees (0: holding the course is one).
    pub(super) min_deg: f64,
    /// Whether turns to port count (rule 17(c) may forbid them).
    pub(super) port: bool,
}

impl Fan {
    /// Every turn, either side, holding the course included.
    pub(super) const ANY: Fan = Fan {
        min_deg: 0.0,
        port: true,
    };
}

impl Steps<'_, '_> {
    /// Gathers into the threat buffer the vessels that could come within their required
    /// distance of own ship at `from`, at `t_s`, over the time a way out from the next
    /// state is followed ([`Steps::way_out_span_s`]); true when there is any.
    pub(super) fn gather_threats(&mut self, from: Vec2, t_s: f64) -> bool {
        let pl = self.planner;
        let s = pl.scenario;
        let span = self.way_out_span_s();
        let bound = pl.safety_nm() + pl.slack_nm;
        self.threats.clear();
        for (k, v) in pl.vessels.iter().enumerate() {
            let closing = s.ship.speed_kn + v.mover.velocity_kn.norm();
            if v.clearance_at_nm(from, t_s) < bound + distance_nm(closing, span) {
                self.threats.push(k);
            }
        }
        !self.threats.is_empty()
    }

    /// How long after the present moment a way out from the next state may still be
    /// followed against vessels, s: the step to that state, the largest turn of the fan,
    /// the horizon counted from the end of that turn, and the last run to a safe state.
    ///
    /// The threats must be every vessel that could reach any part of it, not only those
    /// that could within the horizon from now: a vessel left out would be gathered a few
    /// steps on, when the way out the ship has been keeping may already run into it, with
    /// no other left (a fast ship coming in from far ahead while faster ones overtake).
    fn way_out_span_s(&self) -> f64 {
        let pl = self.planner;
        let tp = pl.options.traffic;
        let dt = pl.scenario.planner.time_step_s;
        let most = 180.0 + tp.way_out_fan_deg.clamp(1.0, 90.0);
        let turn_s = pl.max_turn_deg.map_or(0.0, |m| (most / m).ceil() * dt);
        dt + turn_s + tp.way_out_horizon_s + dt.max(60.0)
    }

    /// Whether a step to `to` on `course_deg` leaves own ship a way out from the vessels
    /// about (true when none threatens).
    pub(super) fn step_keeps_a_way_out(&mut self, to: Vec2, course_deg: f64) -> bool {
        let t1 = self.t_s + self.planner.scenario.planner.time_step_s;
        !self.gather_threats(self.position, self.t_s)
            || self.has_way_out(to, course_deg, t1, Fan::ANY)
    }

    /// Whether own ship at `from` on `course_deg` at `t_s` has a way out (see the module's
    /// documentation) among the turns `fan` allows, against the vessels gathered by
    /// [`Steps::gather_threats`].
    pub(super) fn has_way_out(&mut self, from: Vec2, course_deg: f64, t_s: f64, fan: Fan) -> bool {
        if self.threats.is_empty() {
            return true;
        }
        let allowed = |turn: f64| turn.abs() >= fan.min_deg && (fan.port || turn >= 0.0);
        // The way out found last first: one step on, it is most often still one (the same
        // target course, turned towards on the same side).
        if let Some((target, side)) = self.way_out_hint {
            let starboard = (target - course_deg).rem_euclid(360.0);
            let turn = if side > 0.0 {
                starboard
            } else {
                starboard - 360.0
            };
            let turn = if turn.abs() >= 360.0 - 1e-9 {
                0.0
            } else {
                turn
            };
            if allowed(turn) && self.way_out_clear(from, course_deg, t_s, turn) {
                return true;
            }
        }
        let fan_deg = self.planner.options.traffic.way_out_fan_deg;
        let found = fan_turns(course_deg, fan_deg)
            .find(|&turn| allowed(turn) && self.way_out_clear(from, course_deg, t_s, turn));
        if let Some(turn) = found {
            self.way_out_hint = Some((normalize_course_deg(course_deg + turn), turn.signum()));
        }
        found.is_some()
    }

    /// Whether turning by `turn_deg` (signed, + starboard) at the largest rate from `from`
    /// on `course_deg` at `t_s`, then holding the new course, is a way out.
    fn way_out_clear(&mut self, from: Vec2, course_deg: f64, t_s: f64, turn_deg: f64) -> bool {
        let pl = self.planner;
        let s = pl.scenario;
        let tp: TrafficParams = pl.options.traffic;
        let dt = s.planner.time_step_s;
        let speed = s.ship.speed_kn;
        let bound = pl.safety_nm() + pl.slack_nm;
        let (mut p, mut c, mut t) = (from, course_deg, t_s);
        let side = turn_deg.signum();
        let mut left = turn_deg.abs();
        match pl.max_turn_deg {
            // The turn as the ship sails it, step by step (turn, then a step on the new
            // course): one step on, the rest of the way out is the same steps, so the
            // invariant carries exactly.
            Some(m) if left / m <= tp.way_out_max_turn_steps as f64 => {
                while left > 1e-9 {
                    let a = left.min(m);
                    c = normalize_course_deg(c + side * a);
                    let q = p + course_to_unit(c) * pl.step_nm;
                    if !self.run_clear(p, q, t, t + dt, bound) {
                        return false;
                    }
                    (p, t) = (q, t + dt);
                    left -= a;
                }
            }
            // A turn of very many steps (a short time step): chords of the turning circle,
            // with the sagitta added to the distances.
            Some(m) => {
                let r = pl.orbit_radius_nm;
                while left > 1e-9 {
                    let a = left.min(tp.way_out_chord_deg.max(m));
                    let half = (a / 2.0).to_radians();
                    let chord_dir = normalize_course_deg(c + side * a / 2.0);
                    let q = p + course_to_unit(chord_dir) * (2.0 * r * half.sin());
                    let t1 = t + dt * a / m;
                    if !self.run_clear(p, q, t, t1, bound + r * (1.0 - half.cos())) {
                        return false;
                    }
                    (p, c, t) = (q, normalize_course_deg(c + side * a), t1);
                    left -= a;
                }
            }
            // A ship without a limit turns within the next step.
            None => c = normalize_course_deg(c + turn_deg),
        }
        // Held until every threat is opening ... (the horizon is counted from the end of
        // the turn, which the way out, one step on, shares).
        let horizon_end = t + tp.way_out_horizon_s;
        let own = Mover::from_course(p, c, speed);
        let mut opening_s: f64 = 0.0;
        for &k in &self.threats {
            let v = &pl.vessels[k];
            let other = Mover {
                position: v.mover.at(t),
                velocity_kn: v.mover.velocity_kn,
            };
            opening_s = opening_s.max(cpa(&own, &other).tcpa_s);
        }
        // At least a step: the way out's first step (for a ship without a limit, the turn
        // and all) is checked like the others.
        let run_s = opening_s.clamp(dt, tp.way_out_horizon_s.max(dt));
        let q = p + course_to_unit(c) * distance_nm(speed, run_s);
        if !self.run_clear(p, q, t, t + run_s, bound) {
            return false;
        }
        (p, t) = (q, t + run_s);
        // ... and on, in steps of a minute or more, to a state safe against the static
        // obstacles with room to circle (or turn round, without a limit: a step) clear of
        // every vessel for the rest of the horizon, or, at the horizon, to one safe
        // against the static obstacles. Clear now is not enough: the vessels open from the
        // ship sailing on, not from one circling where she is, and a faster ship from
        // astern came on to where the ship had "room" (being-overtaken+obstacles
        // #5864791610405271765: no way out a step later, 0.014 Nm inside the distance).
        let room = bound + 2.0 * pl.orbit_radius_nm + pl.step_nm;
        let chunk_s = dt.max(60.0);
        loop {
            if self.planner.state_safe(p, c) {
                let pl = self.planner;
                if t >= horizon_end
                    || self
                        .threats
                        .iter()
                        .all(|&k| pl.vessels[k].step_clearance_nm(p, p, t, horizon_end) >= room)
                {
                    return true;
                }
            } else if t >= horizon_end {
                return false;
            }
            let q = p + course_to_unit(c) * distance_nm(speed, chunk_s);
            if self
                .planner
                .index
                .segment_nearest_below(p, q, bound)
                .is_some()
            {
                return false;
            }
            (p, t) = (q, t + chunk_s);
        }
    }

    /// Whether own ship running straight from `a` at `t0_s` to `b` at `t1_s` keeps
    /// `bound_nm` from the static obstacles and from every threat.
    fn run_clear(&self, a: Vec2, b: Vec2, t0_s: f64, t1_s: f64, bound_nm: f64) -> bool {
        let pl = self.planner;
        pl.index.segment_nearest_below(a, b, bound_nm).is_none()
            && self
                .threats
                .iter()
                .all(|&k| pl.vessels[k].step_clearance_nm(a, b, t0_s, t1_s) >= bound_nm)
    }

    /// The step to take instead of `chosen` (the step the route and the rules ask for, if
    /// any is admissible) when it leaves no way out and another step within the turn limit
    /// does: the one nearest `desired_deg`.
    pub(super) fn keep_a_way_out(
        &mut self,
        desired_deg: f64,
        chosen: Option<(f64, Vec2)>,
    ) -> Option<(f64, Vec2)> {
        let pl = self.planner;
        let dt = pl.scenario.planner.time_step_s;
        let t1 = self.t_s + dt;
        if !self.gather_threats(self.position, self.t_s) {
            return chosen;
        }
        if let Some((c, to)) = chosen {
            if self.has_way_out(to, c, t1, Fan::ANY) {
                return chosen;
            }
        }

        let (lo, hi) = match pl.max_turn_deg {
            Some(t) => (-t, t),
            None => (-180.0, 180.0),
        };
        let n = pl.options.traffic.way_out_scan.max(2);
        let want = crate::units::turn_deg(self.course_deg, desired_deg).clamp(lo, hi);
        let h = (hi - lo) / n as f64;
        // Outwards from the wanted turn, both sides in turn; then the limits and the
        // steps that land on a way out's target course, which the grid may step over
        // (they are the first steps of the ways out the last state had).
        let grid = (0..=n).flat_map(|j| [want + h * j as f64, want - h * j as f64]);
        let fan = fan_turns(self.course_deg, pl.options.traffic.way_out_fan_deg);
        for off in grid.chain([lo, hi]).chain(fan) {
            if off < lo - 1e-9 || off > hi + 1e-9 {
                continue;
            }
            let c = normalize_course_deg(self.course_deg + off);
            let to = self.position + course_to_unit(c) * pl.step_nm;
            // A way out ends in a state safe against the static obstacles, so it stands
            // for the static invariant too (a turn then a run is not among the states
            // `state_safe` knows).
            if self.step_safe(to) && self.has_way_out(to, c, t1, Fan::ANY) {
                return Some((c, to));
            }
        }
        chosen
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fan_holds_first_then_turns_onto_courses_true_smallest_first() {
        let turns: Vec<f64> = fan_turns(100.0, 15.0).collect();
        assert_eq!(turns[0], 0.0);
        // Onto 105° (starboard 5°), 90° (port 10°), 120°, 75°, ...
        assert!((turns[1] - 5.0).abs() < 1e-9 && (turns[2] + 10.0).abs() < 1e-9);
        assert!((turns[3] - 20.0).abs() < 1e-9 && (turns[4] + 25.0).abs() < 1e-9);
        assert!(turns.iter().all(|t| t.abs() <= 195.0 + 1e-9));
        // Every course true that is a multiple of 15° is a target, each way round that
        // turns at most 195°.
        for k in 0..24 {
            let target = 15.0 * k as f64;
            let starboard = (target - 100.0).rem_euclid(360.0);
            for (sign, size) in [(1.0, starboard), (-1.0, 360.0 - starboard)] {
                let found = turns.iter().any(|&t| {
                    t * sign > 0.0
                        && normalize_course_deg(100.0 + t) == normalize_course_deg(target)
                });
                assert_eq!(found, size <= 195.0 + 1e-9, "{target} by {sign}");
            }
        }
    }

    #[test]
    fn one_step_along_a_way_out_its_target_is_still_in_the_fan() {
        // A turn of 9.8° a step towards 15° from 276.2°, starboard: 98.8° to go.
        let (from, step) = (276.2, 9.8);
        for &turn in fan_turns(from, 15.0)
            .collect::<Vec<_>>()
            .iter()
            .filter(|t| t.abs() > step)
        {
            let next = normalize_course_deg(from + turn.signum() * step);
            let rest = turn - turn.signum() * step;
            assert!(
                fan_turns(next, 15.0).any(|t| (t - rest).abs() < 1e-6),
                "turn {turn}: {rest} from {next} is not in the fan"
            );
        }
    }
}
