//! A search over the ship's own manoeuvres, for a turn-limited ship that steering by the
//! field or by a guide has brought where no step keeps a safe state (or that starts in
//! such a place): a bend of a channel too narrow to turn round in, where the turn must
//! start early and from the outer side.
//!
//! The search is A* over states (position, course): from each state the ship holds one
//! of five turns (hard and half to either side, or straight) for a few steps, every step
//! checked for clearance. States are merged by cell and course bin. It ends at a state
//! that has made the wanted progress along a guide, on a straight step (so that what
//! steers next cannot reverse its last turn at once), and is safe by the planner's own
//! test (an orbit, a straight run to one, or to the goal), or at the goal. What it returns is
//! a sequence of steps, each of exactly one step's length and within the turn limit.
//!
//! No step reverses a turn at once ([`super::checks::calm_pair`]): after a step that
//! turned more than [`crate::metrics::CHATTER_TURN_DEG`] one way, the next turns at most
//! [`SearchParams::reversal_turn_deg`] the other way (a straight step by default), the
//! first step of the search against the turn the ship made before it too. A manoeuvre held
//! the other way starts with that step: the rudder passes amidships, and the route does
//! not chatter from side to side.
//!
//! # Units
//! Nm, degrees true.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};

use crate::geometry::{Vec2, closest_on_segment};
use crate::units::{course_to_unit, normalize_course_deg, turn_deg, unit_to_course_deg};

/// Settings of [`search`]; see [`crate::model::PlannerConfig`] for where they come from.
#[derive(Clone, Copy, Debug)]
pub(super) struct SearchParams {
    /// V·dt, Nm.
    pub step_nm: f64,
    /// Largest course change in one step, degrees.
    pub max_turn_deg: f64,
    /// Steps each manoeuvre is held before the next is chosen.
    pub hold_steps: usize,
    /// States expanded before the search gives up.
    pub max_expansions: usize,
    /// Progress along the guide that ends the search, Nm.
    pub progress_nm: f64,
    /// The course change of the step that brought the ship to the start, degrees (0 when
    /// there was none): the search's first step does not reverse it at once.
    pub last_turn_deg: f64,
    /// After a step that turned more than [`crate::metrics::CHATTER_TURN_DEG`] one way, the
    /// next turns at most this much the other way, degrees
    /// ([`super::PlannerOptions::reversal_turn_deg`]).
    pub reversal_turn_deg: f64,
}

/// Where the search is going: along `path` (a guide, from near the start to the goal)
/// until `progress_nm` further than the start's projection, or into the goal's radius.
#[derive(Clone, Debug)]
pub(super) struct Target<'a> {
    /// The guide's points, the last one the goal.
    pub path: &'a [Vec2],
    /// The goal's radius, Nm.
    pub goal_radius_nm: f64,
}

/// What the manoeuvres steer for: the goal, and the guide's path (with its arc lengths)
/// one step ahead of the ship's projection on it.
#[derive(Clone, Copy)]
struct Aim<'a> {
    goal: Vec2,
    path: &'a [Vec2],
    cum: &'a [f64],
    step_nm: f64,
}

impl Aim<'_> {
    /// The path's point one step from `p`, ahead of `p`'s projection on it
    /// ([`super::passage::chord_point`]): a ship on the path that steps to it stays on it.
    fn chord(&self, p: Vec2) -> Vec2 {
        let s = project(self.path, self.cum, p).0;
        super::passage::chord_point(self.path, self.cum, p, s, self.step_nm)
    }
}

/// Arc length of the point of `path` nearest to `p`, and the distance to it.
fn project(path: &[Vec2], cum: &[f64], p: Vec2) -> (f64, f64) {
    let mut best = (0.0, f64::INFINITY);
    for (i, w) in path.windows(2).enumerate() {
        let q = closest_on_segment(p, w[0], w[1]);
        let d = p.distance(q);
        if d < best.1 {
            best = (cum[i] + w[0].distance(q), d);
        }
    }
    best
}

#[derive(Clone, Copy, Debug)]
struct Node {
    position: Vec2,
    course_deg: f64,
    parent: usize,
    /// The manoeuvre that led here ([`turn_of`]), and how many steps it was held.
    action: usize,
    held: usize,
    /// Steps from the start.
    g: usize,
    /// The course change of the last step that led here, degrees.
    turn_deg: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Open {
    f: f64,
    node: usize,
}

impl Eq for Open {}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(o.node.cmp(&self.node))
    }
}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// The steps, as (course, end point), from `start` on `course_deg` to a state that has
/// made `params.progress_nm` of progress along the target's guide and passes `accept`,
/// or that is within the goal's radius; each step passes `step_ok`. `None` when the
/// search finds none within its bound of expansions.
pub(super) fn search(
    start: Vec2,
    course_deg: f64,
    target: &Target<'_>,
    params: &SearchParams,
    mut step_ok: impl FnMut(Vec2, Vec2) -> bool,
    mut accept: impl FnMut(Vec2, f64) -> bool,
) -> Option<Vec<(f64, Vec2)>> {
    let path = target.path;
    let goal = *path.last()?;
    let cum = super::passage::arc_lengths(path);
    let total = *cum.last().unwrap_or(&0.0);
    // Beyond the path's end only the goal itself ends the search: a point past the goal
    // projects onto the end too.
    let wanted = project(path, &cum, start).0 + params.progress_nm;
    let l = params.step_nm;
    let t = params.max_turn_deg;
    let hold = params.hold_steps.max(1);
    let cell = 0.5 * l * hold as f64;
    let bin = (0.5 * t * hold as f64).max(2.0);
    let key = |p: Vec2, c: f64| {
        (
            (p.x / cell).floor() as i64,
            (p.y / cell).floor() as i64,
            (normalize_course_deg(c) / bin).floor() as i64,
        )
    };
    // Remaining length along the guide: a close estimate of the steps still needed.
    let h = |p: Vec2| {
        let (s, d) = project(path, &cum, p);
        ((total - s) + d) / l
    };
    let mut nodes = vec![Node {
        position: start,
        course_deg,
        parent: usize::MAX,
        action: 0,
        held: 0,
        g: 0,
        turn_deg: params.last_turn_deg,
    }];
    let mut seen = HashSet::new();
    seen.insert(key(start, course_deg));
    let mut open = BinaryHeap::new();
    open.push(Open {
        f: h(start),
        node: 0,
    });
    let mut expansions = 0;
    let aim = Aim {
        goal,
        path,
        cum: &cum,
        step_nm: l,
    };
    // Short of the goal, the search ends on a straight step, so that whatever steers next
    // cannot reverse its last turn at once.
    let done = |p: Vec2, c: f64, turn: f64, accept: &mut dyn FnMut(Vec2, f64) -> bool| {
        p.distance(goal) <= target.goal_radius_nm
            || (wanted < total
                && turn.abs() <= crate::metrics::CHATTER_TURN_DEG
                && project(path, &cum, p).0 >= wanted
                && accept(p, c))
    };
    while let Some(Open { node, .. }) = open.pop() {
        expansions += 1;
        if expansions > params.max_expansions {
            return None;
        }
        let from = nodes[node];
        // Five fixed turns, one that steers for the goal (the goal may only be reached
        // along one line, into a bay, which fixed turns would rarely hit) and one that
        // steps along the guide's path (in a winding gap of a dense field the path may be
        // the only way through, and fixed turns held for a few steps miss it).
        for action in 0..ACTIONS {
            let (mut p, mut c, mut turn) = (from.position, from.course_deg, from.turn_deg);
            let mut ok = true;
            let mut finished = None;
            for k in 1..=hold {
                turn = calm_turn(action, p, c, turn, params, &aim);
                c = normalize_course_deg(c + turn);
                let q = p + course_to_unit(c) * l;
                if !step_ok(p, q) {
                    ok = false;
                    break;
                }
                p = q;
                if done(p, c, turn, &mut accept) {
                    finished = Some(k);
                    break;
                }
            }
            if !ok {
                continue;
            }
            let held = finished.unwrap_or(hold);
            // A turn one way straight after one the other way costs a held block more: the
            // search would otherwise take the first zigzag that makes progress, and no
            // navigator would sail it.
            let reversal = from.parent != usize::MAX && side_of(from.action) * side_of(action) < 0;
            let n = Node {
                position: p,
                course_deg: c,
                parent: node,
                action,
                held,
                g: from.g + held + if reversal { hold } else { 0 },
                turn_deg: turn,
            };

            if finished.is_some() {
                nodes.push(n);
                return Some(replay(&nodes, nodes.len() - 1, params, &aim));
            }
            if seen.insert(key(p, c)) {
                nodes.push(n);
                // Weighted towards the guide: the first route found is taken, not the best.
                open.push(Open {
                    f: n.g as f64 + 2.0 * h(p),
                    node: nodes.len() - 1,
                });
            }
        }
    }
    None
}

/// The side manoeuvre `action` turns to: −1 port, +1 starboard, 0 straight or towards the
/// goal.
fn side_of(action: usize) -> i32 {
    match action {
        1 | 3 => -1,
        2 | 4 => 1,
        _ => 0,
    }
}

/// How many manoeuvres [`turn_of`] knows.
const ACTIONS: usize = 7;

/// The turn of one step of manoeuvre `action` at (`p`, `c`): straight, half or hard to
/// port or starboard, (5) towards the goal or (6) along the guide's path
/// ([`Aim::chord`]), within the limit `t`, degrees.
fn turn_of(action: usize, p: Vec2, c: f64, t: f64, aim: &Aim<'_>) -> f64 {
    let towards = |q: Vec2| {
        (q - p)
            .normalized()
            .map_or(0.0, |u| turn_deg(c, unit_to_course_deg(u)).clamp(-t, t))
    };
    match action {
        0 => 0.0,
        1 => -0.5 * t,
        2 => 0.5 * t,
        3 => -t,
        4 => t,
        5 => towards(aim.goal),
        _ => towards(aim.chord(p)),
    }
}

/// The turn of the next step of manoeuvre `action` at (`p`, `c`) after a step that turned
/// by `last` degrees: [`turn_of`], or, when that would reverse `last` at once
/// ([`super::checks::calm_pair`]), [`SearchParams::reversal_turn_deg`] only, the same way.
fn calm_turn(
    action: usize,
    p: Vec2,
    c: f64,
    last: f64,
    params: &SearchParams,
    aim: &Aim<'_>,
) -> f64 {
    let turn = turn_of(action, p, c, params.max_turn_deg, aim);
    if super::checks::calm_pair(last, turn, params.reversal_turn_deg) {
        turn
    } else {
        turn.signum() * params.reversal_turn_deg.min(params.max_turn_deg)
    }
}

/// The steps from the start to node `last`, replayed with the same arithmetic as the
/// search so that every point is the one that was checked.
fn replay(nodes: &[Node], last: usize, params: &SearchParams, aim: &Aim<'_>) -> Vec<(f64, Vec2)> {
    let mut chain = Vec::new();
    let mut i = last;
    while nodes[i].parent != usize::MAX {
        chain.push(i);
        i = nodes[i].parent;
    }
    chain.reverse();
    let mut out = Vec::new();
    let (mut p, mut c, mut turn) = (nodes[0].position, nodes[0].course_deg, nodes[0].turn_deg);
    for i in chain {
        let n = nodes[i];
        for _ in 0..n.held {
            turn = calm_turn(n.action, p, c, turn, params, aim);
            c = normalize_course_deg(c + turn);
            p += course_to_unit(c) * params.step_nm;
            out.push((c, p));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_turn_out_of_a_dead_end_and_keeps_the_limits() {
        // Heading north towards a wall at y = 3 (everything north of it is blocked);
        // the goal is back south-east. The ship must turn round within the turn limit.
        let path = [Vec2::ZERO, Vec2::new(4.0, -4.0)];
        let target = Target {
            path: &path,
            goal_radius_nm: 0.2,
        };
        let params = SearchParams {
            step_nm: 0.1,
            max_turn_deg: 10.0,
            hold_steps: 3,
            max_expansions: 20_000,
            progress_nm: 100.0,
            last_turn_deg: 0.0,
            reversal_turn_deg: 0.0,
        };
        let steps = search(
            Vec2::ZERO,
            0.0,
            &target,
            &params,
            |_, b| b.y < 3.0,
            |_, _| false,
        )
        .expect("a way round");
        let mut prev = (0.0, Vec2::ZERO);
        for &(c, p) in &steps {
            assert!(turn_deg(prev.0, c).abs() <= 10.0 + 1e-9);
            assert!((p.distance(prev.1) - 0.1).abs() < 1e-9);
            assert!(p.y < 3.0);
            prev = (c, p);
        }
        assert!(prev.1.distance(Vec2::new(4.0, -4.0)) <= 0.2);
    }

    /// Steps that turn more than 5° and are followed by one that turns more than 5° the
    /// other way, counting the turn before the start.
    fn reversals(last_turn: f64, steps: &[(f64, Vec2)]) -> usize {
        let mut turns = vec![last_turn];
        let mut c = 0.0;
        for &(next, _) in steps {
            turns.push(turn_deg(c, next));
            c = next;
        }
        turns
            .windows(2)
            .filter(|w| w[0].abs() > 5.0 && w[1].abs() > 5.0 && w[0].signum() != w[1].signum())
            .count()
    }

    #[test]
    fn a_slalom_is_sailed_without_reversing_a_turn_at_once() {
        // Walls from either side, staggered: the ship (10° a step) must weave left and
        // right; it came in turning 10° to port. Without the easing (a reversal allowed up
        // to the whole limit) the search takes a hard turn straight after one the other
        // way; with it, a step of at most 0° the other way comes between.
        let path = [Vec2::ZERO, Vec2::new(0.0, 6.0)];
        let target = Target {
            path: &path,
            goal_radius_nm: 0.2,
        };
        let free = |_: Vec2, b: Vec2| {
            b.x.abs() < 1.0
                && !(b.y > 1.0 && b.y < 1.4 && b.x > -0.3)
                && !(b.y > 2.6 && b.y < 3.0 && b.x < 0.3)
        };
        let run = |reversal_turn_deg: f64| {
            let params = SearchParams {
                step_nm: 0.1,
                max_turn_deg: 10.0,
                hold_steps: 3,
                max_expansions: 50_000,
                progress_nm: 100.0,
                last_turn_deg: -10.0,
                reversal_turn_deg,
            };
            search(Vec2::ZERO, 0.0, &target, &params, free, |_, _| false).expect("a way")
        };
        let loose = run(180.0);
        assert!(reversals(-10.0, &loose) > 0, "{loose:?}");
        let calm = run(0.0);
        assert_eq!(reversals(-10.0, &calm), 0, "{calm:?}");
        // Every step still one step long, within the limit, clear, and the goal reached.
        let mut prev = (0.0, Vec2::ZERO);
        for &(c, p) in &calm {
            assert!(turn_deg(prev.0, c).abs() <= 10.0 + 1e-9);
            assert!((p.distance(prev.1) - 0.1).abs() < 1e-9);
            assert!(free(prev.1, p));
            prev = (c, p);
        }
        assert!(prev.1.distance(Vec2::new(0.0, 6.0)) <= 0.2);
    }

    #[test]
    fn gives_up_when_boxed_in() {
        let path = [Vec2::ZERO, Vec2::new(0.0, 10.0)];
        let target = Target {
            path: &path,
            goal_radius_nm: 0.2,
        };
        let params = SearchParams {
            step_nm: 0.1,
            max_turn_deg: 10.0,
            hold_steps: 3,
            max_expansions: 100_000,
            progress_nm: 100.0,
            last_turn_deg: 0.0,
            reversal_turn_deg: 0.0,
        };
        let r = search(
            Vec2::ZERO,
            0.0,
            &target,
            &params,
            |_, b| b.norm() < 1.0,
            |_, _| false,
        );
        assert!(r.is_none());
    }
}
