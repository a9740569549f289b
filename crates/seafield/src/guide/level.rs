//! The outline at one approximation level: circumscribed vertices of the inflated
//! obstacles (nodes), grouped by the arc they circumscribe.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::atomic::{AtomicU8, Ordering};

use rstar::{AABB, RTree};

use super::*;
use crate::geometry::Vec2;

/// One vertex of an approximated inflated outline.
#[derive(Clone, Copy, Debug)]
pub(super) struct Node {
    pub(super) pos: Vec2,
    /// Directions (counter-clockwise travel) of the outline's edges before and after it:
    /// the lines through `pos` tangent to the outline are those between them.
    pub(super) lo: Vec2,
    pub(super) hi: Vec2,
    pub(super) group: u32,
}

/// A run of vertices circumscribing an arc (or a whole circle) of radius `r_in` about
/// `center`: vertex `j` sits at angle `alpha0 + (j + ½)·delta`, at radius `rho`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Group {
    pub(super) center: Vec2,
    pub(super) r_in: f64,
    pub(super) rho: f64,
    pub(super) alpha0: f64,
    pub(super) delta: f64,
    pub(super) first: u32,
    pub(super) len: u32,
    pub(super) closed: bool,
    pub(super) prev: u32,
    pub(super) next: u32,
    /// Radius of the true inflated disc about `center`, slightly shrunk: a segment that
    /// enters it is surely not safe.
    pub(super) occluder_r: f64,
}

/// The visibility graph's nodes at one approximation level.
pub(super) struct Level {
    /// Vertex clearance required of a node, Nm.
    pub(super) node_clearance: f64,
    /// Largest distance of a vertex beyond the true clearance, Nm (margin included).
    pub(super) max_excess: f64,
    pub(super) groups: Vec<Group>,
    pub(super) nodes: Vec<Node>,
    pub(super) group_tree: RTree<BoxEntry>,
    /// Node validity, computed on demand: 0 unknown, 1 node, 2 swallowed.
    pub(super) valid: Vec<AtomicU8>,
    /// First distance band of the wedge queries, Nm.
    pub(super) band: f64,
    /// Size of the whole field, Nm: a band beyond it is the last.
    pub(super) extent: f64,
}

/// How far the outline of `level` is inflated beyond the clearance, Nm.
pub(super) fn outline_margin(guide: &Guide<'_>, level: usize) -> f64 {
    (guide.check * 1e-3 + 1e-12 * guide.scale) / 10f64.powi(level as i32)
}

/// Sides of the polygon circumscribing a circle of radius `r` inflated by `inflate` (the
/// clearance `c` plus the margin), `refine` times finer than the coarsest: vertices at
/// most ~1 % of the clearance beyond the inflated circle.
fn circle_sides(r: f64, c: f64, inflate: f64, refine: usize) -> usize {
    let rel = (0.01 * c.max(0.25 * r).max(MIN_CLEARANCE) / (r + inflate)).min(0.0086);
    let n0 = (PI / (2.0 * rel).sqrt()).ceil().clamp(24.0, 128.0) as usize;
    (n0 * refine).min(1024)
}

/// Largest angle of a ring corner's arc between two vertices, rad.
fn corner_step(refine: usize) -> f64 {
    TAU / (24 * refine) as f64
}

/// How far beyond the clearance the coarsest outline of `shape` may stand, Nm: its
/// vertices (a circle's polygon, a ring's corners) are no farther off.
pub(super) fn outline_excess(guide: &Guide<'_>, shape: &crate::index::Shape) -> f64 {
    let (c, margin) = (guide.check, outline_margin(guide, 0));
    let inflate = c + margin;
    match *shape {
        crate::index::Shape::Circle { radius_nm, .. } => {
            let r = radius_nm.max(0.0);
            let n = circle_sides(r, c, inflate, 1);
            (r + inflate) / (PI / n as f64).cos() - r - c
        }
        crate::index::Shape::Edge { .. } => inflate / (0.5 * corner_step(1)).cos() - c,
    }
}

impl Level {
    /// The nodes of `shapes` at approximation `level`; the rings' corners circumscribe
    /// the clearance plus `ring_excess` (the tolerance of a coarse outline, whose rings
    /// are that near the true ones: see [`GuideChart::coarse`]).
    pub(super) fn build(
        guide: &Guide<'_>,
        shapes: &Shapes,
        level: usize,
        ring_excess: f64,
    ) -> Level {
        let c = guide.check;
        let margin = outline_margin(guide, level);
        let inflate = c + margin;
        let refine = 4usize.pow(level as u32);
        let mut groups = Vec::new();
        let mut nodes = Vec::new();
        let mut max_excess: f64 = 0.0;
        // Unit vectors of the regular n-gons, shared by the circles with the same n.
        let mut tables: std::collections::HashMap<usize, Vec<Vec2>> =
            std::collections::HashMap::new();
        for &(center, r) in &shapes.circles {
            let big_r = r + inflate;
            let n = circle_sides(r, c, inflate, refine);
            let occ = (r + c) * (1.0 - 1e-9);
            let delta = TAU / n as f64;
            let table = tables
                .entry(n)
                .or_insert_with(|| (0..2 * n).map(|k| dir(0.5 * k as f64 * delta)).collect());
            let g = groups.len();
            let rho = big_r / (0.5 * delta).cos();
            let first = nodes.len() as u32;
            for j in 0..n {
                let t = |k: usize| table[k % (2 * n)].perp();
                nodes.push(Node {
                    pos: center + table[2 * j + 1] * rho,
                    lo: t(2 * j),
                    hi: t(2 * j + 2),
                    group: g as u32,
                });
            }
            groups.push(Group {
                center,
                r_in: big_r,
                rho,
                alpha0: 0.0,
                delta,
                first,
                len: n as u32,
                closed: true,
                prev: NONE,
                next: NONE,
                occluder_r: occ,
            });
            max_excess = max_excess.max(groups[g].rho - r - c);
        }
        let step = corner_step(refine);
        for ring in &shapes.rings {
            let n = ring.len();
            let mut vertex_group = vec![NONE; n];
            for i in 0..n {
                let (prev, v, next) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
                let (din, dout) = (v - prev, next - v);
                let (cross, dot) = (din.cross(dout), din.dot(dout));
                // A degenerate, zero-width spike (or a two-vertex "polygon") turns by π.
                let turn = if cross == 0.0 && dot < 0.0 {
                    PI
                } else {
                    cross.atan2(dot)
                };
                if turn.is_nan() || turn <= 1e-12 {
                    continue; // concave or straight: not a corner of the inflated outline
                }
                let k = (turn / step).ceil().max(1.0) as usize;
                let alpha0 = din.y.atan2(din.x) - FRAC_PI_2;
                let occ = c * (1.0 - 1e-9);
                let g = push_group(
                    &mut groups,
                    &mut nodes,
                    v,
                    inflate + ring_excess,
                    alpha0,
                    turn / k as f64,
                    k,
                    false,
                    occ,
                );
                max_excess = max_excess.max(groups[g].rho - c);
                vertex_group[i] = g as u32;
            }
            for i in 0..n {
                let g = vertex_group[i];
                if g != NONE {
                    groups[g as usize].next = vertex_group[(i + 1) % n];
                    groups[g as usize].prev = vertex_group[(i + n - 1) % n];
                }
            }
        }
        let boxes = groups
            .iter()
            .enumerate()
            .map(|(i, g)| {
                let pts = &nodes[g.first as usize..(g.first + g.len) as usize];
                let env = AABB::from_points(
                    pts.iter()
                        .map(|n: &Node| [n.pos.x, n.pos.y])
                        .collect::<Vec<_>>()
                        .iter(),
                );
                BoxEntry {
                    envelope: env,
                    id: i as u32,
                }
            })
            .collect();
        let valid = (0..nodes.len()).map(|_| AtomicU8::new(0)).collect();
        let group_tree: RTree<BoxEntry> = RTree::bulk_load(boxes);
        let env = group_tree.root().envelope();
        let extent = (env.upper()[0] - env.lower()[0])
            .max(env.upper()[1] - env.lower()[1])
            .max(0.0);
        let mean_rho = groups.iter().map(|g| g.rho).sum::<f64>() / groups.len().max(1) as f64;
        Level {
            node_clearance: c + 0.5 * margin,
            max_excess,
            groups,
            nodes,
            group_tree,
            valid,
            band: (4.0 * mean_rho).max(1e-6),
            extent,
        }
    }

    pub(super) fn is_valid(&self, guide: &Guide<'_>, n: usize) -> bool {
        match self.valid[n].load(Ordering::Relaxed) {
            1 => true,
            2 => false,
            _ => {
                let v = guide.point_clear(self.nodes[n].pos, self.node_clearance);
                self.valid[n].store(if v { 1 } else { 2 }, Ordering::Relaxed);
                v
            }
        }
    }

    /// The next vertex counter-clockwise along the outline, if the outline continues there.
    pub(super) fn next_node(&self, n: usize) -> Option<usize> {
        let g = &self.groups[self.nodes[n].group as usize];
        let j = n - g.first as usize;
        if j + 1 < g.len as usize {
            Some(n + 1)
        } else if g.closed {
            Some(g.first as usize)
        } else if g.next != NONE {
            Some(self.groups[g.next as usize].first as usize)
        } else {
            None
        }
    }

    /// The previous vertex along the outline (clockwise).
    pub(super) fn prev_node(&self, n: usize) -> Option<usize> {
        let g = &self.groups[self.nodes[n].group as usize];
        let j = n - g.first as usize;
        if j > 0 {
            Some(n - 1)
        } else if g.closed {
            Some((g.first + g.len - 1) as usize)
        } else if g.prev != NONE {
            let pg = &self.groups[g.prev as usize];
            Some((pg.first + pg.len - 1) as usize)
        } else {
            None
        }
    }

    /// Vertices of `g` that may be tangent points seen from `x`: those around the two
    /// analytic tangent angles (± `2 + extra` steps), or all when `x` is close.
    pub(super) fn candidates(&self, g: &Group, x: Vec2, theta: f64, out: &mut Vec<u32>) {
        out.clear();
        let q = x - g.center;
        let d = norm(q);
        let len = g.len as i64;
        let extra = if theta > 0.0 {
            (theta / g.delta).ceil() as i64
        } else {
            0
        };
        let window = 2 + extra;
        if len <= 2 * window + 1 || d <= g.rho * (1.0 + 1e-9) {
            out.extend(g.first..g.first + g.len);
            return;
        }
        let base = q.y.atan2(q.x);
        let beta = (g.r_in / d).min(1.0).acos();
        let span = g.delta * g.len as f64;
        for phi in [base + beta, base - beta] {
            let a = if g.closed {
                (phi - g.alpha0).rem_euclid(TAU)
            } else {
                (phi - g.alpha0 - 0.5 * span + PI).rem_euclid(TAU) - PI + 0.5 * span
            };
            let jf = (a / g.delta - 0.5).round() as i64;
            for j in jf - window..=jf + window {
                let j = if g.closed {
                    j.rem_euclid(len)
                } else {
                    j.clamp(0, len - 1)
                };
                out.push(g.first + j as u32);
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn push_group(
    groups: &mut Vec<Group>,
    nodes: &mut Vec<Node>,
    center: Vec2,
    r_in: f64,
    alpha0: f64,
    delta: f64,
    len: usize,
    closed: bool,
    occluder_r: f64,
) -> usize {
    let id = groups.len();
    let rho = r_in / (0.5 * delta).cos();
    let first = nodes.len() as u32;
    for j in 0..len {
        let a = alpha0 + j as f64 * delta;
        nodes.push(Node {
            pos: center + dir(a + 0.5 * delta) * rho,
            lo: tangent(a),
            hi: tangent(a + delta),
            group: id as u32,
        });
    }
    groups.push(Group {
        center,
        r_in,
        rho,
        alpha0,
        delta,
        first,
        len: len as u32,
        closed,
        prev: NONE,
        next: NONE,
        occluder_r,
    });
    id
}
