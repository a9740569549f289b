//! What course each mode asks for — the field, a guide, a wall to follow, a random burst —
//! and the obstacles near the ship that the field and the checks look at.

use super::*;

impl Steps<'_, '_> {
    /// Loads the primitives a step may come near (within [`Planner::nearby_nm`] of the
    /// ship, and a margin), when the ship has left the
    /// margin of the last load. Where there are none, a distance within which there is no
    /// primitive is kept instead (the nearest one's, in open water): nothing needs loading
    /// again until the ship has come that near, and the field needs no query while that is
    /// beyond its range.
    pub(super) fn refresh_nearby(&mut self) {
        let p = self.planner;
        let n = &mut self.nearby;
        if n.loaded && n.center.distance(self.position) <= n.valid_nm {
            return;
        }
        let margin = 2.0 * p.step_nm;
        n.center = self.position;
        n.prims.clear();
        p.index
            .primitives_within(self.position, p.nearby_nm + margin, &mut n.prims);
        n.field_nm = p.scenario.planner.detection_range_nm + margin + 2.0 * p.step_nm;
        if n.prims.is_empty() {
            n.clear_nm = p
                .index
                .clear_within_nm(self.position, p.nearby_nm + margin, n.field_nm);
            // Loaded again before the field could need an obstacle (within its range) that
            // the load did not list: the field's list is made only at a load, and without
            // one every force would ask the index (half the long route's steps did).
            let reach_nm = p.nearby_nm.max(p.scenario.planner.detection_range_nm);
            n.valid_nm = (n.clear_nm - reach_nm).max(margin);
        } else {
            n.clear_nm = 0.0;
            n.valid_nm = margin;
        }
        // The field's list: every point the field is read at (the ship, a step ahead) is
        // within the margin and a step of `center`.
        n.field.clear();
        let crowded = n
            .crowded_at
            .is_some_and(|c| c.distance(self.position) <= n.field_nm);
        n.field_listed = n.clear_nm < n.field_nm
            && !crowded
            && p.index.primitives_near_at_most(
                self.position,
                n.field_nm,
                p.options.field_scan_max,
                &mut n.field,
            );
        if n.field_listed {
            n.field.sort_by_key(|q| q.obstacle);
        } else if n.clear_nm < n.field_nm && !crowded {
            n.crowded_at = Some(self.position);
        }
        n.loaded = true;
    }

    /// The nearest point of each obstacle within the detection range.
    pub(super) fn near_obstacles(&mut self) {
        self.near_obstacles_at(self.position);
    }

    /// [`Steps::near_obstacles`] at `p`, in the order of the obstacles: through the index
    /// ([`crate::index::ObstacleIndex::nearest_each`]), unless the nearby cache knows
    /// that nothing is within the range of `p`.
    fn near_obstacles_at(&mut self, p: Vec2) {
        self.scratch.clear();
        let range = self.planner.scenario.planner.detection_range_nm;
        let n = &self.nearby;
        if n.loaded && n.clear_nm - n.center.distance(p) >= range {
            return;
        }
        if n.loaded && n.field_listed && n.center.distance(p) + range <= n.field_nm {
            for group in n.field.chunk_by(|a, b| a.obstacle == b.obstacle) {
                let mut best: Option<Nearest> = None;
                for q in group {
                    let near = q.nearest(p);
                    if best.is_none_or(|b| near.clearance_nm < b.clearance_nm) {
                        best = Some(near);
                    }
                }
                if let Some(b) = best.filter(|b| b.clearance_nm < range) {
                    self.scratch.push(b);
                }
            }
            return;
        }
        self.planner
            .index
            .nearest_each(p, range, &mut self.nearest_each);
        self.scratch
            .extend(self.nearest_each.iter().map(|&(_, near)| near));
    }

    /// The field's force at the ship towards `target`.
    pub(super) fn force(&mut self, target: Vec2) -> Vec2 {
        self.force_at(self.position, target)
    }

    /// The field's force at `p` (within the nearby cache's margin of the ship).
    fn force_at(&mut self, p: Vec2, target: Vec2) -> Vec2 {
        self.near_obstacles_at(p);
        let f = &self.planner.field;
        let mut force = f.attraction(p, target);
        let towards = force;
        for n in &self.scratch {
            force += f.repulsion_circulating(p, *n, towards);
        }
        force
    }

    /// The field's course, without its one-step spikes: where the field turns the ship by
    /// more than [`crate::metrics::CHATTER_TURN_DEG`] and, one step along that course,
    /// would turn it back as much (a ship on the safety boundary, pushed out by a
    /// repulsion that vanishes a step later), the ship turns by that much only. Such
    /// alternations are the field's "oscillation near obstacles" (Koren & Borenstein):
    /// the look-ahead of one step costs one more force where the course changes.
    pub(super) fn field_course(&mut self, target: Vec2) -> f64 {
        let c0 = self.course_deg;
        let f = self.force(target);
        let Some(dir) = f.normalized() else {
            return c0;
        };
        let wanted = unit_to_course_deg(dir);
        let turn = turn_deg(c0, wanted);
        let limit = crate::metrics::CHATTER_TURN_DEG;
        if turn.abs() <= limit {
            return wanted;
        }
        let ahead = self.position + dir * self.planner.step_nm;
        let back = self
            .force_at(ahead, target)
            .normalized()
            .map_or(0.0, |d| turn_deg(wanted, unit_to_course_deg(d)));
        if back.abs() > limit && back.signum() != turn.signum() {
            normalize_course_deg(c0 + turn.signum() * limit)
        } else {
            wanted
        }
    }

    pub(super) fn next_random(&mut self) -> f64 {
        self.rng ^= self.rng << 13;
        self.rng ^= self.rng >> 7;
        self.rng ^= self.rng << 17;
        (self.rng >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The course the current mode asks for.
    pub(super) fn desired_course(&mut self) -> f64 {
        let goal = self.planner.target;
        self.path_hint = None;
        self.on_passage = None;
        if let Mode::Guide {
            path,
            cum,
            progress_nm,
            exact,
            ..
        } = &self.mode
        {
            let window = self.planner.projection_window_nm();
            let (s, off_nm) = project_on_path(path, cum, self.position, *progress_nm, window);
            // The step to the path's point one step away: a ship on the path stays on it.
            let chord = passage::chord_point(path, cum, self.position, s, self.planner.step_nm);
            let next = chord - self.position;
            self.path_hint = (next.norm() > 0.0).then(|| unit_to_course_deg(next));
            // The ship pursues a point two steps (or a turning radius) ahead, which rounds
            // the path's corners smoothly, with the chord as its second choice where a
            // narrow passage refuses the pursuit's course.
            let look = (2.0 * self.planner.step_nm).max(self.planner.orbit_radius_nm);
            let passage = exact.iter().find(|p| p.spans(s));
            // In a passage the ship steps exactly along the path, once it is close to it
            // (a chord from farther off would be a sharp jog): until then it closes in.
            let close = off_nm <= 0.1 * self.planner.step_nm;
            self.on_passage = passage.filter(|_| close).map(|p| p.margin_nm);
            let carrot = match passage {
                Some(_) if close => chord,
                Some(_) => point_at(path, cum, s + 2.0 * self.planner.step_nm),
                None => point_at(path, cum, s + look),
            };
            if let Mode::Guide { progress_nm, .. } = &mut self.mode {
                *progress_nm = s;
            }
            let d = carrot - self.position;
            return if d.norm() > 0.0 {
                unit_to_course_deg(d)
            } else {
                self.course_deg
            };
        }
        match self.mode.clone() {
            Mode::Field => self.field_course(goal),
            Mode::Guide { .. } => unreachable!("handled above"),
            Mode::Wall { side, .. } => {
                self.near_obstacles();
                let nearest = self
                    .scratch
                    .iter()
                    .min_by(|a, b| a.clearance_nm.total_cmp(&b.clearance_nm))
                    .copied();
                match nearest
                    .and_then(|n| (self.position - n.point).normalized().map(|dir| (n, dir)))
                {
                    Some((n, away)) => {
                        let cfg = &self.planner.scenario.planner;
                        let keep = cfg.safety_distance_nm
                            + 0.5 * (cfg.detection_range_nm - cfg.safety_distance_nm);
                        let along = if side > 0.0 {
                            -away.perp()
                        } else {
                            away.perp()
                        };
                        let err = (n.clearance_nm - keep)
                            / (cfg.detection_range_nm - cfg.safety_distance_nm);
                        unit_to_course_deg(along - away * err.clamp(-1.0, 1.0))
                    }
                    None => {
                        let f = self.force(goal);
                        if f.norm() > 0.0 {
                            unit_to_course_deg(f)
                        } else {
                            self.course_deg
                        }
                    }
                }
            }
            Mode::Random { course_deg, .. } => course_deg,
            Mode::Script { .. } => unreachable!("scripted steps are taken as they are"),
        }
    }
}

/// Arc length of the point of `path` nearest to `p`, searching forward from `from_nm` and
/// at most `window_nm` beyond it (never backwards, so a path that doubles back is followed
/// in order).
pub(super) fn project_on_path(
    path: &[Vec2],
    cum: &[f64],
    p: Vec2,
    from_nm: f64,
    window_nm: f64,
) -> (f64, f64) {
    let mut best = (from_nm, f64::INFINITY);
    let start = cum.partition_point(|&c| c <= from_nm).saturating_sub(1);
    for i in start..path.len().saturating_sub(1) {
        let (a, b) = (path[i], path[i + 1]);
        let q = crate::geometry::closest_on_segment(p, a, b);
        let d = p.distance(q);
        let s = (cum[i] + a.distance(q)).max(from_nm);
        if d < best.1 {
            best = (s, d);
        }
        // The ship moves one step at a time, so its projection cannot jump far ahead.
        if cum[i] > from_nm + window_nm {
            break;
        }
    }
    best
}

/// The point at arc length `s_nm` along `path` (clamped to its ends).
pub(super) fn point_at(path: &[Vec2], cum: &[f64], s_nm: f64) -> Vec2 {
    let total = *cum.last().unwrap_or(&0.0);
    if path.len() < 2 || s_nm >= total {
        return *path.last().unwrap_or(&Vec2::ZERO);
    }
    let i = cum
        .partition_point(|&c| c <= s_nm)
        .saturating_sub(1)
        .min(path.len() - 2);
    let len = cum[i + 1] - cum[i];
    let t = if len > 0.0 {
        (s_nm - cum[i]) / len
    } else {
        0.0
    };
    path[i] + (path[i + 1] - path[i]) * t
}
