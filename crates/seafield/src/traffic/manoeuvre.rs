//! What own ship can still do about another ship: the least distance over a manoeuvre
//! (turn at the largest rate onto a new course, then hold it), and whether any alteration
//! still keeps a distance — the test behind rule 17(a)(ii) for a stand-on ship, shared by
//! the planner (when to act) and the judge of the route (whether acting then was early).
//!
//! # Units
//! Nm, knots, seconds, degrees true.

use super::cpa::{Mover, closest_in_interval, closest_on_step, cpa};
use crate::geometry::Vec2;
use crate::units::{course_to_unit, normalize_course_deg, turn_deg};

/// Which sides an alteration may be made to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sides {
    /// To starboard only (rules 14(a) and 15; 17(c) for a crossing ship on the port side).
    Starboard,
    /// To either side.
    Either,
}

impl Sides {
    /// The signs of the turns allowed, starboard (+1) first.
    pub fn signs(self) -> &'static [f64] {
        match self {
            Sides::Starboard => &[1.0],
            Sides::Either => &[1.0, -1.0],
        }
    }
}

/// The alterations a look-ahead tries: from `min_deg` to `max_deg` in steps of
/// `increment_deg`, to the `sides` allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alterations {
    /// The smallest, degrees.
    pub min_deg: f64,
    /// The largest, degrees.
    pub max_deg: f64,
    /// The step between two tried, degrees.
    pub increment_deg: f64,
    /// The sides.
    pub sides: Sides,
}

/// How own ship moves: her speed, her time step and her largest turn in one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Speed, knots.
    pub speed_kn: f64,
    /// One step, s.
    pub step_s: f64,
    /// Largest course change in one step, degrees; `None` for none (turns in one step).
    pub max_turn_deg: Option<f64>,
}

impl Motion {
    fn step_nm(&self) -> f64 {
        self.speed_kn * self.step_s / 3600.0
    }
}

/// A lower bound of [`least_distance_nm`] whatever own ship does: the distance now less
/// how far the two can close within `horizon_s` at their speeds, Nm (may be negative).
/// A vessel whose bound is beyond what is asked needs no closer look: in a log of
/// thousands of AIS targets, most are.
pub fn least_distance_bound_nm(from: Vec2, motion: &Motion, other: &Mover, horizon_s: f64) -> f64 {
    let closing_kn = motion.speed_kn + other.velocity_kn.norm();
    from.distance(other.position) - closing_kn * horizon_s.max(0.0) / 3600.0
}

/// Whether own ship, turning from `from_course_deg` onto `course_deg` as
/// [`least_distance_nm`] has her, keeps at least `clear_nm` from `other` within
/// `horizon_s`: at once when [`least_distance_bound_nm`] says so, else by the exact
/// least distance.
pub fn keeps_clear(
    from: Vec2,
    from_course_deg: f64,
    course_deg: f64,
    motion: &Motion,
    other: &Mover,
    horizon_s: f64,
    clear_nm: f64,
) -> bool {
    least_distance_bound_nm(from, motion, other, horizon_s) >= clear_nm
        || least_distance_nm(from, from_course_deg, course_deg, motion, other, horizon_s)
            .is_none_or(|l| l >= clear_nm)
}

/// The least distance between own ship and `other` over `[0, horizon_s]` when own ship,
/// at `from` on `from_course_deg` at t = 0, turns onto `course_deg` at her largest rate
/// (step by step) and holds it. `None` when, after the turn, the ships are opening and the
/// manoeuvre had no turn (the distance now is all there is to it).
pub fn least_distance_nm(
    from: Vec2,
    from_course_deg: f64,
    course_deg: f64,
    motion: &Motion,
    other: &Mover,
    horizon_s: f64,
) -> Option<f64> {
    let mut p = from;
    let mut least = f64::INFINITY;
    let dt = motion.step_s;
    let mut turn_steps = 0;
    let turn = turn_steps_of(from, from_course_deg, course_deg, motion, horizon_s);
    for (i, (a, b)) in turn.enumerate() {
        let t0 = dt * i as f64;
        least = least.min(closest_on_step(a, b, t0, t0 + dt, other).distance_nm);
        (p, turn_steps) = (b, i + 1);
    }
    let t_end = dt * turn_steps as f64;
    let own = Mover::from_course(p, course_deg, motion.speed_kn);
    let later = Mover {
        position: other.at(t_end),
        velocity_kn: other.velocity_kn,
    };
    if cpa(&own, &later).tcpa_s > 0.0 {
        let rest = (horizon_s - t_end).max(0.0);
        least = least.min(closest_in_interval(&own, &later, 0.0, rest).distance_nm);
    } else if turn_steps == 0 {
        return None;
    }
    Some(least)
}

/// The steps of own ship's turn from `from_course_deg` onto `course_deg` at her largest
/// rate, each from its start to its end (none without a turn limit: she turns within the
/// next step, or when the course is reached already). Only those that begin within
/// `horizon_s`: beyond it they do not matter, and a ship that turns a hair a step would
/// otherwise be stepped through a turn of 10³⁰⁰ steps (a fuzzed `max_turn_rate` of
/// 1e-320 ran for ever).
pub fn turn_steps_of(
    from: Vec2,
    from_course_deg: f64,
    course_deg: f64,
    motion: &Motion,
    horizon_s: f64,
) -> impl Iterator<Item = (Vec2, Vec2)> {
    let turn = turn_deg(from_course_deg, course_deg);
    let m = motion.max_turn_deg.unwrap_or(180.0);
    let within = (horizon_s / motion.step_s).ceil().max(0.0) as usize + 1;
    let steps = motion
        .max_turn_deg
        .map_or(0, |m| (turn.abs() / m - 1e-9).ceil().max(0.0) as usize)
        .min(within);
    let step_nm = motion.step_nm();
    let (mut p, mut c) = (from, from_course_deg);
    (0..steps).map(move |i| {
        c = normalize_course_deg(c + turn.signum() * m.min(turn.abs() - m * i as f64));
        let b = p + course_to_unit(c) * step_nm;
        let a = std::mem::replace(&mut p, b);
        (a, b)
    })
}

/// Whether own ship, holding `course_deg` from `from` for one more step, would then still
/// have an alteration (of the `alterations`) that keeps every one of `others` at its clear
/// distance
/// (`(mover, clear_nm)`) within the horizon. False means she must act now: a stand-on
/// ship may act alone once it is apparent that the other will not (rule 17(a)(ii)), and
/// this is the latest moment it can still help — with several ships, all of them at once.
/// `course_ok` says which courses the coast leaves open (`|_| true` in open water).
pub fn can_wait_a_step(
    from: Vec2,
    course_deg: f64,
    motion: &Motion,
    others: &[(Mover, f64)],
    horizon_s: f64,
    alterations: Alterations,
    course_ok: impl Fn(f64) -> bool,
) -> bool {
    let Alterations {
        min_deg: min,
        max_deg: max,
        increment_deg: increment,
        sides,
    } = alterations;
    let ahead = from + course_to_unit(course_deg) * motion.step_nm();
    let later = |m: &Mover| Mover {
        position: m.at(motion.step_s),
        velocity_kn: m.velocity_kn,
    };
    let mut d = min;
    while d <= max + 1e-9 {
        for &sign in sides.signs() {
            let c = normalize_course_deg(course_deg + sign * d);
            if !course_ok(c) {
                continue;
            }
            let clear = others.iter().all(|(m, clear_nm)| {
                let m = later(m);
                keeps_clear(ahead, course_deg, c, motion, &m, horizon_s, *clear_nm)
            });
            if clear {
                return true;
            }
        }
        d += increment.max(1e-3);
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    const WIDE: Alterations = Alterations {
        min_deg: 30.0,
        max_deg: 150.0,
        increment_deg: 10.0,
        sides: Sides::Either,
    };

    const FAST: Motion = Motion {
        speed_kn: 10.0,
        step_s: 30.0,
        max_turn_deg: None,
    };

    #[test]
    fn a_ship_that_turns_a_hair_a_step_is_stepped_only_within_the_horizon() {
        // At 1e-300° a step the turn onto 90° takes more steps than any loop can run (a
        // fuzzed scenario with max_turn_rate = 1e-320 ran for ever). Within the horizon
        // she sails north, straight into the ship coming south 5 Nm ahead: they meet at
        // 15 min, 2.5 Nm on.
        let m = Motion {
            max_turn_deg: Some(1e-300),
            ..FAST
        };
        let other = Mover::from_course(Vec2::new(0.0, 5.0), 180.0, 10.0);
        let got = least_distance_nm(Vec2::ZERO, 0.0, 90.0, &m, &other, 1800.0).unwrap();
        assert!(got < 1e-9, "{got}");
        // Within 60 s, the steps beginning at 0, 30 and 60 s.
        let steps = turn_steps_of(Vec2::ZERO, 0.0, 90.0, &m, 60.0)
            .last()
            .unwrap();
        assert!((steps.1.y - 3.0 * m.step_nm()).abs() < 1e-12, "{steps:?}");
    }

    #[test]
    fn least_distance_matches_dense_sampling() {
        // Own ship turns from north to 60° at 10° a step; the other crosses from the east.
        let other = Mover::from_course(Vec2::new(4.0, 2.0), 270.0, 12.0);
        let m = Motion {
            max_turn_deg: Some(10.0),
            ..FAST
        };
        let got = least_distance_nm(Vec2::ZERO, 0.0, 60.0, &m, &other, 3600.0).unwrap();
        // Independent: the same turn integrated in fine time steps (step k is sailed on
        // min(10·(k + 1), 60) degrees).
        let (mut p, mut best) = (Vec2::ZERO, f64::INFINITY);
        let n = 36_000;
        let dt = 3600.0 / n as f64;
        for i in 0..=n {
            let t = dt * i as f64;
            best = best.min(p.distance(other.at(t)));
            let k = (t / 30.0).floor();
            let heading = (10.0 * (k + 1.0)).min(60.0);
            p += course_to_unit(heading) * (10.0 * dt / 3600.0);
        }
        assert!(
            (got - best).abs() < 1e-3,
            "closed form {got}, sampled {best}"
        );
    }

    #[test]
    fn a_ship_far_off_can_wait_one_close_alongside_cannot() {
        let far = Mover::from_course(Vec2::new(0.0, -8.0), 0.0, 16.0);
        assert!(can_wait_a_step(
            Vec2::ZERO,
            0.0,
            &FAST,
            &[(far, 1.3)],
            1200.0,
            WIDE,
            |_| true
        ));
        // Overtaking fast from 0.9 Nm on the same track: nothing gets 1.3 Nm now.
        let close = Mover::from_course(Vec2::new(0.0, -0.9), 0.0, 30.0);
        assert!(!can_wait_a_step(
            Vec2::ZERO,
            0.0,
            &FAST,
            &[(close, 1.3)],
            1200.0,
            WIDE,
            |_| true
        ));
        // Either alone leaves a way out; both at once, from either side, do not.
        let port = Mover::from_course(Vec2::new(-1.6, -1.0), 30.0, 20.0);
        let starboard = Mover::from_course(Vec2::new(1.6, -1.0), 330.0, 20.0);
        let both = [(port, 1.3), (starboard, 1.3)];
        let alone =
            |m: Mover| can_wait_a_step(Vec2::ZERO, 0.0, &FAST, &[(m, 1.3)], 1200.0, WIDE, |_| true);
        let jointly = can_wait_a_step(Vec2::ZERO, 0.0, &FAST, &both, 1200.0, WIDE, |_| true);
        // And a coast that leaves no course open leaves no waiting either.
        let far = Mover::from_course(Vec2::new(0.0, -8.0), 0.0, 16.0);
        assert!(!can_wait_a_step(
            Vec2::ZERO,
            0.0,
            &FAST,
            &[(far, 1.3)],
            1200.0,
            WIDE,
            |_| false
        ));
        assert!(alone(port) && alone(starboard) && !jointly);
    }
}
