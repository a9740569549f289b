//! The scenario: own ship, goal, obstacles, other vessels, planner settings, and their
//! validation.
//!
//! # Units
//! Positions in Nm (x east, y north), speeds in knots, courses in degrees true, times in
//! seconds, turn rates in degrees per minute.

use crate::geometry::Vec2;
use crate::obstacle::{Circle, Nearest, Obstacle, Polygon};

/// Own ship at the start of the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Ship {
    /// Start position, Nm.
    pub position: Vec2,
    /// Initial course, degrees true.
    pub course_deg: f64,
    /// Constant speed through the water, knots, `> 0`.
    pub speed_kn: f64,
    /// Largest rate of turn, degrees per minute; `None` is unlimited.
    pub max_turn_rate_deg_per_min: Option<f64>,
}

/// The destination.
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    /// Goal position, Nm.
    pub position: Vec2,
    /// The paper's d1: the goal counts as reached within this distance, Nm, `> 0`.
    pub radius_nm: f64,
}

/// Default goal radius d1, Nm.
pub const DEFAULT_GOAL_RADIUS_NM: f64 = 0.2;

/// Another ship on constant course and speed: it does not react. The planner keeps at least
/// the safety distance plus [`Vessel::radius_nm`] from it at every moment, and acts on the
/// encounter by the collision regulations ([`crate::traffic`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Vessel {
    /// Position at t = 0, Nm.
    pub position: Vec2,
    /// Course, degrees true.
    pub course_deg: f64,
    /// Speed, knots, `>= 0`.
    pub speed_kn: f64,
    /// Radius of the vessel's own extent, Nm, `>= 0`.
    pub radius_nm: f64,
}

/// What the planner does when the field stalls (a local minimum or an oscillation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EscapeStrategy {
    /// Follow the global guide (shortest safe path around the inflated obstacles) waypoint
    /// by waypoint. Complete: finds a route whenever one exists. The default.
    #[default]
    Guide,
    /// Follow the edge of the obstacle area (the safety boundary), keeping it on one side,
    /// until the ship is closer to the goal than where it stalled and the way is clear.
    WallFollow,
    /// Random movement: a burst of steps on a random admissible course (seeded, repeatable).
    Random,
    /// No escape: a stall ends the plan as `Stuck`, as plain potential fields do.
    None,
}

impl EscapeStrategy {
    /// Every strategy with its name in scenario files.
    pub const ALL: [(EscapeStrategy, &'static str); 4] = [
        (EscapeStrategy::Guide, "guide"),
        (EscapeStrategy::WallFollow, "wall-follow"),
        (EscapeStrategy::Random, "random"),
        (EscapeStrategy::None, "none"),
    ];
    /// The name used in scenario files and reports.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(s, _)| *s == self)
            .map(|(_, n)| *n)
            .unwrap_or("guide")
    }
    /// The strategy with this name in scenario files.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(_, n)| *n == name).map(|(s, _)| *s)
    }
}

/// Where the repulsive distance ρ is measured from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RepulsionFrom {
    /// ρ is the distance to the safety boundary (clearance minus the safety distance): the
    /// repulsion grows without bound as the ship nears the safety distance. The default.
    #[default]
    SafetyBoundary,
    /// ρ is the distance to the obstacle itself, as printed in the paper.
    Obstacle,
}

impl RepulsionFrom {
    /// Every choice with its name in scenario files.
    pub const ALL: [(RepulsionFrom, &'static str); 2] = [
        (RepulsionFrom::SafetyBoundary, "safety-boundary"),
        (RepulsionFrom::Obstacle, "obstacle"),
    ];
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(s, _)| *s == self)
            .map(|(_, n)| *n)
            .unwrap_or("safety-boundary")
    }
    /// The choice with this name in scenario files.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(_, n)| *n == name).map(|(s, _)| *s)
    }
}

/// Planner settings. [`Default`] gives the paper's values.
///
/// The coefficients only set the balance between attraction and repulsion, since the ship
/// steers along the direction of the resultant force at constant speed.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    /// kp, attractive coefficient (per Nm): attraction is kp · d_goal.
    pub attraction: f64,
    /// ko, repulsive coefficient (Nm³ per Nm of kp): repulsion is ko · (1/ρ − 1/ρ0) / ρ².
    pub repulsion: f64,
    /// d, the detection range: obstacles with a smaller clearance repel, Nm (paper: 1.5).
    pub detection_range_nm: f64,
    /// The safe passing distance no route may come below, Nm (paper: 1.0).
    pub safety_distance_nm: f64,
    /// dt, the time step, s. The step it gives, V·dt, must be at least
    /// [`MIN_STEP_RELATIVE`] (1e-9) × the scenario's largest coordinate (at least 1 Nm), so
    /// that it is resolvable in floating point there, and at most [`MAX_STEP_NM`]
    /// ([`Scenario::validate`] checks both).
    pub time_step_s: f64,
    /// Largest number of steps before the plan ends as `StepLimit`.
    pub max_steps: usize,
    /// What to do when the field stalls.
    pub escape: EscapeStrategy,
    /// Follow the global guide from the start rather than only after a stall.
    pub follow_guide: bool,
    /// Where ρ is measured from.
    pub repulsion_from: RepulsionFrom,
    /// Weight of the circulating part of the repulsion: each obstacle's push also turns
    /// the ship along its boundary, towards the goal's side, by this fraction of the
    /// repulsion. It removes the head-on stand-off of plain potential fields (where the
    /// repulsion is straight against the attraction) and so the large course alterations;
    /// 0 gives the paper's field exactly.
    pub circulation: f64,
    /// Seed for the `random` escape, so plans are repeatable.
    pub seed: u64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            attraction: 1.0,
            repulsion: 0.3,
            detection_range_nm: 1.5,
            safety_distance_nm: 1.0,
            time_step_s: 30.0,
            max_steps: 20_000,
            escape: EscapeStrategy::Guide,
            follow_guide: false,
            repulsion_from: RepulsionFrom::SafetyBoundary,
            circulation: 1.0,
            seed: 1,
        }
    }
}

/// Everything the planner needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Free text.
    pub name: Option<String>,
    /// Own ship.
    pub ship: Ship,
    /// Destination.
    pub goal: Goal,
    /// Static obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Other vessels.
    pub vessels: Vec<Vessel>,
    /// How encounters with [`Scenario::vessels`] are classified and acted on (the
    /// `[colregs]` table of a scenario file).
    pub colregs: crate::traffic::colregs::ColregsConfig,
    /// Planner settings.
    pub planner: PlannerConfig,
}

/// A value in a scenario that cannot be planned with.
///
/// `field` is the path of the value as written in a scenario file (`ship.speed`,
/// `obstacles[2].radius`, 0-based), so file readers can report it as it was written.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {problem}")]
pub struct ValidationError {
    /// Path of the offending value, e.g. `planner.time_step`.
    pub field: String,
    /// The offending value, as text.
    pub value: String,
    /// What is wrong with it.
    pub problem: String,
}

fn bad(
    field: impl Into<String>,
    value: impl ToString,
    problem: impl Into<String>,
) -> ValidationError {
    ValidationError {
        field: field.into(),
        value: value.to_string(),
        problem: problem.into(),
    }
}

/// A number as a user would write it: plain, or in exponent form when very large or small
/// (so `1e308` does not print as 309 digits).
pub fn fmt_num(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-6..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// `v`, which is below `limit`, with enough significant digits (3 to 17) that it does not
/// print as `limit` does: a clearance 1e-9 Nm short of 1 Nm is not "1.000".
fn fmt_below(v: f64, limit: f64) -> String {
    let limit: f64 = limit.to_string().parse().unwrap_or(limit);
    for digits in 3..=17 {
        let decimals = if v == 0.0 || !v.is_finite() {
            digits - 1
        } else {
            (digits as i32 - 1 - v.abs().log10().floor() as i32).max(0) as usize
        };
        let s = format!("{v:.decimals$}");
        if s.parse::<f64>().is_ok_and(|x| x != limit) {
            return s;
        }
    }
    v.to_string()
}

/// Extra clearance, Nm, beyond the safety distance of a goal's safe point that is not the
/// goal itself ([`Scenario::goal_safe_point`]): the planner's slack against rounding.
pub const SAFE_POINT_MARGIN_NM: f64 = 1e-9;

fn fmt_point(p: Vec2) -> String {
    format!("[{}, {}]", fmt_num(p.x), fmt_num(p.y))
}

fn finite(field: &str, v: f64) -> Result<(), ValidationError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(bad(field, fmt_num(v), "must be a finite number"))
    }
}

/// Largest coordinate accepted, Nm: a local plane far larger than the Earth is a mistake,
/// and squares of such numbers would overflow.
pub const MAX_COORDINATE_NM: f64 = 1e6;

fn finite_point(field: &str, p: Vec2) -> Result<(), ValidationError> {
    if !p.is_finite() {
        return Err(bad(field, fmt_point(p), "must be finite numbers"));
    }
    if p.x.abs() > MAX_COORDINATE_NM || p.y.abs() > MAX_COORDINATE_NM {
        return Err(bad(
            field,
            fmt_point(p),
            format!("is beyond ±{MAX_COORDINATE_NM:e} Nm of the origin"),
        ));
    }
    Ok(())
}

/// Smallest step V·dt accepted, as a fraction of the scenario's scale: the largest
/// |coordinate| of the ship, the goal and the obstacles (a circle's centre ± its radius),
/// and at least 1 Nm. A step of 1e-9 of the coordinates is still some four million units
/// in the last place of an f64 there, so positions advance by the step and not by rounding;
/// anything smaller cannot be resolved, or plans a metre's route in millions of steps.
pub const MIN_STEP_RELATIVE: f64 = 1e-9;

/// Largest step V·dt accepted, Nm: twice [`MAX_COORDINATE_NM`], the width of the plane of
/// accepted coordinates. A longer step leaves it in one step (and an infinite one is not a
/// step at all).
pub const MAX_STEP_NM: f64 = 2.0 * MAX_COORDINATE_NM;

/// Relative slack of the step bounds, so that a bound printed with three digits passes.
const STEP_BOUND_SLACK: f64 = 1e-10;

/// `v` with three significant digits, rounded up when `up` (so that a printed lower bound
/// is still one), as [`fmt_num`] writes numbers.
fn fmt3(v: f64, up: bool) -> String {
    if !v.is_finite() || v == 0.0 {
        return fmt_num(v);
    }
    let short: f64 = format!("{v:.2e}").parse().unwrap_or(v);
    // Rounding noise (3.6000000000000003e-6) is not worth a digit: the bound it prints
    // is checked with the same relative slack.
    let short = if up && short < v * (1.0 - STEP_BOUND_SLACK) {
        // One unit in the third digit more.
        let unit = 10f64.powi(v.abs().log10().floor() as i32 - 2);
        format!("{:.2e}", short + unit).parse().unwrap_or(v)
    } else {
        short
    };
    fmt_num(short)
}

fn distance(field: &str, v: f64) -> Result<(), ValidationError> {
    non_negative(field, v)?;
    if v <= MAX_COORDINATE_NM {
        Ok(())
    } else {
        Err(bad(
            field,
            fmt_num(v),
            format!("must be at most {MAX_COORDINATE_NM:e} Nm"),
        ))
    }
}

/// The fastest ship a scenario may hold, own ship or vessel, knots: faster than any ship
/// afloat, and slow enough that its track over a plan's time stays within the
/// coordinates' range.
pub const MAX_VESSEL_SPEED_KN: f64 = 1000.0;

fn validate_colregs(c: &crate::traffic::colregs::ColregsConfig) -> Result<(), ValidationError> {
    let angle = |field: &str, v: f64, max: f64| {
        non_negative(field, v)?;
        if v <= max {
            Ok(())
        } else {
            Err(bad(
                field,
                fmt_num(v),
                format!("must be at most {max} degrees"),
            ))
        }
    };
    angle("colregs.head_on_bearing", c.head_on_bearing_deg, 90.0)?;
    angle("colregs.head_on_course", c.head_on_course_deg, 90.0)?;
    angle(
        "colregs.overtaking_abaft_beam",
        c.overtaking_abaft_beam_deg,
        90.0,
    )?;
    positive("colregs.min_alteration", c.min_alteration_deg)?;
    angle("colregs.min_alteration", c.min_alteration_deg, 90.0)?;
    positive("colregs.horizon", c.horizon_s)?;
    non_negative("colregs.stand_on_act_tcpa", c.stand_on_act_tcpa_s)?;
    distance("colregs.stand_on_act_range", c.stand_on_act_range_nm)?;
    Ok(())
}

/// An error when a ship's speed is above [`MAX_VESSEL_SPEED_KN`].
fn speed_at_most(field: &str, speed_kn: f64) -> Result<(), ValidationError> {
    if speed_kn > MAX_VESSEL_SPEED_KN {
        return Err(bad(
            field,
            fmt_num(speed_kn),
            format!("must be at most {MAX_VESSEL_SPEED_KN} kn"),
        ));
    }
    Ok(())
}

fn positive(field: &str, v: f64) -> Result<(), ValidationError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(bad(field, fmt_num(v), "must be greater than 0"))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), ValidationError> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(bad(field, fmt_num(v), "must not be negative"))
    }
}

impl PlannerConfig {
    /// Checks every setting; field names are those of the `[planner]` table.
    ///
    /// # Errors
    /// The first setting that is not finite, not positive where it must be, or a detection
    /// range not greater than the safety distance.
    pub fn validate(&self) -> Result<(), ValidationError> {
        positive("planner.attraction", self.attraction)?;
        positive("planner.repulsion", self.repulsion)?;
        positive("planner.time_step", self.time_step_s)?;
        non_negative("planner.circulation", self.circulation)?;
        distance("planner.safety_distance", self.safety_distance_nm)?;
        positive("planner.detection_range", self.detection_range_nm)?;
        distance("planner.detection_range", self.detection_range_nm)?;
        if self.detection_range_nm <= self.safety_distance_nm {
            return Err(bad(
                "planner.detection_range",
                fmt_num(self.detection_range_nm),
                format!(
                    "must be greater than planner.safety_distance ({} Nm)",
                    self.safety_distance_nm
                ),
            ));
        }
        if self.max_steps == 0 {
            return Err(bad("planner.max_steps", 0, "must be at least 1"));
        }
        Ok(())
    }
}

impl Scenario {
    /// Checks the whole scenario before planning.
    ///
    /// # Errors
    /// The first bad value: non-finite numbers, speed or time step not positive (or a speed
    /// above [`MAX_VESSEL_SPEED_KN`]), negative
    /// radii or distances, a detection range not greater than the safety distance, a polygon
    /// with fewer than 3 distinct vertices, zero area or crossing edges, a step V·dt shorter
    /// than [`MIN_STEP_RELATIVE`] × [`Scenario::coordinate_scale_nm`] or longer than
    /// [`MAX_STEP_NM`], and a start or goal inside an obstacle or closer to one than the
    /// safety distance.
    pub fn validate(&self) -> Result<(), ValidationError> {
        let s = &self.ship;
        finite_point("ship.position", s.position)?;
        finite("ship.course", s.course_deg)?;
        positive("ship.speed", s.speed_kn)?;
        speed_at_most("ship.speed", s.speed_kn)?;
        if let Some(r) = s.max_turn_rate_deg_per_min {
            positive("ship.max_turn_rate", r)?;
        }
        finite_point("goal.position", self.goal.position)?;
        positive("goal.radius", self.goal.radius_nm)?;
        self.planner.validate()?;
        for (i, o) in self.obstacles.iter().enumerate() {
            validate_obstacle(i, o)?;
        }
        self.validate_step()?;
        for (i, v) in self.vessels.iter().enumerate() {
            finite_point(&format!("vessels[{i}].position"), v.position)?;
            finite(&format!("vessels[{i}].course"), v.course_deg)?;
            non_negative(&format!("vessels[{i}].speed"), v.speed_kn)?;
            distance(&format!("vessels[{i}].radius"), v.radius_nm)?;
            speed_at_most(&format!("vessels[{i}].speed"), v.speed_kn)?;
        }
        validate_colregs(&self.colregs)?;
        let safety = self.planner.safety_distance_nm;
        let start = s.position;
        // A start on the safety boundary is accepted, also when its clearance computes a
        // rounding error below it (a scenario scaled up from one on the boundary); one a
        // billionth of a Nm inside is not.
        let rounding = 64.0 * f64::EPSILON * (start.x.abs().max(start.y.abs()) + safety);
        for (i, o) in self.obstacles.iter().enumerate() {
            let c = o.clearance_nm(start);
            if c == 0.0 {
                return Err(bad(
                    "ship.position",
                    fmt_point(start),
                    format!("is inside obstacles[{i}]"),
                ));
            }
            if c < safety - rounding {
                return Err(bad(
                    "ship.position",
                    fmt_point(start),
                    format!(
                        "is {} Nm from obstacles[{i}], closer than the safety distance ({safety} Nm)",
                        fmt_below(c, safety)
                    ),
                ));
            }
        }
        self.validate_goal()
    }

    /// The goal must not be inside an obstacle, and some point within goal.radius (d1) of it
    /// must keep the safety distance: see [`Scenario::goal_safe_point`].
    fn validate_goal(&self) -> Result<(), ValidationError> {
        let (g, d1) = (self.goal.position, self.goal.radius_nm);
        let safety = self.planner.safety_distance_nm;
        let mut near = Vec::new();
        for (i, o) in self.obstacles.iter().enumerate() {
            let c = o.clearance_nm(g);
            if c == 0.0 {
                return Err(bad(
                    "goal.position",
                    fmt_point(g),
                    format!("is inside obstacles[{i}]"),
                ));
            }
            if c + d1 < safety + SAFE_POINT_MARGIN_NM {
                return Err(bad(
                    "goal.position",
                    fmt_point(g),
                    format!(
                        "is {} Nm from obstacles[{i}], so no point within goal.radius ({} Nm) of \
                         it keeps the safety distance ({safety} Nm)",
                        fmt_below(c, safety - d1),
                        fmt_num(d1)
                    ),
                ));
            }
            if c < safety {
                near.push(i);
            }
        }
        if near.is_empty() || self.goal_safe_point().is_some() {
            return Ok(());
        }
        let names: Vec<String> = near.iter().map(|i| format!("obstacles[{i}]")).collect();
        Err(bad(
            "goal.position",
            fmt_point(g),
            format!(
                "no point within goal.radius ({} Nm) of it keeps the safety distance ({safety} \
                 Nm) from {} at once",
                fmt_num(d1),
                names.join(" and ")
            ),
        ))
    }

    /// A point within goal.radius (d1) of the goal that keeps the safety distance from every
    /// obstacle, the one the plan may end at; `None` when there is none.
    ///
    /// The rule: the goal itself when it is at least the safety distance from every
    /// obstacle. Otherwise a point within d1 of it whose clearance is at least the safety
    /// distance plus [`SAFE_POINT_MARGIN_NM`] from every obstacle: for one obstacle within
    /// the safety distance, the nearest such point (it exists exactly when the goal's
    /// clearance exceeds safety − d1 by the margin); with several, one is searched
    /// (repeated pushes away from the nearest obstacle, then rings of points around the
    /// goal), and a point returned is always checked. A goal inside an obstacle has none.
    pub fn goal_safe_point(&self) -> Option<Vec2> {
        let (g, d1) = (self.goal.position, self.goal.radius_nm);
        let safety = self.planner.safety_distance_nm;
        let target = safety + SAFE_POINT_MARGIN_NM;
        // Clearance is 1-Lipschitz: only obstacles within target + d1 of the goal matter.
        let mut near: Vec<&Obstacle> = Vec::new();
        let mut goal_safe = true;
        for o in &self.obstacles {
            let c = o.clearance_nm(g);
            if c == 0.0 || c + d1 < target {
                return None;
            }
            goal_safe &= c >= safety;
            if c < target + d1 {
                near.push(o);
            }
        }
        if goal_safe {
            return Some(g);
        }
        // The obstacle nearest to p and its nearest point.
        let worst = |p: Vec2| {
            near.iter()
                .map(|o| o.nearest(p))
                .min_by(|a, b| a.clearance_nm.total_cmp(&b.clearance_nm))
        };
        let safe =
            |p: Vec2| p.distance(g) <= d1 && worst(p).is_none_or(|n| n.clearance_nm >= target);
        let push = |p: Vec2, n: Nearest| {
            let away = p - n.point;
            let len = away.norm();
            (len > 0.0).then(|| n.point + away * (target / len))
        };
        let mut best: Option<Vec2> = None;
        for o in &near {
            let mut p = g;
            let mut n = o.nearest(g);
            for _ in 0..32 {
                let Some(q) = push(p, n) else { break };
                p = q;
                if p.distance(g) > d1 {
                    break;
                }
                match worst(p) {
                    Some(w) if w.clearance_nm < target => n = w,
                    _ => break,
                }
            }
            if safe(p) && best.is_none_or(|b| p.distance(g) < b.distance(g)) {
                best = Some(p);
            }
        }
        if best.is_some() {
            return best;
        }
        const RINGS: usize = 32;
        const DIRECTIONS: usize = 96;
        (1..=RINGS)
            .flat_map(|k| {
                let r = d1 * k as f64 / RINGS as f64;
                (0..DIRECTIONS).map(move |m| {
                    let a = std::f64::consts::TAU * m as f64 / DIRECTIONS as f64;
                    g + Vec2::new(a.cos(), a.sin()) * r
                })
            })
            .find(|&p| safe(p))
    }
}

impl Scenario {
    /// The scale of the scenario, Nm: the largest |coordinate| of the ship, the goal and the
    /// obstacles (a circle's centre ± its radius), and at least 1 Nm.
    pub fn coordinate_scale_nm(&self) -> f64 {
        let mut scale = 1.0_f64;
        let mut see = |p: Vec2, r: f64| scale = scale.max(p.x.abs() + r).max(p.y.abs() + r);
        see(self.ship.position, 0.0);
        see(self.goal.position, 0.0);
        for o in &self.obstacles {
            match o {
                Obstacle::Circle(c) => see(c.center, c.radius_nm),
                Obstacle::Polygon(_) | Obstacle::Line(_) => o.vertices().for_each(|v| see(v, 0.0)),
            }
        }
        scale
    }

    /// The step V·dt must be at least [`MIN_STEP_RELATIVE`] × [`Self::coordinate_scale_nm`]
    /// and at most [`MAX_STEP_NM`]; the speed and time step are already known positive.
    fn validate_step(&self) -> Result<(), ValidationError> {
        let (speed, dt) = (self.ship.speed_kn, self.planner.time_step_s);
        let step = crate::units::distance_nm(speed, dt);
        let min = MIN_STEP_RELATIVE * self.coordinate_scale_nm();
        let gives = format!(
            "gives a step of {} Nm at {} kn",
            fmt3(step, false),
            fmt_num(speed)
        );
        if step.is_finite() && step < min * (1.0 - STEP_BOUND_SLACK) {
            let min_dt = min * crate::units::SECONDS_PER_HOUR / speed;
            return Err(bad(
                "planner.time_step",
                fmt_num(dt),
                format!(
                    "{gives}; the step must be at least {} Nm at these coordinates \
                     ({MIN_STEP_RELATIVE:e} × the largest coordinate, at least 1 Nm): \
                     time_step >= {} s",
                    fmt3(min, true),
                    fmt3(min_dt, true)
                ),
            ));
        }
        if step > MAX_STEP_NM {
            let max_dt = MAX_STEP_NM * crate::units::SECONDS_PER_HOUR / speed;
            return Err(bad(
                "planner.time_step",
                fmt_num(dt),
                format!(
                    "{gives}; the step must be at most {MAX_STEP_NM:e} Nm (the width of the \
                     plane): time_step <= {} s",
                    fmt3(max_dt, false)
                ),
            ));
        }
        Ok(())
    }
}

fn validate_obstacle(i: usize, o: &Obstacle) -> Result<(), ValidationError> {
    match o {
        Obstacle::Circle(Circle { center, radius_nm }) => {
            // The fields' paths are written out only for an error: most scenarios are
            // thousands of circles that are all fine.
            if finite_point("", *center)
                .and(distance("", *radius_nm))
                .is_ok()
            {
                return Ok(());
            }
            finite_point(&format!("obstacles[{i}].center"), *center)?;
            distance(&format!("obstacles[{i}].radius"), *radius_nm)
        }
        Obstacle::Polygon(p) => {
            validate_ring(&format!("obstacles[{i}].vertices"), p, "vertices")?;
            for (j, h) in p.holes().iter().enumerate() {
                validate_ring(
                    &format!("obstacles[{i}].holes[{j}]"),
                    h,
                    &format!("holes[{j}]"),
                )?;
            }
            validate_holes(i, p)
        }
        Obstacle::Line(l) => {
            let field = format!("obstacles[{i}].points");
            for q in l.points() {
                finite_point(&field, *q)?;
            }
            if l.points().len() < 2 {
                let written = l.written_len();
                let value = if written == l.points().len() {
                    format!("{written} distinct points")
                } else {
                    format!("{written} points, {} distinct", l.points().len())
                };
                return Err(bad(field, value, "a line needs at least 2"));
            }
            Ok(())
        }
    }
}

/// One ring of a polygon (the outer ring, or a hole's, `name` as written in errors:
/// `vertices`, `holes[2]`): finite, at least 3 distinct vertices, simple, non-zero area.
fn validate_ring(field: &str, p: &Polygon, name: &str) -> Result<(), ValidationError> {
    let v = p.vertices();
    for q in v {
        finite_point(field, *q)?;
    }
    // The count as written: repeats and a closing vertex are in the file too.
    let written = p.written_len();
    let count = format!("{written} vertices");
    if v.len() < 3 {
        let value = if written == v.len() {
            format!("{written} distinct vertices")
        } else {
            format!("{count}, {} distinct", v.len())
        };
        let what = if name == "vertices" {
            "a polygon"
        } else {
            "a hole"
        };
        return Err(bad(field, value, format!("{what} needs at least 3")));
    }
    if let Some((a, b)) = p.self_intersection() {
        let (a, b) = (p.written_edge(a), p.written_edge(b));
        let edge = |j: usize| format!("{name}[{j}] to {name}[{}]", (j + 1) % written);
        return Err(bad(
            field,
            count,
            format!(
                "self-intersecting: the edge from {} crosses the edge from {}",
                edge(a.min(b)),
                edge(a.max(b))
            ),
        ));
    }
    if p.outer_area_nm2() <= 0.0 {
        let what = if name == "vertices" {
            "the polygon"
        } else {
            "the hole"
        };
        return Err(bad(field, count, format!("{what} has zero area")));
    }
    Ok(())
}

/// The holes of polygon `obstacles[i]`, each already a valid ring: inside the outer ring,
/// not inside another hole, and no two rings sharing a point.
fn validate_holes(i: usize, p: &Polygon) -> Result<(), ValidationError> {
    let holes = p.holes();
    if holes.is_empty() {
        return Ok(());
    }
    let name = |r: usize| {
        if r == 0 {
            "vertices".to_string()
        } else {
            format!("holes[{}]", r - 1)
        }
    };
    let ring = |r: usize| if r == 0 { p } else { &holes[r - 1] };
    if let Some(((ra, ea), (rb, eb))) = p.rings_crossing() {
        // Report it on the later ring (a hole), naming the edge of each as written.
        let edge = |r: usize, k: usize| {
            let poly = ring(r);
            let j = poly.written_edge(k);
            let n = poly.written_len();
            format!("{0}[{j}] to {0}[{1}]", name(r), (j + 1) % n)
        };
        let h = ring(rb);
        let other = if ra == 0 {
            "the outer ring".to_string()
        } else {
            name(ra)
        };
        return Err(bad(
            format!("obstacles[{i}].{}", name(rb)),
            format!("{} vertices", h.written_len()),
            format!(
                "crosses or touches {other}: the edge from {} meets the edge from {}",
                edge(rb, eb),
                edge(ra, ea)
            ),
        ));
    }
    for (j, h) in holes.iter().enumerate() {
        let field = format!("obstacles[{i}].holes[{j}]");
        let count = format!("{} vertices", h.written_len());
        // No ring meets another, so one vertex tells where the whole hole is.
        let v = h.vertices()[0];
        if !p.outer_contains(v) {
            return Err(bad(field, count, "is not inside the outer ring (vertices)"));
        }
        if let Some(k) = (0..holes.len()).find(|&k| k != j && holes[k].outer_contains(v)) {
            return Err(bad(
                field,
                count,
                format!("is inside holes[{k}]: holes may not nest"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Polygon;

    fn scenario() -> Scenario {
        Scenario {
            name: None,
            ship: Ship {
                position: Vec2::ZERO,
                course_deg: 0.0,
                speed_kn: 10.0,
                max_turn_rate_deg_per_min: None,
            },
            goal: Goal {
                position: Vec2::new(0.0, 10.0),
                radius_nm: 0.2,
            },
            obstacles: vec![Obstacle::Circle(Circle {
                center: Vec2::new(0.0, 5.0),
                radius_nm: 0.5,
            })],
            vessels: vec![],
            colregs: Default::default(),
            planner: PlannerConfig::default(),
        }
    }

    #[test]
    fn a_good_scenario_validates() {
        assert_eq!(scenario().validate(), Ok(()));
    }

    #[test]
    fn bad_values_name_their_field() {
        let mut s = scenario();
        s.ship.speed_kn = 0.0;
        assert_eq!(s.validate().unwrap_err().field, "ship.speed");
        // Too fast is the speed's fault, not the time step's (the step would be infinite).
        let mut s = scenario();
        s.ship.speed_kn = 1e308;
        let e = s.validate().unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.value.as_str()),
            ("ship.speed", "1e308")
        );
        let mut s = scenario();
        s.planner.detection_range_nm = 1.0;
        assert_eq!(s.validate().unwrap_err().field, "planner.detection_range");
        let mut s = scenario();
        s.planner.time_step_s = f64::NAN;
        assert_eq!(s.validate().unwrap_err().field, "planner.time_step");
        let mut s = scenario();
        s.goal.position = Vec2::new(0.0, 5.8);
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "goal.position");
        assert!(e.problem.contains("safety distance"), "{e}");
        let mut s = scenario();
        s.obstacles.push(Obstacle::Polygon(Polygon::new(vec![
            Vec2::ZERO,
            Vec2::new(1.0, 0.0),
        ])));
        assert_eq!(s.validate().unwrap_err().field, "obstacles[1].vertices");
    }

    #[test]
    fn a_step_too_short_for_the_coordinates_is_refused() {
        let mut s = scenario();
        s.planner.time_step_s = 1e-20;
        let e = s.validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            "planner.time_step = 1e-20: gives a step of 2.78e-23 Nm at 10 kn; the step must be \
             at least 1e-8 Nm at these coordinates (1e-9 × the largest coordinate, at least \
             1 Nm): time_step >= 0.0000036 s"
        );
        s.planner.time_step_s = 3.6e-6;
        assert_eq!(s.validate(), Ok(()));
        // The bound follows the coordinates: at 12 kn the step is dt / 300 Nm; 1e-9 × 10 Nm
        // (the goal) here, so dt >= 3e-6 s; with the goal at 1000 Nm, dt >= 3e-4 s.
        let mut s = scenario();
        s.ship.speed_kn = 12.0;
        s.planner.time_step_s = 3e-6;
        assert_eq!(s.validate(), Ok(()));
        s.planner.time_step_s = 2.99e-6;
        assert_eq!(s.validate().unwrap_err().field, "planner.time_step");
        s.planner.time_step_s = 3e-6;
        s.goal.position = Vec2::new(0.0, 1e3);
        assert_eq!(
            s.validate().unwrap_err().problem,
            "gives a step of 1e-8 Nm at 12 kn; the step must be at least 0.000001 Nm at these \
             coordinates (1e-9 × the largest coordinate, at least 1 Nm): time_step >= 0.0003 s"
        );
        s.planner.time_step_s = 3e-4;
        assert_eq!(s.validate(), Ok(()));
        s.planner.time_step_s = 2.99e-4;
        assert_eq!(s.validate().unwrap_err().field, "planner.time_step");
        // A circle's extent counts.
        let mut s = scenario();
        s.obstacles = vec![Obstacle::Circle(Circle {
            center: Vec2::new(-3e4, 0.0),
            radius_nm: 2e4,
        })];
        assert_eq!(s.coordinate_scale_nm(), 5e4);
        // A printed bound that is rounded up is still a bound.
        s.ship.speed_kn = 7.0;
        s.planner.time_step_s = 1e-9;
        let e = s.validate().unwrap_err();
        let min_dt: f64 = e
            .problem
            .rsplit(">= ")
            .next()
            .unwrap()
            .trim_end_matches(" s")
            .parse()
            .unwrap();
        assert!(min_dt > 5e4 * 1e-9 * 3600.0 / 7.0, "{e}");
        s.planner.time_step_s = min_dt;
        assert_eq!(s.validate(), Ok(()));
    }

    #[test]
    fn a_step_beyond_the_plane_is_refused() {
        let mut s = scenario();
        s.planner.time_step_s = 1e300;
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .starts_with("planner.time_step = 1e300: gives a step of 2.78e297 Nm at 10 kn; ")
        );
        s.planner.time_step_s = 1e308;
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "planner.time_step = 1e308: gives a step of inf Nm at 10 kn; the step must be at \
             most 2e6 Nm (the width of the plane): time_step <= 720000000 s"
        );
        s.planner.time_step_s = 7.2e8;
        assert_eq!(s.validate(), Ok(()));
        s.planner.time_step_s = 7.21e8;
        assert_eq!(s.validate().unwrap_err().field, "planner.time_step");
    }

    fn circle(x: f64, y: f64, r: f64) -> Obstacle {
        Obstacle::Circle(Circle {
            center: Vec2::new(x, y),
            radius_nm: r,
        })
    }

    #[test]
    fn a_clearance_just_short_of_the_safety_distance_prints_the_difference() {
        let mut s = scenario();
        s.obstacles = vec![circle(0.0, 2.0, 1.0 + 1e-9)];
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "ship.position = [0, 0]: is 0.999999999 Nm from obstacles[0], closer than the \
             safety distance (1 Nm)"
        );
        // Far enough off, three digits.
        s.obstacles = vec![circle(0.0, 1.2, 0.5)];
        assert_eq!(
            s.validate().unwrap_err().problem,
            "is 0.700 Nm from obstacles[0], closer than the safety distance (1 Nm)"
        );
        // The goal's bound is the safety distance less its radius, 0.8 Nm here.
        let mut s = scenario();
        s.obstacles = vec![circle(0.0, 11.3 - 1e-9, 0.5)];
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "goal.position = [0, 10]: is 0.799999999 Nm from obstacles[0], so no point within \
             goal.radius (0.2 Nm) of it keeps the safety distance (1 Nm)"
        );
        assert_eq!(s.goal_safe_point(), None);
    }

    #[test]
    fn a_goal_with_a_safe_part_of_its_disk_is_accepted() {
        let mut s = scenario();
        // 0.85 Nm north of the goal: the safe point is 0.15 Nm (and the margin) south of it.
        s.obstacles = vec![circle(0.0, 11.35, 0.5)];
        assert_eq!(s.validate(), Ok(()));
        let p = s.goal_safe_point().unwrap();
        let expected = 11.35 - 0.5 - 1.0 - SAFE_POINT_MARGIN_NM;
        assert!(p.x.abs() < 1e-15 && (p.y - expected).abs() < 1e-12, "{p:?}");
        assert!(s.obstacles[0].clearance_nm(p) >= 1.0 + 0.5 * SAFE_POINT_MARGIN_NM);
        // Safe already: the goal itself.
        s.obstacles = vec![circle(0.0, 11.5, 0.5)];
        assert_eq!(s.goal_safe_point(), Some(s.goal.position));
        // A goal inside an obstacle is refused even when its disk reaches a safe part.
        s.goal.radius_nm = 3.0;
        s.obstacles = vec![circle(0.0, 10.0, 0.1)];
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "goal.position = [0, 10]: is inside obstacles[0]"
        );
        assert_eq!(s.goal_safe_point(), None);
    }

    #[test]
    fn two_obstacles_near_the_goal() {
        let mut s = scenario();
        // North and east of the goal: the safe part is to the south-west, found by pushes.
        s.obstacles = vec![circle(0.0, 11.35, 0.5), circle(1.4, 10.0, 0.5)];
        assert_eq!(s.validate(), Ok(()));
        let p = s.goal_safe_point().unwrap();
        assert!(p.distance(s.goal.position) <= 0.2, "{p:?}");
        for o in &s.obstacles {
            assert!(o.clearance_nm(p) >= 1.0, "{p:?}");
        }
        assert!(p.x < 0.0 && p.y < 10.0, "{p:?}");
        // Each alone leaves a safe part, both at once leave none: west and east.
        s.obstacles = vec![circle(-1.35, 10.0, 0.5), circle(1.35, 10.0, 0.5)];
        assert_eq!(s.goal_safe_point(), None);
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "goal.position = [0, 10]: no point within goal.radius (0.2 Nm) of it keeps the \
             safety distance (1 Nm) from obstacles[0] and obstacles[1] at once"
        );
    }

    #[test]
    fn lines_and_holes_are_validated_naming_their_field() {
        use crate::obstacle::Polyline;
        let pts = |p: &[(f64, f64)]| p.iter().map(|&(x, y)| Vec2::new(x, y)).collect::<Vec<_>>();
        let with = |o: Obstacle| {
            let mut s = scenario();
            s.obstacles = vec![o];
            s.validate()
        };
        assert_eq!(
            with(Obstacle::Line(Polyline::new(pts(&[
                (3.0, 3.0),
                (8.0, 4.0)
            ])))),
            Ok(())
        );
        let e = with(Obstacle::Line(Polyline::new(pts(&[
            (3.0, 3.0),
            (3.0, 3.0),
        ]))))
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "obstacles[0].points = 2 points, 1 distinct: a line needs at least 2"
        );
        let e = with(Obstacle::Line(Polyline::new(pts(&[
            (3.0, 3.0),
            (f64::NAN, 4.0),
        ]))))
        .unwrap_err();
        assert_eq!(e.field, "obstacles[0].points");
        let outer = pts(&[(3.0, 2.0), (13.0, 2.0), (13.0, 9.0), (3.0, 9.0)]);
        let holed = |holes: &[&[(f64, f64)]]| {
            Obstacle::Polygon(Polygon::with_holes(
                outer.clone(),
                holes.iter().map(|h| pts(h)).collect(),
            ))
        };
        let a: &[(f64, f64)] = &[(4.0, 3.0), (6.0, 3.0), (6.0, 5.0), (4.0, 5.0)];
        let b: &[(f64, f64)] = &[(7.0, 3.0), (9.0, 3.0), (9.0, 5.0), (7.0, 5.0)];
        assert_eq!(with(holed(&[a, b])), Ok(()));
        let e = with(holed(&[a, &[(5.0, 4.0), (8.0, 4.0), (8.0, 6.0)]])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "obstacles[0].holes[1] = 3 vertices: crosses or touches holes[0]: the edge from \
             holes[1][0] to holes[1][1] meets the edge from holes[0][1] to holes[0][2]"
        );
        let e = with(holed(&[&[(10.0, 3.0), (14.0, 3.0), (14.0, 5.0)]])).unwrap_err();
        assert_eq!(e.field, "obstacles[0].holes[0]");
        assert!(
            e.problem.starts_with("crosses or touches the outer ring"),
            "{e}"
        );
        let e = with(holed(&[&[(20.0, 3.0), (24.0, 3.0), (24.0, 5.0)]])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "obstacles[0].holes[0] = 3 vertices: is not inside the outer ring (vertices)"
        );
        let inner: &[(f64, f64)] = &[(4.5, 3.5), (5.5, 3.5), (5.5, 4.5)];
        let e = with(holed(&[a, inner])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "obstacles[0].holes[1] = 3 vertices: is inside holes[0]: holes may not nest"
        );
        let e = with(holed(&[&[(4.0, 3.0), (6.0, 5.0), (6.0, 3.0), (4.0, 5.0)]])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "obstacles[0].holes[0] = 4 vertices: self-intersecting: the edge from holes[0][0] \
             to holes[0][1] crosses the edge from holes[0][2] to holes[0][3]"
        );
        let e = with(holed(&[&[(4.0, 3.0), (6.0, 3.0), (4.0, 3.0)]])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "obstacles[0].holes[0] = 3 vertices, 2 distinct: a hole needs at least 3"
        );
        // A start in a hole of an island is water, not "inside" it.
        let mut s = scenario();
        s.obstacles = vec![Obstacle::Polygon(Polygon::with_holes(
            pts(&[(-6.0, -6.0), (6.0, -6.0), (6.0, 6.0), (-6.0, 6.0)]),
            vec![pts(&[(-4.0, -4.0), (4.0, -4.0), (4.0, 4.0), (-4.0, 4.0)])],
        ))];
        s.goal.position = Vec2::new(1.0, 2.0);
        assert_eq!(s.validate(), Ok(()));
        s.goal.position = Vec2::new(5.0, 2.0);
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "goal.position = [5, 2]: is inside obstacles[0]"
        );
    }

    #[test]
    fn strategy_names_round_trip() {
        for (s, n) in EscapeStrategy::ALL {
            assert_eq!(EscapeStrategy::from_name(n), Some(s));
            assert_eq!(s.name(), n);
        }
    }
}
