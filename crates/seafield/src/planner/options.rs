//! The planner's tuning, as data: every number the step loop, the escapes, the manoeuvre
//! search and the passages use, with why it is what it is. [`Planner::new`] plans with
//! [`PlannerOptions::default`]; [`Planner::with_options`] with any.
//!
//! These are not the scenario's settings ([`crate::PlannerConfig`]: the paper's gains,
//! distances and time step, which a user writes in a scenario file); they are how hard the
//! planner tries and how much it keeps in reserve.
//!
//! [`Planner::new`]: super::Planner::new
//! [`Planner::with_options`]: super::Planner::with_options

use super::TrafficParams;

/// How the planner works; see the module's documentation. Units in the field names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerOptions {
    /// Slack kept above the safety distance by every checked step, as a fraction of the
    /// scenario's own length scale (the larger of the safety distance and the step), so
    /// that an independent check never sees a value a rounding error below it, at any
    /// scale. Default 1e-9.
    pub clearance_slack: f64,
    /// How many stall windows of points a withdrawal may cut (and so how many points wait
    /// before they are handed out). Default 8.
    pub history_windows: usize,
    /// Escapes that may use a local guide before the global one takes over. Default 100.
    pub local_escapes: usize,
    /// Stall escapes allowed in one plan before it ends as stuck. Default 200.
    pub max_escapes: usize,
    /// A turn-limited ship's wide guide's path (with a turning radius more clearance, room
    /// to turn) is taken unless it is this many times longer than the exact one (plus
    /// 1 Nm). Default 1.25.
    pub wide_detour: f64,
    /// The same for a ship without a turn limit, whose wide guide has only half a step
    /// more clearance, so that its corners can be cut: she needs no room to turn, and the
    /// global guide's path is sailed to the goal (with 1.25, 59 routes of `bench --random
    /// 10000 --seed 1` were 6–29 % longer than with this). Default 1.02.
    pub wide_detour_unlimited: f64,
    /// Fraction of the safety distance the narrowest guide gives up, so that a route point
    /// at exactly the safety distance is never inside its inflated shapes; its
    /// "unreachable" is the proof that no route keeps the safety distance. Default 2e-3.
    pub guide_slack: f64,
    /// Lengths here are in Nm at sea scale: for a scenario whose safety distance and
    /// start-to-goal distance are both small (drawn in metres, or in micrometres of a Nm)
    /// they shrink with it: they are multiplied by the larger of the safety distance and
    /// a 25th of the start-to-goal distance, when both are below 1 Nm.
    ///
    /// The longest straight run to a safe orbit that makes a turn-limited ship's state
    /// safe (channels narrower than a turning circle), Nm; at most 100 000 steps. (It was
    /// at most 400 steps, which at a 1 s step is about 1 Nm: a channel longer than that
    /// had no safe state in it, and a ship ended against a bend with no course at all.)
    /// A run costs an orbit query only every (safety − the orbit's clearance) / step
    /// steps, a dozen in a narrow channel. Default 8.
    pub straight_run_nm: f64,
    /// The smallest radius of the local guide built at a stall, Nm (it is also at least
    /// six detection ranges plus four turning radii). Default 12.
    pub local_radius_min_nm: f64,
    /// A stall's local guide is used only when it holds at most this share of the
    /// chart's obstacles; else the global guide answers (built once for the plan, its
    /// path followed all the way to the goal rather than for half the local radius).
    /// Among a few dozen circles the local guide holds them all, and the field that took
    /// over where its path ended turned the routes 1.8 times as much as their shortest
    /// safe paths (`bench --random 10000 --seed 1`, from the start); with the global
    /// guide, 1.53 times, and the dense fields plan faster. Default 0.125.
    pub local_guide_max_share: f64,
    /// A local guide takes an obstacle of more edges than this as the lines of its edges
    /// near the stall, not whole (a stall beside a coast must not copy the coast).
    /// Default 1 024.
    pub local_whole_edges: usize,
    /// The stall's guides (local or over the whole chart) search first a coarse outline
    /// of every obstacle of more than [`PlannerOptions::local_whole_edges`] edges: its
    /// Douglas–Peucker simplification within this fraction of the safety distance, kept
    /// that much farther off ([`crate::guide::GuideChart::coarse`]). Their paths are still
    /// checked exactly against the true coast; where the coarse outline has no path, the
    /// exact one answers. A coast of 10⁶ vertices then costs a graph of its shape, not of
    /// its vertices. 0: no coarse outline. Default 0.05.
    pub coarse_guide_tolerance: f64,
    /// The field reads the obstacles near the ship from a list loaded with the nearby
    /// cache when at most this many primitives are within its detection range (a field
    /// of circles, a small island: scanning a short list is cheaper than a walk of the
    /// tree at every step); beyond it, through the index (a coast of thousands of edges).
    /// Default 256.
    pub field_scan_max: usize,
    /// Manoeuvre searches allowed in one plan. Default 50.
    pub max_maneuvers: usize,
    /// Manoeuvre searches that may find nothing in one plan; after that no more are
    /// made. A search that finds nothing has spent all its expansions, and a ship that no
    /// manoeuvre gets out (a goal inside its tightest turn) stalls again and again: 50 of
    /// them took 10 s of a 20 000-step plan following the walls of an empty sea.
    /// Default 8.
    pub max_failed_maneuvers: usize,
    /// States one manoeuvre search may expand. Default 50 000.
    pub maneuver_expansions: usize,
    /// How far along the guide a manoeuvre search must get a turn-limited ship (plus four
    /// turning radii), Nm. Default 6.
    pub maneuver_horizon_nm: f64,
    /// The largest turn a step of the manoeuvre search allows a ship without a turn
    /// limit (searched only after a third stall on the guide), degrees. Default 45.
    pub unlimited_search_turn_deg: f64,
    /// Reversals of a turn forced on a guide's path that may be repaired by a manoeuvre
    /// search from one step back (`Steps::repair_reversal` in the planner) in one plan: each
    /// costs a search of up to [`PlannerOptions::maneuver_expansions`] states. Default 8.
    pub max_reversal_repairs: usize,
    /// A repair's steps are taken only if they make at least this fraction of their
    /// length in progress along the guide's path: a search that went round another way
    /// made a real archipelago's route 13 % longer than the reversal it spared.
    /// Default 0.8.
    pub repair_efficiency: f64,
    /// How many legs of a guide's path before and after a narrow gap may be replaced to
    /// enter and leave its mid-line. Default 48.
    pub rejoin_window: usize,
    /// The shortest distance from a narrow gap's neck at which the ship may enter or
    /// leave its mid-line, as a fraction of the safety distance (it is also at least a
    /// step, and a step and a turning radius for a turn-limited ship); farther entries are
    /// tried at doublings of it. Entries a few small steps from the neck lie where the
    /// guide's path still hugs the inflated obstacles, so no leg reaches them clear of
    /// those: at a 5 s step, 2 % of thin gaps were stalled in. Default 0.05.
    pub passage_entry_min: f64,
    /// The longest landing of a turn-limited ship on a passage's mid-line, steps.
    /// Default 64.
    pub max_landing_steps: usize,
    /// After a step that turned by more than [`crate::metrics::CHATTER_TURN_DEG`] to one
    /// side, the next turns at most this much to the other side, degrees, unless only a
    /// sharper turn back is admissible (safety first): a reversal of the rudder passes
    /// amidships, and the route does not chatter from side to side (the field alternating
    /// between two obstacles, the nearest admissible course alternating between the two
    /// edges of the refused courses along a wall). Default 0: a straight step between.
    pub reversal_turn_deg: f64,
    /// Steps over which a swinging of the field's course is looked for
    /// ([`PlannerOptions::wobble_reversals`]). Default 12.
    pub wobble_window: usize,
    /// Turns of more than [`crate::metrics::CHATTER_TURN_DEG`] that change side this many
    /// times within [`PlannerOptions::wobble_window`] steps, while the field steers, make
    /// a stall: the field is swinging the ship between obstacles, and the guide takes
    /// over (0: never). Default 2 (a turn out, one back and out again; a single turn out
    /// and back round an obstacle is sailed on).
    pub wobble_reversals: usize,
    /// A net turn of at least this much within a stall window (three detection ranges'
    /// steps, 20 to 400), while the field steers, makes a stall: the field is turning the
    /// ship round in circles in a pocket, and the guide takes over (0: never), degrees.
    /// Default 270 (`bench --random 10000 --seed 1`: turning from the start 1.505 times
    /// the shortest path's with 360, 1.5005 with 270).
    pub circling_turn_deg: f64,
    /// The steering for vessels.
    pub traffic: TrafficParams,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        PlannerOptions {
            clearance_slack: 1e-9,
            history_windows: 8,
            local_escapes: 100,
            max_escapes: 200,
            wide_detour: 1.25,
            wide_detour_unlimited: 1.02,
            guide_slack: 2e-3,
            straight_run_nm: 8.0,
            local_radius_min_nm: 12.0,
            local_guide_max_share: 0.125,
            local_whole_edges: 1024,
            coarse_guide_tolerance: 0.05,
            field_scan_max: 256,
            max_maneuvers: 50,
            max_failed_maneuvers: 8,
            maneuver_expansions: 50_000,
            maneuver_horizon_nm: 6.0,
            unlimited_search_turn_deg: 45.0,
            max_reversal_repairs: 8,
            repair_efficiency: 0.8,
            rejoin_window: 48,
            passage_entry_min: 0.05,
            max_landing_steps: 64,
            reversal_turn_deg: 0.0,
            wobble_window: 12,
            wobble_reversals: 2,
            circling_turn_deg: 270.0,
            traffic: TrafficParams::default(),
        }
    }
}
