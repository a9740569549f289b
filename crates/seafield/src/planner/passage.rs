//! Narrow passages on a guide's path, and following a path step by step.
//!
//! The guide is a shortest path around obstacles inflated by circumscribed polygons, and
//! where it finds a gap only at its proof level (a hair inside the safety distance) its
//! path through the gap is not safe at the safety distance itself. Between two convex
//! pieces `A` and `B` (a circle, a polygon edge) whose nearest points are `a` and `b`,
//! the line through the midpoint of `a`–`b` and square to it keeps at least |ab|/2 from
//! both: `A` lies behind the line through `a` square to `ab`, and `B` behind the one
//! through `b`. So where the path squeezes between two obstacles, it is replaced by that
//! mid-line, entered and left far enough from the neck for a step to turn onto it; any
//! gap wider than twice the safety distance is then sailed through, however thin its
//! margin, along a straight line that fixed-length steps follow exactly.
//!
//! # Units
//! Nm.

use std::collections::HashMap;

use rstar::RTreeObject;

use crate::geometry::{Vec2, closest_on_segment, segments_intersect};
use crate::index::{ObstacleIndex, Primitive, Shape};
use crate::units::{course_to_unit, normalize_course_deg, turn_deg, unit_to_course_deg};

/// A primitive as a core (a point or a segment) and a radius around it.
fn core(p: &Primitive) -> (Vec2, Vec2, f64) {
    match p.shape {
        Shape::Circle { center, radius_nm } => (center, center, radius_nm),
        Shape::Edge { a, b } => (a, b, 0.0),
    }
}

/// The closest points of segments `a`–`b` and `c`–`d` (either may be a point); `None`
/// when they cross.
fn closest_pair(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> Option<(Vec2, Vec2)> {
    if a != b && c != d && segments_intersect(a, b, c, d) {
        return None;
    }
    [
        (a, closest_on_segment(a, c, d)),
        (b, closest_on_segment(b, c, d)),
        (closest_on_segment(c, a, b), c),
        (closest_on_segment(d, a, b), d),
    ]
    .into_iter()
    .min_by(|x, y| x.0.distance(x.1).total_cmp(&y.0.distance(y.1)))
}

/// A gap between two obstacles: its midpoint and the unit direction across it (square to
/// the line between the obstacles' nearest points).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Gap {
    /// Midpoint of the nearest points, Nm.
    pub mid: Vec2,
    /// Unit vector along the mid-line, in the path's direction.
    pub along: Vec2,
    /// Free width between the two obstacles, Nm.
    pub width_nm: f64,
}

/// The side of path segment `a`–`b` that a primitive within `band_nm` of it is on (0 to
/// the left, 1 to the right, by where it is nearest to the segment); `None` when it is
/// farther, crosses the segment or touches its line there.
fn side_of(q: &Primitive, a: Vec2, b: Vec2, band_nm: f64) -> Option<usize> {
    if q.segment_clearance_nm(a, b) >= band_nm {
        return None;
    }
    let (c, d, _) = core(q);
    let (on_core, on_path) = closest_pair(c, d, a, b)?;
    let side = (b - a).cross(on_core - on_path);
    if side > 0.0 {
        Some(0)
    } else if side < 0.0 {
        Some(1)
    } else {
        None
    }
}

/// The gap between `p`, left of path segment `a`–`b`, and `q`, right of it, when its
/// midpoint is no farther than `band_nm` from the segment (and the two do not meet).
fn pair_gap(p: &Primitive, q: &Primitive, a: Vec2, b: Vec2, band_nm: f64) -> Option<Gap> {
    let (pa, pb, pr) = core(p);
    let (qa, qb, qr) = core(q);
    let (cp, cq) = closest_pair(pa, pb, qa, qb)?;
    let n = (cq - cp).normalized()?;
    let (sp, sq) = (cp + n * pr, cq - n * qr);
    let width = (cq - cp).norm() - pr - qr;
    let mid = (sp + sq) * 0.5;
    if mid.distance(closest_on_segment(mid, a, b)) > band_nm {
        return None;
    }
    let mut along = n.perp();
    if along.dot(b - a) < 0.0 {
        along = -along;
    }
    Some(Gap {
        mid,
        along,
        width_nm: width,
    })
}

/// The tightest gap narrower than `below_nm` that the path segment `a`–`b` squeezes
/// through: two primitives of `index` on opposite sides of it ([`side_of`]), each within
/// `band_nm` of it, and the pinch between them no farther than `band_nm` from the
/// segment ([`pair_gap`]). Of equally tight gaps, the first of the pairs in the order of
/// the index's iterators (left primitive first, then right), so that the answer is that of
/// every pair compared, whatever the order the pairs are looked at in.
///
/// Not every pair is compared: the primitives come from the corridor about the segment
/// ([`ObstacleIndex::primitives_along`]), and for each one of the smaller side, only the
/// other side's primitives whose boxes come within the tightest width so far of its box
/// are tried ([`ObstacleIndex::primitives_along_in`]): a pair narrower than that has
/// points that near each other. Beside a coast with nothing across, nothing is paired.
fn gap_on(a: Vec2, b: Vec2, index: &ObstacleIndex<'_>, band_nm: f64, below_nm: f64) -> Option<Gap> {
    let mut sides: [Vec<&Primitive>; 2] = [Vec::new(), Vec::new()];
    // Each primitive in the corridor, by its place in the tree (the same primitive the
    // queries below meet again): its side and its rank on that side.
    let mut rank: HashMap<*const Primitive, (usize, usize)> = HashMap::new();
    for q in index.primitives_along(a, b, band_nm) {
        if let Some(s) = side_of(q, a, b, band_nm) {
            rank.insert(std::ptr::from_ref(q), (s, sides[s].len()));
            sides[s].push(q);
        }
    }
    if sides.iter().any(Vec::is_empty) {
        return None;
    }
    let outer = usize::from(sides[1].len() < sides[0].len());
    // The tightest gap so far with the ranks of its left and right primitives.
    let mut best: Option<(Gap, usize, usize)> = None;
    for (k, o) in sides[outer].iter().enumerate() {
        let bound = best.map_or(below_nm, |(g, _, _)| g.width_nm).max(0.0);
        let env = o.envelope();
        let (l, h) = (env.lower(), env.upper());
        let scale = 1.0 + l[0].abs().max(l[1].abs()).max(h[0].abs()).max(h[1].abs());
        let grow = bound * (1.0 + 1e-9) + 1e-12 * scale;
        let (lo, hi) = (
            Vec2::new(l[0] - grow, l[1] - grow),
            Vec2::new(h[0] + grow, h[1] + grow),
        );
        for q in index.primitives_along_in(a, b, band_nm, lo, hi) {
            let Some(&(s, r)) = rank.get(&std::ptr::from_ref(q)) else {
                continue;
            };
            if s == outer {
                continue;
            }
            let (i, j, left, right) = if outer == 0 {
                (k, r, *o, q)
            } else {
                (r, k, q, *o)
            };
            let Some(g) = pair_gap(left, right, a, b, band_nm) else {
                continue;
            };
            let tighter = best.is_none_or(|(bg, bi, bj)| {
                g.width_nm < bg.width_nm || (g.width_nm == bg.width_nm && (i, j) < (bi, bj))
            });
            if g.width_nm < below_nm && tighter {
                best = Some((g, i, j));
            }
        }
    }
    best.map(|(g, _, _)| g)
}

/// Most points tried along one leg of the path for where it may leave for a passage's
/// entry (one per step of the leg's length).
const LEG_SAMPLES: usize = 16;

/// Where `path` may leave for a passage's `entry` without doubling back: the earliest
/// vertex, or else the earliest point along a leg long enough to sample (a few steps),
/// whose leg to the entry is clear and turns onto the mid-line (direction `along`) by an
/// angle whose cosine is at least `min_cos`. A point past the entry (the guide's corner at the neck) would send a
/// turn-limited ship back round in a loop it may have no room for. The index of the
/// vertex and, for a point along its leg, the point.
fn leave_before(
    path: &[Vec2],
    entry: Vec2,
    along: Vec2,
    min_cos: f64,
    step_nm: f64,
    clear: impl Fn(Vec2, Vec2) -> bool,
) -> Option<(usize, Option<Vec2>)> {
    let sees = |q: Vec2| (entry - q).dot(along) >= min_cos * entry.distance(q) && clear(q, entry);
    path.iter().enumerate().find_map(|(b, &v)| {
        if sees(v) {
            return Some((b, None));
        }
        let next = *path.get(b + 1)?;
        let n = ((v.distance(next) / step_nm) as usize).min(LEG_SAMPLES);
        (1..n)
            .map(|k| v + (next - v) * (k as f64 / n as f64))
            .find(|&q| sees(q))
            .map(|q| (b, Some(q)))
    })
}

/// The two tests a passage's new legs and points pass: a segment keeps `clear_nm` from
/// every obstacle; a point has [`PassageParams::room_nm`] more than that around it.
fn checks<'i>(
    index: &'i ObstacleIndex<'_>,
    p: PassageParams,
) -> (
    impl Fn(Vec2, Vec2) -> bool + Copy + 'i,
    impl Fn(Vec2) -> bool + Copy + 'i,
) {
    let clear = move |a: Vec2, b: Vec2| index.segment_nearest_below(a, b, p.clear_nm).is_none();
    let roomy = move |q: Vec2| {
        index
            .nearest(q)
            .is_none_or(|c| c.clearance_nm >= p.clear_nm + p.room_nm)
    };
    (clear, roomy)
}

/// Settings of [`through_gaps`].
#[derive(Clone, Copy, Debug)]
pub(super) struct PassageParams {
    /// The clearance every new leg must keep: the safety distance plus the slack, Nm.
    pub clear_nm: f64,
    /// A path within this much more than `clear_nm` of obstacles on both sides is in a
    /// narrow passage, Nm (a step, and a turning radius for a turn-limited ship).
    pub band_nm: f64,
    /// The ship's step, Nm: the shortest distance from the neck to enter the mid-line.
    pub step_nm: f64,
    /// The clearance beyond `clear_nm` that a mid-line's entry and exit need, Nm: a step,
    /// for the chord that cuts the corner there; for a turn-limited ship also a turning
    /// radius and a step, to turn onto the line.
    pub room_nm: f64,
    /// An entry or exit without that room will do when the chord across its corner is
    /// clear: for a ship without a turn limit, whose safety distance is at least a step.
    pub corners: bool,
    /// How many path vertices before a gap's entry, and after its exit, may be cut short
    /// ([`super::PlannerOptions::rejoin_window`]).
    pub rejoin_window: usize,
    /// The shortest distance of a mid-line's entry or exit from the neck, Nm: at least
    /// `step_nm` and `band_nm` ([`super::PlannerOptions::passage_entry_min`]).
    pub entry_min_nm: f64,
}

/// `path` with each narrow passage it squeezes through replaced by the passage's
/// mid-line, where the new legs keep the clearance; other parts are unchanged. Also the
/// index of each mid-line's first point (the leg from it to the next is the mid-line),
/// and each one's margin: how far the ship may stray from it at the neck and still keep
/// `clear_nm` (half the gap's width less `clear_nm`), Nm.
pub(super) fn through_gaps(
    path: &[Vec2],
    index: &ObstacleIndex<'_>,
    p: PassageParams,
) -> (Vec<Vec2>, Vec<usize>, Vec<f64>) {
    let Some(&first) = path.first() else {
        return (Vec::new(), Vec::new(), Vec::new());
    };
    let mut mid_lines = Vec::new();
    let mut margins = Vec::new();
    let mut passed: Vec<Vec2> = Vec::new();
    let (clear, roomy) = checks(index, p);
    // The chord a ship cuts across the corner at `v` (from `a`, on to `b`), from a step
    // before it to a step after: clear, it leaves no room inside the corner for an
    // obstacle inflated by the safety distance, when that is at least a step.
    let corner = |a: Vec2, v: Vec2, b: Vec2| {
        let back = (a - v)
            .normalized()
            .map_or(v, |d| v + d * p.step_nm.min(a.distance(v)));
        let on = (b - v)
            .normalized()
            .map_or(v, |d| v + d * p.step_nm.min(b.distance(v)));
        clear(back, on)
    };
    let mut out = vec![first];
    let mut i = 0;
    while i + 1 < path.len() {
        let (a, b) = (*out.last().expect("never empty"), path[i + 1]);
        // Only a narrow gap (a path between two obstacles it merely touches on either side,
        // an inner tangent, is safe as it is), and one not passed already.
        let wide = 2.0 * (p.clear_nm + p.band_nm);
        // A leg that runs into an obstacle squeezes through no gap: it is a local guide's
        // straight tail to the goal, across a coast beyond the guide's reach. The pairs of
        // edges at its crossings cost most of a plan round a large island (7 of 9.5 s at
        // 10⁶ vertices), for nothing.
        let gap = if index.segment_near(a, b, 1e-6 * p.clear_nm) {
            None
        } else {
            gap_on(a, b, index, p.clear_nm + p.band_nm, wide)
        };
        let gap = gap.filter(|g| {
            (2.0 * p.clear_nm..wide).contains(&g.width_nm)
                && passed.iter().all(|m: &Vec2| m.distance(g.mid) > p.step_nm)
        });
        let mut next = i + 1;
        if let Some(g) = gap {
            // Never back into the passage before: from its exit on.
            let floor = mid_lines.last().map_or(0, |&m| m + 1);
            // First a way onto the mid-line that does not double back (from any earlier
            // point of the path, or a point along one of its long legs); only then the
            // earliest point within the window that sees the entry at all, which a ship
            // without a turn limit can always follow.
            // A turn-limited ship lines up best after a small turn: turns of at most 45°
            // first, then of at most 120°.
            //
            // The entry and the exit are chosen apart, each the nearest to the neck (of
            // sizes doubling from `entry_min_nm`) that has room
            // around it and a way on: in a dense field one side of a gap may be open and
            // the other crowded.
            const SIZES: [f64; 7] = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0];
            let unit = p.entry_min_nm;
            // Entries and exits without room at two units from the neck at least: with a
            // mid-line of two steps the turns onto and off it would follow each other.
            let corners = p.corners;
            for strict in [Some(45.0_f64), Some(120.0), None] {
                let cos = strict.map(|t| t.to_radians().cos());
                let leave = SIZES.iter().find_map(|&k| {
                    let entry = g.mid - g.along * (k * unit);
                    let room = roomy(entry);
                    if !((room || (corners && k >= 2.0)) && clear(entry, g.mid)) {
                        return None;
                    }
                    let leave = match cos {
                        Some(cos) => {
                            leave_before(&out[floor..], entry, g.along, cos, p.step_nm, clear)
                                .map(|(b, q)| (b + floor, q))
                        }
                        None => {
                            let first_back = out.len().saturating_sub(p.rejoin_window).max(floor);
                            (first_back..out.len())
                                .find(|&b| clear(out[b], entry))
                                .map(|b| (b, None))
                        }
                    };
                    leave
                        .filter(|&(b, q)| room || corner(q.unwrap_or(out[b]), entry, g.mid))
                        .map(|(b, q)| (entry, b, q))
                });
                let Some((entry, leave, on_leg)) = leave else {
                    continue;
                };
                // Rejoin the path at the last point the exit sees (a path that wraps round
                // one side of the gap is cut short): in the strict passes the last of all
                // that the mid-line runs on to without turning back, else the last within
                // a window.
                let rejoin = SIZES.iter().find_map(|&k| {
                    let exit = g.mid + g.along * (k * unit);
                    let room = roomy(exit);
                    if !((room || (corners && k >= 2.0)) && clear(g.mid, exit)) {
                        return None;
                    }
                    let j = match cos {
                        Some(cos) => (i + 1..path.len()).rev().find(|&j| {
                            (path[j] - exit).dot(g.along) >= cos * exit.distance(path[j])
                                && clear(exit, path[j])
                        }),
                        None => {
                            let last = (i + p.rejoin_window).min(path.len() - 1);
                            (i + 1..=last).rev().find(|&j| clear(exit, path[j]))
                        }
                    };
                    j.filter(|&j| room || corner(g.mid, exit, path[j]))
                        .map(|j| (exit, j))
                });
                let Some((exit, j)) = rejoin else {
                    continue;
                };
                out.truncate(leave + 1);
                out.extend(on_leg);
                passed.push(g.mid);
                mid_lines.push(out.len());
                margins.push(g.width_nm / 2.0 - p.clear_nm);
                out.extend([entry, exit]);
                if path[j] != exit {
                    out.push(path[j]);
                }
                next = j;
                break;
            }
        }
        if next == i + 1 && out.last() != Some(&path[i + 1]) {
            out.push(path[i + 1]);
        }
        i = next;
    }
    (out, mid_lines, margins)
}

/// For a goal (the last point of `path`) with no room to turn round it: `path` with its
/// last part replaced by a straight final approach, from an entry with room around it
/// (as a mid-line's, [`PassageParams::room_nm`]) to the goal, and the entry's index. The
/// approach runs along the path's last leg, or turned from it by up to 30°, the nearest
/// such that is clear; the path leaves for the entry as for a passage (never before the
/// exit of the last mid-line in `mid_lines`). `None` when there is none.
pub(super) fn final_approach(
    path: &[Vec2],
    mid_lines: &[usize],
    index: &ObstacleIndex<'_>,
    p: PassageParams,
) -> Option<(Vec<Vec2>, usize)> {
    let n = path.len();
    if n < 2 {
        return None;
    }
    let goal = path[n - 1];
    let base = unit_to_course_deg((goal - path[n - 2]).normalized()?);
    let (clear, roomy) = checks(index, p);
    let floor = mid_lines.last().map_or(0, |&m| m + 1).min(n - 1);
    let unit = p.step_nm.max(p.band_nm);
    for max_turn in [45.0_f64, 120.0] {
        let cos = max_turn.to_radians().cos();
        for k in 0..=30 {
            let off = if k % 2 == 0 { k / 2 } else { -(k / 2 + 1) };
            let u = course_to_unit(normalize_course_deg(base + 2.0 * off as f64));
            for size in APPROACH_SIZES {
                let entry = goal - u * (size * unit);
                if !(roomy(entry) && clear(entry, goal)) {
                    continue;
                }
                let Some((b, on_leg)) =
                    leave_before(&path[floor..n - 1], entry, u, cos, p.step_nm, clear)
                else {
                    continue;
                };
                let mut out = path[..=floor + b].to_vec();
                out.extend(on_leg);
                let at = out.len();
                out.extend([entry, goal]);
                return Some((out, at));
            }
        }
    }
    None
}

/// The final approach's lengths tried, in units of a step or a band
/// ([`final_approach`]): nearest first, each about 1.26× the last, so that the shortest
/// one with room at its entry is found within a quarter (doubling missed an entry just
/// outside a bay's mouth, and the next was behind the ship).
const APPROACH_SIZES: [f64; 16] = [
    1.0, 1.26, 1.59, 2.0, 2.52, 3.17, 4.0, 5.04, 6.35, 8.0, 10.1, 12.7, 16.0, 20.2, 25.4, 32.0,
];

/// The arc length of each of `path`'s points from its first, Nm.
pub(super) fn arc_lengths(path: &[Vec2]) -> Vec<f64> {
    let mut acc = 0.0;
    let mut out = Vec::with_capacity(path.len());
    out.push(0.0);
    for w in path.windows(2) {
        acc += w[0].distance(w[1]);
        out.push(acc);
    }
    out
}

/// The point of `path` ahead of arc length `from_nm` that is exactly `step_nm` from `p`
/// (where the circle of that radius about `p` leaves the path), or the path's end when
/// it is nearer. A ship on the path that steps to it stays on the path: fixed-length
/// steps follow a straight leg exactly and cut each corner by one chord.
pub(super) fn chord_point(path: &[Vec2], cum: &[f64], p: Vec2, from_nm: f64, step_nm: f64) -> Vec2 {
    let end = *path.last().unwrap_or(&p);
    if p.distance(end) <= step_nm {
        return end;
    }
    let start = cum.partition_point(|&c| c <= from_nm).saturating_sub(1);
    for i in start..path.len().saturating_sub(1) {
        let (a, b) = (path[i], path[i + 1]);
        let d = b - a;
        let len2 = d.norm_2();
        if len2 <= 0.0 {
            continue;
        }
        // |a + t·d − p|² = step²: the larger root is where the circle is left.
        let f = a - p;
        let bq = f.dot(d);
        let c = f.norm_2() - step_nm * step_nm;
        let disc = bq * bq - len2 * c;
        if disc < 0.0 {
            continue;
        }
        let t = (-bq + disc.sqrt()) / len2;
        let t_from = if i == start && len2 > 0.0 {
            ((from_nm - cum[i]) / len2.sqrt()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        if (t_from..=1.0).contains(&t) {
            return a + d * t;
        }
    }
    end
}

/// The steps (course, end point) of a manoeuvre that puts a ship at `p` on course `c_deg`
/// exactly on the line from `entry` to `exit`, heading along it, before it passes `exit`:
/// the first step on a course within the turn limit, then steps that turn evenly, each by
/// at most `max_turn_deg`, until the course is the line's. The last of them runs along the
/// line, so the one before ends on it. `None` when the ship is on the line already, or no
/// such manoeuvre of at most `max_steps` steps exists
/// ([`super::PlannerOptions::max_landing_steps`]).
///
/// `calm(first, then)` accepts the first step's turn and the even turns after it (see
/// [`super::Steps::calm`]); a manoeuvre it refuses is not taken.
///
/// The first course is found by bisection on the final distance from the line, which is
/// continuous in it for a fixed number of steps, so the manoeuvre ends on the line to
/// rounding; the fewest steps that do it are taken.
pub(super) fn landing_plan(
    p: Vec2,
    c_deg: f64,
    (entry, exit): (Vec2, Vec2),
    step_nm: f64,
    max_turn_deg: f64,
    max_steps: usize,
    calm: impl Fn(f64, f64) -> bool,
) -> Option<Vec<(f64, Vec2)>> {
    let u = (exit - entry).normalized()?;
    let line_deg = unit_to_course_deg(u);
    let off = |q: Vec2| u.cross(q - entry);
    let scale = step_nm * 1e-9 + 4.0 * f64::EPSILON * (entry.norm() + p.norm());
    if off(p).abs() <= scale && turn_deg(line_deg, c_deg).abs() <= 1e-9 {
        return None;
    }
    // Only from close to the entry, and on courses within 90° of the line's: farther out
    // the guide brings the ship there; a landing from farther round would be a loop.
    let to_entry = (entry - p).norm();
    let radius = step_nm / (2.0 * (max_turn_deg.to_radians() / 2.0).sin());
    if (exit - p).dot(u) <= step_nm
        || to_entry > 4.0 * (radius + step_nm)
        || turn_deg(line_deg, c_deg).abs() > 90.0 + max_turn_deg
    {
        return None;
    }
    // The steps: the first on `c1`, then `n − 1` that turn evenly to the line's course.
    let steps = |c1: f64, n: usize| -> Vec<(f64, Vec2)> {
        let theta = turn_deg(line_deg, c1);
        let mut q = p + course_to_unit(c1) * step_nm;
        let mut out = vec![(c1, q)];
        for k in 1..n {
            let ck = normalize_course_deg(c1 - theta * k as f64 / (n - 1) as f64);
            q += course_to_unit(ck) * step_nm;
            out.push((ck, q));
        }
        out
    };
    // Final offset from the line, and how far along it.
    let end = |c1: f64, n: usize| -> (f64, f64) {
        let q = steps(c1, n).last().map_or(p, |s| s.1);
        (off(q), (q - p).dot(u))
    };
    for n in 2..=max_steps {
        // First courses within the turn limit whose error the rest can take out.
        let reach = (n - 1) as f64 * max_turn_deg;
        let from_here = turn_deg(line_deg, c_deg);
        let lo = (from_here - max_turn_deg).max(-reach).max(-90.0);
        let hi = (from_here + max_turn_deg).min(reach).min(90.0);
        if lo > hi {
            continue;
        }
        // A bracket of the offset's sign change, then bisection.
        const SAMPLES: usize = 16;
        let at = |i: usize| lo + (hi - lo) * i as f64 / SAMPLES as f64;
        let mut prev = (at(0), end(normalize_course_deg(line_deg + at(0)), n).0);
        for i in 1..=SAMPLES {
            let t = at(i);
            let f = end(normalize_course_deg(line_deg + t), n).0;
            if prev.1 == 0.0 || (prev.1 < 0.0) != (f < 0.0) {
                let (mut a, mut fa, mut b) = (prev.0, prev.1, t);
                for _ in 0..80 {
                    let m = 0.5 * (a + b);
                    let fm = end(normalize_course_deg(line_deg + m), n).0;
                    if (fm < 0.0) == (fa < 0.0) && fm != 0.0 {
                        a = m;
                        fa = fm;
                    } else {
                        b = m;
                    }
                }
                let c1 = normalize_course_deg(line_deg + 0.5 * (a + b));
                // Landed before the exit, and not behind the ship.
                let (_, along) = end(c1, n);
                // Nor a turn one way and straight back (the first step against the
                // others), nor a reversal of the ship's last turn: the landing is sailed
                // as one smooth turn.
                let first = turn_deg(c_deg, c1);
                let then = -turn_deg(line_deg, c1) / (n - 1) as f64;
                if along > 0.0 && along + step_nm < (exit - p).dot(u) && calm(first, then) {
                    return Some(steps(c1, n));
                }
            }
            prev = (t, f);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::{Circle, Obstacle, Polygon, Polyline};

    /// The gap search as it was, every pair of opposite primitives compared: the oracle
    /// for [`gap_on`]. Also how many pairs are as tight as the answer but give another gap
    /// (ties that the order must break).
    fn gap_pairwise(a: Vec2, b: Vec2, prims: &[Primitive], band_nm: f64) -> (Option<Gap>, usize) {
        let dir = b - a;
        let mut sides: [Vec<&Primitive>; 2] = [Vec::new(), Vec::new()];
        for q in prims {
            if q.segment_clearance_nm(a, b) >= band_nm {
                continue;
            }
            let (c, d, _) = core(q);
            let Some((on_core, on_path)) = closest_pair(c, d, a, b) else {
                continue;
            };
            let side = dir.cross(on_core - on_path);
            if side > 0.0 {
                sides[0].push(q);
            } else if side < 0.0 {
                sides[1].push(q);
            }
        }
        let mut all = Vec::new();
        let mut best: Option<Gap> = None;
        for p in &sides[0] {
            for q in &sides[1] {
                let (pa, pb, pr) = core(p);
                let (qa, qb, qr) = core(q);
                let Some((cp, cq)) = closest_pair(pa, pb, qa, qb) else {
                    continue;
                };
                let Some(n) = (cq - cp).normalized() else {
                    continue;
                };
                let (sp, sq) = (cp + n * pr, cq - n * qr);
                let width = (cq - cp).norm() - pr - qr;
                let mid = (sp + sq) * 0.5;
                if mid.distance(closest_on_segment(mid, a, b)) > band_nm {
                    continue;
                }
                let mut along = n.perp();
                if along.dot(dir) < 0.0 {
                    along = -along;
                }
                let g = Gap {
                    mid,
                    along,
                    width_nm: width,
                };
                all.push(g);
                if best.is_none_or(|g| width < g.width_nm) {
                    best = Some(g);
                }
            }
        }
        let ties = best.map_or(0, |g| {
            all.iter()
                .filter(|h| h.width_nm == g.width_nm && **h != g)
                .count()
        });
        (best, ties)
    }

    fn uniform(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Circles, squares on a grid (whose parallel sides give equally tight pairs),
    /// triangles and lines, about the origin.
    fn random_field(seed: &mut u64) -> Vec<Obstacle> {
        let mut out = Vec::new();
        let count = 2 + (uniform(seed) * 14.0) as usize;
        for _ in 0..count {
            let at =
                |seed: &mut u64| Vec2::new(uniform(seed) * 12.0 - 6.0, uniform(seed) * 12.0 - 6.0);
            let c = at(seed);
            let kind = (uniform(seed) * 6.0) as usize;
            out.push(match kind {
                0 => Obstacle::Circle(Circle {
                    center: c,
                    radius_nm: uniform(seed) * 1.0,
                }),
                1..=3 => {
                    let (x, y) = (c.x.round(), c.y.round());
                    let s = 1.0 + (uniform(seed) * 2.0).floor();
                    Obstacle::Polygon(Polygon::new(vec![
                        Vec2::new(x, y),
                        Vec2::new(x + s, y),
                        Vec2::new(x + s, y + s),
                        Vec2::new(x, y + s),
                    ]))
                }
                4 => {
                    let (d, e) = (at(seed), at(seed));
                    Obstacle::Polygon(Polygon::new(vec![c, c + (d - c) * 0.3, c + (e - c) * 0.3]))
                }
                _ => {
                    let (d, e) = (at(seed), at(seed));
                    Obstacle::Line(Polyline::new(vec![c, c + (d - c) * 0.4, d + (e - d) * 0.2]))
                }
            });
        }
        out
    }

    #[test]
    fn the_indexed_gap_search_finds_what_comparing_every_pair_finds() {
        let mut seed = 0x5EA_F1E1D_u64;
        let (mut found, mut tied, mut cut) = (0, 0, 0);
        for case in 0..4000 {
            let obstacles = random_field(&mut seed);
            let index = ObstacleIndex::new(&obstacles);
            // Every primitive, in the tree's order (as the old search was given them).
            let mut prims = Vec::new();
            index.primitives_near(Vec2::ZERO, 1e9, &mut prims);
            // Legs on the grid too (through squares' corners, along their sides).
            let mut end = || {
                let p = Vec2::new(
                    uniform(&mut seed) * 14.0 - 7.0,
                    uniform(&mut seed) * 14.0 - 7.0,
                );
                if case % 3 == 0 {
                    Vec2::new(p.x.round() + 0.5, p.y.round())
                } else {
                    p
                }
            };
            let (a, b) = (end(), end());
            let band = 0.2 + uniform(&mut seed) * 2.5;
            let below = match case % 4 {
                0 => f64::INFINITY,
                1 => 2.0 * band,
                _ => uniform(&mut seed) * 3.0,
            };
            let (old, ties) = gap_pairwise(a, b, &prims, band);
            let want = old.filter(|g| g.width_nm < below);
            if old.is_some() && want.is_none() {
                cut += 1;
            }
            if want.is_some() {
                found += 1;
                tied += usize::from(ties > 0);
            }
            assert_eq!(
                gap_on(a, b, &index, band, below),
                want,
                "case {case}: {a:?} {b:?}"
            );
        }
        // The cases compared are not all empty, and some have ties to break and gaps wider
        // than the bound.
        assert!(
            found > 1000 && tied > 60 && cut > 250,
            "{found} {tied} {cut}"
        );
    }

    #[test]
    fn a_turn_limited_ship_lands_on_a_line_exactly() {
        // Heading north-east, 2 Nm west of a line running north; 10° a step at most.
        let (entry, exit) = (Vec2::new(2.0, 0.0), Vec2::new(2.0, 20.0));
        let (mut p, mut c) = (Vec2::ZERO, 45.0);
        let step = 0.1;
        let mut landed = false;
        let plan =
            landing_plan(p, c, (entry, exit), step, 10.0, 64, |_, _| true).expect("a landing");
        for (next, q) in plan {
            assert!(turn_deg(c, next).abs() <= 10.0 + 1e-9, "{c} -> {next}");
            assert!((q.distance(p) - step).abs() < 1e-12);
            (c, p) = (next, q);
            landed = true;
        }
        assert!(landed);
        // On the line and along it: nothing more to do.
        assert_eq!(
            landing_plan(p, c, (entry, exit), step, 10.0, 64, |_, _| true),
            None
        );
        assert!((p.x - 2.0).abs() < 1e-9, "{p:?}");
        assert!(turn_deg(0.0, c).abs() < 1e-6, "{c}");
    }

    #[test]
    fn chord_points_stay_on_the_path() {
        let path = [Vec2::ZERO, Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0)];
        let c = arc_lengths(&path);
        let q = chord_point(&path, &c, Vec2::ZERO, 0.0, 0.5);
        assert!((q - Vec2::new(0.0, 0.5)).norm() < 1e-12);
        // Across the corner: on the second leg, at exactly 0.5 from the ship.
        let p = Vec2::new(0.0, 0.8);
        let q = chord_point(&path, &c, p, 0.8, 0.5);
        assert!((q.y - 1.0).abs() < 1e-12 && (q.distance(p) - 0.5).abs() < 1e-12);
        // Near the end: the end itself.
        let q = chord_point(&path, &c, Vec2::new(0.9, 1.0), 1.9, 0.5);
        assert_eq!(q, Vec2::new(1.0, 1.0));
    }

    /// Two circles of radius 0.5 whose edges are 2.00002 Nm apart across the y axis.
    fn thin_gap() -> Vec<Obstacle> {
        let r = 0.5;
        let half = 1.00001 + r;
        [-half, half]
            .into_iter()
            .map(|x| {
                Obstacle::Circle(Circle {
                    center: Vec2::new(x, 0.0),
                    radius_nm: r,
                })
            })
            .collect()
    }

    #[test]
    fn a_path_through_a_thin_gap_takes_its_mid_line() {
        // Two circles 2.00002 Nm apart at the edges; the path crosses the gap at 45°.
        let obstacles = thin_gap();
        let index = ObstacleIndex::new(&obstacles);
        let path = [Vec2::new(5.0, -5.0), Vec2::new(-5.0, 5.0)];
        let p = PassageParams {
            clear_nm: 1.0 + 1e-9,
            band_nm: 0.1,
            step_nm: 1.0 / 12.0,
            room_nm: 0.2,
            corners: false,
            rejoin_window: 48,
            entry_min_nm: 0.1,
        };
        let (out, mid_lines, _) = through_gaps(&path, &index, p);
        assert_eq!(out.len(), 4, "{out:?}");
        assert_eq!(mid_lines, [1]);
        assert_eq!(out[0], path[0]);
        assert_eq!(out[3], path[1]);
        // Entry and exit on the mid-line (x = 0), in the path's direction (north).
        assert!(out[1].x.abs() < 1e-12 && out[2].x.abs() < 1e-12);
        assert!(out[1].y < 0.0 && out[2].y > 0.0);
        for w in out.windows(2) {
            let c = obstacles
                .iter()
                .map(|o| o.segment_clearance_nm(w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(c >= 1.0, "{w:?}: {c}");
        }
    }

    #[test]
    fn a_guide_turning_at_the_neck_is_not_followed_back() {
        // The guide's path turns at the neck of a gap 2.00002 Nm wide (its proof level
        // lets it): whatever the turn, the path taken sails north through the mid-line
        // (x = 0) and never back south, with every leg clear of the safety distance.
        let obstacles = thin_gap();
        let index = ObstacleIndex::new(&obstacles);
        let p = PassageParams {
            clear_nm: 1.0 + 1e-9,
            band_nm: 0.6,
            step_nm: 0.1,
            room_nm: 0.2,
            corners: false,
            rejoin_window: 48,
            entry_min_nm: 0.6,
        };
        for a_in in [-60.0, -30.0, 0.0, 20.0, 50.0_f64] {
            for a_out in [-50.0, -10.0, 0.0, 35.0, 60.0_f64] {
                let (ui, uo) = (course_to_unit(a_in), course_to_unit(a_out));
                // The neck is the guide's only corner, as a shortest path has it.
                let path = [ui * -8.0, Vec2::ZERO, uo * 8.0];
                let (out, mid_lines, _) = through_gaps(&path, &index, p);
                assert_eq!(mid_lines.len(), 1, "{a_in} {a_out}: {out:?}");
                let m = mid_lines[0];
                assert!(
                    out[m].x.abs() < 1e-9 && out[m + 1].x.abs() < 1e-9,
                    "{out:?}"
                );
                assert!(out[m].y < 0.0 && out[m + 1].y > 0.0, "{out:?}");
                for w in out.windows(2) {
                    assert!(w[1].y > w[0].y, "{a_in} {a_out}: doubles back: {out:?}");
                    let c = obstacles
                        .iter()
                        .map(|o| o.segment_clearance_nm(w[0], w[1]))
                        .fold(f64::INFINITY, f64::min);
                    assert!(c >= 1.0, "{w:?}: {c}");
                }
                assert_eq!((out[0], *out.last().unwrap()), (path[0], path[2]));
            }
        }
    }

    #[test]
    fn a_wide_path_is_left_alone() {
        let obstacles = vec![Obstacle::Circle(Circle {
            center: Vec2::new(3.0, 0.0),
            radius_nm: 0.5,
        })];
        let index = ObstacleIndex::new(&obstacles);
        let path = [Vec2::new(0.0, -5.0), Vec2::new(0.0, 5.0)];
        let p = PassageParams {
            clear_nm: 1.0,
            band_nm: 0.1,
            step_nm: 0.1,
            room_nm: 0.2,
            corners: false,
            rejoin_window: 48,
            entry_min_nm: 0.1,
        };
        assert_eq!(
            through_gaps(&path, &index, p),
            (path.to_vec(), vec![], vec![])
        );
    }
}
