//! Seeded encounters with other vessels: one to three targets on a collision course with
//! own ship, each set up to be a given class of the collision regulations at t = 0, with
//! or without static obstacles beside the track.
//!
//! They are a family of their own ([`EncounterCategory`]), not more [`super::Category`]
//! values: the static categories' mixed sequence cycles [`super::Category::ALL`], and
//! adding to it would move every static benchmark number.
//!
//! # Construction
//! Own ship starts at a random place (±20 Nm) on a random course C, at 5–20 kn, with the
//! goal straight ahead beyond the last encounter (3–8 Nm past where she would meet the
//! last target). Half of the ships turn at most 10–40°/min. Each target has a meeting
//! time T (12–60 min), a course and speed for its class, and a signed miss distance d
//! with |d| ≤ [`MAX_MISS_FRACTION`] × safety. It is put where it is at T a distance d from
//! own ship's position at T, *across the relative velocity* w: the relative position is
//! then `d·n + w·(t − T)` with n ⊥ w, so without action the straight-line TCPA is exactly
//! T and the DCPA exactly |d|, below the safety distance: every target is a real threat.
//!
//! A draw is kept only when, at t = 0, every target:
//! - classifies ([`colregs::classify`], the scenario's own settings) as the class it was
//!   drawn for;
//! - has a straight-line DCPA below the safety distance and 0 < TCPA ≤ 60 min;
//! - starts at least the safety distance + its radius + [`START_MARGIN_NM`] from own ship;
//! - passes every other target at [`TARGET_SEPARATION_NM`] or more (they do not avoid one
//!   another; a draw where they would collide is not a realistic picture);
//!
//! - and the targets together leave own ship a way out: one manoeuvre from the start —
//!   turn at her largest rate onto a course (every [`ESCAPE_COURSE_STEP_DEG`], holding
//!   on included), then hold it — keeps every target at the safety distance plus its
//!   radius, at every moment, for [`ESCAPE_HORIZON_S`] ([`escapable`]; in open water:
//!   the islands below are not weighed). Without it a slow, turn-limited ship met by a
//!   fast one could be run down whatever she did (one in some 20 000 draws): no planner
//!   could keep the distance, and the encounter would test nothing;
//!
//! and, with obstacles, when the 2–5 circles (radius 0.2–1 Nm) keep clear of the straight
//! track (safety + 0.5 Nm), of the start and the goal (safety + [`super::ENDPOINT_MARGIN_NM`])
//! and of every target's own track until own ship would arrive (0.3 Nm: no target runs
//! aground), and [`super::feasibility_by_grid`] proves the scenario statically feasible.
//! Draws that fail are redrawn from a derived seed; after as many draws as the static
//! categories allow, those of [`FALLBACK_SEED`] are used (a unit test checks that one
//! passes), named after the seed asked for.
//!
//! # Units
//! Nm, knots, seconds, degrees true; x east, y north.

use std::fmt;

use super::{
    ATTEMPTS, ENDPOINT_MARGIN_NM, Feasibility, Rng, circle, feasibility_by_grid,
    generation_cell_nm, mix,
};
use crate::geometry::{Vec2, point_segment_distance};
use crate::model::{DEFAULT_GOAL_RADIUS_NM, Goal, PlannerConfig, Scenario, Ship, Vessel};
use crate::traffic::colregs::{self, Encounter, ShipState};
use crate::traffic::cpa::{Mover, cpa};
use crate::traffic::manoeuvre;
use crate::units::{SECONDS_PER_HOUR, course_to_unit, normalize_course_deg};

/// The largest straight-line miss distance of a generated target, as a fraction of the
/// safety distance: well below it, so that no rounding makes a target harmless.
pub const MAX_MISS_FRACTION: f64 = 0.6;

/// A target starts at least this much beyond the safety distance plus its radius from own
/// ship, Nm: the encounter is ahead, not already lost. Beyond the 2 Nm at which rule
/// 17(a)(ii) lets a stand-on ship act, plus room to act: a faster ship overtaking from
/// 0.5 Nm beyond the distance cannot be kept clear of by a slower one, whatever she does.
pub const START_MARGIN_NM: f64 = 3.0;

/// Targets of one scenario pass one another at least this far apart, centre to centre, Nm.
pub const TARGET_SEPARATION_NM: f64 = 0.5;

/// Earliest and latest meeting time, s (12 and 60 minutes: overtaking closes slowly, and
/// must start [`START_MARGIN_NM`] away).
pub const MEETING_S: (f64, f64) = (720.0, 3600.0);

/// Own ship's and the targets' speeds, knots.
pub const SPEED_KN: (f64, f64) = (5.0, 20.0);

/// The turn-rate limit of the half of own ships that have one, degrees per minute.
pub const TURN_RATE_DEG_PER_MIN: (f64, f64) = (10.0, 40.0);

/// The courses of the way-out witness ([`escapable`]) are this many degrees apart.
pub const ESCAPE_COURSE_STEP_DEG: f64 = 5.0;

/// How long the way-out witness ([`escapable`]) must keep every target clear, s: beyond
/// the latest meeting time ([`MEETING_S`]).
pub const ESCAPE_HORIZON_S: f64 = 2.0 * MEETING_S.1;

/// The seed whose draws are used when none of a seed's draws passes.
pub const FALLBACK_SEED: u64 = 0;

/// The situation: one target of a class, or a mix of two or three.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EncounterKind {
    /// Rule 14: one target on a reciprocal course (within 3°), nearly dead ahead.
    HeadOn,
    /// Rule 15: one target crossing from starboard (its course 20–160° to port of own):
    /// own ship gives way.
    CrossingGiveWay,
    /// Rule 15: one target crossing from port (20–160° to starboard): own ship stands on.
    CrossingStandOn,
    /// Rule 13: own ship (8–20 kn) comes up on a slower target (at least 3 kn slower)
    /// ahead on a course within 20° of hers.
    Overtaking,
    /// Rule 13: a target at least 3 kn faster comes up from astern within 20° of own
    /// course; own ship stands on.
    BeingOvertaken,
    /// Two targets, each of one of the five classes above (drawn at random).
    TwoShip,
    /// Three targets, each of one of the five classes above.
    ThreeShip,
}

impl EncounterKind {
    /// Every kind, in the order [`EncounterCategory::ALL`] has them.
    pub const ALL: [EncounterKind; 7] = [
        EncounterKind::HeadOn,
        EncounterKind::CrossingGiveWay,
        EncounterKind::CrossingStandOn,
        EncounterKind::Overtaking,
        EncounterKind::BeingOvertaken,
        EncounterKind::TwoShip,
        EncounterKind::ThreeShip,
    ];

    /// The kind's name in reports and on command lines.
    pub fn name(self) -> &'static str {
        match self {
            EncounterKind::HeadOn => "head-on",
            EncounterKind::CrossingGiveWay => "crossing-give-way",
            EncounterKind::CrossingStandOn => "crossing-stand-on",
            EncounterKind::Overtaking => "overtaking",
            EncounterKind::BeingOvertaken => "being-overtaken",
            EncounterKind::TwoShip => "two-ship",
            EncounterKind::ThreeShip => "three-ship",
        }
    }

    /// The class of a single-target kind; `None` for the mixes.
    pub fn class(self) -> Option<Encounter> {
        match self {
            EncounterKind::HeadOn => Some(Encounter::HeadOn),
            EncounterKind::CrossingGiveWay => Some(Encounter::CrossingGiveWay),
            EncounterKind::CrossingStandOn => Some(Encounter::CrossingStandOn),
            EncounterKind::Overtaking => Some(Encounter::Overtaking),
            EncounterKind::BeingOvertaken => Some(Encounter::BeingOvertaken),
            EncounterKind::TwoShip | EncounterKind::ThreeShip => None,
        }
    }

    /// How many targets it has.
    pub fn targets(self) -> usize {
        match self {
            EncounterKind::TwoShip => 2,
            EncounterKind::ThreeShip => 3,
            _ => 1,
        }
    }
}

/// The classes a generated target can have, in the order reports list them.
pub const CLASSES: [Encounter; 5] = [
    Encounter::HeadOn,
    Encounter::CrossingGiveWay,
    Encounter::CrossingStandOn,
    Encounter::Overtaking,
    Encounter::BeingOvertaken,
];

/// A class's name in reports: as the single-target kind of that class.
pub fn class_name(class: Encounter) -> &'static str {
    match class {
        Encounter::Safe => "safe",
        Encounter::HeadOn => "head-on",
        Encounter::CrossingGiveWay => "crossing-give-way",
        Encounter::CrossingStandOn => "crossing-stand-on",
        Encounter::Overtaking => "overtaking",
        Encounter::BeingOvertaken => "being-overtaken",
    }
}

/// A kind of encounter, with or without static obstacles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EncounterCategory {
    /// The targets.
    pub kind: EncounterKind,
    /// With 2–5 circles beside the track (see the module documentation).
    pub obstacles: bool,
}

impl EncounterCategory {
    /// Every category, in the order [`generate_encounter_mixed`] cycles through them: each
    /// kind without, then with obstacles.
    pub const ALL: [EncounterCategory; 14] = {
        let mut all = [EncounterCategory {
            kind: EncounterKind::HeadOn,
            obstacles: false,
        }; 14];
        let mut i = 0;
        while i < 14 {
            all[i] = EncounterCategory {
                kind: EncounterKind::ALL[i / 2],
                obstacles: i % 2 == 1,
            };
            i += 1;
        }
        all
    };

    /// The name in reports, file names and on command lines: the kind's, followed by
    /// `+obstacles` with obstacles (`head-on`, `head-on+obstacles`).
    pub fn name(self) -> &'static str {
        const NAMES: [&str; 14] = [
            "head-on",
            "head-on+obstacles",
            "crossing-give-way",
            "crossing-give-way+obstacles",
            "crossing-stand-on",
            "crossing-stand-on+obstacles",
            "overtaking",
            "overtaking+obstacles",
            "being-overtaken",
            "being-overtaken+obstacles",
            "two-ship",
            "two-ship+obstacles",
            "three-ship",
            "three-ship+obstacles",
        ];
        NAMES[self.position()]
    }

    /// Index into [`EncounterCategory::ALL`].
    fn position(self) -> usize {
        let k = EncounterKind::ALL
            .iter()
            .position(|&k| k == self.kind)
            .unwrap_or(0);
        2 * k + usize::from(self.obstacles)
    }

    /// The category with this name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    fn index(self) -> u64 {
        // Away from the static categories' indices (0–9), so that the streams differ.
        100 + self.position() as u64
    }
}

impl fmt::Display for EncounterCategory {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a generated target was set up to be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// Index into the scenario's vessels.
    pub vessel: usize,
    /// Its class at t = 0.
    pub class: Encounter,
    /// When own ship, holding course and speed, would pass closest, s.
    pub meeting_s: f64,
    /// How close, Nm (centre to centre): the straight-line DCPA.
    pub miss_nm: f64,
}

/// A generated encounter scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratedEncounter {
    /// What kind of situation it is.
    pub category: EncounterCategory,
    /// The seed: `generate_encounter(category, seed)` gives this scenario again.
    pub seed: u64,
    /// The scenario; it validates.
    pub scenario: Scenario,
    /// Ground truth: always [`Feasibility::Feasible`]: statically, proven on the grid;
    /// against the targets, a way out in open water ([`escapable`]).
    pub feasibility: Feasibility,
    /// The targets, one per vessel, in order.
    pub targets: Vec<Target>,
}

/// The encounter scenario of `category` for `seed`: always the same for the same
/// arguments. The name is e.g. `head-on+obstacles #7`. See the module documentation.
pub fn generate_encounter(category: EncounterCategory, seed: u64) -> GeneratedEncounter {
    let name = format!("{} #{seed}", category.name());
    let (scenario, targets) = draw_seed(category, seed, &name)
        .or_else(|| draw_seed(category, FALLBACK_SEED, &name))
        .expect("a draw of the fallback seed passes (unit test)");
    GeneratedEncounter {
        category,
        seed,
        scenario,
        feasibility: Feasibility::Feasible,
        targets,
    }
}

/// The `index`-th scenario of the mixed sequence of every encounter category:
/// [`EncounterCategory::ALL`] in order (`index % 14`), each with a seed derived from `seed`
/// and `index`; the derived seed is the result's `seed`.
pub fn generate_encounter_mixed(index: u64, seed: u64) -> GeneratedEncounter {
    let all = EncounterCategory::ALL;
    let category = all[(index % all.len() as u64) as usize];
    generate_encounter(category, mix(&[seed, index, 0xE5C0]))
}

/// The first of [`ATTEMPTS`] draws for `seed` that passes every check.
fn draw_seed(
    category: EncounterCategory,
    seed: u64,
    name: &str,
) -> Option<(Scenario, Vec<Target>)> {
    (0..ATTEMPTS).find_map(|attempt| {
        let mut rng = Rng::new(mix(&[seed, category.index(), attempt]));
        draw(&mut rng, category, name)
    })
}

/// Course and speed of a target of `class` against own ship's course `own_deg` and speed
/// `own_kn` (which it may change: an overtaking own ship must be faster), or `None` when
/// the class is impossible at that speed.
fn class_motion(rng: &mut Rng, class: Encounter, own_deg: f64, own_kn: f64) -> Option<(f64, f64)> {
    let (lo, hi) = SPEED_KN;
    let (delta, speed) = match class {
        Encounter::HeadOn => (180.0 + rng.range(-3.0, 3.0), rng.range(lo, hi)),
        Encounter::CrossingGiveWay => (-rng.range(20.0, 160.0), rng.range(lo, hi)),
        Encounter::CrossingStandOn => (rng.range(20.0, 160.0), rng.range(lo, hi)),
        Encounter::Overtaking => {
            if own_kn < lo + 3.0 {
                return None;
            }
            (rng.range(-20.0, 20.0), rng.range(lo, own_kn - 3.0))
        }
        Encounter::BeingOvertaken => {
            if own_kn > hi - 3.0 {
                return None;
            }
            (rng.range(-20.0, 20.0), rng.range(own_kn + 3.0, hi))
        }
        Encounter::Safe => return None,
    };
    Some((normalize_course_deg(own_deg + delta), speed))
}

/// Own speed that allows every class in `classes`: faster than 8 kn to overtake, slower
/// than 17 kn to be overtaken.
fn own_speed(rng: &mut Rng, classes: &[Encounter]) -> f64 {
    let (mut lo, mut hi) = SPEED_KN;
    if classes.contains(&Encounter::Overtaking) {
        lo = lo.max(8.0);
    }
    if classes.contains(&Encounter::BeingOvertaken) {
        hi = hi.min(17.0);
    }
    rng.range(lo, hi)
}

/// Tries for one target before the whole draw is given up.
const TARGET_TRIES: usize = 16;

/// One target of `class` for own ship `own` (see the module documentation), or `None`
/// when this try fails a check: its class at t = 0, the threat, the start distance, or the
/// separation from the targets already drawn.
fn draw_target(
    rng: &mut Rng,
    class: Encounter,
    own_state: &ShipState,
    cfg: &colregs::ColregsConfig,
    safety: f64,
    others: &[Vessel],
) -> Option<(Vessel, Target)> {
    let own = own_state.mover();
    let (t_course, t_speed) = class_motion(rng, class, own_state.course_deg, own_state.speed_kn)?;
    let meeting_s = rng.range(MEETING_S.0, MEETING_S.1);
    let radius_nm = rng.range(0.05, 0.2);
    let velocity = course_to_unit(t_course) * t_speed;
    let w = velocity - own.velocity_kn;
    let n = w.normalized()?.perp();
    // A head-on target must stay within the bearing sector: the miss distance is a
    // lateral offset seen from the start, limited to about 3° of it.
    let range0 = w.norm() * meeting_s / SECONDS_PER_HOUR;
    let mut max_miss = MAX_MISS_FRACTION * safety;
    if class == Encounter::HeadOn {
        max_miss = max_miss.min(range0 * 3f64.to_radians().tan());
    }
    let miss = rng.range(-max_miss, max_miss);
    let meet = own.at(meeting_s) + n * miss;
    let position = meet - velocity * (meeting_s / SECONDS_PER_HOUR);
    let vessel = Vessel {
        position,
        course_deg: t_course,
        speed_kn: t_speed,
        radius_nm,
    };
    if colregs::classify(own_state, &ShipState::from(&vessel), cfg) != class {
        return None;
    }
    let c = cpa(&own, &Mover::from_vessel(&vessel));
    if !(c.dcpa_nm < safety && c.tcpa_s > 0.0 && c.tcpa_s <= MEETING_S.1) {
        return None;
    }
    if position.distance(own_state.position) < safety + radius_nm + START_MARGIN_NM {
        return None;
    }
    let apart = others.iter().all(|o| {
        let c = cpa(&Mover::from_vessel(o), &Mover::from_vessel(&vessel));
        let least = if c.tcpa_s > 0.0 {
            c.dcpa_nm
        } else {
            o.position.distance(position)
        };
        least >= TARGET_SEPARATION_NM
    });
    if !apart {
        return None;
    }
    Some((
        vessel,
        Target {
            vessel: others.len(),
            class,
            meeting_s: c.tcpa_s,
            miss_nm: c.dcpa_nm,
        },
    ))
}

fn draw(rng: &mut Rng, category: EncounterCategory, name: &str) -> Option<(Scenario, Vec<Target>)> {
    let planner = PlannerConfig::default();
    let colregs_cfg = colregs::ColregsConfig::default();
    let safety = planner.safety_distance_nm;
    let classes: Vec<Encounter> = match category.kind.class() {
        Some(c) => vec![c],
        None => (0..category.kind.targets())
            .map(|_| CLASSES[rng.int(0, CLASSES.len() - 1)])
            .collect(),
    };
    let start = Vec2::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0));
    let course_deg = rng.range(0.0, 360.0);
    let speed_kn = own_speed(rng, &classes);
    let max_turn_rate_deg_per_min = rng
        .chance(0.5)
        .then(|| rng.range(TURN_RATE_DEG_PER_MIN.0, TURN_RATE_DEG_PER_MIN.1));
    let own_state = ShipState {
        position: start,
        course_deg,
        speed_kn,
    };

    let mut vessels: Vec<Vessel> = Vec::with_capacity(classes.len());
    let mut targets = Vec::with_capacity(classes.len());
    for &class in &classes {
        // Each target is redrawn on its own, so that a mix of three is not rejected for
        // one bad target.
        let (vessel, target) = (0..TARGET_TRIES)
            .find_map(|_| draw_target(rng, class, &own_state, &colregs_cfg, safety, &vessels))?;
        vessels.push(vessel);
        targets.push(target);
    }

    if !escapable(
        &own_state,
        max_turn_rate_deg_per_min,
        planner.time_step_s,
        safety,
        &vessels,
    ) {
        return None;
    }
    let last_s = targets.iter().map(|t| t.meeting_s).fold(0.0, f64::max);
    let dir = course_to_unit(course_deg);
    let length = speed_kn * last_s / SECONDS_PER_HOUR + rng.range(3.0, 8.0);
    let goal = start + dir * length;
    let arrival_s = length / speed_kn * SECONDS_PER_HOUR;
    let obstacles = if category.obstacles {
        let n = rng.int(2, 5);
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            for _ in 0..20 {
                let r = rng.range(0.2, 1.0);
                let side = rng.sign();
                let across = side * (r + safety + 0.5 + rng.range(0.0, 5.0));
                let c = start + dir * rng.range(0.0, length) + dir.perp() * across;
                let keep = safety + ENDPOINT_MARGIN_NM + 0.05;
                let clear_of_track = point_segment_distance(c, start, goal) - r >= safety + 0.5;
                let clear_of_ends = c.distance(start) - r >= keep && c.distance(goal) - r >= keep;
                let clear_of_targets = vessels.iter().all(|v| {
                    let m = Mover::from_vessel(v);
                    point_segment_distance(c, m.at(0.0), m.at(arrival_s)) - r >= v.radius_nm + 0.3
                });
                if clear_of_track && clear_of_ends && clear_of_targets {
                    out.push(circle(c, r));
                    break;
                }
            }
        }
        if out.is_empty() {
            return None;
        }
        out
    } else {
        Vec::new()
    };

    let scenario = Scenario {
        name: Some(name.to_owned()),
        ship: Ship {
            position: start,
            course_deg,
            speed_kn,
            max_turn_rate_deg_per_min,
        },
        goal: Goal {
            position: goal,
            radius_nm: DEFAULT_GOAL_RADIUS_NM,
        },
        obstacles,
        vessels,
        colregs: colregs_cfg,
        planner,
    };
    scenario.validate().ok()?;
    if feasibility_by_grid(&scenario, generation_cell_nm(&scenario)) != Some(Feasibility::Feasible)
    {
        return None;
    }
    Some((scenario, targets))
}

/// Whether own ship (`own` at t = 0, turning at most `max_turn_rate_deg_per_min`, in steps
/// of `step_s`) has a way out of the `vessels`: a turn at her largest rate onto one of the
/// courses [`ESCAPE_COURSE_STEP_DEG`] apart from her own (none, either side, up to 180°),
/// then that course held, that keeps every vessel at `safety_nm` plus its radius over
/// [`ESCAPE_HORIZON_S`], each step's closest approach in closed form
/// ([`manoeuvre::least_distance_nm`]). Static obstacles are not weighed.
pub fn escapable(
    own: &ShipState,
    max_turn_rate_deg_per_min: Option<f64>,
    step_s: f64,
    safety_nm: f64,
    vessels: &[Vessel],
) -> bool {
    let motion = manoeuvre::Motion {
        speed_kn: own.speed_kn,
        step_s,
        max_turn_deg: max_turn_rate_deg_per_min.map(|r| r * step_s / 60.0),
    };
    let movers: Vec<(Mover, f64)> = vessels
        .iter()
        .map(|v| (Mover::from_vessel(v), safety_nm + v.radius_nm))
        .collect();
    let n = (180.0 / ESCAPE_COURSE_STEP_DEG).round() as i32;
    (-n..=n).any(|k| {
        let course = normalize_course_deg(own.course_deg + k as f64 * ESCAPE_COURSE_STEP_DEG);
        movers.iter().all(|(m, required)| {
            let least = manoeuvre::least_distance_nm(
                own.position,
                own.course_deg,
                course,
                &motion,
                m,
                ESCAPE_HORIZON_S,
            );
            // None: holding on, the two are opening already: the distance now is the least.
            least.unwrap_or_else(|| own.position.distance(m.position)) >= *required
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_distinct() {
        let names: Vec<&str> = EncounterCategory::ALL.iter().map(|c| c.name()).collect();
        for (i, c) in EncounterCategory::ALL.into_iter().enumerate() {
            assert_eq!(EncounterCategory::from_name(c.name()), Some(c));
            assert!(!names[..i].contains(&names[i]));
            assert_eq!(c.position(), i);
            let expected = if c.obstacles {
                format!("{}+obstacles", c.kind.name())
            } else {
                c.kind.name().to_owned()
            };
            assert_eq!(c.name(), expected);
        }
        assert_eq!(EncounterCategory::from_name("u-trap"), None);
        assert_eq!(EncounterCategory::ALL[1].name(), "head-on+obstacles");
    }

    /// The fallback: the fixed seed's draws pass for every category.
    #[test]
    fn fallback_seed_passes() {
        for c in EncounterCategory::ALL {
            assert!(
                draw_seed(c, FALLBACK_SEED, "fallback").is_some(),
                "{c}: no draw of the fallback seed passes"
            );
        }
    }

    /// Most draws pass, so that generation stays fast and the fallback is rare.
    #[test]
    fn most_draws_pass() {
        for c in EncounterCategory::ALL {
            let ok = (0..40)
                .filter(|&s| {
                    let mut rng = Rng::new(mix(&[s, c.index(), 0]));
                    draw(&mut rng, c, "x").is_some()
                })
                .count();
            assert!(ok >= 25, "{c}: only {ok} of 40 draws pass");
        }
    }

    /// Seed 5's crossing ship at 14.9 kn from port against own ship at 5.1 kn turning
    /// 10.6°/min: the best turn-and-hold manoeuvre keeps 1.009 Nm of the 1.054 Nm required
    /// (an independent brute force found the same), so it has no way out; the draw now
    /// made for that seed has one.
    #[test]
    fn a_ship_that_could_not_be_kept_clear_of_is_no_longer_drawn() {
        let own = ShipState {
            position: Vec2::new(15.3190636293375, -7.625980443181607),
            course_deg: 335.61114556074006,
            speed_kn: 5.088552888296879,
        };
        let vessel = Vessel {
            position: Vec2::new(11.048260402944978, -6.317876259853331),
            course_deg: 96.71976582103781,
            speed_kn: 14.926886685107778,
            radius_nm: 0.053957455024804035,
        };
        let rate = Some(10.622815583349738);
        assert!(!escapable(
            &own,
            rate,
            30.0,
            1.0,
            std::slice::from_ref(&vessel)
        ));
        // Without the turn limit she turns away in time.
        assert!(escapable(&own, None, 30.0, 1.0, &[vessel]));
        let g = generate_encounter(
            EncounterCategory::from_name("crossing-stand-on").unwrap(),
            5962162799850364094,
        );
        let s = &g.scenario;
        let own = ShipState {
            position: s.ship.position,
            course_deg: s.ship.course_deg,
            speed_kn: s.ship.speed_kn,
        };
        assert!(escapable(
            &own,
            s.ship.max_turn_rate_deg_per_min,
            30.0,
            1.0,
            &s.vessels
        ));
    }

    /// [`escapable`] against a brute force: own ship stepped through each manoeuvre by
    /// hand, the distance sampled 20 times a step, over random single targets.
    #[test]
    fn the_way_out_agrees_with_sampling_every_manoeuvre() {
        let mut rng = Rng::new(7);
        let (mut yes, mut no) = (0, 0);
        for _ in 0..300 {
            let own = ShipState {
                position: Vec2::ZERO,
                course_deg: rng.range(0.0, 360.0),
                speed_kn: rng.range(5.0, 20.0),
            };
            let rate = rng.chance(0.7).then(|| rng.range(5.0, 40.0));
            // On a collision course: it meets own ship (holding on) after `meet_s`, missing
            // her by at most half a mile.
            let (course_deg, speed_kn) = (rng.range(0.0, 360.0), rng.range(0.0, 25.0));
            let meet_h = rng.range(120.0, 1500.0) / 3600.0;
            let own_v = course_to_unit(own.course_deg) * own.speed_kn;
            let w = course_to_unit(course_deg) * speed_kn - own_v;
            let miss = w
                .normalized()
                .map_or(Vec2::ZERO, |u| u.perp() * rng.range(-0.5, 0.5));
            let vessel = Vessel {
                position: own_v * meet_h - course_to_unit(course_deg) * speed_kn * meet_h + miss,
                course_deg,
                speed_kn,
                radius_nm: rng.range(0.0, 0.3),
            };
            let required = 1.0 + vessel.radius_nm;
            if vessel.position.norm() < required + 0.05 {
                continue;
            }
            let (step_s, samples) = (30.0, 20);
            let max_turn = rate.map_or(180.0, |r| r * step_s / 60.0);
            let step_nm = own.speed_kn * step_s / 3600.0;
            let m = Mover::from_vessel(&vessel);
            let mut best = f64::NEG_INFINITY;
            for k in -36..=36 {
                let target = own.course_deg + 5.0 * k as f64;
                let (mut p, mut c, mut least) = (own.position, own.course_deg, f64::INFINITY);
                let steps = (ESCAPE_HORIZON_S / step_s) as usize;
                for i in 0..steps {
                    // Each step turns by at most the limit at its start, then runs straight.
                    let left = crate::units::turn_deg(c, target);
                    c += left.signum() * left.abs().min(max_turn);
                    let q = p + course_to_unit(c) * step_nm;
                    for j in 0..samples {
                        let f = j as f64 / samples as f64;
                        let t = (i as f64 + f) * step_s;
                        least = least.min((p + (q - p) * f).distance(m.at(t)));
                    }
                    p = q;
                }
                best = best.max(least - required);
            }
            // Sampling can only overestimate the least distance, by a little.
            if best.abs() < 0.02 {
                continue;
            }
            let got = escapable(&own, rate, step_s, 1.0, std::slice::from_ref(&vessel));
            assert_eq!(
                got,
                best > 0.0,
                "{own:?} {rate:?} {vessel:?}: sampled {best}"
            );
            if got { yes += 1 } else { no += 1 }
        }
        assert!(yes > 50 && no > 20, "{yes} {no}");
    }
}
