//! The A* search over the visibility graph: point states, lazily verified edge states.

use std::f64::consts::TAU;

use super::*;
use crate::geometry::Vec2;

/// A* state: at a point (`START`, `GOAL`, or `2 + 2·node + cw`), or having taken a not yet
/// verified edge between two such points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum St {
    At(u32),
    Via(u32, u32),
}

pub(super) fn state_id(node: usize, cw: bool) -> u32 {
    2 + 2 * node as u32 + cw as u32
}

pub(super) fn node_of(id: u32) -> usize {
    ((id - 2) / 2) as usize
}

pub(super) struct Search<'g> {
    pub(super) guide: &'g Guide<'g>,
    pub(super) level: &'g Level,
    pub(super) start: Vec2,
    pub(super) goal: Vec2,
    pub(super) eps: f64,
    pub(super) start_depth: f64,
    pub(super) goal_depth: f64,
    /// No state whose cost plus heuristic exceeds this is queued, micro-Nm (`u64::MAX`:
    /// no limit): a search for a path no longer than a known bound.
    pub(super) limit: u64,
}

pub(super) struct SearchState {
    /// Cost of each point state when it was expanded (`UNSEEN` before).
    pub(super) g_exp: Vec<u64>,
    /// Best verified cost of each point state.
    pub(super) g_conf: Vec<u64>,
    pub(super) expansions: usize,
    pub(super) edge_checks: usize,
    pub(super) queued: usize,
    pub(super) cands: Vec<u32>,
    pub(super) groups: Vec<u32>,
    pub(super) shadow: Shadow,
}

impl Search<'_> {
    pub(super) fn pos(&self, id: u32) -> Vec2 {
        match id {
            START => self.start,
            GOAL => self.goal,
            _ => self.level.nodes[node_of(id)].pos,
        }
    }

    pub(super) fn heuristic(&self, id: u32) -> u64 {
        (norm(self.pos(id) - self.goal) * MICRO).floor() as u64
    }

    /// Queues an unverified edge `from` → `to` unless it cannot improve `to`.
    pub(super) fn push(
        &self,
        from: u32,
        g: u64,
        p: Vec2,
        to: u32,
        st: &SearchState,
        out: &mut Vec<(St, u64)>,
    ) {
        if st.g_exp[to as usize] != UNSEEN {
            return;
        }
        let cost = edge_cost(p, self.pos(to));
        let g_to = g.saturating_add(cost);
        if g_to >= st.g_conf[to as usize]
            || (self.limit != u64::MAX && g_to.saturating_add(self.heuristic(to)) > self.limit)
        {
            return;
        }
        out.push((St::Via(from, to), cost));
    }

    /// What is left of the limit after cost `g`, Nm, to reach the goal by way of a node:
    /// nodes `q` with `|p − q| + |q − goal|` above it cannot be on a path within it.
    fn budget_nm(&self, g: u64) -> f64 {
        if self.limit == u64::MAX {
            f64::INFINITY
        } else {
            self.limit.saturating_sub(g) as f64 / MICRO + self.eps
        }
    }

    /// Expands a point state: the candidate edges that obey the tangent rule and are not
    /// surely hidden behind a nearer obstacle.
    pub(super) fn expand(&self, id: u32, st: &mut SearchState) -> Vec<(St, u64)> {
        let g = st.g_conf[id as usize];
        st.g_exp[id as usize] = g;
        st.expansions += 1;
        let mut out = Vec::new();
        if id == GOAL {
            return out;
        }
        let nodes = &self.level.nodes;
        let groups = &self.level.groups;
        let p = self.pos(id);
        let budget = self.budget_nm(g);
        // No vertex of a group is nearer to `p` (or the goal) than its centre less `rho`.
        let beyond = |grp: &Group| {
            budget.is_finite()
                && norm(grp.center - p) + norm(grp.center - self.goal)
                    - 2.0 * grp.rho * (1.0 + 1e-9)
                    > budget
        };
        let mut cands = std::mem::take(&mut st.cands);
        let mut near = std::mem::take(&mut st.groups);
        let mut shadow = std::mem::take(&mut st.shadow);
        near.clear();
        if id == START {
            near.extend(0..groups.len() as u32);
            shadow.reset(Vec2::new(1.0, 0.0), TAU, 1024);
            for &gi in &near {
                let grp = &groups[gi as usize];
                shadow.add(p, grp.center, grp.occluder_r);
            }
            shadow.finish();
            for &gi in &near {
                let grp = &groups[gi as usize];
                let d = (norm(grp.center - p) - grp.rho).max(1e-300);
                if d > shadow.max || beyond(grp) {
                    continue;
                }
                self.level
                    .candidates(grp, p, widening(d, self.start_depth), &mut cands);
                for &w in &cands {
                    let node = &nodes[w as usize];
                    let u = node.pos - p;
                    let len = norm(u);
                    if len == 0.0 || shadow.hides(u, len) {
                        continue;
                    }
                    let theta = widening(len, self.start_depth);
                    if in_wedge_widened(u, node.lo, node.hi, len, theta, self.eps) {
                        self.push(id, g, p, state_id(w as usize, false), st, &mut out);
                    }
                    if in_wedge_widened(u, -node.lo, -node.hi, len, theta, self.eps) {
                        self.push(id, g, p, state_id(w as usize, true), st, &mut out);
                    }
                }
            }
        } else {
            let n = node_of(id);
            let cw = (id - 2) & 1 == 1;
            let me = &nodes[n];
            let (lo, hi) = if cw { (-me.lo, -me.hi) } else { (me.lo, me.hi) };
            // Along the outline, keeping the obstacle on the same side.
            let along = if cw {
                self.level.prev_node(n)
            } else {
                self.level.next_node(n)
            };
            let along_id = along.map(|w| state_id(w, cw));
            if let Some(a) = along_id {
                self.push(id, g, p, a, st, &mut out);
            }
            // Nearest groups first: farther bands only while the shadow lets them be seen.
            shadow.reset(lo, lo.cross(hi).atan2(lo.dot(hi)), 32);
            let mut r_min = 0.0;
            let mut r_max = self.level.band;
            loop {
                let sel = WedgeNear {
                    apex: p,
                    lo,
                    hi,
                    r_min,
                    r_max,
                    ellipse: budget.is_finite().then_some((self.goal, budget)),
                };
                let from = near.len();
                near.extend(
                    self.level
                        .group_tree
                        .locate_with_selection_function(sel)
                        .map(|e| e.id)
                        .filter(|&gi| gi != me.group),
                );
                for &gi in &near[from..] {
                    let grp = &groups[gi as usize];
                    shadow.add(p, grp.center, grp.occluder_r);
                }
                shadow.finish();
                if shadow.max <= r_max || r_max == f64::INFINITY {
                    break;
                }
                r_min = r_max;
                r_max = if r_max > self.level.extent {
                    f64::INFINITY
                } else {
                    4.0 * r_max
                };
            }
            for &gi in &near {
                let grp = &groups[gi as usize];
                if norm(grp.center - p) - grp.rho > shadow.max
                    || beyond(grp)
                    || shadow.hides_disc(p, grp.center, grp.rho)
                {
                    continue;
                }
                self.level.candidates(grp, p, 0.0, &mut cands);
                for &w in &cands {
                    let node = &nodes[w as usize];
                    let u = node.pos - p;
                    let len = norm(u);
                    if len == 0.0 || !in_wedge(u, lo, hi, len, self.eps) || shadow.hides(u, len) {
                        continue;
                    }
                    for arrive_cw in [false, true] {
                        let (wl, wh) = if arrive_cw {
                            (-node.lo, -node.hi)
                        } else {
                            (node.lo, node.hi)
                        };
                        let to = state_id(w as usize, arrive_cw);
                        if Some(to) != along_id && in_wedge(u, wl, wh, len, self.eps) {
                            self.push(id, g, p, to, st, &mut out);
                        }
                    }
                }
            }
            let u = self.goal - p;
            let len = norm(u);
            if in_wedge_widened(u, lo, hi, len, widening(len, self.goal_depth), self.eps) {
                self.push(id, g, p, GOAL, st, &mut out);
            }
        }
        st.cands = cands;
        st.groups = near;
        st.shadow = shadow;
        st.queued += out.len();
        out
    }

    /// Expands an edge state: the exact check, then the point it reaches.
    pub(super) fn verify(&self, from: u32, to: u32, st: &mut SearchState) -> Vec<(St, u64)> {
        if st.g_exp[to as usize] != UNSEEN {
            return Vec::new();
        }
        let (a, b) = (self.pos(from), self.pos(to));
        let g = st.g_exp[from as usize] + edge_cost(a, b);
        if g >= st.g_conf[to as usize] {
            return Vec::new();
        }
        if to != GOAL && !self.level.is_valid(self.guide, node_of(to)) {
            return Vec::new();
        }
        st.edge_checks += 1;
        if !self.guide.segment_clear(a, b) {
            return Vec::new();
        }
        st.g_conf[to as usize] = g;
        vec![(St::At(to), 0)]
    }
}
