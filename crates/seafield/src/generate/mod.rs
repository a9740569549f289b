//! Seeded random scenarios for benchmarks and property tests, each with a ground truth of
//! feasibility that does not depend on the planner or the guide.
//!
//! [`generate`] builds a scenario of a [`Category`] from a seed, deterministically. Every
//! scenario validates, keeps its start and goal at least the safety distance plus
//! [`ENDPOINT_MARGIN_NM`] from every obstacle, and has been checked by
//! [`feasibility_by_grid`]: the categories other than [`Category::Enclosed`] are proven
//! [`Feasibility::Feasible`], the enclosed ones proven [`Feasibility::Infeasible`]. A draw
//! the grid cannot confirm is discarded and redrawn from a derived seed; after a bounded
//! number of draws a simple construction that is right by design is used instead.
//!
//! # Ground truth
//! A *safe path* is a curve from the start to the goal every point of which has a clearance
//! (distance to the nearest obstacle, 0 inside) of at least the safety distance s, ending
//! anywhere in the goal's disc of radius d1, as the planner's routes do (generated goals keep
//! s + [`ENDPOINT_MARGIN_NM`] > s + d1 from everything, so their whole disc is free; a
//! scenario read from a file may have its goal within s of an obstacle).
//!
//! [`feasibility_by_grid`] lays square cells of side c over a box and computes the exact
//! clearance of every cell centre. Clearance is 1-Lipschitz and every point of a cell is
//! within c·√2/2 < 0.75·c of its centre, so:
//!
//! * On the *conservative* grid a cell is free when its centre's clearance is at least
//!   s + 0.75·c; then every point of the cell keeps more than s. Two 4-adjacent cells are
//!   joined by the segment between their centres, which lies in their union, and the start
//!   (goal) is joined to its own cell's centre by a segment inside that cell. A 4-connected
//!   chain of free cells from the start's cell to the goal's, or to a cell whose centre is
//!   within d1 − 0.75·c of the goal (so the whole cell lies in the disc), therefore *is* a
//!   safe path: `Feasible` is proven.
//! * On the *optimistic* grid a cell is free when its centre's clearance is at least
//!   s − 0.75·c. Every point p of a safe path lies in some (closed) cell whose centre is
//!   within 0.71·c of p, so that centre keeps more than s − 0.75·c: every cell a safe path
//!   touches is optimistic-free. The cells it touches form an 8-connected set (two closed
//!   cells that are not 8-neighbours are disjoint, so a split would disconnect the path)
//!   containing the start's cell and the cell of the path's last point, whose centre is
//!   within d1 + 0.75·c of the goal. If the 8-connected flood fill from the start's cell
//!   reaches no such cell, no safe path exists *inside the box*.
//! * The box is the bounding box of the obstacles, the start and the goal, grown by
//!   2·(s + detection range) + 2·c. That margin exceeds s, so the whole boundary of the box
//!   (and everything outside it) is more than s from every obstacle. A safe path that
//!   leaves the box can have each excursion replaced by a walk along the boundary from its
//!   exit to its re-entry point, which is safe too: if any safe path exists, one exists
//!   inside the box. So the optimistic fill not reaching the goal proves `Infeasible`.
//!
//! When neither proof succeeds (a passage within about a cell of 2·s) the answer is `None`.
//!
//! # Witnessed categories
//! The grid knows nothing of turning, and cannot see a passage narrower than about a cell
//! beyond 2·s. The five categories of [`Category::WITNESSED`] (thin gaps, bends and bays
//! for turn-limited ships, starts on the safety boundary, dense fields at a small safety
//! distance) are therefore proven feasible by a *witness*: the generator designs a route
//! together with the obstacles (straight legs, and circular arcs of at least 1.05 times the
//! tightest turn R = V·dt / (2·sin(θ/2)), θ = rate·dt/60, where the ship is turn-limited;
//! through a gap, the straight segment along the gap's perpendicular bisector through its
//! midpoint), places the obstacles clear of it, and sails it: from the ship's position and
//! initial course, every step aims at the point of the design exactly V·dt ahead and moves
//! V·dt along that course. [`check_witness`] then proves the sailed route, independently
//! of the design and of the planner, with its own point–segment and segment–segment
//! distances: it starts at the ship, every step is V·dt long, turns at most θ from the
//! course before it (the first from the initial course), keeps at least s from every circle
//! and polygon edge over its whole length, and ends within the goal radius of the goal. The
//! route starts outside every obstacle and never comes within s > 0 of an edge, so it never
//! enters a polygon either: it is a safe route the ship can sail, which is a stronger proof
//! than the grid's (which is for a ship that turns on the spot). A start exactly on the
//! safety boundary is allowed by the convexity of the distance to a circle or an edge along
//! a line: the first step passes when the start's own clearance (the formula of
//! [`Obstacle::clearance_nm`](crate::Obstacle::clearance_nm)) is at least s and the step leaves the nearest point.
//!
//! A draw whose route fails the check is redrawn from a derived seed, as for the grid;
//! after the same bounded number of draws, the draws of a fixed seed are used (a unit test checks that
//! one of them passes), named after the seed asked for.
//!
//! The clearance of cell centres is computed exactly (the same formulas as
//! [`Obstacle::clearance_nm`](crate::Obstacle::clearance_nm)), but only where it matters: each circle and polygon edge
//! writes its distance into the cells within s + c of its bounding box, polygon interiors
//! are filled by scan lines, and all other cells are known to be farther than s + c from
//! everything, which is all both grids need to know.
//!
//! # Encounters
//! Scenarios with other vessels are a family of their own, in [`encounters`]: their
//! targets are built to be a class of the collision regulations, their static part is
//! proven feasible on the same grid.
//!
//! # Units
//! Nm, knots, degrees and degrees per minute, as everywhere in the crate.

use std::fmt;

use crate::geometry::Vec2;
use crate::model::Scenario;

mod bend_channel;
mod boundary_start;
mod classic;
mod dense_field;
mod design;
pub mod encounters;
mod grid;
mod narrow_bay;
mod offset_gap;
mod rng;
mod shapes;
mod witness;

pub use witness::WitnessFault;

use classic::{draw, fallback};
use grid::verdict;
pub use grid::{feasibility_by_grid, generation_cell_nm};
use rng::{Rng, mix};
use shapes::{Frame, circle, polar, realize, safety, v};

/// The kind of situation a generated scenario shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Category {
    /// 5–40 circles of radius 0.1–1 Nm scattered within 6 Nm of the straight track, some
    /// dead on it. Feasible.
    CircleField,
    /// A U-shaped trap, 3–8 Nm across and 0.7–1.1 times as deep, open towards the start,
    /// across the straight track, turned up to ±40°: one non-convex polygon with walls
    /// 0.3–1 Nm thick, or a chain of overlapping circles of radius 0.25–0.6 Nm (thinner
    /// where needed so the pocket is wide enough to enter); plus up to 4 circles. Feasible
    /// (around the U).
    UTrap,
    /// A V-shaped trap: two walls 3–8 Nm long meeting at an apex (40–100°) that points at
    /// the goal, open towards the start, turned up to ±40°: a polygon with walls 0.3–1 Nm
    /// thick or chains of circles of radius 0.25–0.6 Nm; plus up to 4 circles. Feasible.
    VTrap,
    /// Two islands or coasts with a passage 2·safety + 0.45 to 2·safety + 3 Nm wide that the
    /// straight track needs: polygons 1.5–6 Nm thick along the passage, half of them with a
    /// kink in it, or lines of overlapping circles (radius 0.4–1 Nm); each reaches 2–6 Nm or
    /// (half of them, nearly square to the track) 15–25 Nm from the passage, which is then
    /// the only reasonable way. A quarter are harbours instead: the goal in a bay whose only
    /// way in is such a passage through a wall 1–3 Nm thick. Plus up to 3 circles. Feasible.
    Channel,
    /// The goal enclosed, 2.3–5 Nm from it: by a ring of circles (radius 0.3–1.1 Nm) with
    /// gaps of at most 2·safety − 0.3 Nm, by two C-shaped polygons 0.3–1 Nm thick with two
    /// such gaps, or in a bay whose only way in is a channel that narrow through a wall
    /// 1–3 Nm thick; plus up to 3 circles. Infeasible.
    Enclosed,
    /// A wall across the track with one gap, between two circles or a circle and the flat
    /// end of a polygon, whose free width is 2·safety + ε, ε log-uniform from 1e-7·safety
    /// to 0.5 Nm, its midpoint 0–10 Nm off the straight track; the walls (chains of circles
    /// or polygons) reach 15–30 Nm beyond the track, or (half of them) are closed round the
    /// goal by a U-shaped polygon, so that the gap is the only way. A quarter of the ships
    /// turn at 30–90°/min at most. Feasible (witness through the gap).
    OffsetGap,
    /// A channel closed at both ends with one bend of 30–120°, its free width (width −
    /// 2·safety) 1.2·R to 4 Nm, for a ship whose tightest turn has radius R = 0.3–1.5 Nm;
    /// banks and caps are polygons; the start in the first leg heading along it, the goal
    /// in the second. Feasible (witness round the bend).
    BendChannel,
    /// A turn-limited ship (R = 0.3–1.5 Nm) and the goal at the end of a U-shaped bay
    /// 2–6 Nm deep whose free width is 0.2–1.9·R, too narrow to turn in, its axis in line
    /// with the ship's approach; open water elsewhere. Feasible (witness straight in).
    Bay,
    /// The start on the safety boundary of a circle or a polygon edge, exactly (half of
    /// them) or 1e-10–1e-6 Nm beyond it, heading away from it or along it; half the ships
    /// turn-limited; then a field of 5–40 circles. A fifth are micro-scale: every length
    /// and time step multiplied by 1e-6 (safety 1e-6 Nm), turn rates divided by it, and a
    /// wall with a gap 2·safety + ε wide to pass instead of the field. Feasible (witness).
    BoundaryStart,
    /// 1 000–1 500 circles (radius 0.03–0.3 Nm) with a safety distance of 0.1–0.15 Nm, the
    /// detection range 1.5 times it and the step 1/12 to 1/2 of it, over a route of
    /// 20–40 Nm that has to weave through them. Feasible (witness).
    DenseField,
}

impl Category {
    /// Every category, in the order [`generate_all_mixed`] cycles through them: the
    /// [`Category::GRID_PROVEN`] ones, then the [`Category::WITNESSED`] ones.
    pub const ALL: [Category; 10] = [
        Category::CircleField,
        Category::UTrap,
        Category::VTrap,
        Category::Channel,
        Category::Enclosed,
        Category::OffsetGap,
        Category::BendChannel,
        Category::Bay,
        Category::BoundaryStart,
        Category::DenseField,
    ];

    /// The categories whose ground truth [`feasibility_by_grid`] proves, for a ship that
    /// turns on the spot: random ships, default planner settings, tracks of 10–25 Nm; in
    /// the order [`generate_mixed`] cycles through them.
    pub const GRID_PROVEN: [Category; 5] = [
        Category::CircleField,
        Category::UTrap,
        Category::VTrap,
        Category::Channel,
        Category::Enclosed,
    ];

    /// The categories proven feasible by a witness route the ship itself can sail (see the
    /// module documentation), each with its own ships and settings.
    pub const WITNESSED: [Category; 5] = [
        Category::OffsetGap,
        Category::BendChannel,
        Category::Bay,
        Category::BoundaryStart,
        Category::DenseField,
    ];

    /// The category's name in reports and on command lines.
    pub fn name(self) -> &'static str {
        match self {
            Category::CircleField => "circle-field",
            Category::UTrap => "u-trap",
            Category::VTrap => "v-trap",
            Category::Channel => "channel",
            Category::Enclosed => "enclosed",
            Category::OffsetGap => "offset-gap",
            Category::BendChannel => "bend-channel",
            Category::Bay => "bay",
            Category::BoundaryStart => "boundary-start",
            Category::DenseField => "dense-field",
        }
    }

    /// The category with this name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The feasibility every scenario of this category has: infeasible for
    /// [`Category::Enclosed`], feasible for the others.
    pub fn feasibility(self) -> Feasibility {
        match self {
            Category::Enclosed => Feasibility::Infeasible,
            _ => Feasibility::Feasible,
        }
    }

    fn index(self) -> u64 {
        match self {
            Category::CircleField => 0,
            Category::UTrap => 1,
            Category::VTrap => 2,
            Category::Channel => 3,
            Category::Enclosed => 4,
            Category::OffsetGap => 5,
            Category::BendChannel => 6,
            Category::Bay => 7,
            Category::BoundaryStart => 8,
            Category::DenseField => 9,
        }
    }

    /// True for the [`Category::WITNESSED`] ones.
    pub fn is_witnessed(self) -> bool {
        Self::WITNESSED.contains(&self)
    }
}

impl fmt::Display for Category {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Whether a route keeping the safety distance from the start to the goal exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Feasibility {
    /// A safe route exists.
    Feasible,
    /// No safe route exists.
    Infeasible,
}

impl Feasibility {
    /// `feasible` or `infeasible`, for reports.
    pub fn name(self) -> &'static str {
        match self {
            Feasibility::Feasible => "feasible",
            Feasibility::Infeasible => "infeasible",
        }
    }
}

/// A generated scenario and its ground truth.
#[derive(Clone, Debug, PartialEq)]
pub struct Generated {
    /// What kind of situation it is.
    pub category: Category,
    /// The seed: `generate(category, seed)` gives this scenario again.
    pub seed: u64,
    /// The scenario; it validates.
    pub scenario: Scenario,
    /// Ground truth, proven by [`feasibility_by_grid`] or by the witness; always
    /// `category.feasibility()`.
    pub feasibility: Feasibility,
    /// For the [`Category::WITNESSED`] categories, the route that proves the scenario
    /// feasible (see [`check_witness`]): the ship's position, then one point per step.
    pub witness: Option<Vec<Vec2>>,
}

/// Extra clearance, Nm, beyond the safety distance that generated starts and goals keep
/// from every obstacle.
pub const ENDPOINT_MARGIN_NM: f64 = 0.3;

/// Smallest cell side, Nm, of the grid that checks generated scenarios.
pub const GENERATION_CELL_NM: f64 = 0.1;

/// Largest number of cells of the grid that checks generated scenarios; a larger box gets
/// larger cells (see [`generation_cell_nm`]).
pub const GENERATION_MAX_CELLS: f64 = 160_000.0;

/// Draws before falling back to the simple construction.
const ATTEMPTS: u64 = 64;

/// The scenario of `category` for `seed`: always the same for the same arguments.
///
/// Start and goal are 10–25 Nm apart at a random place and bearing; the ship makes 8–16 kn
/// on an initial course within 60° of the goal's bearing, a quarter of them with a turn-rate
/// limit of 30–90°/min; the goal radius is 0.2 Nm, the planner settings are
/// [`PlannerConfig::default`](crate::PlannerConfig::default), and the name is e.g. `u-trap #7`.
///
/// The [`Category::WITNESSED`] categories set their own ships and settings (see each).
pub fn generate(category: Category, seed: u64) -> Generated {
    let name = format!("{} #{seed}", category.name());
    if category.is_witnessed() {
        return generate_witnessed(category, seed, &name);
    }
    let want = category.feasibility();
    for attempt in 0..ATTEMPTS {
        let mut rng = Rng::new(mix(&[seed, category.index(), attempt]));
        let Some(layout) = draw(category, &mut rng) else {
            continue;
        };
        let Some(scenario) = realize(&mut rng, layout, &name) else {
            continue;
        };
        if verdict(&scenario, generation_cell_nm(&scenario), want) == Some(want) {
            return Generated {
                category,
                seed,
                scenario,
                feasibility: want,
                witness: None,
            };
        }
    }
    let mut rng = Rng::new(mix(&[seed, category.index(), u64::MAX]));
    let scenario = realize(&mut rng, fallback(category), &name)
        .expect("the fallback layouts keep clear of the start and the goal");
    Generated {
        category,
        seed,
        scenario,
        feasibility: want,
        witness: None,
    }
}

/// The draw of a witnessed category for `seed`, or else that of [`FALLBACK_SEED`].
fn generate_witnessed(category: Category, seed: u64, name: &str) -> Generated {
    let found = witnessed_draw(category, seed, name)
        .or_else(|| witnessed_draw(category, FALLBACK_SEED, name))
        .expect("a draw of the fallback seed passes (unit test)");
    Generated {
        category,
        seed,
        scenario: found.scenario,
        feasibility: Feasibility::Feasible,
        witness: Some(found.route),
    }
}

/// The seed whose draws are used when none of a seed's draws passes.
const FALLBACK_SEED: u64 = 0;

/// The first of `ATTEMPTS` draws for `seed` whose witness passes the check.
fn witnessed_draw(category: Category, seed: u64, name: &str) -> Option<design::Witnessed> {
    (0..ATTEMPTS).find_map(|attempt| {
        let mut rng = Rng::new(mix(&[seed, category.index(), attempt]));
        let layout = match category {
            Category::OffsetGap => offset_gap::offset_gap(&mut rng),
            Category::BendChannel => bend_channel::bend_channel(&mut rng),
            Category::Bay => narrow_bay::bay(&mut rng),
            Category::BoundaryStart => boundary_start::boundary_start(&mut rng),
            Category::DenseField => dense_field::dense_field(&mut rng),
            _ => None,
        }?;
        design::place(&mut rng, layout, name)
    })
}

/// Proves that `route` is a safe route `scenario`'s ship can sail, or says why not; see
/// the module documentation. [`Generated::witness`] passes it.
///
/// # Errors
/// The first thing wrong with the route.
pub fn check_witness(scenario: &Scenario, route: &[Vec2]) -> Result<(), WitnessFault> {
    witness::check(scenario, route)
}

/// The `index`-th scenario of a mixed sequence of the grid-proven categories: those of
/// [`Category::GRID_PROVEN`] in order (`index % 5`), each with a seed derived from `seed`
/// and `index`; the derived seed is the result's `seed`, so `generate(g.category, g.seed)`
/// gives it again.
pub fn generate_mixed(index: u64, seed: u64) -> Generated {
    mixed(&Category::GRID_PROVEN, index, seed)
}

/// The `index`-th scenario of a mixed sequence of every category: [`Category::ALL`] in
/// order (`index % 10`), with the seeds of [`generate_mixed`], so that the two sequences
/// agree wherever they give the same category (`index % 10 < 5`).
pub fn generate_all_mixed(index: u64, seed: u64) -> Generated {
    mixed(&Category::ALL, index, seed)
}

fn mixed(categories: &[Category], index: u64, seed: u64) -> Generated {
    let category = categories[(index % categories.len() as u64) as usize];
    generate(category, mix(&[seed, index]))
}

#[cfg(test)]
mod tests;
