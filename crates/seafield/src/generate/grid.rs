//! The grid behind [`feasibility_by_grid`]: cell centres with their exact clearance, and
//! the two flood fills (conservative and optimistic) whose answers are proofs; see the
//! [module documentation](super) for why.

use super::{Feasibility, GENERATION_CELL_NM, GENERATION_MAX_CELLS};
use crate::geometry::{Vec2, point_segment_distance};
use crate::model::Scenario;
use crate::obstacle::{Obstacle, Polygon};

/// Grids with more cells than this are not built ([`feasibility_by_grid`] returns `None`).
const MAX_GRID_CELLS: f64 = (1u64 << 26) as f64;

/// The cell side, Nm, with which [`generate`](super::generate) checks a scenario: [`GENERATION_CELL_NM`], or
/// larger so that the grid has at most [`GENERATION_MAX_CELLS`] cells.
pub fn generation_cell_nm(scenario: &Scenario) -> f64 {
    let (lo, hi) = grid_box(scenario, GENERATION_CELL_NM);
    let area = (hi.x - lo.x) * (hi.y - lo.y);
    GENERATION_CELL_NM.max((area / GENERATION_MAX_CELLS).sqrt())
}

/// Ground truth of feasibility on a grid of `cell_nm` cells, independent of the planner: a
/// proof that a safe route exists, a proof that none does, or `None` when the grid is too
/// coarse to tell (or `cell_nm` is not a positive number, or the grid would be enormous).
///
/// A route arrives anywhere within the goal radius d1 of the goal, as the planner's does,
/// so a goal closer than the safety distance to an obstacle can still be reached at a point
/// of its disc that keeps it. A start closer than the safety distance to an obstacle, a goal
/// inside one, or a goal whose whole disc is closer (clearance + d1 < safety) is
/// `Infeasible`. See the module documentation for why both answers are proofs. Cost: one
/// pass over the cells, plus each obstacle's neighbourhood; a few milliseconds at 0.1 Nm for
/// a 40 Nm box.
pub fn feasibility_by_grid(scenario: &Scenario, cell_nm: f64) -> Option<Feasibility> {
    verdict(scenario, cell_nm, Feasibility::Feasible)
}

/// [`feasibility_by_grid`], trying the proof of `first` first. Both proofs are sound, so
/// the order changes only the time taken (one flood fill instead of two when right).
pub(super) fn verdict(
    scenario: &Scenario,
    cell_nm: f64,
    first: Feasibility,
) -> Option<Feasibility> {
    if !(cell_nm > 0.0 && cell_nm.is_finite()) {
        return None;
    }
    let safety = scenario.planner.safety_distance_nm;
    let start = scenario.ship.position;
    let (goal, d1) = (scenario.goal.position, scenario.goal.radius_nm.max(0.0));
    let exact = |p: Vec2| {
        scenario
            .obstacles
            .iter()
            .map(|o| o.clearance_nm(p))
            .fold(f64::INFINITY, f64::min)
    };
    let at_goal = exact(goal);
    // Clearance is 1-Lipschitz: no point of the disc keeps more than at_goal + d1.
    if exact(start) < safety || at_goal == 0.0 || at_goal + d1 < safety {
        return Some(Feasibility::Infeasible);
    }
    let grid = Grid::build(scenario, cell_nm)?;
    let from = grid.cell_of(start);
    let goal_cell = grid.cell_of(goal);
    let near_goal = |k: usize, within: f64| grid.centre_of(k).distance(goal) <= within;
    // A conservative chain ends at the goal (joined to its own cell's centre inside that
    // cell), or at the centre of a cell lying wholly in the disc (centre within d1 − 0.75·c).
    let feasible = || {
        grid.search(safety + 0.75 * cell_nm, from, goal_cell, false, |k| {
            k == goal_cell || near_goal(k, d1 - 0.75 * cell_nm)
        })
        .is_some()
    };
    // A safe route's last point lies in the disc, in a cell whose centre is within
    // d1 + 0.75·c of the goal.
    let infeasible = || {
        grid.search(safety - 0.75 * cell_nm, from, goal_cell, true, |k| {
            near_goal(k, d1 + 0.75 * cell_nm)
        })
        .is_none()
    };
    let order = match first {
        Feasibility::Feasible => [Feasibility::Feasible, Feasibility::Infeasible],
        Feasibility::Infeasible => [Feasibility::Infeasible, Feasibility::Feasible],
    };
    order.into_iter().find(|f| match f {
        Feasibility::Feasible => feasible(),
        Feasibility::Infeasible => infeasible(),
    })
}

// ---------------------------------------------------------------------------------------
// The grid.

/// The box the grid covers: obstacles, start and goal, grown by 2·(s + d) + 2·c.
pub(super) fn grid_box(scenario: &Scenario, cell_nm: f64) -> (Vec2, Vec2) {
    let (a, b) = (scenario.ship.position, scenario.goal.position);
    let mut lo = Vec2::new(a.x.min(b.x), a.y.min(b.y));
    let mut hi = Vec2::new(a.x.max(b.x), a.y.max(b.y));
    for o in &scenario.obstacles {
        let (ol, oh) = o.bounds();
        lo = Vec2::new(lo.x.min(ol.x), lo.y.min(ol.y));
        hi = Vec2::new(hi.x.max(oh.x), hi.y.max(oh.y));
    }
    // max() keeps the margin above s even for settings that would not validate.
    let safety = scenario.planner.safety_distance_nm.max(0.0);
    let detection = scenario.planner.detection_range_nm.max(safety);
    let m = 2.0 * (safety + detection) + 2.0 * cell_nm;
    (lo - Vec2::new(m, m), hi + Vec2::new(m, m))
}

/// Cell centres with their clearance, exact wherever it is below the band s + c.
pub(super) struct Grid {
    lo: Vec2,
    cell: f64,
    pub(super) nx: usize,
    pub(super) ny: usize,
    /// Row-major (index j·nx + i). Exact clearance where that is below the band; elsewhere
    /// some value not below the band (infinity when no obstacle is near).
    pub(super) clearance: Vec<f64>,
}

/// The cells `k` in `0..n` whose centre `origin + (k + ½)·cell` may lie in `[a, b]` (a
/// superset by up to a cell on either side), or `None`.
pub(super) fn span(origin: f64, cell: f64, n: usize, a: f64, b: f64) -> Option<(usize, usize)> {
    let k0 = ((a - origin) / cell - 0.5).floor().max(0.0);
    let k1 = ((b - origin) / cell - 0.5).ceil().min(n as f64 - 1.0);
    (k0 <= k1).then_some((k0 as usize, k1 as usize))
}

impl Grid {
    pub(super) fn build(scenario: &Scenario, cell: f64) -> Option<Grid> {
        let (lo, hi) = grid_box(scenario, cell);
        if !(lo.is_finite() && hi.is_finite()) {
            return None;
        }
        let nx = ((hi.x - lo.x) / cell).ceil().max(1.0);
        let ny = ((hi.y - lo.y) / cell).ceil().max(1.0);
        if nx * ny > MAX_GRID_CELLS {
            return None;
        }
        let (nx, ny) = (nx as usize, ny as usize);
        let mut grid = Grid {
            lo,
            cell,
            nx,
            ny,
            clearance: vec![f64::INFINITY; nx * ny],
        };
        let band = scenario.planner.safety_distance_nm.max(0.0) + cell;
        for o in &scenario.obstacles {
            match o {
                Obstacle::Circle(c) => {
                    let r = Vec2::new(c.radius_nm, c.radius_nm);
                    grid.stamp(c.center - r, c.center + r, band, |p| {
                        // As Obstacle::nearest.
                        let dist = (p - c.center).norm();
                        if dist <= c.radius_nm {
                            0.0
                        } else {
                            dist - c.radius_nm
                        }
                    });
                }
                Obstacle::Polygon(poly) => {
                    for (a, b) in poly.edges() {
                        let lo = Vec2::new(a.x.min(b.x), a.y.min(b.y));
                        let hi = Vec2::new(a.x.max(b.x), a.y.max(b.y));
                        grid.stamp(lo, hi, band, |p| point_segment_distance(p, a, b));
                    }
                    grid.fill_inside(poly);
                }
                Obstacle::Line(l) => {
                    for (a, b) in l.segments() {
                        let lo = Vec2::new(a.x.min(b.x), a.y.min(b.y));
                        let hi = Vec2::new(a.x.max(b.x), a.y.max(b.y));
                        grid.stamp(lo, hi, band, |p| point_segment_distance(p, a, b));
                    }
                    if let [only] = l.points() {
                        grid.stamp(*only, *only, band, |p| p.distance(*only));
                    }
                }
            }
        }
        Some(grid)
    }

    pub(super) fn centre(&self, i: usize, j: usize) -> Vec2 {
        Vec2::new(
            self.lo.x + (i as f64 + 0.5) * self.cell,
            self.lo.y + (j as f64 + 0.5) * self.cell,
        )
    }

    /// The centre of cell `k` (row-major index).
    pub(super) fn centre_of(&self, k: usize) -> Vec2 {
        self.centre(k % self.nx, k / self.nx)
    }

    /// The cell whose closed square contains `p` (a point of the box).
    pub(super) fn cell_of(&self, p: Vec2) -> usize {
        let i = ((p.x - self.lo.x) / self.cell)
            .floor()
            .clamp(0.0, self.nx as f64 - 1.0) as usize;
        let j = ((p.y - self.lo.y) / self.cell)
            .floor()
            .clamp(0.0, self.ny as f64 - 1.0) as usize;
        j * self.nx + i
    }

    /// Lowers the clearance of the cells within `band` of the box `lo`–`hi` to `dist`.
    pub(super) fn stamp(&mut self, lo: Vec2, hi: Vec2, band: f64, dist: impl Fn(Vec2) -> f64) {
        let Some((i0, i1)) = span(self.lo.x, self.cell, self.nx, lo.x - band, hi.x + band) else {
            return;
        };
        let Some((j0, j1)) = span(self.lo.y, self.cell, self.ny, lo.y - band, hi.y + band) else {
            return;
        };
        for j in j0..=j1 {
            for i in i0..=i1 {
                let d = dist(self.centre(i, j));
                let c = &mut self.clearance[j * self.nx + i];
                if d < *c {
                    *c = d;
                }
            }
        }
    }

    /// Sets the cells whose centre is inside `poly` to 0, with the even-odd rule and the
    /// crossing formula of [`Polygon::contains`], one scan line per row (over every ring,
    /// so that a hole stays water).
    pub(super) fn fill_inside(&mut self, poly: &Polygon) {
        let (lo, hi) = Obstacle::Polygon(poly.clone()).bounds();
        let Some((i0, i1)) = span(self.lo.x, self.cell, self.nx, lo.x, hi.x) else {
            return;
        };
        let Some((j0, j1)) = span(self.lo.y, self.cell, self.ny, lo.y, hi.y) else {
            return;
        };
        let mut xs: Vec<f64> = Vec::new();
        for j in j0..=j1 {
            let py = self.centre(0, j).y;
            xs.clear();
            for (a, b) in poly.edges() {
                if (a.y > py) != (b.y > py) {
                    xs.push(a.x + (py - a.y) / (b.y - a.y) * (b.x - a.x));
                }
            }
            if xs.is_empty() {
                continue;
            }
            xs.sort_by(f64::total_cmp);
            for i in i0..=i1 {
                let px = self.centre(i, j).x;
                // contains() toggles once per crossing with px < x.
                let right = xs.len() - xs.partition_point(|&x| x <= px);
                if right % 2 == 1 {
                    self.clearance[j * self.nx + i] = 0.0;
                }
            }
        }
    }

    /// Depth-first search from cell `from` to the first cell `arrives` accepts, over the
    /// cells whose clearance is at least `free`, 4-connected, or 8-connected with
    /// `diagonal`: the chain of cells. The search is steered towards cell `to`.
    pub(super) fn search(
        &self,
        free: f64,
        from: usize,
        to: usize,
        diagonal: bool,
        arrives: impl Fn(usize) -> bool,
    ) -> Option<Vec<usize>> {
        const UNSEEN: u32 = u32::MAX;
        let c = &self.clearance;
        if c[from] < free {
            return None;
        }
        let nx = self.nx;
        let (ti, tj) = (to % nx, to / nx);
        // The cell each cell was reached from (MAX_GRID_CELLS < u32::MAX).
        let mut parent = vec![UNSEEN; c.len()];
        let mut stack = vec![from];
        parent[from] = from as u32;
        let mut next = [0usize; 8];
        while let Some(k) = stack.pop() {
            if arrives(k) {
                let mut chain = vec![k];
                let mut at = k;
                while at != from {
                    at = parent[at] as usize;
                    chain.push(at);
                }
                chain.reverse();
                return Some(chain);
            }
            let (i, j) = (k % nx, k / nx);
            let (w, e, s, n) = (i > 0, i + 1 < nx, j > 0, j + 1 < self.ny);
            let mut m = 0;
            // The neighbour index is only computed when it exists.
            macro_rules! push {
                ($ok:expr, $q:expr) => {
                    if $ok {
                        next[m] = $q;
                        m += 1;
                    }
                };
            }
            if diagonal {
                push!(s && w, k - nx - 1);
                push!(s && e, k - nx + 1);
                push!(n && w, k + nx - 1);
                push!(n && e, k + nx + 1);
            }
            // The step towards the goal is pushed last, so it is taken first: in open
            // water the search walks straight there.
            let (east_away, north_away) = (ti < i, tj < j);
            let y_major = ti.abs_diff(i) < tj.abs_diff(j);
            for step in 0..4 {
                let (along_x, away) = match (y_major, step) {
                    (true, 0) | (false, 1) => (true, true),
                    (true, 1) | (false, 0) => (false, true),
                    (true, 2) | (false, 3) => (true, false),
                    _ => (false, false),
                };
                if along_x {
                    if away == east_away {
                        push!(e, k + 1);
                    } else {
                        push!(w, k - 1);
                    }
                } else if away == north_away {
                    push!(n, k + nx);
                } else {
                    push!(s, k - nx);
                }
            }
            for &q in &next[..m] {
                if parent[q] == UNSEEN && c[q] >= free {
                    parent[q] = k as u32;
                    stack.push(q);
                }
            }
        }
        None
    }
}
