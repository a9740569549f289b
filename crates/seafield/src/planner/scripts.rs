//! Steps planned as a whole and sailed as scripts: the manoeuvre search ([`super::maneuver`])
//! for a turn-limited ship with no safe course, and the landing on a narrow passage's
//! mid-line ([`super::passage::landing_plan`]).

use super::*;

impl Steps<'_, '_> {
    /// For a turn-limited ship: searches its manoeuvres ([`maneuver::search`]) from the
    /// present state along the local guide, and follows what it finds. False when the ship
    /// has no turn limit, the searches are used up, or none is found.
    ///
    /// With `near_goal_only`, only when the goal is within twice the search's horizon
    /// along the guide (then the search goes all the way to it).
    pub(super) fn maneuver(&mut self, near_goal_only: bool) -> bool {
        match self.planner.max_turn_deg {
            Some(turn) => self.maneuver_with(near_goal_only, turn, None),
            None => false,
        }
    }

    /// For a ship without a turn limit that stalled a third time on the global guide: the
    /// same search, as a ship turning at most
    /// [`PlannerOptions::unlimited_search_turn_deg`] a step (she can do all such a ship
    /// can), to a point a little along the guide. The field and the guide's corners can
    /// lead into a pocket of a dense field that the guide's path leaves only by a way the
    /// course search does not find step by step.
    pub(super) fn maneuver_unlimited(&mut self) -> bool {
        self.planner.max_turn_deg.is_none()
            && self.maneuver_with(false, self.planner.options.unlimited_search_turn_deg, None)
    }

    /// A step that reverses a turn at once (the only admissible courses lie the other way:
    /// [`Steps::calmed`] could not calm it) is not taken when a manoeuvre search from one
    /// step back finds calm steps on: the step before had turned the ship into a place
    /// where only the sharp turn back was left, which a look-ahead of one step
    /// ([`Steps::settled`]) does not see. The search's steps never reverse a turn at once,
    /// the first against the turn before it too. True when such steps were found, make
    /// their way along the path ([`PlannerOptions::repair_efficiency`]), and the last step
    /// was withdrawn; false (nothing changed) when the repairs are used up
    /// ([`PlannerOptions::max_reversal_repairs`]), the last step cannot be withdrawn, or
    /// the search finds nothing that does.
    pub(super) fn repair_reversal(&mut self) -> bool {
        let pl = self.planner;
        // Along the path being followed: a fresh guide's path may go another way round,
        // which the path resumed after would undo.
        let Mode::Guide { path, .. } = &self.mode else {
            return false;
        };
        if self.reversal_repairs >= pl.options.max_reversal_repairs {
            return false;
        }
        let Some(keep) = self.pending.len().checked_sub(2) else {
            return false;
        };
        if self.withdrawal_point(None).is_none_or(|first| first > keep) {
            return false;
        }
        let along = path.clone();
        let turn = pl
            .max_turn_deg
            .unwrap_or(pl.options.unlimited_search_turn_deg);
        let saved = *self.pending.back().expect("two points pending");
        let mode = self.mode.clone();
        let counts = (self.maneuvers, self.failed_maneuvers);
        self.reversal_repairs += 1;
        self.withdraw_to(keep);
        if self.maneuver_with(false, turn, Some(along)) && self.repair_accepted(&mode) {
            if let Mode::Script { then, .. } = &mut self.mode {
                *then = Some(Box::new(mode));
            }
            return true;
        }
        // Nothing found: the withdrawn step taken again.
        (self.maneuvers, self.failed_maneuvers) = counts;
        self.mode = mode;
        self.t_s = saved.t_s;
        self.take(saved.position, saved.course_deg);
        false
    }

    /// Cuts a repair's script ([`Steps::repair_reversal`]) to its steps until the ship is
    /// past the reversal, in a safe state with the rudder amidships (a straight step): then
    /// on along the path as before (`mode`), with nothing committed, so that a stall may
    /// still cut these steps with the dead end they are in (the whole search, 58 steps,
    /// left a real archipelago's narrows). True when what is left makes its way along the
    /// path ([`PlannerOptions::repair_efficiency`]): a search that goes round another way
    /// is longer than the reversal it spares.
    fn repair_accepted(&mut self, mode: &Mode) -> bool {
        let pl = self.planner;
        let (Mode::Script { steps, .. }, Mode::Guide { path, cum, .. }) = (&mut self.mode, mode)
        else {
            return false;
        };
        let mut before = self.course_deg;
        let end = steps.iter().enumerate().position(|(i, &(c, p))| {
            let straight = turn_deg(before, c).abs() <= crate::metrics::CHATTER_TURN_DEG;
            before = c;
            i >= 1 && straight && pl.state_safe(p, c)
        });
        if let Some(end) = end {
            steps.truncate(end + 1);
        }
        let Some(&(_, last)) = steps.back() else {
            return false;
        };
        let from = project_on_path(path, cum, self.position, 0.0, f64::INFINITY).0;
        let to = project_on_path(path, cum, last, from, f64::INFINITY).0;
        to - from >= pl.options.repair_efficiency * steps.len() as f64 * pl.step_nm
    }

    /// The manoeuvre search with a turn limit of `turn` degrees a step, along `along` (a
    /// repair's path, searched a step at a time: [`Steps::repair_reversal`]) or else the
    /// stall guide's path from here.
    fn maneuver_with(&mut self, near_goal_only: bool, turn: f64, along: Option<Vec<Vec2>>) -> bool {
        let pl = self.planner;
        if self.maneuvers >= pl.options.max_maneuvers
            || self.failed_maneuvers >= pl.options.max_failed_maneuvers
        {
            return false;
        }
        let goal = &pl.scenario.goal;
        let repair = along.is_some();
        let path = match along {
            Some(p) => p,
            None => match pl
                .stall_guide(self.position)
                .path_within(self.position, pl.target, Prefer::Narrow)
                .0
            {
                GuidePath::Path(p) => p,
                GuidePath::Unreachable { .. } => vec![self.position, pl.target],
            },
        };
        let horizon = match pl.max_turn_deg {
            Some(_) => pl.options.maneuver_horizon_nm * pl.length_scale + 4.0 * pl.orbit_radius_nm,
            None => (40.0 * pl.step_nm).max(2.0 * pl.scenario.planner.detection_range_nm),
        };
        let total: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
        if near_goal_only && total > 2.0 * horizon {
            return false;
        }
        self.maneuvers += 1;
        let target = maneuver::Target {
            path: &path,
            goal_radius_nm: goal.radius_nm,
        };
        let params = maneuver::SearchParams {
            step_nm: pl.step_nm,
            max_turn_deg: turn,
            // Coarser for wide turning circles, whose manoeuvres span more steps; a step at
            // a time for a repair, which needs the few calm steps past one reversal (turns
            // held for three steps found only an orbit: circle field #15276939851322105222).
            hold_steps: if repair {
                1
            } else {
                ((pl.orbit_radius_nm / (4.0 * pl.step_nm)).ceil() as usize).clamp(3, 12)
            },
            max_expansions: pl.options.maneuver_expansions,
            // Near the goal, to the goal itself: the last part (a bay) is the hard one.
            progress_nm: if total <= 2.0 * horizon {
                f64::INFINITY
            } else {
                horizon
            },
            last_turn_deg: self.last_turn_deg(),
            reversal_turn_deg: pl.options.reversal_turn_deg,
        };
        let clear = pl.safety_nm() + pl.slack_nm;
        let step_ok = |a: Vec2, b: Vec2| pl.index.segment_nearest_below(a, b, clear).is_none();
        let accept = |p: Vec2, c: f64| pl.state_safe(p, c);
        let found = maneuver::search(
            self.position,
            self.course_deg,
            &target,
            &params,
            step_ok,
            accept,
        );
        match found {
            Some(steps) if !steps.is_empty() => {
                self.mode = Mode::Script {
                    steps: steps.into(),
                    then: None,
                };
                true
            }
            _ => {
                self.failed_maneuvers += 1;
                false
            }
        }
    }

    /// A turn-limited ship in a narrow passage's approach that is not on its mid-line
    /// lands on it exactly ([`passage::landing_plan`]), by steps planned as a whole and
    /// checked, then follows the guide on. True when such a landing was started.
    pub(super) fn start_landing(&mut self) -> bool {
        let pl = self.planner;
        let Some(turn) = pl.max_turn_deg else {
            return false;
        };
        let Mode::Guide {
            path,
            cum,
            progress_nm,
            exact,
            ..
        } = &self.mode
        else {
            return false;
        };
        let window = pl.projection_window_nm();
        let (s, _) = project_on_path(path, cum, self.position, *progress_nm, window);
        let Some(&Passage { entry, exit, .. }) = exact.iter().find(|p| p.spans(s)) else {
            return false;
        };
        let Some(steps) = passage::landing_plan(
            self.position,
            self.course_deg,
            (entry, exit),
            pl.step_nm,
            turn,
            pl.options.max_landing_steps,
            |first, then| {
                let cap = pl.options.reversal_turn_deg;
                checks::calm_pair(self.last_turn_deg(), first, cap)
                    && checks::calm_pair(first, then, cap)
            },
        ) else {
            return false;
        };
        let clear = pl.safety_nm() + pl.slack_nm;
        let mut from = self.position;
        for &(_, to) in &steps {
            if pl.index.segment_nearest_below(from, to, clear).is_some() {
                return false;
            }
            from = to;
        }
        let Some(&(last_course, last)) = steps.last() else {
            return false;
        };
        // The state it ends in is safe (it will sail the mid-line on).
        if !pl.state_safe(last, last_course) {
            return false;
        }
        let then = Box::new(std::mem::replace(&mut self.mode, Mode::Field));
        self.mode = Mode::Script {
            steps: steps.into(),
            then: Some(then),
        };
        true
    }
}
