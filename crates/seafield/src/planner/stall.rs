//! Progress and stalls, and the escapes from them: the guide's answer (a path, or the proof
//! that there is none), the withdrawal that cuts a dead end, and the strategies.

use super::*;

impl Steps<'_, '_> {
    /// Records progress; returns true on a stall.
    pub(super) fn stalled(&mut self) -> bool {
        // Following a wall or moving at random may lead away from the goal for a while:
        // those escapes end by their own rules, and progress is counted afresh after.
        if matches!(self.mode, Mode::Wall { .. } | Mode::Random { .. }) {
            return false;
        }
        if self.field_chattered() {
            return true;
        }
        let goal = self.planner.target;
        let d = self.position.distance(goal);
        let progress = match &self.mode {
            Mode::Guide {
                path,
                cum,
                progress_nm,
                ..
            } => {
                // Progress along a guide is the length of it still ahead.
                let total = *cum.last().unwrap_or(&0.0);
                let window = self.planner.projection_window_nm();
                total - project_on_path(path, cum, self.position, *progress_nm, window).0
            }
            _ => d,
        };
        if progress < self.best_goal_nm - 0.25 * self.planner.step_nm {
            self.best_goal_nm = progress;
            self.best_step = self.step;
            self.since_progress = 0;
            return false;
        }
        self.since_progress += 1;
        // An oscillation: the last few steps went nowhere.
        const K: usize = 8;
        let n = self.pending.len();
        let shuttling = self.since_progress >= K
            && n > K
            && self.pending[n - 1]
                .position
                .distance(self.pending[n - 1 - K].position)
                < 2.0 * self.planner.step_nm;
        shuttling || self.since_progress >= self.planner.stall_window || self.wobbling()
    }

    /// The field swings the ship from side to side: within the last
    /// [`PlannerOptions::wobble_window`] steps, the turns of more than
    /// [`crate::metrics::CHATTER_TURN_DEG`] change side at least
    /// [`PlannerOptions::wobble_reversals`] times (straight steps between them do not
    /// count: the calmed reversals of [`Steps::calmed`] are still a swing). Koren and
    /// Borenstein's oscillation between close obstacles and in narrow passages: the field
    /// alone will not settle, so it is a stall, and the guide takes the ship through.
    /// So is a field that turns the ship round in circles: a net turn of at least
    /// [`PlannerOptions::circling_turn_deg`] within a stall window (in a pocket between
    /// circles, turns of 120–180° one way with calm 5° steps between).
    /// Only in the field's own mode: a guide is followed on.
    pub(super) fn wobbling(&self) -> bool {
        let o = &self.planner.options;
        if !matches!(self.mode, Mode::Field) {
            return false;
        }
        let n = self.pending.len();
        let w = o.wobble_window.min(n.saturating_sub(1));
        let mut side = 0.0;
        let mut reversals = 0;
        for k in n - w..n {
            let t = turn_deg(self.pending[k - 1].course_deg, self.pending[k].course_deg);
            if t.abs() <= crate::metrics::CHATTER_TURN_DEG {
                continue;
            }
            if side != 0.0 && t.signum() != side {
                reversals += 1;
            }
            side = t.signum();
        }
        let swinging = o.wobble_reversals > 0 && reversals >= o.wobble_reversals;
        let cw = self.planner.stall_window.min(n.saturating_sub(1));
        let net: f64 = (n - cw..n)
            .map(|k| turn_deg(self.pending[k - 1].course_deg, self.pending[k].course_deg))
            .sum();
        let circling = o.circling_turn_deg > 0.0 && net.abs() >= o.circling_turn_deg;
        swinging || circling
    }

    /// The field's last step chattered ([`crate::metrics::chatters`]): it left the ship no
    /// calm step ([`Steps::calmed`] found none), only a sharp turn back. A stall, with
    /// progress or without: the escape cuts the dead end that led there.
    fn field_chattered(&self) -> bool {
        let n = self.pending.len();
        matches!(self.mode, Mode::Field)
            && n >= 3
            && crate::metrics::chatters(
                turn_deg(
                    self.pending[n - 3].course_deg,
                    self.pending[n - 2].course_deg,
                ),
                turn_deg(
                    self.pending[n - 2].course_deg,
                    self.pending[n - 1].course_deg,
                ),
            )
    }

    /// Makes sure the start-to-goal guide is known; false (and the outcome set to
    /// unreachable) when there is no safe path at all.
    pub(super) fn reference(&mut self) -> bool {
        if self.guide.is_some() {
            return true;
        }
        match self.planner.shortest_safe_path() {
            GuidePath::Path(path) => {
                self.guide = Some(path);
                true
            }
            GuidePath::Unreachable { reason } => {
                self.outcome = Some(Outcome::Unreachable { reason });
                false
            }
        }
    }

    /// Starts an escape after a stall; returns false (with the outcome set) when there is
    /// none to start.
    ///
    /// First the guide answers whether any safe route is left: a *local* guide, over the
    /// obstacles within [`Planner::local_radius_nm`] of the stall, unless an earlier
    /// escape started near here, many have been needed, or the local guide would hold
    /// more than [`PlannerOptions::local_guide_max_share`] of the obstacles, when the
    /// global guide over all obstacles is used. No path among a subset of the obstacles
    /// proves that there is none among all of them, so either answer of "unreachable" is
    /// final.
    pub(super) fn escape(&mut self) -> bool {
        // A turn-limited ship that stalls again near the goal may need to line up with a
        // narrow way in: a search finds it, where the guide's corners cannot be followed.
        // Only where it stalled before, or for a goal with no room to turn round it (a
        // bay): elsewhere the guide gets the ship on, and by a shorter way than the search's.
        let pl = self.planner;
        let again = self.escapes.iter().any(|e| {
            e.position.distance(self.position) < 2.0 * pl.scenario.planner.detection_range_nm
        });
        if !self.escapes.is_empty() && (again || pl.goal_is_tight()) && self.maneuver(true) {
            return true;
        }
        let pl = self.planner;
        let cfg = &pl.scenario.planner;
        let goal = pl.target;
        let stall = self.position;
        let r = pl.local_radius_nm;
        let following = match &self.mode {
            Mode::Guide { leave, .. } => Some(leave.is_some()),
            _ => None,
        };
        // A stall on the global guide: plan it again from here, the second time from the
        // other level (wide or not) than the path that stalled; a third stall near the same
        // place ends the plan.
        let mut prefer = Prefer::Auto;
        if following == Some(false) {
            let near = self
                .global_stalls
                .iter()
                .filter(|p| p.distance(stall) < 2.0 * cfg.detection_range_nm)
                .count();
            if near >= 2 && (self.maneuver(false) || self.maneuver_unlimited()) {
                return true;
            }
            if near >= 2 {
                self.outcome = Some(Outcome::Stuck {
                    reason: StuckReason::GuideStalled {
                        near: stall,
                        turn_limited: pl.max_turn_deg.is_some(),
                    },
                });
                return false;
            }
            if near == 1 {
                prefer = if self.last_wide {
                    Prefer::Narrow
                } else {
                    Prefer::Wide
                };
            }
            self.global_stalls.push(stall);
        }
        let repeat = self.escapes.iter().any(|e| e.position.distance(stall) < r);
        // The strategies that find their own way (wall-following, random bursts) ask the
        // guide only whether a route is left, and the global guide's first answer holds
        // for the whole plan: every step is safe, so the ship never leaves the free
        // region it started in. Asking again at every escape (a search across the whole
        // chart each time) was most of their cost.
        let own_way = matches!(
            cfg.escape,
            EscapeStrategy::Random | EscapeStrategy::WallFollow
        );
        let mut path = None;
        let mut within = None;
        if !(own_way && self.route_proven) {
            let global = own_way
                || repeat
                || following.is_some()
                || self.escapes.len() >= pl.options.local_escapes;
            let guide = if global {
                StallGuide::Global(pl.escape_guide())
            } else {
                pl.stall_guide(stall)
            };
            within = guide.is_local().then_some((stall, r / 2.0));
            // Withdraw only where the guide can take the ship on from. A path from there
            // answers for the stall too (the route joins the two, clear all the way), so
            // the stall's own search is needed only when there is none.
            if self.escapes.len() < pl.options.max_escapes && cfg.escape == EscapeStrategy::Guide {
                if let Some(k) = self.withdrawal_point(within) {
                    let (found, wide) = guide.path_within(self.pending[k].position, goal, prefer);
                    if let GuidePath::Path(p) = found {
                        self.last_wide = wide;
                        self.withdraw_to(k);
                        path = Some(p);
                    }
                }
            }
            if path.is_none() {
                let (found, wide) = guide.path_within(stall, goal, prefer);
                self.last_wide = wide;
                match found {
                    GuidePath::Path(p) => path = Some(p),
                    GuidePath::Unreachable { reason } => {
                        self.outcome = Some(Outcome::Unreachable { reason });
                        return false;
                    }
                }
            }
            self.route_proven |= !guide.is_local();
        }
        if self.escapes.len() >= pl.options.max_escapes || cfg.escape == EscapeStrategy::None {
            let reason = if cfg.escape == EscapeStrategy::None {
                StuckReason::NoEscape
            } else {
                StuckReason::EscapesExhausted {
                    escapes: pl.options.max_escapes,
                    strategy: cfg.escape,
                }
            };
            self.outcome = Some(Outcome::Stuck { reason });
            return false;
        }
        // Random bursts withdraw as the guide does (a route exists from every point of the
        // route); wall-following starts where the ship stalled: it needs the wall at hand.
        if cfg.escape == EscapeStrategy::Random {
            if let Some(k) = self.withdrawal_point(within) {
                self.withdraw_to(k);
            }
        }
        self.since_progress = 0;
        self.best_goal_nm = f64::INFINITY;
        self.escapes.push(Escape {
            step: self.step,
            position: self.position,
            strategy: cfg.escape,
        });
        self.mode = match cfg.escape {
            EscapeStrategy::Guide | EscapeStrategy::None => match path {
                // Settled turns onto it, unless the ship stalled near here before or on a
                // guide's path: then they may be what missed a bend there (a channel at
                // 14°/min was missed three times; a fjord's narrows twice, and the third
                // path went round the islands), and the path's turns are made in full.
                Some(path) => pl.guide_mode(path, within, !repeat && following.is_none()),
                None => Mode::Field,
            },
            EscapeStrategy::WallFollow => {
                self.near_obstacles();
                let to_goal = goal - self.position;
                let side = match self
                    .scratch
                    .iter()
                    .min_by(|a, b| a.clearance_nm.total_cmp(&b.clearance_nm))
                {
                    Some(n) => {
                        let away = self.position - n.point;
                        // Keep the wall on the side that sets off towards the goal first.
                        if (-away.perp()).dot(to_goal) >= 0.0 {
                            1.0
                        } else {
                            -1.0
                        }
                    }
                    None => 1.0,
                };
                Mode::Wall {
                    side,
                    stall_goal_nm: to_goal.norm(),
                    steps: 0,
                }
            }
            EscapeStrategy::Random => {
                let c = self.next_random() * 360.0;
                Mode::Random {
                    course_deg: c,
                    steps_left: pl.stall_window,
                }
            }
        };
        true
    }

    /// Leaves a wall-follow or random escape when its end condition holds.
    pub(super) fn end_escape_if_done(&mut self) {
        let goal = self.planner.target;
        let done = match &mut self.mode {
            Mode::Guide {
                leave: Some((c, r)),
                ..
            } => self.position.distance(*c) > *r,
            Mode::Random { steps_left, .. } => {
                *steps_left = steps_left.saturating_sub(1);
                *steps_left == 0
            }
            Mode::Wall {
                stall_goal_nm,
                steps,
                ..
            } => {
                *steps += 1;
                let closer = self.position.distance(goal) < *stall_goal_nm - self.planner.step_nm;
                let long = *steps > 20 * self.planner.stall_window;
                closer || long
            }
            _ => false,
        };
        if done {
            if let Mode::Wall { .. } = self.mode {
                // Only leave the wall when the field itself would move on towards the goal.
                let f = self.force(goal);
                if f.dot(goal - self.position) <= 0.0 {
                    return;
                }
            }
            self.mode = Mode::Field;
            self.since_progress = 0;
            self.best_goal_nm = self.position.distance(goal);
        }
    }

    /// Cuts the dead end before a stall out of the route and puts the ship back at the
    /// start of it: the paper's withdrawal "to a position that excludes the entry into the
    /// area of obstacles", so a stall leaves no dead end in the returned route.
    ///
    /// This finds the point to go back to, [`Steps::withdraw_to`] goes there: the earliest
    /// point still pending (at most [`PlannerOptions::history_windows`] stall windows back), within
    /// `within` of the stall point when given. Going back as far as possible costs nothing:
    /// the shortest safe path from an earlier point of the route is never longer than the
    /// route from there to any later point plus the shortest path on from that point
    /// (the triangle inequality), so the guide from the earliest point gives the shortest
    /// route that the points already handed out allow.
    ///
    /// A manoeuvre's steps are never cut: they got the ship out of a place the field and
    /// the guide could not, and going back before them would lead it there again.
    ///
    /// With vessels there is no withdrawal: going back in the route goes back in time, and
    /// the encounters followed since (who gave way, who stood on) would no longer match.
    pub(super) fn withdrawal_point(&self, within: Option<(Vec2, f64)>) -> Option<usize> {
        if !self.planner.vessels.is_empty() {
            return None;
        }
        let front = self.step + 1 - self.pending.len();
        let first = self.committed_step.saturating_sub(front);
        let k = self
            .pending
            .iter()
            .enumerate()
            .skip(first)
            .find(|(_, q)| within.is_none_or(|(c, r)| q.position.distance(c) <= r))?
            .0;
        (k + 1 < self.pending.len()).then_some(k)
    }

    /// Goes back to pending point `keep`, cutting the points after it.
    pub(super) fn withdraw_to(&mut self, keep: usize) {
        let front = self.step + 1 - self.pending.len();
        self.pending.truncate(keep + 1);
        let back = *self.pending.back().expect("the kept point is pending");
        self.position = back.position;
        self.course_deg = back.course_deg;
        self.t_s = back.t_s;
        self.step = front + keep;
    }
}
