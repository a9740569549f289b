//! The planner: the paper's iteration, made safe by construction and complete.
//!
//! Each step of `dt` seconds the ship
//! 1. computes the resultant of the attraction to its target (the goal, or a point on the
//!    global guide) and the repulsion of the obstacles whose clearance is below the
//!    detection range ([`crate::field`]);
//! 2. takes the course of that force, limited by the rate of turn when one is set;
//! 3. checks the step of V·dt along that course over its whole length: no point of it may
//!    come closer than the safety distance to any obstacle. With a turn-rate limit the
//!    state after the step must also keep a safe *escape orbit* (see below). When the
//!    field's course fails the check, the admissible course nearest to it is taken;
//! 4. stops within d1 of the goal (the last step may be shorter and lands on the goal).
//!
//! # Guarantees
//! - **Clearance.** Every point and every segment of a returned route keeps at least the
//!   safety distance from every obstacle: each step is checked before it is taken.
//! - **Turn-rate limit.** A ship turning at its largest rate with equal steps moves on a
//!   circle (a regular polygon inscribed in it). A state is *safe* when one of its two
//!   such orbits (port or starboard) keeps the safety distance, or a straight run leads to
//!   such a state or into the goal ([`safety`]); a step is only taken if it leads to a safe
//!   state, and straight on or the hardest turn always does, so the ship is never carried
//!   into a place it cannot turn away from. Where the initial state is not safe, or no
//!   course keeps a safe state, a search over the ship's manoeuvres ([`maneuver`]) finds a
//!   checked way to one; when it finds none the steps are still checked but the plan may
//!   end stuck. Narrow gaps on a guide are sailed along their mid-lines ([`passage`]).
//! - **Answer.** The shortest safe path (the global guide, [`crate::guide`]) is computed
//!   first: when none exists the plan ends `Unreachable` at once. When the field stalls
//!   (a local minimum, an oscillation), the configured [`EscapeStrategy`] takes over; the
//!   default follows the guide from where the ship is, which reaches the goal whenever a
//!   safe route exists and the ship can turn tightly enough to follow it.
//! - **Vessels.** Every step is also checked against every vessel over its whole duration
//!   (both move linearly, so the least distance has a closed form, [`crate::hazard`]): the
//!   route keeps the safety distance plus the vessel's radius at every moment, or records
//!   the step that could not ([`crate::plan::VesselBreach`]) — never silently. The
//!   collision regulations choose the course while an encounter is dangerous
//!   ([`traffic`]). What is *not* assured against vessels: the turn-rate invariant above is
//!   over the static obstacles only (a vessel that does not give way can close on any
//!   state), so the look-ahead against vessels is the encounters' straight-line CPA over
//!   the horizon; and with vessels a stall withdraws nothing (going back in the route would
//!   go back in time). Scenarios without vessels plan exactly as before.
//!
//! # Units
//! Nm, knots, s, degrees true.

mod checks;
mod lookahead;
mod maneuver;
mod options;
mod passage;
mod safety;
mod scripts;
mod stall;
mod steering;
mod traffic;

use steering::project_on_path;

pub use options::PlannerOptions;
pub use traffic::TrafficParams;

use std::collections::VecDeque;

use crate::field::FieldParams;
use crate::geometry::Vec2;
use crate::guide::{Guide, GuideChart, GuidePath};
use crate::hazard::{Hazard, MovingVessel};
use crate::index::{ObstacleIndex, Primitive};
use crate::model::{EscapeStrategy, Scenario, ValidationError};
use crate::obstacle::Nearest;
use crate::obstacle::{Obstacle, Polyline};
use crate::plan::{
    Escape, Outcome, Plan, StuckReason, TrajectoryPoint, UnreachableReason, VesselBreach,
};
use crate::units::{
    course_to_unit, distance_nm, normalize_course_deg, turn_deg, unit_to_course_deg,
};

/// A validated scenario, indexed and ready to plan.
#[derive(Debug)]
pub struct Planner<'a> {
    scenario: &'a Scenario,
    index: ObstacleIndex<'a>,
    field: FieldParams,
    /// V·dt, Nm.
    step_nm: f64,
    /// Largest course change in one step, degrees; `None` for unlimited.
    max_turn_deg: Option<f64>,
    /// Radius of the hardest-turn orbit, Nm (0 without a limit).
    orbit_radius_nm: f64,
    /// The ship's nearby cache holds the primitives this near it, Nm: a bound on what
    /// one step can come near (the safety distance, a step and the slack). A turn-limited
    /// ship's orbits and straight runs ask the index themselves ([`safety`]).
    nearby_nm: f64,
    /// Steps without progress that make a stall.
    stall_window: usize,
    /// Longest straight run, in steps, that may lead to a safe orbit (turn-limited only).
    straight_run: usize,
    /// The global guide's graph, built on first use: plain open-water routes never need it.
    guide: std::sync::OnceLock<Guides<'a>>,
    /// The stall's guides over the whole chart when they differ from `guide`
    /// ([`Planner::escape_guide`]).
    escape_guide: std::sync::OnceLock<Option<Guides<'a>>>,
    /// Radius of the local guide built at a stall, Nm.
    local_radius_nm: f64,
    /// The scenario's `length_scale`: how much lengths at sea scale shrink for it.
    length_scale: f64,
    /// Clearance kept above the safety distance by every checked step, Nm: relative to the
    /// scenario's scale ([`PlannerOptions::clearance_slack`] of the safety distance or the
    /// step, whichever is larger) plus a few rounding units of its coordinates.
    slack_nm: f64,
    /// Where the ship steers to: the goal, or the nearest point within its radius that
    /// keeps the safety distance when the goal itself does not
    /// ([`Scenario::goal_safe_point`]). Arrival is still within d1 of the goal.
    target: Vec2,
    /// The scenario's vessels as moving hazards.
    vessels: Vec<MovingVessel>,
    /// The planner's tuning.
    options: PlannerOptions,
}

impl<'a> Planner<'a> {
    /// Validates the scenario and builds the obstacle index.
    ///
    /// # Errors
    /// The first invalid value of the scenario ([`Scenario::validate`]).
    pub fn new(scenario: &'a Scenario) -> Result<Self, ValidationError> {
        Self::with_options(scenario, PlannerOptions::default())
    }

    /// [`Planner::new`] with other tuning than the default ([`PlannerOptions`]).
    ///
    /// # Errors
    /// As [`Planner::new`].
    pub fn with_options(
        scenario: &'a Scenario,
        options: PlannerOptions,
    ) -> Result<Self, ValidationError> {
        scenario.validate()?;
        let cfg = &scenario.planner;
        let step_nm = distance_nm(scenario.ship.speed_kn, cfg.time_step_s);
        if !(step_nm.is_finite() && step_nm > 0.0) {
            return Err(ValidationError {
                field: "planner.time_step".into(),
                value: crate::model::fmt_num(cfg.time_step_s),
                problem: format!(
                    "gives a step of {} Nm at {} kn, which cannot be planned",
                    crate::model::fmt_num(step_nm),
                    crate::model::fmt_num(scenario.ship.speed_kn)
                ),
            });
        }
        let max_turn_deg = scenario
            .ship
            .max_turn_rate_deg_per_min
            .map(|r| r * cfg.time_step_s / 60.0)
            .filter(|&d| d < 180.0);
        let orbit_radius_nm = match max_turn_deg {
            Some(d) => step_nm / (2.0 * (d.to_radians() / 2.0).sin()),
            None => 0.0,
        };
        let scale = length_scale(scenario);
        // Straight runs of up to a few Nm, for turn-limited ships in channels.
        let straight_run = match max_turn_deg {
            Some(_) => {
                ((options.straight_run_nm * scale / step_nm).ceil() as usize).clamp(1, 100_000)
            }
            None => 0,
        };
        let stall_window =
            ((3.0 * cfg.detection_range_nm / step_nm).ceil() as usize).clamp(20, 400);
        let coordinates = [scenario.ship.position, scenario.goal.position]
            .iter()
            .fold(0.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        let slack_nm = options.clearance_slack * cfg.safety_distance_nm.max(step_nm)
            + 16.0 * f64::EPSILON * coordinates;
        // At least the reach of `Steps::gather_close`, which picks what it needs from it.
        let nearby_nm = cfg.safety_distance_nm + step_nm * (1.0 + 1e-6) + 4.0 * slack_nm;
        Ok(Planner {
            scenario,
            index: ObstacleIndex::new(&scenario.obstacles),
            field: FieldParams::new(cfg),
            step_nm,
            max_turn_deg,
            orbit_radius_nm,
            nearby_nm,
            stall_window,
            straight_run,
            guide: std::sync::OnceLock::new(),
            escape_guide: std::sync::OnceLock::new(),
            local_radius_nm: (6.0 * cfg.detection_range_nm + 4.0 * orbit_radius_nm)
                .max(options.local_radius_min_nm * scale),
            slack_nm,
            length_scale: scale,
            target: scenario.goal_safe_point().unwrap_or(scenario.goal.position),
            vessels: scenario
                .vessels
                .iter()
                .enumerate()
                .map(|(i, v)| MovingVessel::new(i, v))
                .collect(),
            options,
        })
    }

    /// The guide for a stall at `center`: the local one ([`Planner::local_guide`]), or the
    /// global one where that would hold too much of the chart.
    fn stall_guide(&self, center: Vec2) -> StallGuide<'_, 'a> {
        match self.local_guide(center) {
            Some(local) => StallGuide::Local(local),
            None => StallGuide::Global(self.escape_guide()),
        }
    }

    /// The guide over the obstacles within the local radius of `center`: cheap to build
    /// among thousands of obstacles, and enough to get out of the trap at hand. `None`
    /// when it would hold more than [`PlannerOptions::local_guide_max_share`] of them: it
    /// would be no cheaper than the global guide, which is built once for every later
    /// escape and whose path leads to the goal.
    fn local_guide(&self, center: Vec2) -> Option<Guides<'a>> {
        let r = self.local_radius_nm;
        let mut prims = Vec::new();
        self.index.primitives_near(center, r, &mut prims);
        let mut ids: Vec<usize> = prims.iter().map(|p| p.obstacle).collect();
        ids.sort_unstable();
        ids.dedup();
        let all = self.scenario.obstacles.len() as f64;
        if ids.len() as f64 > self.options.local_guide_max_share * all {
            return None;
        }
        // The box `primitives_near` looked in.
        let (lo, hi) = (center - Vec2::new(r, r), center + Vec2::new(r, r));
        let mut obstacles = Vec::with_capacity(ids.len());
        for &i in &ids {
            let o = &self.scenario.obstacles[i];
            // A long coast is not copied: only its edges near the stall (those
            // `primitives_near` found), as the polylines they form. Fewer obstacles than
            // the chart, so the local guide's "unreachable" still means none among all.
            let lines = |points: &[Vec2], closed: bool| {
                crate::geometry::runs_near(points, closed, lo, hi)
                    .into_iter()
                    .map(|c| Obstacle::Line(Polyline::new(c)))
            };
            match o {
                Obstacle::Polygon(p) if p.edge_count() > self.options.local_whole_edges => {
                    for ring in std::iter::once(p).chain(p.holes()) {
                        obstacles.extend(lines(ring.vertices(), true));
                    }
                }
                Obstacle::Line(l) if l.points().len() > self.options.local_whole_edges => {
                    obstacles.extend(lines(l.points(), false));
                }
                _ => obstacles.push(o.clone()),
            }
        }
        Some(self.guides(self.coarse(GuideChart::owned(obstacles))))
    }

    /// `chart` with the coarse outline of its large obstacles for the stall's searches
    /// ([`PlannerOptions::coarse_guide_tolerance`]).
    fn coarse(&self, chart: GuideChart<'a>) -> GuideChart<'a> {
        chart.coarse(
            self.options.coarse_guide_tolerance * self.safety_nm(),
            self.options.local_whole_edges,
        )
    }

    /// The guides over the whole chart for a stall's escape, the start-to-goal guide
    /// ([`Planner::shortest_safe_path`]) and the path followed from the start:
    /// [`Planner::guide`]'s, unless some obstacle is large enough for a coarse outline;
    /// then guides of their own over the same trees whose first search is the coarse
    /// outline's.
    fn escape_guide(&self) -> &Guides<'a> {
        self.escape_guide
            .get_or_init(|| {
                let big = self.scenario.obstacles.iter().any(|o| match o {
                    Obstacle::Circle(_) => false,
                    Obstacle::Polygon(p) => p.edge_count() > self.options.local_whole_edges,
                    Obstacle::Line(l) => l.points().len() > self.options.local_whole_edges + 1,
                });
                (big && self.options.coarse_guide_tolerance > 0.0)
                    .then(|| self.guides(self.coarse(GuideChart::from_index(&self.index))))
            })
            .as_ref()
            .unwrap_or_else(|| self.guide())
    }

    /// The guides over `obstacles`, from the widest clearance to the narrowest, each built
    /// only when the one before it finds no path:
    /// 1. for a ship with a turn-rate limit, one turning radius more than the safety
    ///    distance, so that it has room to follow the bends; for one without, half a step
    ///    more: a step of the ship's length between two points of such a path keeps the
    ///    safety distance (each of its points is within half a step of an end), so its
    ///    corners can be cut by a chord (in a dense field a path hugging two obstacles at
    ///    1e-3 Nm over the safety distance, with a 10° corner, could not be followed);
    /// 2. the safety distance itself;
    /// 3. a hair less ([`PlannerOptions::guide_slack`]), so that a point of a route at
    ///    exactly the safety distance is never inside the guide's inflated shapes. Its
    ///    "unreachable" is the proof that no route keeps the safety distance.
    ///
    /// The guides share `chart` (its trees are built once, or are the planner's index's).
    fn guides(&self, chart: GuideChart<'a>) -> Guides<'a> {
        let s = self.safety_nm();
        let mut clearances = Vec::with_capacity(3);
        if self.orbit_radius_nm > 0.0 {
            clearances.push(s + self.orbit_radius_nm);
        } else {
            clearances.push(s + 0.5 * self.step_nm);
        }
        clearances.push(s);
        clearances.push((s * (1.0 - self.options.guide_slack)).max(0.0));
        Guides {
            safety_nm: s,
            length_scale: self.length_scale,
            wide_detour: if self.orbit_radius_nm > 0.0 {
                self.options.wide_detour
            } else {
                self.options.wide_detour_unlimited
            },
            chart,
            levels: clearances
                .into_iter()
                .map(|c| (c, std::sync::OnceLock::new()))
                .collect(),
        }
    }

    fn guide(&self) -> &Guides<'a> {
        self.guide
            .get_or_init(|| self.guides(GuideChart::from_index(&self.index)))
    }

    /// The shortest safe path from the start to the goal (the global guide): the reference
    /// for the length ratio, and the proof when the goal is unreachable. [`Planner::plan`]
    /// computes it only when it needs it (a stall, or `follow_guide`); this computes it
    /// on demand, reusing the guide's graph.
    ///
    /// Among obstacles of more than [`PlannerOptions::local_whole_edges`] edges (a coast)
    /// it is searched on their coarse outline first, as the stalls' guides are
    /// ([`PlannerOptions::coarse_guide_tolerance`]): exactly safe, but up to about 1 %
    /// longer than the shortest round a big island. The exact graph of a 10⁶-vertex coast
    /// took 40 s of a 41 s `seafield plan` with `follow_guide`.
    pub fn shortest_safe_path(&self) -> GuidePath {
        let s = self.scenario;
        self.escape_guide()
            .path_within(s.ship.position, self.target, Prefer::Narrow)
            .0
    }

    /// Fills [`Plan::guide`] with the start-to-goal shortest safe path when the plan did
    /// not compute it, so that reports and benchmarks can give the length ratio.
    ///
    /// A reached plan bounds the search: the route is a safe path of length L (plus what is
    /// left to the goal), so the shortest safe path is no longer and lies inside the ellipse
    /// of the points whose distances to the start and the goal add up to at most L. Only
    /// the obstacles that come near such an ellipse are given to the guide (a long route
    /// past thousands of obstacles needs a few of them): see [`Planner::corridor_path`].
    /// A corridor with an obstacle of more than [`PlannerOptions::local_whole_edges`]
    /// edges (a coast) is searched on its coarse outline first, as the stalls' guides are
    /// ([`PlannerOptions::coarse_guide_tolerance`]): the path is still exactly safe, but
    /// it may be a little longer than the shortest (about 1 % round a big island), so the
    /// length ratio there is a little low. The exact search of a 10⁶-vertex coast took
    /// 17 s of a 21 s `seafield plan`.
    ///
    /// A route that reached and is shorter than the guide's path (a gap narrower than the
    /// guide's finest graph can pass, within 2 × safety × (1 + 4e-5) or so, which the field
    /// went through) is itself the shortest safe path known: it takes the guide's place,
    /// so that the length ratio is never below 1 (it was down to 0.17).
    pub fn fill_guide(&self, plan: &mut Plan) {
        let g = self.target;
        let reached = plan.outcome.is_reached();
        let route_nm = crate::metrics::length_to_goal_nm(&plan.points, g);
        if plan.guide.is_none() {
            let corridor = reached.then(|| self.corridor_path(route_nm)).flatten();
            let path = match corridor {
                Some(p) => GuidePath::Path(p),
                None => self.shortest_safe_path(),
            };
            if let GuidePath::Path(p) = path {
                plan.guide = Some(p);
            }
        }
        let guide_nm = plan
            .guide
            .as_deref()
            .map_or(f64::INFINITY, crate::geometry::polyline_length_nm);
        if reached && route_nm < guide_nm {
            let mut route: Vec<Vec2> = plan.points.iter().map(|p| p.position).collect();
            let last = *route.last().expect("a reached plan has points");
            // The leg to the goal's point itself (the route ends within the goal's radius)
            // is checked: without it the route is no path from start to target.
            if last != g && self.segment_safe(last, g) {
                route.push(g);
            }
            if route.last() == Some(&g) {
                plan.guide = Some(route);
            }
        }
    }

    /// The shortest safe path from the start to the target among the obstacles near an
    /// ellipse of foci start and target, for a route of `route_nm` that reached: `None`
    /// when no corridor gives it (then the whole guide must answer).
    ///
    /// A path of length at most B found among the obstacles near the ellipse of sum B
    /// lies inside that ellipse, so it keeps clear of the obstacles left out as well, and
    /// none shorter passes through them: it is the whole guide's answer. The search is
    /// bounded by B too ([`Guide::path_within_length`]): it never looks beyond the ellipse.
    /// No path within B proves nothing, and the next, wider corridor is tried. The first
    /// ellipse takes a quarter of the route's excess over the straight line (most routes
    /// are within a few per cent of their shortest safe paths, and the ellipse's width
    /// grows with the square root of the excess: a 300 Nm route past a field of clutter
    /// needs the obstacles within 10 Nm of the track, not all within 48); the second,
    /// the route's length with 5 % to spare for the guide's polygons, which are a little
    /// longer than the true shortest path. Last, an unbounded search among the second's
    /// obstacles (a path that needs a finer graph than the coarsest).
    fn corridor_path(&self, route_nm: f64) -> Option<Vec<Vec2>> {
        let (s, g) = (self.scenario.ship.position, self.target);
        let straight = s.distance(g);
        let bounds = [
            straight + 0.25 * (route_nm - straight).max(0.0),
            1.05 * route_nm + 2.0 * self.safety_nm(),
        ];
        let wide = self.corridor_obstacles(bounds[1])?;
        // The narrower corridor only when it leaves obstacles out: else its search is the
        // wider one's.
        let narrow = self.corridor_obstacles(bounds[0])?;
        if narrow.len() < wide.len() {
            let chart = self.coarse(GuideChart::from_index_subset(&self.index, narrow));
            let guide = Guide::on(chart, self.safety_nm());
            if let Some(p) = guide.path_within_length(s, g, bounds[0]) {
                return Some(p);
            }
        }
        // The whole guide's narrow answer comes from the safety distance's level whenever
        // that has a path (see `Guides::path_within`); the bounded search builds that
        // level's graph, which the unbounded one after it reuses.
        // Every obstacle in the corridor: the escapes' guides over the coarse outline, when a
        // stall built them, are these very guides (their graphs already made: round a
        // 10⁶-vertex island the outline and the graph cost as much again).
        let built;
        let guides = match self.escape_guide.get() {
            Some(Some(g)) if wide.len() == self.scenario.obstacles.len() => g,
            _ => {
                built = self.guides(self.coarse(GuideChart::from_index_subset(&self.index, wide)));
                &built
            }
        };
        let k = usize::from(guides.levels.len() > 2);
        let (c, level) = &guides.levels[k];
        let at_safety = level.get_or_init(|| Guide::on(guides.chart.clone(), *c));
        // The route itself is a safe path within this bound: the finer graphs are
        // searched too when the coarsest has none (a gap its corners close).
        if let Some(p) = at_safety.path_within_length_refined(s, g, bounds[1]) {
            return Some(p);
        }
        match guides.path_within(s, g, Prefer::Narrow).0 {
            GuidePath::Path(p) if crate::geometry::polyline_length_nm(&p) <= bounds[1] => Some(p),
            _ => None,
        }
    }

    /// The obstacles that may matter to a safe path from the start to the target no longer
    /// than `bound_nm`: those whose bounding box, widened by the safety distance, comes
    /// near the ellipse of the points whose distances to the two add up to `bound_nm`.
    /// `None` when the start is the target. The obstacles by their indices, in order.
    fn corridor_obstacles(&self, bound_nm: f64) -> Option<Vec<usize>> {
        let (s, g) = (self.scenario.ship.position, self.target);
        let normal = (g - s).normalized()?.perp();
        let half = 0.5 * s.distance(g);
        // A point q at distance d from the line through s and g has |q − s| + |q − g| ≥
        // 2·sqrt(d² + half²): only points within `reach` of the line (less the safety
        // distance) can be on such a path.
        let reach = ((0.5 * bound_nm).powi(2) - half * half).max(0.0).sqrt() + self.safety_nm();
        let near = self
            .scenario
            .obstacles
            .iter()
            .enumerate()
            .filter(|(_, o)| {
                let (lo, hi) = o.bounds();
                let (min, max) = [lo, Vec2::new(lo.x, hi.y), hi, Vec2::new(hi.x, lo.y)]
                    .iter()
                    .map(|&p| normal.dot(p - s))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                        (a.min(x), b.max(x))
                    });
                let across = if min <= 0.0 && max >= 0.0 {
                    0.0
                } else {
                    min.abs().min(max.abs())
                };
                across <= reach
            })
            .map(|(i, _)| i)
            .collect();
        Some(near)
    }

    /// How far ahead along a guide the ship's projection is looked for, Nm.
    fn projection_window_nm(&self) -> f64 {
        4.0 * self.step_nm + 2.0 * self.orbit_radius_nm + self.scenario.planner.detection_range_nm
    }

    /// The index of the scenario's obstacles the planner checks every step against (for
    /// measuring the route with the same one: [`crate::metrics::evaluate_with`]).
    pub fn index(&self) -> &ObstacleIndex<'a> {
        &self.index
    }

    /// Length of one step, V·dt, Nm.
    pub fn step_nm(&self) -> f64 {
        self.step_nm
    }

    /// The route as a stream of steps: the start first, then one point per step. After
    /// the last point, [`Steps::outcome`] says how the plan ended.
    pub fn steps(&self) -> Steps<'_, 'a> {
        Steps::new(self)
    }

    /// Plans the whole route.
    pub fn plan(&self) -> Plan {
        let mut steps = self.steps();
        let points: Vec<TrajectoryPoint> = steps.by_ref().collect();
        let (outcome, escapes, guide, vessel_breaches) = steps.finish();
        Plan {
            outcome,
            encounters: crate::traffic::compliance::evaluate_in(
                &points,
                self.scenario,
                &self.options.traffic,
                // The traffic steering's own test of an alteration's course.
                &|p, c| {
                    let len = self.options.traffic.run_check_nm.max(self.step_nm);
                    let to = p + course_to_unit(c) * len;
                    self.index
                        .segment_nearest_below(p, to, self.safety_nm() + self.slack_nm)
                        .is_none()
                },
            ),
            points,
            escapes,
            guide,
            vessel_breaches,
        }
    }

    /// For a turn-limited ship: no orbit at the tightest turn through the goal, on any of
    /// 16 courses, keeps the safety distance (the goal lies in a bay or a narrow channel).
    fn goal_is_tight(&self) -> bool {
        let Some(turn) = self.max_turn_deg else {
            return false;
        };
        !(0..16).any(|k| {
            let c = 22.5 * k as f64;
            self.orbit_safe(self.target, c + turn, 1.0)
                || self.orbit_safe(self.target, c - turn, -1.0)
        })
    }

    /// How the ship moves, for the traffic look-aheads.
    fn motion(&self) -> crate::traffic::manoeuvre::Motion {
        crate::traffic::manoeuvre::Motion {
            speed_kn: self.scenario.ship.speed_kn,
            step_s: self.scenario.planner.time_step_s,
            max_turn_deg: self.max_turn_deg,
        }
    }

    fn safety_nm(&self) -> f64 {
        self.scenario.planner.safety_distance_nm
    }
}

/// A stall's guide: one built over the obstacles near it, or the global one the plan keeps
/// ([`Planner::escape_guide`]).
enum StallGuide<'p, 'a> {
    Local(Guides<'a>),
    Global(&'p Guides<'a>),
}

impl StallGuide<'_, '_> {
    fn is_local(&self) -> bool {
        matches!(self, StallGuide::Local(_))
    }
}

impl<'a> std::ops::Deref for StallGuide<'_, 'a> {
    type Target = Guides<'a>;

    fn deref(&self) -> &Guides<'a> {
        match self {
            StallGuide::Local(g) => g,
            StallGuide::Global(g) => g,
        }
    }
}

/// Which guide level a path should come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Prefer {
    /// The wide level unless its path is a long way round ([`PlannerOptions::wide_detour`],
    /// [`PlannerOptions::wide_detour_unlimited`]).
    Auto,
    /// The wide level whenever it has a path.
    Wide,
    /// Never the wide level.
    Narrow,
}

/// How much the planner's lengths in Nm at sea scale ([`PlannerOptions`]) shrink for
/// `scenario`: 1 unless both its safety distance and a 25th of its start-to-goal distance
/// are below 1 Nm, else the larger of the two, in Nm. A scenario drawn at a millionth of
/// the scale (and with a repulsion scaled to match) is then planned step for step as the
/// full-size one: the radius of a local guide, the straight run of a turn-limited ship,
/// a manoeuvre's horizon are parts of the scene, not fixed distances.
fn length_scale(scenario: &Scenario) -> f64 {
    let span = scenario.ship.position.distance(scenario.goal.position) / 25.0;
    let scale = scenario.planner.safety_distance_nm.max(span).min(1.0);
    if scale.is_finite() && scale > 0.0 {
        scale
    } else {
        1.0
    }
}

/// The guides of a set of obstacles at decreasing clearances: see [`Planner::guides`].
#[derive(Debug)]
struct Guides<'a> {
    safety_nm: f64,
    /// The scenario's `length_scale`, for the wide guide's detour.
    length_scale: f64,
    /// [`PlannerOptions::wide_detour`], or [`PlannerOptions::wide_detour_unlimited`] for a
    /// ship without a turn limit.
    wide_detour: f64,
    chart: GuideChart<'a>,
    levels: Vec<(f64, std::sync::OnceLock<Guide<'a>>)>,
}

impl Guides<'_> {
    /// The path of the widest guide that has one (see [`Prefer::Auto`]), else the
    /// narrowest guide's answer.
    fn path(&self, from: Vec2, to: Vec2) -> GuidePath {
        self.path_within(from, to, Prefer::Auto).0
    }

    /// The path from `from` to `to` as `prefer` says, and whether the wide level gave it.
    fn path_within(&self, from: Vec2, to: Vec2, prefer: Prefer) -> (GuidePath, bool) {
        let has_wide = self.levels.len() > 2;
        let level = |k: usize| {
            let (c, g) = &self.levels[k];
            g.get_or_init(|| Guide::on(self.chart.clone(), *c))
                .path(from, to)
        };
        if has_wide && prefer != Prefer::Narrow {
            let wide = level(0);
            if wide.is_path() {
                if prefer == Prefer::Wide {
                    return (wide, true);
                }
                // The wide level only when it is no long way round: a passage too narrow
                // for it may still be sailed straight through. No narrower path is shorter
                // than the straight line, so a wide path close to it needs no comparison.
                let straight = from.distance(to);
                if wide
                    .length_nm()
                    .is_some_and(|w| w <= self.wide_detour * straight + self.length_scale)
                {
                    return (wide, true);
                }
                let narrow = level(1);
                return match (wide.length_nm(), narrow.length_nm()) {
                    (Some(w), Some(n)) if w > self.wide_detour * n + self.length_scale => {
                        (narrow, false)
                    }
                    _ => (wide, true),
                };
            }
        }
        let first = usize::from(has_wide);
        let mut last = GuidePath::Unreachable {
            reason: UnreachableReason::NoGuide,
        };
        for k in first..self.levels.len() {
            last = level(k);
            if last.is_path() {
                break;
            }
        }
        // The proof is made a hair inside the safety distance; it is stated for the
        // safety distance itself, which it covers.
        if let GuidePath::Unreachable { reason } = &mut last {
            reason.restate_clearance(self.safety_nm);
        }
        (last, false)
    }
}

/// Validates and plans `scenario`.
///
/// # Errors
/// The first invalid value of the scenario.
pub fn plan(scenario: &Scenario) -> Result<Plan, ValidationError> {
    Ok(Planner::new(scenario)?.plan())
}

/// What steers the ship at the moment.
#[derive(Debug, Clone)]
enum Mode {
    /// The potential field towards the goal.
    Field,
    /// Following a guide polyline towards the goal.
    Guide {
        path: Vec<Vec2>,
        cum: Vec<f64>,
        progress_nm: f64,
        /// For a local guide: back to the field once this far from this point.
        leave: Option<(Vec2, f64)>,
        /// The path is an escape's out of a stall in the field (not near an earlier
        /// escape), joined from wherever the field left the ship: a turn-limited ship's
        /// turns onto it are settled ([`Steps::settled`]). False for a path followed from
        /// the start, after a manoeuvre, or out of a stall on a guide's path: its turns
        /// are made in full.
        out_of_stall: bool,
        /// The path's narrow passages, where the ship steps exactly along the path.
        exact: Vec<Passage>,
    },
    /// Following the edge of the obstacle area.
    Wall {
        side: f64,
        stall_goal_nm: f64,
        steps: usize,
    },
    /// A burst of random movement.
    Random { course_deg: f64, steps_left: usize },
    /// Steps found by a manoeuvre search ([`maneuver`]), each checked, taken as they are.
    /// Steps planned as a whole (a manoeuvre search, a landing on a passage's mid-line),
    /// each checked, taken as they are; then `then` (a fresh guide when `None`).
    Script {
        steps: VecDeque<(f64, Vec2)>,
        then: Option<Box<Mode>>,
    },
}

/// A narrow passage on a guide's path ([`passage::through_gaps`]).
#[derive(Debug, Clone, Copy)]
struct Passage {
    /// Arc-length span (Nm) of the passage and its approaches: from the leg before its
    /// mid-line to the leg after it.
    from_nm: f64,
    to_nm: f64,
    /// The mid-line, which a turn-limited ship lands on exactly.
    entry: Vec2,
    exit: Vec2,
    /// How far off the mid-line the ship may be at the neck, Nm (see
    /// [`passage::through_gaps`]); infinite for a final approach, which has no neck.
    margin_nm: f64,
}

impl Passage {
    fn spans(&self, s_nm: f64) -> bool {
        (self.from_nm..=self.to_nm).contains(&s_nm)
    }
}

/// The obstacles near the ship, refreshed when it has moved far enough
/// ([`Steps::refresh_nearby`]).
#[derive(Debug, Default)]
struct Nearby {
    center: Vec2,
    valid_nm: f64,
    /// The primitives within [`Planner::nearby_nm`] and a margin of `center`.
    prims: Vec<Primitive>,
    /// When `prims` is empty: nothing is nearer `center` than this, Nm — the distance to
    /// the nearest primitive when that is beyond `field_nm`, else the radius of the load
    /// (whose primitives are none); else 0.
    clear_nm: f64,
    loaded: bool,
    /// The primitives within `field_nm` of `center`, in the order of their obstacles, when
    /// there are at most [`PlannerOptions::field_scan_max`] of them (`field_listed`).
    field: Vec<Primitive>,
    field_nm: f64,
    field_listed: bool,
    /// The centre of the last load whose field list overflowed: within `field_nm` of it
    /// the list is not tried again (beside a dense coast every try would count
    /// [`PlannerOptions::field_scan_max`] primitives only to give up; the field then reads
    /// the index, which is exact either way).
    crowded_at: Option<Vec2>,
}

/// The route as an iterator of points; see [`Planner::steps`].
#[derive(Debug)]
pub struct Steps<'p, 'a> {
    planner: &'p Planner<'a>,
    position: Vec2,
    course_deg: f64,
    t_s: f64,
    step: usize,
    /// Points not yet handed out: a stall can still cut them (the withdrawal), so the
    /// last `history_windows * stall_window + 1` points
    /// ([`PlannerOptions::history_windows`]) wait here. The last one is the ship's state.
    pending: VecDeque<TrajectoryPoint>,
    /// The course of the last point handed out, degrees: the turn into the first pending
    /// point is against it ([`Steps::last_turn_deg`] after a withdrawal to that point).
    handed_course_deg: Option<f64>,
    /// Step at which progress was last made.
    best_step: usize,
    outcome: Option<Outcome>,
    mode: Mode,
    escapes: Vec<Escape>,
    guide: Option<Vec<Vec2>>,
    nearby: Nearby,
    best_goal_nm: f64,
    since_progress: usize,
    rng: u64,
    /// Obstacle nearest the ship after the last step: (clearance, nearest point).
    scratch: Vec<Nearest>,
    /// The index's answer behind `scratch`, with the obstacles.
    nearest_each: Vec<(usize, Nearest)>,
    /// The nearby primitives a single step could come too near.
    close: Vec<Primitive>,
    /// The least clearance a step from the ship's position must keep, Nm: the safety
    /// distance plus the slack, or less only where the ship already is (a start on the
    /// safety boundary); see [`Steps::gather_close`].
    step_min_nm: f64,
    /// While following a guide: the course along it for one step.
    path_hint: Option<f64>,
    /// In a narrow passage, on its path: the passage's margin ([`Passage::margin_nm`]).
    /// A step that [`Steps::calmed`] or [`Steps::settled`] would put in place of the one
    /// along the path must end within half of it of the path, or where the step back onto
    /// the path is clear: a gap may be wider than twice the safety distance by 1e-7 of it,
    /// and then only the mid-line goes through.
    on_passage: Option<f64>,
    /// Where the ship stalled while following the global guide.
    global_stalls: Vec<Vec2>,
    /// The global guide has found a route from a point of this plan: one exists from
    /// every point of it (see [`Steps::escape`]).
    route_proven: bool,
    /// Manoeuvre searches made so far, and those of them that found nothing.
    maneuvers: usize,
    failed_maneuvers: usize,
    /// Reversals repaired so far ([`Steps::repair_reversal`]).
    reversal_repairs: usize,
    /// No withdrawal goes back before this step (the end of the last manoeuvre).
    committed_step: usize,
    /// Whether the last guide path came from the wide level.
    last_wide: bool,
    /// For a turn-limited ship whose goal has no room to turn round it: the entry of the
    /// goal's final approach on the global guide, until the ship, steered by the field,
    /// comes within landing range of it ([`Steps::take_the_approach`]).
    approach: Option<Vec2>,
    /// The vessels (indices) that a step from the ship's position could come too near.
    close_vessels: Vec<usize>,
    /// Every vessel's encounter.
    traffic: traffic::Traffic,
    /// Steps that could not keep the safety distance from a vessel.
    breaches: Vec<VesselBreach>,
    /// The vessels the look-ahead weighs (a buffer, [`Steps::gather_threats`]).
    threats: Vec<usize>,
    /// The last way out found: its target course true and side (+1 starboard).
    way_out_hint: Option<(f64, f64)>,
}

impl<'p, 'a> Steps<'p, 'a> {
    fn new(planner: &'p Planner<'a>) -> Self {
        let s = planner.scenario;
        let mut steps = Steps {
            planner,
            position: s.ship.position,
            course_deg: normalize_course_deg(s.ship.course_deg),
            t_s: 0.0,
            step: 0,
            pending: VecDeque::new(),
            handed_course_deg: None,
            best_step: 0,
            outcome: None,
            mode: Mode::Field,
            escapes: Vec::new(),
            guide: None,
            nearby: Nearby::default(),
            best_goal_nm: s.ship.position.distance(planner.target),
            since_progress: 0,
            rng: s.planner.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
            scratch: Vec::new(),
            nearest_each: Vec::new(),
            close: Vec::new(),
            step_min_nm: planner.safety_nm() + planner.slack_nm,
            path_hint: None,
            on_passage: None,
            global_stalls: Vec::new(),
            route_proven: false,
            maneuvers: 0,
            failed_maneuvers: 0,
            reversal_repairs: 0,
            committed_step: 0,
            last_wide: false,
            approach: None,
            close_vessels: Vec::new(),
            traffic: traffic::Traffic::new(s.vessels.len()),
            breaches: Vec::new(),
            threats: Vec::new(),
            way_out_hint: None,
        };
        steps.pending.push_back(steps.point());
        // A vessel that is not under way and keeps the whole goal disk within its
        // distance is an obstacle that never moves: no route can arrive.
        let safety = planner.safety_nm();
        if let Some((k, v)) = s.vessels.iter().enumerate().find(|(_, v)| {
            v.speed_kn == 0.0
                && v.position.distance(s.goal.position) + s.goal.radius_nm < safety + v.radius_nm
        }) {
            steps.outcome = Some(Outcome::Unreachable {
                reason: UnreachableReason::GoalCoveredByVessel {
                    vessel: k,
                    safety_nm: safety,
                    radius_nm: v.radius_nm,
                },
            });
            return steps;
        }
        // Following the guide from the start, or (a goal with no room to turn round it)
        // only its final approach once near: the widest guide the ship has room for (the
        // reference keeps the safety distance only).
        let follow = s.planner.follow_guide;
        if (follow || planner.goal_is_tight()) && steps.reference() {
            let guide = planner.escape_guide();
            if let GuidePath::Path(path) = guide.path(s.ship.position, planner.target) {
                let mode = planner.guide_mode(path, None, false);
                if let (false, Mode::Guide { exact, .. }) = (follow, &mode) {
                    steps.approach = exact
                        .last()
                        .filter(|p| p.margin_nm.is_infinite())
                        .map(|p| p.entry);
                } else {
                    steps.mode = mode;
                }
            }
        }
        steps
    }

    /// How the plan ended; `None` while steps remain.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }

    /// The escapes from stalls so far.
    pub fn escapes(&self) -> &[Escape] {
        &self.escapes
    }

    /// The steps so far that could not keep the safety distance from a vessel.
    pub fn vessel_breaches(&self) -> &[VesselBreach] {
        &self.breaches
    }

    /// Ends the stream: the outcome, the escapes, the start-to-goal guide and the vessel
    /// breaches.
    fn finish(mut self) -> (Outcome, Vec<Escape>, Option<Vec<Vec2>>, Vec<VesselBreach>) {
        for _ in self.by_ref() {}
        let outcome = self.outcome.take().unwrap_or(Outcome::StepLimit);
        (outcome, self.escapes, self.guide, self.breaches)
    }

    fn point(&self) -> TrajectoryPoint {
        TrajectoryPoint {
            t_s: self.t_s,
            position: self.position,
            course_deg: self.course_deg,
        }
    }

    /// One step: pushes its point to `pending`, or sets the outcome.
    fn advance(&mut self) {
        if self.outcome.is_some() {
            return;
        }
        let pl = self.planner;
        let s = pl.scenario;
        if self.position.distance(s.goal.position) <= s.goal.radius_nm || self.position == pl.target
        {
            self.outcome = Some(Outcome::Reached);
            return;
        }
        let goal = pl.target;
        if self.step >= s.planner.max_steps {
            self.outcome = Some(Outcome::StepLimit);
            return;
        }
        self.refresh_nearby();
        self.gather_close();
        self.gather_close_vessels();
        // A scripted step was checked against the static obstacles when it was planned;
        // a vessel may stand in its way now: then the script is dropped.
        // So is one that leaves no way out from the vessels about.
        if let Mode::Script { steps, .. } = &self.mode {
            if let Some(&(course, to)) = steps.front() {
                if self.vessels_clear(to, s.planner.time_step_s) < pl.safety_nm() + pl.slack_nm
                    || !self.step_keeps_a_way_out(to, course)
                {
                    self.mode = Mode::Field;
                }
            }
        }
        if let Mode::Script { steps, then } = &mut self.mode {
            match steps.pop_front() {
                Some((course, to)) => {
                    self.t_s += s.planner.time_step_s;
                    self.take(to, course);
                    return;
                }
                None if then.is_some() => {
                    self.mode = *then.take().expect("checked");
                    // The script may have gone farther than a step's projection window.
                    let here = self.position;
                    if let Mode::Guide {
                        path,
                        cum,
                        progress_nm,
                        ..
                    } = &mut self.mode
                    {
                        *progress_nm =
                            project_on_path(path, cum, here, *progress_nm, f64::INFINITY).0;
                    }
                }
                None => {
                    self.committed_step = self.step;
                    // On along the guide from where the manoeuvre ended: the field is what
                    // led the ship into trouble.
                    let guide = pl.stall_guide(self.position);
                    self.mode = match guide.path_within(self.position, goal, Prefer::Auto).0 {
                        GuidePath::Path(p) => pl.guide_mode(p, None, false),
                        GuidePath::Unreachable { .. } => Mode::Field,
                    };
                    self.since_progress = 0;
                    self.best_goal_nm = f64::INFINITY;
                }
            }
        }
        // A turn-limited ship that starts where it cannot keep a safe state finds its way
        // out by a search first.
        if self.step == 0
            && pl.max_turn_deg.is_some()
            && !pl.state_safe(self.position, self.course_deg)
            && self.maneuver(false)
        {
            return;
        }
        // The last step lands on the goal when it is within reach, turnable and safe.
        let to_goal = goal - self.position;
        if to_goal.norm() <= pl.step_nm {
            let c = unit_to_course_deg(to_goal);
            let turn_ok = pl
                .max_turn_deg
                .is_none_or(|t| turn_deg(self.course_deg, c).abs() <= t);
            let dt = s.planner.time_step_s * to_goal.norm() / pl.step_nm;
            if turn_ok && self.step_safe_for(goal, dt) {
                self.t_s += dt;
                self.take(goal, c);
                self.outcome = Some(Outcome::Reached);
                return;
            }
        }
        // Open water for a ship without a turn limit: nothing within a step of the safety
        // distance, so the field's own direction is admissible and needs no search.
        // With vessels every step is followed by the encounters' steering.
        if self.close.is_empty()
            && pl.max_turn_deg.is_none()
            && pl.vessels.is_empty()
            && matches!(self.mode, Mode::Field)
            && self.force(goal).norm() > 0.0
        {
            // Every course is clear here, so a reversal is always calmed.
            let field = self.field_course(goal);
            let c = self.eased(field);
            self.t_s += s.planner.time_step_s;
            self.take(self.position + course_to_unit(c) * pl.step_nm, c);
            if self.stalled() {
                self.escape();
            }
            return;
        }
        self.take_the_approach();
        if self.start_landing() {
            return;
        }
        let intended = self.desired_course();
        // The collision regulations override the route's course while an encounter acts.
        let ruled = self.traffic_course(intended);
        let desired = ruled.unwrap_or(intended);
        let hinted = match self.path_hint {
            Some(h) if ruled.is_none() && self.admissible(desired).is_none() => {
                let turn = turn_deg(self.course_deg, h);
                let turn_ok = pl.max_turn_deg.is_none_or(|t| turn.abs() <= t) && self.calm(turn);
                let found = turn_ok
                    .then(|| self.admissible(h).map(|to| (h, to)))
                    .flatten();
                // Settled as the nearest admissible course is: a chord onto the path that
                // turns sharply into a state with no calm step after was reversed at once.
                self.settled(found)
            }
            _ => None,
        };
        let mut chosen = hinted.or_else(|| self.nearest_admissible(desired));
        // With a vessel about: a step that leaves a way out (see lookahead.rs).
        if !pl.vessels.is_empty() {
            chosen = self.keep_a_way_out(desired, chosen);
        }
        if chosen.is_none() && !self.close_vessels.is_empty() {
            // Safety from the vessels cannot be kept: the step that keeps the most, said.
            chosen = self.least_bad_step();
            if let Some((_, to)) = chosen {
                self.record_breaches(to, s.planner.time_step_s);
            }
        }
        let Some((course, to)) = chosen else {
            if self.maneuver(false) {
                return;
            }
            self.outcome = Some(Outcome::Stuck {
                reason: StuckReason::NoCourse {
                    at: self.position,
                    turn_limited: pl.max_turn_deg.is_some(),
                },
            });
            return;
        };
        // A reversal forced on a guide's path is repaired from a step back; in the field
        // it is a stall (Steps::stalled). Not with vessels: going back goes back in time.
        if pl.vessels.is_empty()
            && matches!(self.mode, Mode::Guide { .. })
            && crate::metrics::chatters(self.last_turn_deg(), turn_deg(self.course_deg, course))
            && self.repair_reversal()
        {
            return;
        }
        self.t_s += s.planner.time_step_s;
        self.take(to, course);
        self.end_escape_if_done();
        if self.traffic.engaged() {
            // Giving way or standing on is not a stall: progress is counted afresh after.
            self.since_progress = 0;
            self.best_goal_nm = f64::INFINITY;
        } else if self.stalled() {
            // On failure the outcome is set and the stream ends.
            self.escape();
        }
    }

    /// A turn-limited ship steered by the field towards a goal with no room to turn round
    /// it follows the global guide, and lands on the goal's final approach, from within
    /// landing range of the approach's entry (four turning radii and steps, as
    /// [`passage::landing_plan`] lands from): the field alone brings it to the mouth of
    /// the bay at whatever angle, and one it cannot turn from in the room there. Farther
    /// out the field steers (following the guide all the way cost a channel's bends).
    fn take_the_approach(&mut self) {
        let pl = self.planner;
        let Some(entry) = self.approach else {
            return;
        };
        if !matches!(self.mode, Mode::Field)
            || self.position.distance(entry) > 4.0 * (pl.orbit_radius_nm + pl.step_nm)
        {
            return;
        }
        self.approach = None;
        if let GuidePath::Path(path) = pl.escape_guide().path(self.position, pl.target) {
            self.mode = pl.guide_mode(path, None, false);
        }
    }

    fn take(&mut self, to: Vec2, course_deg: f64) {
        self.position = to;
        self.course_deg = course_deg;
        self.step += 1;
        self.pending.push_back(self.point());
    }
}

impl Iterator for Steps<'_, '_> {
    type Item = TrajectoryPoint;
    fn next(&mut self) -> Option<TrajectoryPoint> {
        loop {
            if self.outcome.is_some()
                || self.pending.len()
                    > self.planner.options.history_windows * self.planner.stall_window + 1
            {
                let p = self.pending.pop_front();
                if let Some(q) = p {
                    self.handed_course_deg = Some(q.course_deg);
                }
                return p;
            }
            self.advance();
        }
    }
}

impl Planner<'_> {
    /// The mode that follows `path`, its narrow passages replaced by their mid-lines
    /// ([`passage::through_gaps`]).
    fn guide_mode(&self, path: Vec<Vec2>, leave: Option<(Vec2, f64)>, out_of_stall: bool) -> Mode {
        let band_nm = self.step_nm + self.orbit_radius_nm;
        let params = passage::PassageParams {
            clear_nm: self.safety_nm() + self.slack_nm,
            band_nm,
            room_nm: if self.max_turn_deg.is_some() {
                2.0 * self.step_nm + self.orbit_radius_nm
            } else {
                self.step_nm
            },
            corners: self.max_turn_deg.is_none() && self.safety_nm() >= self.step_nm,
            step_nm: self.step_nm,
            rejoin_window: self.options.rejoin_window,
            entry_min_nm: band_nm.max(self.options.passage_entry_min * self.safety_nm()),
        };
        let (mut path, mut mid_lines, mut margins) =
            passage::through_gaps(&path, &self.index, params);
        // A goal with no room to turn round it (a bay) is sailed into along a straight
        // final approach, which a turn-limited ship lands on exactly like a mid-line.
        if path.last() == Some(&self.target) && self.goal_is_tight() {
            if let Some((p, entry)) =
                passage::final_approach(&path, &mid_lines, &self.index, params)
            {
                path = p;
                mid_lines.push(entry);
                margins.push(f64::INFINITY);
            }
        }
        let cum = passage::arc_lengths(&path);
        // From the leg before the entry to the leg after the exit: the ship is on the path
        // by the entry, and leaves the narrow part along the path.
        let last = cum.len() - 1;
        let exact = mid_lines
            .iter()
            .zip(margins)
            .map(|(&i, margin_nm)| Passage {
                from_nm: cum[i.saturating_sub(1)],
                to_nm: cum[(i + 2).min(last)],
                entry: path[i],
                exit: path[i + 1],
                margin_nm,
            })
            .collect();
        Mode::Guide {
            path,
            cum,
            progress_nm: 0.0,
            leave,
            out_of_stall,
            exact,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Goal, PlannerConfig, Ship};
    use crate::obstacle::{Circle, Obstacle};

    fn scenario(obstacles: Vec<Obstacle>) -> Scenario {
        Scenario {
            name: None,
            ship: Ship {
                position: Vec2::ZERO,
                course_deg: 0.0,
                speed_kn: 10.0,
                max_turn_rate_deg_per_min: None,
            },
            goal: Goal {
                position: Vec2::new(0.0, 12.0),
                radius_nm: 0.2,
            },
            obstacles,
            vessels: vec![],
            colregs: Default::default(),
            planner: PlannerConfig::default(),
        }
    }

    #[test]
    fn a_channel_too_narrow_to_turn_in_is_passed_at_a_one_second_step() {
        // Room for the ship's centre 0.6 Nm wide, 4 Nm long; the tightest turn is 0.48 Nm
        // in radius, so a state in the channel is safe only by the straight run out of it.
        // The run was capped at 400 steps, 1.1 Nm at this step: no state in the channel was
        // safe, and the ship went through on steps that were merely clear.
        let wall = |x0: f64, x1: f64| {
            Obstacle::Polygon(crate::obstacle::Polygon::new(vec![
                Vec2::new(x0, 2.0),
                Vec2::new(x1, 2.0),
                Vec2::new(x1, 6.0),
                Vec2::new(x0, 6.0),
            ]))
        };
        let mut s = scenario(vec![wall(-3.0, -1.3), wall(1.3, 3.0)]);
        s.ship.max_turn_rate_deg_per_min = Some(20.0);
        // Off the channel's line: a run straight to the goal would make any state safe.
        s.goal.position = Vec2::new(4.0, 12.0);
        s.planner.time_step_s = 1.0;
        s.planner.max_steps = 20_000;
        // The turn-rate invariant holds in the channel: not merely steps that each keep
        // the distance (the fallback of an unsafe state, which can end against a bend).
        let planner = Planner::new(&s).unwrap();
        assert!(planner.state_safe(Vec2::new(0.0, 2.5), 0.0));
        assert!(!planner.state_safe(Vec2::new(0.0, 2.5), 10.0));
        let p = planner.plan();
        assert!(p.outcome.is_reached(), "{:?}", p.outcome);
        let through = p
            .points
            .iter()
            .filter(|q| (2.0..6.0).contains(&q.position.y));
        assert!(through.clone().count() > 1000);
        assert!(through.clone().all(|q| q.position.x.abs() <= 0.3 + 1e-9));
    }

    #[test]
    fn open_water_goes_straight_to_the_goal() {
        let s = scenario(vec![]);
        let p = plan(&s).unwrap();
        assert!(p.outcome.is_reached());
        // 12 Nm at 10 kn in 30 s steps: 144 steps of 1/12 Nm.
        // 12 Nm less d1 = 0.2 Nm at 1/12 Nm a step: 142 steps.
        assert_eq!(p.steps(), 142);
        assert!((p.points.last().unwrap().position.y - 142.0 / 12.0).abs() < 1e-9);
        assert!(p.points.iter().all(|q| q.position.x.abs() < 1e-9));
        assert!((p.points.last().unwrap().t_s - 142.0 * 30.0).abs() < 1e-6);
    }

    #[test]
    fn the_stream_of_steps_is_the_plan_and_can_stop_early() {
        let s = scenario(vec![Obstacle::Circle(Circle {
            center: Vec2::new(0.1, 6.0),
            radius_nm: 0.5,
        })]);
        let planner = Planner::new(&s).unwrap();
        let plan = planner.plan();
        let mut steps = planner.steps();
        let streamed: Vec<TrajectoryPoint> = steps.by_ref().collect();
        assert_eq!(streamed, plan.points);
        assert_eq!(steps.outcome(), Some(&plan.outcome));
        assert_eq!(steps.escapes(), plan.escapes.as_slice());
        let first: Vec<_> = planner.steps().take(5).collect();
        assert_eq!(first, plan.points[..5]);
    }

    #[test]
    fn first_point_is_the_start_at_t0() {
        let s = scenario(vec![]);
        let p = plan(&s).unwrap();
        assert_eq!(
            p.points[0],
            TrajectoryPoint {
                t_s: 0.0,
                position: Vec2::ZERO,
                course_deg: 0.0
            }
        );
    }

    #[test]
    fn circle_on_the_track_is_passed_at_the_safety_distance() {
        let s = scenario(vec![Obstacle::Circle(Circle {
            center: Vec2::new(0.1, 6.0),
            radius_nm: 0.5,
        })]);
        let p = plan(&s).unwrap();
        assert!(p.outcome.is_reached(), "{:?}", p.outcome);
        let m = crate::metrics::evaluate(&p.points, &s.obstacles);
        assert!(m.min_clearance.unwrap().clearance_nm >= 1.0, "{m:?}");
        assert!(m.path_length_nm < 12.0 * 1.15, "{m:?}");
    }

    #[test]
    fn turn_rate_limit_holds_at_every_step() {
        let mut s = scenario(vec![Obstacle::Circle(Circle {
            center: Vec2::new(0.0, 6.0),
            radius_nm: 0.5,
        })]);
        s.ship.course_deg = 180.0;
        s.ship.max_turn_rate_deg_per_min = Some(20.0);
        let p = plan(&s).unwrap();
        assert!(p.outcome.is_reached(), "{:?}", p.outcome);
        for w in p.points.windows(2) {
            assert!(turn_deg(w[0].course_deg, w[1].course_deg).abs() <= 10.0 + 1e-9);
        }
        let m = crate::metrics::evaluate(&p.points, &s.obstacles);
        assert!(m.min_clearance.unwrap().clearance_nm >= 1.0);
    }
}
