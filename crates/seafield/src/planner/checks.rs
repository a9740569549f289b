//! Whether a step may be taken: clear of the static obstacles near the ship and of every
//! vessel over the step's time ([`crate::hazard`]), into a state that keeps the turn-rate
//! invariant ([`super::safety`]); the admissible course nearest to a wanted one; and, when
//! no step keeps the distance from a vessel, the one that keeps the most.

use super::*;

impl Steps<'_, '_> {
    /// True when a step from the ship's position to `b` keeps the safety distance: only the
    /// primitives within one step of the safety distance can break it.
    ///
    /// A ship that starts inside the slack band (on the safety boundary, as a user may
    /// place it) may take a step that keeps its own clearance, if the step ends outside the
    /// band: the route never comes below the start's clearance, and leaves the band at once.
    ///
    /// Vessels are checked over the step's time, one full step of `dt` (see
    /// [`Steps::step_safe_for`] for a shorter one).
    pub(super) fn step_safe(&self, b: Vec2) -> bool {
        self.step_safe_for(b, self.planner.scenario.planner.time_step_s)
    }

    /// [`Steps::step_safe`] for a step of `dt_s` seconds.
    pub(super) fn step_safe_for(&self, b: Vec2, dt_s: f64) -> bool {
        let full = self.planner.safety_nm() + self.planner.slack_nm;
        self.static_step_safe(b) && self.vessels_clear(b, dt_s) >= full
    }

    /// [`Steps::step_safe`] against the static obstacles only.
    pub(super) fn static_step_safe(&self, b: Vec2) -> bool {
        let full = self.planner.safety_nm() + self.planner.slack_nm;
        let min = self.step_min_nm;
        self.close.iter().all(|q| {
            q.segment_clearance_nm(self.position, b) >= min
                && (min >= full || q.nearest(b).clearance_nm >= full)
        })
    }

    /// When no step keeps the safety distance from every vessel: the step within the turn
    /// limit, clear of the static obstacles, that keeps the largest distance from them.
    ///
    /// Of those, only steps into a state that keeps the turn-rate invariant against the
    /// static obstacles count while there is any: a vessel may make the distance from it
    /// impossible to keep, but the obstacles' never is, and a step out of the invariant
    /// to gain a little on a vessel left a turn-limited ship against a coast, stuck, once
    /// the vessel had passed.
    pub(super) fn least_bad_step(&self) -> Option<(f64, Vec2)> {
        let pl = self.planner;
        let (lo, hi) = match pl.max_turn_deg {
            Some(t) => (-t, t),
            None => (-180.0, 180.0),
        };
        let dt = pl.scenario.planner.time_step_s;
        let n = 72;
        // (invariant kept, clearance from the vessels, course, end)
        let mut best: Option<(bool, f64, f64, Vec2)> = None;
        let offsets = (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .chain([0.0]);
        for off in offsets {
            let c = normalize_course_deg(self.course_deg + off);
            let to = self.position + course_to_unit(c) * pl.step_nm;
            if !self.static_step_safe(to) {
                continue;
            }
            let kept = pl.state_safe(to, c);
            let clear = self.vessels_clear(to, dt);
            if best.is_none_or(|b| (kept, clear) > (b.0, b.1)) {
                best = Some((kept, clear, c, to));
            }
        }
        best.map(|(_, _, c, to)| (c, to))
    }

    /// The least clearance from the close vessels of a step to `b` of `dt_s` seconds, Nm
    /// (infinite with none).
    pub(super) fn vessels_clear(&self, b: Vec2, dt_s: f64) -> f64 {
        let (a, t0) = (self.position, self.t_s);
        self.close_vessels
            .iter()
            .map(|&k| self.planner.vessels[k].step_clearance_nm(a, b, t0, t0 + dt_s))
            .fold(f64::INFINITY, f64::min)
    }

    /// Gathers the vessels a step from here could come too near: those whose clearance now
    /// is within a step of each ship's travel of the safety distance.
    pub(super) fn gather_close_vessels(&mut self) {
        let pl = self.planner;
        let dt = pl.scenario.planner.time_step_s;
        let full = pl.safety_nm() + pl.slack_nm;
        self.close_vessels.clear();
        for (k, v) in pl.vessels.iter().enumerate() {
            let travel = pl.step_nm + crate::units::distance_nm(v.mover.velocity_kn.norm(), dt);
            if v.clearance_at_nm(self.position, self.t_s)
                < full + travel * (1.0 + 1e-9) + pl.slack_nm
            {
                self.close_vessels.push(k);
            }
        }
    }

    /// Records, for each close vessel, a step to `b` that comes nearer than the safety
    /// distance (taken because no admissible step kept it).
    pub(super) fn record_breaches(&mut self, b: Vec2, dt_s: f64) {
        let pl = self.planner;
        let full = pl.safety_nm() + pl.slack_nm;
        for &k in &self.close_vessels {
            let v = &pl.vessels[k];
            let c = v.step_clearance_nm(self.position, b, self.t_s, self.t_s + dt_s);
            if c < full {
                self.breaches.push(VesselBreach {
                    vessel: k,
                    t_s: self.t_s,
                    distance_nm: c + v.radius_nm,
                    required_nm: pl.safety_nm() + v.radius_nm,
                });
            }
        }
    }

    /// Gathers the primitives that a step from the ship's position could come too near,
    /// and the least clearance the step must keep.
    pub(super) fn gather_close(&mut self) {
        let pl = self.planner;
        let full = pl.safety_nm() + pl.slack_nm;
        let reach = full + pl.step_nm * (1.0 + 1e-9) + pl.slack_nm;
        let p = self.position;
        self.close.clear();
        let mut here = f64::INFINITY;
        for q in &self.nearby.prims {
            let c = q.nearest(p).clearance_nm;
            if c < reach {
                here = here.min(c);
                self.close.push(*q);
            }
        }
        self.step_min_nm = full.min(here);
    }

    pub(super) fn admissible(&self, course_deg: f64) -> Option<Vec2> {
        let to = self.position + course_to_unit(course_deg) * self.planner.step_nm;
        (self.step_safe(to) && self.planner.state_safe(to, course_deg)).then_some(to)
    }

    /// The course change of the last step (the first step's against the initial course),
    /// degrees; 0 before the first. After a withdrawal to the first pending point, against
    /// the last point handed out.
    pub(super) fn last_turn_deg(&self) -> f64 {
        let n = self.pending.len();
        let before = match n {
            0 => return 0.0,
            1 => match self.handed_course_deg {
                Some(c) => c,
                None => return 0.0,
            },
            _ => self.pending[n - 2].course_deg,
        };
        turn_deg(before, self.pending[n - 1].course_deg)
    }

    /// Whether a step turning by `turn` from the present course is calm ([`calm_pair`]).
    pub(super) fn calm(&self, turn: f64) -> bool {
        calm_pair(
            self.last_turn_deg(),
            turn,
            self.planner.options.reversal_turn_deg,
        )
    }

    /// The admissible course nearest to `desired_deg` within the turn limit, and where
    /// the step on it ends; calmed ([`Steps::calmed`]).
    pub(super) fn nearest_admissible(&self, desired_deg: f64) -> Option<(f64, Vec2)> {
        let found = self.nearest_admissible_uncalmed(desired_deg);
        self.settled(self.calmed(found))
    }

    /// A step that turns more than [`crate::metrics::CHATTER_TURN_DEG`] into a state from
    /// which the calm step back ([`PlannerOptions::reversal_turn_deg`] the other way:
    /// straight on by default) is not admissible leaves the next step only a reversal, if
    /// the course wanted then lies the other way (a sharp turn round a corner of the guide
    /// that overshoots, the field turning the ship towards a wall). It is replaced by the
    /// turn the same way nearest to it (¾, 1¼, ½, 1½, ¼ or twice as much, within the turn
    /// limit), or straight on, that is admissible and does leave that step (a step of at
    /// most 5° leaves any), or for a turn-limited ship by a turn the other way that is calm
    /// and leaves that step; it is kept when none does: every step taken is still
    /// admissible, the look-ahead only chooses among them. Not for a turn-limited ship on
    /// a guide's path whose turns are made in full (`out_of_stall` false: see
    /// [`Mode::Guide`]).
    pub(super) fn settled(&self, found: Option<(f64, Vec2)>) -> Option<(f64, Vec2)> {
        let (course, to) = found?;
        let turn = turn_deg(self.course_deg, course);
        // A turn-limited ship on a guide followed from the start (or again after a stall
        // on one) makes the turns its path asks for in full: the path's bends and
        // passages are planned with the room to turn, and a smaller turn there can cost
        // the bend (a channel bend at 14°/min was missed). A path out of a stall in the
        // field is joined from wherever the field left the ship: turning onto it in full
        // overshot it (a reversal right after).
        if self.planner.max_turn_deg.is_some()
            && matches!(
                self.mode,
                Mode::Guide {
                    out_of_stall: false,
                    ..
                }
            )
        {
            return found;
        }
        if turn.abs() <= crate::metrics::CHATTER_TURN_DEG || self.calm_step_after(to, course, turn)
        {
            return found;
        }
        let limit = self.planner.max_turn_deg.unwrap_or(180.0);
        // The step turning by `t` when it is admissible and leaves a calm step.
        let settles = |t: f64| {
            let c = normalize_course_deg(self.course_deg + t);
            self.admissible(c)
                .filter(|&b| self.keeps_passage(b))
                .filter(|&b| {
                    t.abs() <= crate::metrics::CHATTER_TURN_DEG || self.calm_step_after(b, c, t)
                })
                .map(|b| (c, b))
        };
        // A turn the same way is as calm against the last one as `turn`.
        let same_way = [0.75, 1.25, 0.5, 1.5, 0.25, 2.0, 0.0]
            .into_iter()
            .find_map(|k| settles((k * turn).clamp(-limit, limit)));
        if same_way.is_some() {
            return same_way;
        }
        // None the same way: for a turn-limited ship, a turn the other way that is calm
        // after the last one and leaves a calm step (in a channel, turned by the field
        // towards a wall until only a sharp turn back was safe). Not for a ship without a
        // limit, which can always turn back: there it cost a thin gap (offset gap
        // #5864913338003368164 stalled at its neck).
        if self.planner.max_turn_deg.is_none() {
            return found;
        }
        let away = -turn.signum();
        for k in [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0] {
            let t = away * (k * turn.abs()).min(limit);
            if !self.calm(t) {
                break;
            }
            if let Some(step) = settles(t) {
                return Some(step);
            }
            if t.abs() >= limit {
                break;
            }
        }
        found
    }

    /// Whether a step to `b` in place of the one along a narrow passage's path keeps the
    /// ship within half the passage's margin of the path, or where the step back onto the
    /// path is clear ([`Steps::on_passage`]); true outside passages.
    fn keeps_passage(&self, b: Vec2) -> bool {
        let Some((margin_nm, off_nm, back)) = self.passage_chord(b) else {
            return true;
        };
        // Farther off than half the margin, the step back onto the path must be clear.
        off_nm <= 0.5 * margin_nm || self.planner.segment_safe(b, back)
    }

    /// On a narrow passage's path ([`Steps::on_passage`]): its margin, how far `p` is off
    /// the path, and the path's point one step from `p` (the step that follows it exactly,
    /// [`passage::chord_point`]), Nm. `None` elsewhere.
    fn passage_chord(&self, p: Vec2) -> Option<(f64, f64, Vec2)> {
        let (
            Some(margin_nm),
            Mode::Guide {
                path,
                cum,
                progress_nm,
                ..
            },
        ) = (self.on_passage, &self.mode)
        else {
            return None;
        };
        let window = self.planner.projection_window_nm();
        let (s, off_nm) = project_on_path(path, cum, p, *progress_nm, window);
        let chord = passage::chord_point(path, cum, p, s, self.planner.step_nm);
        Some((margin_nm, off_nm, chord))
    }

    /// Whether, after a step to `at` on `course_deg` that turned by `turn`, a calm step is
    /// admissible (clear of the static obstacles, into a safe state): the one that turns
    /// back by [`PlannerOptions::reversal_turn_deg`] only, one that goes on turning the
    /// same way ([`Steps::continued_turns`], which [`Steps::calmed`] tries too), or, in a narrow
    /// passage, the step along its path (round a corner of the path, the chord that cuts
    /// it is followed by the same turn again).
    fn calm_step_after(&self, at: Vec2, course_deg: f64, turn: f64) -> bool {
        let pl = self.planner;
        let clear = |c: f64| {
            let b = at + course_to_unit(c) * pl.step_nm;
            pl.segment_safe(at, b) && pl.state_safe(b, c)
        };
        let back = normalize_course_deg(course_deg - turn.signum() * pl.options.reversal_turn_deg);
        if clear(back) {
            return true;
        }
        if let Some(along) = self.passage_course_from(at) {
            let t = turn_deg(course_deg, along);
            let within = pl.max_turn_deg.is_none_or(|m| t.abs() <= m);
            if within && calm_pair(turn, t, pl.options.reversal_turn_deg) && clear(along) {
                return true;
            }
        }
        self.continued_turns(turn)
            .any(|t| clear(normalize_course_deg(course_deg + t)))
    }

    /// Turns that go on the same way as a step that turned by `last` degrees, for a ship
    /// without a turn limit steered by the field: half as much, as much and twice as much.
    /// None for a turn-limited ship, whose turn held on is an orbit: in bend channels it
    /// made whole circles (1 000° more turning on some routes) where a reversal was
    /// shorter. None on a guide, where the reversal turns back towards the path: going on
    /// took ships in dense fields at a 60 s step off it until they were stuck.
    fn continued_turns(&self, last: f64) -> impl Iterator<Item = f64> + use<> {
        let k: &[f64] = match (self.planner.max_turn_deg, &self.mode) {
            (None, Mode::Field) => &[0.5, 1.0, 2.0],
            _ => &[],
        };
        k.iter().map(move |k| (k * last).clamp(-180.0, 180.0))
    }

    /// On a narrow passage's path, the course from `at` along it ([`Steps::passage_chord`]);
    /// `None` elsewhere.
    fn passage_course_from(&self, at: Vec2) -> Option<f64> {
        let d = self.passage_chord(at)?.2 - at;
        (d.norm() > 0.0).then(|| unit_to_course_deg(d))
    }

    /// A step that would reverse a turn of more than [`crate::metrics::CHATTER_TURN_DEG`]
    /// by more than [`PlannerOptions::reversal_turn_deg`] is replaced by the step that turns
    /// by that much only (straight on by default), when that one is admissible: as a rudder
    /// passes amidships before it is put over the other way, and the route does not chatter
    /// from side to side. When it is not, a ship without a turn limit goes on turning the
    /// same way if she can ([`Steps::continued_turns`]). Safety first: a reversal that only
    /// a sharp turn back makes admissible is still taken ([`Steps::settled`] makes that
    /// rare, and the step loop answers it: a stall in the field, a manoeuvre search from a
    /// step back on a guide, [`Steps::repair_reversal`]).
    pub(super) fn calmed(&self, found: Option<(f64, Vec2)>) -> Option<(f64, Vec2)> {
        let (course, _) = found?;
        let eased = self.eased(course);
        if eased == course {
            return found;
        }
        if let Some(to) = self.admissible(eased).filter(|&b| self.keeps_passage(b)) {
            return Some((eased, to));
        }
        // Else the turn goes on the same way, if it can (the step before may have been
        // settled on one such: [`Steps::calm_step_after`]).
        self.continued_turns(self.last_turn_deg())
            .find_map(|t| {
                let c = normalize_course_deg(self.course_deg + t);
                self.admissible(c)
                    .filter(|&b| self.keeps_passage(b))
                    .map(|b| (c, b))
            })
            .or(found)
    }

    /// `course_deg` when a step onto it is calm ([`Steps::calm`]), else the course that
    /// turns by [`PlannerOptions::reversal_turn_deg`] only, the same way: not checked.
    pub(super) fn eased(&self, course_deg: f64) -> f64 {
        let turn = turn_deg(self.course_deg, course_deg);
        if self.calm(turn) {
            course_deg
        } else {
            normalize_course_deg(
                self.course_deg + turn.signum() * self.planner.options.reversal_turn_deg,
            )
        }
    }

    /// [`Steps::nearest_admissible`] before it is calmed.
    fn nearest_admissible_uncalmed(&self, desired_deg: f64) -> Option<(f64, Vec2)> {
        let (lo, hi) = match self.planner.max_turn_deg {
            Some(t) => (-t, t),
            None => (-180.0, 180.0),
        };
        let want = turn_deg(self.course_deg, desired_deg).clamp(lo, hi);
        let c = normalize_course_deg(self.course_deg + want);
        if let Some(to) = self.admissible(c) {
            return Some((c, to));
        }
        // Outwards from the wanted course on each side in coarse increments, then a
        // bisection back towards it, to within a fraction of a degree of the boundary of
        // the admissible set. Of the two sides, the one nearer the wanted course wins, with
        // half the turn from the present course added: without that the ship may chatter
        // along a wall, turning back and forth across the refused courses.
        let span = hi - lo;
        let inc = (span / 72.0).clamp(0.05, 5.0);
        let mut best: Option<(f64, f64, Vec2)> = None;
        for sign in [1.0, -1.0] {
            let limit = if sign > 0.0 { hi } else { lo };
            // The last offset refused on this side.
            let mut prev = want;
            // Bounded, whatever the courses (a NaN would never reach the limit).
            for _ in 0..(span / inc).ceil() as usize + 2 {
                let mut off = prev + sign * inc;
                if (off - limit) * sign > 1e-9 {
                    // The limit itself last: at a channel's corner the hardest turn may be
                    // the only admissible one on this side (a safe orbit goes on).
                    if (limit - prev) * sign <= 1e-9 {
                        break;
                    }
                    off = limit;
                }
                let c = normalize_course_deg(self.course_deg + off);
                if let Some(to) = self.admissible(c) {
                    let (mut bad, mut good) = (prev, (off, c, to));
                    for _ in 0..6 {
                        let mid = 0.5 * (bad + good.0);
                        let cm = normalize_course_deg(self.course_deg + mid);
                        match self.admissible(cm) {
                            Some(tm) => good = (mid, cm, tm),
                            None => bad = mid,
                        }
                    }
                    let cost = (good.0 - want).abs() + 0.5 * good.0.abs();
                    if best.is_none_or(|b| cost < b.0) {
                        best = Some((cost, good.1, good.2));
                    }
                    break;
                }
                if off == limit {
                    break;
                }
                prev = off;
            }
        }
        if let Some((_, c, to)) = best {
            return Some((c, to));
        }
        // The invariant's own successors, which the search above may step over (in a neck
        // they can be the only admissible courses): straight on (a state safe by a straight
        // run leads to one with a shorter run), and the exact limits (a safe orbit goes on),
        // which for a ship without a limit are also the way back.
        for off in [0.0, lo, hi] {
            let c = normalize_course_deg(self.course_deg + off);
            if let Some(to) = self.admissible(c) {
                return Some((c, to));
            }
        }
        // Only reached when the state is already unsafe (a turn-limited start too close to
        // an obstacle): every step is still checked, the room to turn is no longer assured.
        let mut best: Option<(f64, f64, Vec2)> = None;
        let n = ((hi - lo) / inc).ceil() as usize;
        for i in 0..=n {
            let off = lo + (hi - lo) * i as f64 / n.max(1) as f64;
            let c = normalize_course_deg(self.course_deg + off);
            let to = self.position + course_to_unit(c) * self.planner.step_nm;
            if self.step_safe(to) && best.is_none_or(|b| (off - want).abs() < b.0) {
                best = Some(((off - want).abs(), c, to));
            }
        }
        best.map(|(_, c, to)| (c, to))
    }
}

/// Whether a step turning by `next` degrees after one that turned by `last` is calm: `last`
/// is at most [`crate::metrics::CHATTER_TURN_DEG`], or `next` turns at most `cap` the other
/// way ([`PlannerOptions::reversal_turn_deg`]).
pub(super) fn calm_pair(last: f64, next: f64, cap: f64) -> bool {
    last.abs() <= crate::metrics::CHATTER_TURN_DEG || next * last.signum() >= -cap - 1e-9
}
