//! Tests of the guide.

use super::*;
use crate::obstacle::{Circle, Polygon};
use std::f64::consts::{PI, TAU};

fn circle(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle::Circle(Circle {
        center: Vec2::new(x, y),
        radius_nm: r,
    })
}

fn poly(v: &[(f64, f64)]) -> Obstacle {
    Obstacle::Polygon(Polygon::new(
        v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
    ))
}

/// Independent check: brute-force segment clearance over all obstacles.
fn assert_safe(obstacles: &[Obstacle], path: &[Vec2], c: f64) {
    for w in path.windows(2) {
        let cl = obstacles
            .iter()
            .map(|o| o.segment_clearance_nm(w[0], w[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(
            cl >= c,
            "segment {:?}-{:?} has clearance {cl} < {c}",
            w[0],
            w[1]
        );
    }
}

fn solve(obstacles: &[Obstacle], s: Vec2, g: Vec2, c: f64) -> (Vec<Vec2>, GuideStats) {
    let (p, stats) = Guide::new(obstacles, c).path_with_stats(s, g);
    match p {
        GuidePath::Path(pts) => {
            assert_eq!(pts.first(), Some(&s));
            assert_eq!(pts.last(), Some(&g));
            assert_safe(obstacles, &pts, c);
            (pts, stats)
        }
        GuidePath::Unreachable { reason } => {
            panic!("unexpectedly unreachable: {reason} ({stats:?})")
        }
    }
}

fn length(p: &[Vec2]) -> f64 {
    p.windows(2).map(|w| w[0].distance(w[1])).sum()
}

#[test]
fn wedge_and_box_helpers() {
    let lo = Vec2::new(1.0, 0.0);
    let hi = Vec2::new(1.0, 1.0).normalized().unwrap();
    assert!(in_wedge(Vec2::new(2.0, 0.5), lo, hi, 2.06, 0.0));
    assert!(!in_wedge(Vec2::new(-2.0, -0.5), lo, hi, 2.06, 0.0));
    assert!(!in_wedge(Vec2::new(0.0, 1.0), lo, hi, 1.0, 0.0));
    let w = WedgeNear {
        apex: Vec2::ZERO,
        lo,
        hi,
        r_min: 0.0,
        r_max: f64::INFINITY,
        ellipse: None,
    };
    assert!(w.hits(&AABB::from_corners([5.0, 1.0], [6.0, 2.0]), true));
    assert!(!w.hits(&AABB::from_corners([-6.0, 1.0], [-5.0, 2.0]), true));
    assert!(!w.hits(&AABB::from_corners([1.0, 5.0], [2.0, 6.0]), true));
    let band = WedgeNear {
        apex: Vec2::ZERO,
        lo,
        hi,
        r_min: 3.0,
        r_max: 5.5,
        ellipse: None,
    };
    assert!(band.hits(&AABB::from_corners([5.0, 1.0], [6.0, 2.0]), true));
    assert!(!band.hits(&AABB::from_corners([2.0, 0.5], [6.0, 2.0]), true));
    assert!(band.hits(&AABB::from_corners([2.0, 0.5], [6.0, 2.0]), false));
    assert!(!band.hits(&AABB::from_corners([6.0, 0.5], [7.0, 2.0]), false));
    assert!(crate::geometry::segment_meets_box(
        Vec2::ZERO,
        Vec2::new(4.0, 4.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(2.0, 2.0)
    ));
    assert!(!crate::geometry::segment_meets_box(
        Vec2::ZERO,
        Vec2::new(4.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(2.0, 2.0)
    ));
}

#[test]
fn straight_line_when_clear() {
    let obs = vec![circle(5.0, 5.0, 1.0)];
    let (s, g) = (Vec2::new(0.0, 0.0), Vec2::new(10.0, 0.0));
    assert_eq!(
        shortest_safe_path(&obs, s, g, 1.0),
        GuidePath::Path(vec![s, g])
    );
    let (p, stats) = solve(&obs, s, g, 1.0);
    assert_eq!(p, vec![s, g]);
    assert!(stats.straight);
    assert_eq!(
        shortest_safe_path(&[], s, g, 1.0),
        GuidePath::Path(vec![s, g])
    );
}

#[test]
fn detour_around_one_circle_is_nearly_the_analytic_shortest() {
    let (r, c) = (2.0, 1.0);
    let obs = vec![circle(0.0, 10.0, r)];
    let (s, g) = (Vec2::new(0.0, 0.0), Vec2::new(0.0, 20.0));
    let (p, stats) = solve(&obs, s, g, c);
    assert_eq!(stats.level, Some(0));
    let big_r: f64 = r + c;
    let d: f64 = 10.0;
    let tangent = (d * d - big_r * big_r).sqrt();
    let arc = big_r * (PI - 2.0 * (big_r / d).acos());
    let exact = 2.0 * tangent + arc;
    let got = length(&p);
    assert!(got >= exact - 1e-9, "{got} < analytic {exact}");
    assert!(
        got <= exact * 1.01,
        "{got} is more than 1% above analytic {exact}"
    );
}

/// Length of the shortest path from `p` around circle (`c`, `r`) counter-clockwise
/// (circle on the left) to the boundary point at normal angle `exit`.
fn tangent_then_arc(p: Vec2, c: Vec2, r: f64, exit: f64) -> f64 {
    let q = p - c;
    let d = q.norm();
    let touch = q.y.atan2(q.x) + (r / d).acos();
    (d * d - r * r).sqrt() + r * (exit - touch).rem_euclid(TAU)
}

#[test]
fn path_around_a_polygon() {
    let c = 1.0;
    let obs = vec![poly(&[(-3.0, 4.0), (3.0, 4.0), (3.0, 6.0), (-3.0, 6.0)])];
    let (s, g) = (Vec2::new(0.5, 0.0), Vec2::new(0.0, 10.0));
    let (p, stats) = solve(&obs, s, g, c);
    assert_eq!(stats.level, Some(0));
    assert!(
        p.iter().all(|q| q.x >= 0.0),
        "should pass on the right: {p:?}"
    );
    // Analytic: tangent to the rounded corner at (3, 4), up the offset edge x = 4, and
    // (mirrored: from the goal, clockwise) around the corner at (3, 6).
    let low = tangent_then_arc(s, Vec2::new(3.0, 4.0), c, 0.0);
    let mirror = |v: Vec2| Vec2::new(v.x, 10.0 - v.y);
    let high = tangent_then_arc(mirror(g), mirror(Vec2::new(3.0, 6.0)), c, 0.0);
    let exact = low + 2.0 + high;
    let got = length(&p);
    assert!(
        got >= exact - 1e-9 && got <= exact * 1.01,
        "{got} vs analytic {exact}"
    );
}

#[test]
fn u_shaped_polygon_trap() {
    // A U open to the south; the ship starts inside it and the goal is north.
    let obs = vec![poly(&[
        (-5.0, 0.0),
        (-4.0, 0.0),
        (-4.0, 8.0),
        (4.0, 8.0),
        (4.0, 0.0),
        (5.0, 0.0),
        (5.0, 9.0),
        (-5.0, 9.0),
    ])];
    let (s, g) = (Vec2::new(0.0, 4.0), Vec2::new(0.0, 15.0));
    let (p, _) = solve(&obs, s, g, 1.0);
    assert!(
        p.iter().any(|q| q.y < -0.9),
        "must leave the U southwards: {p:?}"
    );
    assert!(length(&p) > 20.0);
}

#[test]
fn u_shaped_trap_of_circles() {
    let mut obs = Vec::new();
    for i in 0..=10 {
        let t = i as f64;
        obs.push(circle(-5.0, t, 0.6));
        obs.push(circle(5.0, t, 0.6));
        obs.push(circle(-5.0 + t, 10.0, 0.6));
    }
    let (s, g) = (Vec2::new(0.0, 5.0), Vec2::new(0.0, 20.0));
    let (p, _) = solve(&obs, s, g, 1.0);
    assert!(p.iter().any(|q| q.y < 0.0));
}

fn ring(n: usize, radius: f64, r: f64, skip: Option<usize>, gap_nm: Option<f64>) -> Vec<Obstacle> {
    // Circles on a ring; with `skip`, circle `skip` is removed and its neighbours
    // are moved so that the surface gap between them is `gap_nm`.
    let mut obs = Vec::new();
    let step = TAU / n as f64;
    for i in 0..n {
        if Some(i) == skip {
            continue;
        }
        let mut a = i as f64 * step;
        if let (Some(k), Some(gap)) = (skip, gap_nm) {
            // Half-angle of the opening so the chord between centres is gap + 2r.
            let half = ((gap + 2.0 * r) / (2.0 * radius)).asin();
            let ka = k as f64 * step;
            if i == (k + 1) % n {
                a = ka + half;
            } else if i == (k + n - 1) % n {
                a = ka - half;
            }
        }
        obs.push(circle(radius * a.cos(), radius * a.sin(), r));
    }
    obs
}

#[test]
fn goal_inside_ring_with_narrow_gaps_is_unreachable() {
    let c = 1.0;
    // 40 circles of radius 0.5 on a ring of radius 10: centre spacing 1.57, surface gap
    // 0.57 < 2c.
    let obs = ring(40, 10.0, 0.5, None, None);
    let (s, g) = (Vec2::new(-20.0, 0.0), Vec2::new(0.0, 0.0));
    let (p, stats) = Guide::new(&obs, c).path_with_stats(s, g);
    assert!(matches!(p, GuidePath::Unreachable { .. }), "{p:?}");
    assert!(stats.separated);
    // And from the inside out.
    let (p, _) = Guide::new(&obs, c).path_with_stats(g, s);
    assert!(!p.is_path());
    // The free function agrees.
    assert!(!shortest_safe_path(&obs, s, g, c).is_path());
}

#[test]
fn gap_slightly_wider_than_twice_the_clearance_is_used() {
    let c = 1.0;
    // Not in line with the gap, so the path has to bend in it.
    let (s, g) = (Vec2::new(-20.0, 8.0), Vec2::new(2.0, -3.0));
    // Remove the circle facing the start (index 20 at angle π) and open a gap of
    // 2c + 0.05 there.
    let obs = ring(40, 10.0, 0.5, Some(20), Some(2.0 * c + 0.05));
    let guide = Guide::new(&obs, c);
    let (p, stats) = guide.path_with_stats(s, g);
    let pts = p.points().unwrap_or_else(|| panic!("{p:?}")).to_vec();
    assert_safe(&obs, &pts, c);
    assert_eq!(stats.level, Some(0));
    assert!(length(&pts) < 30.0, "should go through the gap: {pts:?}");
    // Slightly narrower than 2c: closed.
    let obs = ring(40, 10.0, 0.5, Some(20), Some(2.0 * c - 0.01));
    assert!(!Guide::new(&obs, c).path(s, g).is_path());
    // Through a gap at the far side: path goes around.
    let obs = ring(40, 10.0, 0.5, Some(0), Some(2.0 * c + 0.05));
    let (pts, _) = solve(&obs, s, g, c);
    assert!(pts.iter().any(|q| q.x > 9.0), "{pts:?}");
}

#[test]
fn very_narrow_gap_needs_a_finer_level() {
    // Two large circles with a surface gap of 2c + 0.005, in a closed wall around the
    // goal: the coarse outline closes the gap, a finer level opens it.
    let c = 1.0;
    let y0 = 5.0 + c + 0.0025;
    let mut obs = vec![circle(0.0, y0, 5.0), circle(0.0, -y0, 5.0)];
    for i in 0..=30 {
        let t = i as f64;
        if t >= 11.0 {
            obs.push(circle(0.0, t, 0.8));
            obs.push(circle(0.0, -t, 0.8));
        }
        obs.push(circle(t, 30.0, 0.8));
        obs.push(circle(t, -30.0, 0.8));
        obs.push(circle(30.0, t, 0.8));
        obs.push(circle(30.0, -t, 0.8));
    }
    let (p, stats) = solve(&obs, Vec2::new(-8.0, 1.0), Vec2::new(8.0, -1.0), c);
    assert!(length(&p) < 17.0, "{p:?}");
    assert!(stats.level >= Some(1), "{stats:?}");
}

#[test]
fn start_or_goal_too_close_is_reported() {
    let obs = vec![circle(0.0, 0.0, 1.0)];
    let p = shortest_safe_path(&obs, Vec2::new(1.5, 0.0), Vec2::new(10.0, 0.0), 1.0);
    match p {
        GuidePath::Unreachable { reason } => {
            assert_eq!(
                reason,
                UnreachableReason::EndTooClose {
                    end: Endpoint::Start,
                    at: Vec2::new(1.5, 0.0),
                    distance_nm: 0.5,
                    clearance_nm: 1.0,
                }
            );
            assert_eq!(
                reason.to_string(),
                "the start [1.5, 0] is 0.500 Nm from the nearest obstacle, closer than the clearance (1 Nm)"
            );
        }
        other => panic!("{other:?}"),
    }
    let p = shortest_safe_path(&obs, Vec2::new(10.0, 0.0), Vec2::new(0.5, 0.0), 1.0);
    assert!(
        matches!(
            p,
            GuidePath::Unreachable {
                reason: UnreachableReason::EndTooClose {
                    end: Endpoint::Goal,
                    ..
                }
            }
        ),
        "{p:?}"
    );
}

#[test]
fn start_and_goal_in_the_approximation_margin() {
    // Start and goal just outside the clearance, in a corner of the circumscribed
    // polygon, on opposite sides of the circle.
    let (r, c) = (3.0, 1.0);
    let obs = vec![circle(0.0, 0.0, r)];
    let guide = Guide::new(&obs, c);
    for k in 0..12 {
        let a = k as f64 * 0.37;
        let s = dir(a) * (r + c + 1e-7);
        let g = dir(a + PI + 0.01) * (r + c + 1e-6);
        let (p, stats) = guide.path_with_stats(s, g);
        let pts = p.points().unwrap_or_else(|| panic!("{p:?}"));
        assert_safe(&obs, pts, c);
        assert_eq!(stats.level, Some(0), "{stats:?}");
        // Nearly half the inflated circle.
        let half = PI * (r + c);
        let got = length(pts);
        assert!(got < half * 1.01 && got > 2.0 * (r + c), "{got}");
    }
}

#[test]
fn polygon_bay_closed_by_the_clearance() {
    // A C-shaped polygon whose mouth (1.5 Nm) is narrower than 2c: goal in the bay.
    let obs = vec![poly(&[
        (0.0, 0.0),
        (10.0, 0.0),
        (10.0, 10.0),
        (0.0, 10.0),
        (0.0, 5.75),
        (8.0, 5.75),
        (8.0, 2.0),
        (2.0, 2.0),
        (2.0, 4.25),
        (0.0, 4.25),
    ])];
    let g = Vec2::new(5.0, 4.0);
    let s = Vec2::new(-5.0, 5.0);
    let p = shortest_safe_path(&obs, s, g, 1.0);
    assert!(!p.is_path(), "{p:?}");
    // With a smaller clearance the mouth is open.
    let (pts, _) = solve(&obs, s, g, 0.6);
    assert!(pts.len() >= 3);
}

#[test]
fn zero_clearance_avoids_the_interior() {
    let obs = vec![
        circle(0.0, 5.0, 1.0),
        poly(&[(2.0, 8.0), (4.0, 8.0), (3.0, 12.0)]),
    ];
    let (p, _) = solve(&obs, Vec2::ZERO, Vec2::new(3.0, 15.0), 0.0);
    for w in p.windows(2) {
        for o in &obs {
            assert!(o.segment_clearance_nm(w[0], w[1]) > 0.0);
        }
    }
}

#[test]
fn one_guide_answers_several_queries() {
    let obs: Vec<Obstacle> = (0..10).map(|i| circle(i as f64 * 3.0, 0.0, 0.5)).collect();
    let guide = Guide::new(&obs, 1.0);
    for k in 0..10 {
        let s = Vec2::new(k as f64 * 3.0 + 0.1, -5.0);
        let g = Vec2::new(27.0 - k as f64 * 3.0, 5.0);
        let p = guide.path(s, g);
        assert_safe(&obs, p.points().unwrap(), 1.0);
    }
}

fn rng(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn overlapping_circles_swallow_vertices_and_wall_is_passed_at_its_end() {
    let obs: Vec<Obstacle> = (0..50)
        .map(|i| circle(i as f64 * 0.4 - 10.0, 0.0, 0.5))
        .collect();
    let (p, _) = solve(&obs, Vec2::new(0.0, -5.0), Vec2::new(0.0, 5.0), 1.0);
    assert!(p.iter().any(|q| q.x > 9.0 || q.x < -10.5), "{p:?}");
}

#[test]
fn random_fields_give_safe_paths_or_unreachable() {
    let mut found = 0;
    for seed in 1..=20u64 {
        let mut s = seed * 7919;
        let obs: Vec<Obstacle> = (0..300)
            .map(|_| {
                circle(
                    rng(&mut s) * 60.0,
                    rng(&mut s) * 60.0,
                    0.2 + rng(&mut s) * 0.8,
                )
            })
            .collect();
        let start = Vec2::new(-2.0, rng(&mut s) * 60.0);
        let goal = Vec2::new(62.0, rng(&mut s) * 60.0);
        let c = 0.5;
        match Guide::new(&obs, c).path(start, goal) {
            GuidePath::Path(p) => {
                found += 1;
                assert_safe(&obs, &p, c);
                assert!(length(&p) >= start.distance(goal) - 1e-9);
            }
            GuidePath::Unreachable { reason } => panic!("seed {seed}: {reason}"),
        }
    }
    assert_eq!(found, 20);
}

/// Signed crossings of the closed polygon `poly` with segment `s`–`g`.
fn cycle_crossings(poly: &[Vec2], s: Vec2, g: Vec2) -> i64 {
    (0..poly.len())
        .map(|k| crossings(poly[k], poly[(k + 1) % poly.len()], s, g))
        .sum()
}

#[test]
fn crossings_of_a_cycle_with_vertices_on_the_track_line_cancel() {
    // Start, goal and three circle centres of `CircleField` #14915911161672399116: the
    // first and last centres lie on the line through start and goal (within 2e-15 Nm),
    // so the triangle's edges run along it or end on it. The triangle encloses neither
    // endpoint; the rounded cross products counted it as winding once.
    let s = Vec2::new(-12.195424756518612, -2.4452420940756845);
    let g = Vec2::new(5.920936162879251, 3.127264940048124);
    let tri = [
        Vec2::new(-2.4027859903671906, 0.5669273283485863),
        Vec2::new(0.9698636856031684, 1.2469669805115107),
        Vec2::new(0.11901272534807994, 1.3426206999087067),
    ];
    assert_eq!(cycle_crossings(&tri, s, g), 0);
    // Random polygons with most vertices (rounded) on the track line, between start
    // and goal: they enclose neither, so every sum is 0.
    let mut seed = 12345u64;
    for _ in 0..2000 {
        let n = 3 + (rng(&mut seed) * 6.0) as usize;
        let poly: Vec<Vec2> = (0..n)
            .map(|_| {
                let t = 0.2 + 0.6 * rng(&mut seed);
                let on = s + (g - s) * t;
                if rng(&mut seed) < 0.7 {
                    on
                } else {
                    on + Vec2::new(-(g - s).y, (g - s).x) * ((rng(&mut seed) - 0.5) * 1e-3)
                }
            })
            .collect();
        assert_eq!(cycle_crossings(&poly, s, g), 0, "{poly:?}");
    }
    // A square around the goal winds once, whichever way round; around both, not at all.
    let sq = |c: Vec2, h: f64| {
        [
            c + Vec2::new(-h, -h),
            c + Vec2::new(h, -h),
            c + Vec2::new(h, h),
            c + Vec2::new(-h, h),
        ]
    };
    assert_eq!(cycle_crossings(&sq(g, 1.0), s, g).abs(), 1);
    let mut rev = sq(g, 1.0);
    rev.reverse();
    assert_eq!(
        cycle_crossings(&rev, s, g),
        -cycle_crossings(&sq(g, 1.0), s, g)
    );
    assert_eq!(cycle_crossings(&sq((s + g) * 0.5, 20.0), s, g), 0);
}

#[test]
fn circles_dead_on_the_track_do_not_separate() {
    // A chain of overlapping circles centred exactly on the track (as the generator
    // makes them), plus one off it that closes a small triangle: nothing encloses the
    // start or the goal.
    let (s, g) = (Vec2::new(-12.3, -2.7), Vec2::new(6.1, 3.3));
    let mut obs = Vec::new();
    for k in 0..12 {
        let p = s + (g - s) * (0.3 + 0.03 * k as f64);
        obs.push(circle(p.x, p.y, 0.3));
    }
    let mid = s + (g - s) * 0.45;
    obs.push(circle(mid.x + 0.2, mid.y + 1.5, 0.4));
    let guide = Guide::new(&obs, 1.0);
    assert!(!guide.topology().separates(s, g));
    assert!(!guide.topology().separates(g, s));
    let (p, stats) = solve(&obs, s, g, 1.0);
    assert!(!stats.separated);
    assert!(p.len() >= 3);
}

#[test]
fn touching_within_rounding_is_not_a_barrier_but_the_gap_stays_closed() {
    // Ring of circles around the goal whose inflated discs touch exactly (surface gap
    // 2c): the separation test does not claim it, and the search finds no path.
    let c = 1.0;
    let (n, radius) = (20, 10.0);
    let step = TAU / n as f64;
    let chord = 2.0 * radius * (step / 2.0).sin();
    let r = (chord - 2.0 * c) / 2.0;
    let obs = ring(n, radius, r, None, None);
    let (s, g) = (Vec2::new(-20.0, 0.3), Vec2::new(0.0, 0.0));
    let (p, stats) = Guide::new(&obs, c).path_with_stats(s, g);
    assert!(!stats.separated, "{p:?} {stats:?}");
    assert!(!p.is_path(), "{p:?}");
    // Slightly more overlap is a certain barrier.
    let obs = ring(n, radius, r + 1e-6, None, None);
    let (p, stats) = Guide::new(&obs, c).path_with_stats(s, g);
    assert!(!p.is_path() && stats.separated, "{p:?} {stats:?}");
}

/// The separation test over every overlapping pair, as it was before pairs close along a
/// ring were left out: the reference for the faster one.
fn topology_all_pairs(guide: &Guide<'_>) -> Topology {
    let prims = &guide.shapes().primitives;
    let reach = 2.0 * guide.check;
    let slack = (1e-9 * reach + 1e-13 * guide.scale).min(0.5 * reach);
    let mut pairs = Vec::new();
    for i in 0..prims.len() {
        for j in i + 1..prims.len() {
            let (a, b, d) = core_closest(&prims[i].shape, &prims[j].shape);
            if d < reach - slack {
                pairs.push((i as u32, j as u32, (a + b) * 0.5));
            }
        }
    }
    let anchors = guide.topology().anchors.clone();
    Topology { anchors, pairs }
}

/// A star-shaped island of `n` vertices about `c` (radius `r`, wavy), optionally with a
/// bay cut in it towards the centre.
fn wavy_island(c: Vec2, r: f64, n: usize, seed: u64) -> Vec<Vec2> {
    let mut s = seed;
    let (a1, a2, p1, p2) = (
        rng(&mut s),
        rng(&mut s),
        rng(&mut s) * TAU,
        rng(&mut s) * TAU,
    );
    (0..n)
        .map(|k| {
            let t = TAU * k as f64 / n as f64;
            let rr =
                r * (1.0 + 0.15 * a1 * (3.0 * t + p1).sin() + 0.05 * a2 * (11.0 * t + p2).sin());
            c + Vec2::new(t.cos(), t.sin()) * rr
        })
        .collect()
}

#[test]
fn leaving_out_pairs_close_along_a_ring_changes_no_separation() {
    let mut s = 5u64;
    let mut proofs = 0;
    for case in 0..12 {
        let mut obs = Vec::new();
        // Dense wavy islands, a U-shaped bay of fine edges, lines and circles.
        for k in 0..3 {
            let c = Vec2::new(rng(&mut s) * 30.0, rng(&mut s) * 30.0);
            let ring = wavy_island(
                c,
                1.0 + rng(&mut s) * 4.0,
                40 + 60 * k,
                (case * 7 + k) as u64,
            );
            obs.push(Obstacle::Polygon(Polygon::new(ring)));
        }
        let mut u: Vec<Vec2> = Vec::new();
        let (ox, oy, w) = (rng(&mut s) * 30.0, rng(&mut s) * 30.0, 1.5 + rng(&mut s));
        for k in 0..=40 {
            u.push(Vec2::new(ox + 8.0 * k as f64 / 40.0, oy));
        }
        for k in 0..=20 {
            u.push(Vec2::new(ox + 8.0, oy + (w + 1.0) * k as f64 / 20.0));
        }
        for k in 0..=40 {
            u.push(Vec2::new(ox + 8.0 - 8.0 * k as f64 / 40.0, oy + w + 1.0));
        }
        u.push(Vec2::new(ox, oy + w + 0.5));
        u.push(Vec2::new(ox + 7.5, oy + w + 0.5));
        u.push(Vec2::new(ox + 7.5, oy + 0.5));
        u.push(Vec2::new(ox, oy + 0.5));
        obs.push(Obstacle::Polygon(Polygon::new(u)));
        // A dense atoll whose lagoon keeps the clearance in its middle, and a bottle-shaped
        // bay whose neck the clearance closes.
        let atoll = Vec2::new(rng(&mut s) * 30.0, rng(&mut s) * 30.0);
        obs.push(Obstacle::Polygon(Polygon::with_holes(
            wavy_island(atoll, 6.0, 150, case as u64),
            vec![wavy_island(atoll, 4.0, 120, case as u64 + 100)],
        )));
        let neck = Vec2::new(rng(&mut s) * 30.0, rng(&mut s) * 30.0);
        let mut bottle: Vec<Vec2> = (0..=100)
            .map(|k| {
                let t = 0.3 + (TAU - 0.6) * k as f64 / 100.0;
                neck + Vec2::new(t.cos(), t.sin()) * 3.0
            })
            .collect();
        bottle.extend((0..=100).rev().map(|k| {
            let t = 0.4 + (TAU - 0.8) * k as f64 / 100.0;
            neck + Vec2::new(t.cos(), t.sin()) * 2.8
        }));
        obs.push(Obstacle::Polygon(Polygon::new(bottle)));
        for _ in 0..6 {
            let a = Vec2::new(rng(&mut s) * 30.0, rng(&mut s) * 30.0);
            obs.push(Obstacle::Line(crate::obstacle::Polyline::new(
                (0..8)
                    .map(|k| a + Vec2::new(k as f64 * 0.4, (k as f64).sin() * 0.5))
                    .collect(),
            )));
            obs.push(circle(rng(&mut s) * 30.0, rng(&mut s) * 30.0, rng(&mut s)));
        }
        let c = 0.3 + rng(&mut s);
        let guide = Guide::new(&obs, c);
        let all = topology_all_pairs(&guide);
        assert!(guide.topology().pairs.len() <= all.pairs.len());
        for _ in 0..40 {
            let mut p = Vec2::new(rng(&mut s) * 36.0 - 3.0, rng(&mut s) * 36.0 - 3.0);
            let q = Vec2::new(rng(&mut s) * 36.0 - 3.0, rng(&mut s) * 36.0 - 3.0);
            let pick = rng(&mut s);
            if pick < 0.3 {
                p = atoll + Vec2::new(rng(&mut s) - 0.5, rng(&mut s) - 0.5);
            } else if pick < 0.6 {
                p = neck + Vec2::new(rng(&mut s) - 0.5, rng(&mut s) - 0.5) * 0.5;
            }
            if guide.clearance_below(p, guide.check) < guide.check
                || guide.clearance_below(q, guide.check) < guide.check
            {
                continue;
            }
            let fast = guide.topology().separates(p, q);
            assert_eq!(fast, all.separates(p, q), "case {case}: {p:?} {q:?}");
            proofs += usize::from(fast);
        }
    }
    assert!(proofs > 5, "only {proofs} separations tried");
}

#[test]
fn a_dense_island_has_pairs_in_proportion_to_its_edges() {
    for n in [1000, 4000] {
        let obs = vec![Obstacle::Polygon(Polygon::new(wavy_island(
            Vec2::ZERO,
            10.0,
            n,
            3,
        )))];
        let guide = Guide::new(&obs, 1.0);
        let pairs = guide.topology().pairs.len();
        assert!(pairs <= 2 * n, "{n} edges: {pairs} pairs");
        // Round it, still: the island is no barrier, a goal across it is reached.
        let (p, _) = solve(&obs, Vec2::new(-15.0, 0.0), Vec2::new(15.0, 0.0), 1.0);
        assert!(p.len() > 2);
    }
}

/// A search bounded by a length finds the unbounded search's path when that is within
/// the bound, and nothing when it is not.
#[test]
fn a_search_within_a_length_finds_the_same_path_or_none() {
    // A row of circles across the straight line, and clutter well off it.
    let mut obstacles: Vec<Obstacle> = (0..8)
        .map(|k| {
            circle(
                if k % 2 == 0 { 0.4 } else { -0.4 },
                4.0 + 4.0 * k as f64,
                0.3,
            )
        })
        .collect();
    for k in 0..40 {
        let side = if k % 2 == 0 { 1.0 } else { -1.0 };
        obstacles.push(circle(side * (6.0 + (k % 5) as f64), 1.0 + k as f64, 0.4));
    }
    let (s, g) = (Vec2::ZERO, Vec2::new(0.0, 40.0));
    let guide = Guide::new(&obstacles, 1.0);
    let (whole, _) = solve(&obstacles, s, g, 1.0);
    let l = length(&whole);
    assert!(l > 40.1 && l < 44.0, "{l}");
    let bounded = guide
        .path_within_length(s, g, l + 1e-6)
        .expect("within its own length");
    assert_safe(&obstacles, &bounded, 1.0);
    assert!(
        (length(&bounded) - l).abs() < 1e-9,
        "{} vs {l}",
        length(&bounded)
    );
    assert!(guide.path_within_length(s, g, l - 1e-3).is_none());
    // The straight line when it is clear, and nothing from an end too close.
    let open = Guide::new(&obstacles[8..], 1.0);
    assert_eq!(open.path_within_length(s, g, 40.0), Some(vec![s, g]));
    assert!(
        guide
            .path_within_length(Vec2::new(0.4, 4.0), g, 100.0)
            .is_none()
    );
}

/// A field of every kind of obstacle for the shared-chart tests: wavy islands (one with a
/// lagoon), circles and lines, some of them close enough to pinch passages shut.
fn mixed_field(s: &mut u64, case: usize) -> Vec<Obstacle> {
    let mut obs = Vec::new();
    for k in 0..4 {
        let c = Vec2::new(rng(s) * 30.0, rng(s) * 30.0);
        let n = if k == 0 { 300 } else { 20 + 30 * k };
        let ring = wavy_island(c, 1.0 + rng(s) * 3.0, n, (case * 5 + k) as u64);
        obs.push(Obstacle::Polygon(Polygon::new(ring)));
    }
    let atoll = Vec2::new(rng(s) * 30.0, rng(s) * 30.0);
    obs.push(Obstacle::Polygon(Polygon::with_holes(
        wavy_island(atoll, 5.0, 120, case as u64),
        vec![wavy_island(atoll, 3.0, 90, case as u64 + 50)],
    )));
    for _ in 0..12 {
        obs.push(circle(rng(s) * 30.0, rng(s) * 30.0, 0.2 + rng(s)));
    }
    for _ in 0..4 {
        let a = Vec2::new(rng(s) * 30.0, rng(s) * 30.0);
        obs.push(Obstacle::Line(crate::obstacle::Polyline::new(
            (0..6)
                .map(|k| a + Vec2::new(k as f64 * 0.6, (k as f64).cos() * 0.7))
                .collect(),
        )));
    }
    obs
}

/// A guide over the planner's index (all of it, or some of its obstacles) answers as a
/// guide with trees of its own over the same obstacles: the same paths point for point,
/// the same proofs, the same search statistics. Queries over the shared trees pass over
/// the obstacles left out, however near.
#[test]
fn a_guide_on_a_shared_index_answers_as_one_with_its_own_trees() {
    let mut s = 11u64;
    let (mut paths, mut unreachable, mut searched) = (0, 0, 0);
    for case in 0..10 {
        let obs = mixed_field(&mut s, case);
        let index = ObstacleIndex::new(&obs);
        let ids: Vec<usize> = (0..obs.len()).filter(|_| rng(&mut s) < 0.6).collect();
        let subset: Vec<Obstacle> = ids.iter().map(|&i| obs[i].clone()).collect();
        let c = 0.3 + 0.7 * rng(&mut s);
        let own_all = Guide::new(&obs, c);
        let shared_all = Guide::on(GuideChart::from_index(&index), c);
        let own_some = Guide::new(&subset, c);
        let shared_some = Guide::on(GuideChart::from_index_subset(&index, ids.clone()), c);
        assert_eq!(shared_some.chart().len(), ids.len());
        for _ in 0..25 {
            let p = Vec2::new(rng(&mut s) * 36.0 - 3.0, rng(&mut s) * 36.0 - 3.0);
            let q = Vec2::new(rng(&mut s) * 36.0 - 3.0, rng(&mut s) * 36.0 - 3.0);
            for (own, shared) in [(&own_all, &shared_all), (&own_some, &shared_some)] {
                let (a, sa) = own.path_with_stats(p, q);
                let (b, sb) = shared.path_with_stats(p, q);
                assert_eq!(a, b, "case {case}: {p:?} → {q:?}");
                assert_eq!(sa, sb, "case {case}: {p:?} → {q:?}");
                let bound = p.distance(q) * 1.2;
                assert_eq!(
                    own.path_within_length(p, q, bound),
                    shared.path_within_length(p, q, bound),
                    "case {case}: {p:?} → {q:?}"
                );
                match a {
                    GuidePath::Path(_) => paths += 1,
                    GuidePath::Unreachable { .. } => unreachable += 1,
                }
                searched += usize::from(sa.level.is_some());
            }
        }
    }
    assert!(
        paths > 100 && unreachable > 50 && searched > 50,
        "{paths} paths, {unreachable} unreachable, {searched} searched"
    );
}

/// A chart from the index shares its trees (nothing is bulk-loaded again), and so do the
/// guides of every clearance over one chart.
#[test]
fn a_chart_from_the_index_shares_its_trees() {
    let mut s = 3u64;
    let obs = mixed_field(&mut s, 0);
    let index = ObstacleIndex::new(&obs);
    let (prims, polys) = index.shared_trees();
    let chart = GuideChart::from_index_subset(&index, vec![0, 2, 5]);
    let (g1, g2) = (Guide::on(chart.clone(), 1.0), Guide::on(chart, 0.5));
    for g in [&g1, &g2] {
        assert!(Arc::ptr_eq(&g.chart.inner.primitives, &prims));
        assert!(Arc::ptr_eq(&g.chart.inner.polygons, &polys));
    }
    assert!(Arc::ptr_eq(&g1.chart.inner, &g2.chart.inner));
    // The index's tree, the two clones and the chart's.
    assert_eq!(Arc::strong_count(&prims), 3);
}

/// A coarse outline of a coast of thousands of vertices gives paths that keep the
/// clearance exactly (checked against the true coast, inside the polygon included), a
/// little longer than the exact guide's, from a graph of far fewer nodes; "unreachable"
/// answers are the exact guide's.
#[test]
fn a_coarse_outline_of_a_big_coast_gives_safe_paths_and_the_same_proofs() {
    let c = 1.0;
    let island = Obstacle::Polygon(Polygon::new(wavy_island(
        Vec2::new(0.0, 0.0),
        10.0,
        4000,
        3,
    )));
    let obs = vec![island, circle(14.0, 3.0, 0.5)];
    let exact = Guide::new(&obs, c);
    let coarse = Guide::on(GuideChart::new(&obs).coarse(0.05 * c, 1024), c);
    let mut s = 21u64;
    let (mut compared, mut from_coarse) = (0, 0);
    for _ in 0..16 {
        let ang = rng(&mut s) * TAU;
        let p = Vec2::new(ang.cos(), ang.sin()) * (14.0 + 6.0 * rng(&mut s));
        let q = -p + Vec2::new(rng(&mut s) - 0.5, rng(&mut s) - 0.5);
        let (a, _) = exact.path_with_stats(p, q);
        let (b, sb) = coarse.path_with_stats(p, q);
        assert_eq!(a.is_path(), b.is_path(), "{p:?} → {q:?}: {a:?} vs {b:?}");
        if let (Some(pa), Some(pb)) = (a.points(), b.points()) {
            assert_safe(&obs, pb, c);
            for w in pb {
                assert!(!obs[0].contains(*w), "{w:?} inside");
            }
            let (la, lb) = (length(pa), length(pb));
            assert!(lb >= la - 1e-9 && lb <= la * 1.02 + 0.1, "{la} vs {lb}");
            compared += 1;
            from_coarse += usize::from(sb.coarse);
        }
    }
    assert!(
        compared >= 12 && from_coarse >= compared - 1,
        "{from_coarse}/{compared}"
    );
    let nodes = |lv: &OnceLock<Level>| lv.get().map_or(0, |l| l.nodes.len());
    let (n_exact, n_coarse) = (nodes(&exact.levels[0]), nodes(&coarse.coarse_level));
    assert!(n_coarse * 4 < n_exact, "{n_coarse} vs {n_exact} nodes");

    // A C-shaped atoll of many vertices whose slot is wider than twice the clearance but
    // narrower than the coarse outline lets through: the exact guide finds the way in.
    let w = 2.08 * c;
    let (ho, hi) = ((0.5 * w / 10.0_f64).asin(), (0.5 * w / 6.0_f64).asin());
    let mut ring: Vec<Vec2> = (0..=3000)
        .map(|k| {
            let t = ho + (TAU - 2.0 * ho) * k as f64 / 3000.0;
            Vec2::new(t.cos(), t.sin()) * 10.0
        })
        .collect();
    ring.extend((0..=2000).rev().map(|k| {
        let t = hi + (TAU - 2.0 * hi) * k as f64 / 2000.0;
        Vec2::new(t.cos(), t.sin()) * 6.0
    }));
    let atoll = vec![Obstacle::Polygon(Polygon::new(ring))];
    let (p, q) = (Vec2::new(16.0, 0.0), Vec2::new(0.0, 0.0));
    let coarse = Guide::on(GuideChart::new(&atoll).coarse(0.05 * c, 1024), c);
    let (b, sb) = coarse.path_with_stats(p, q);
    let pb = b.points().expect("through the slot");
    assert!(!sb.coarse, "{sb:?}");
    assert_safe(&atoll, pb, c);
    assert!(length(pb) < 16.5, "{}", length(pb));
    // Closed by the clearance: the same proof as the exact guide's.
    let wide = Guide::on(GuideChart::new(&atoll).coarse(0.05 * c, 1024), 1.1 * c);
    let (e, _) = Guide::new(&atoll, 1.1 * c).path_with_stats(p, q);
    let (f, _) = wide.path_with_stats(p, q);
    assert_eq!(e, f);
    assert!(!e.is_path());
}

#[test]
fn a_disc_hidden_whole_has_every_point_on_it_hidden() {
    // Random wedges shadowed by random discs: whenever a disc is hidden whole, each point
    // of its circle (where a group's vertices are) is hidden one by one too.
    let mut s = 17u64;
    let (mut whole, mut tried) = (0, 0);
    for _ in 0..3000 {
        let p = Vec2::new(rng(&mut s) * 20.0 - 10.0, rng(&mut s) * 20.0 - 10.0);
        let lo = dir(rng(&mut s) * TAU);
        let span = 0.05 + rng(&mut s) * 2.5;
        let mut shadow = Shadow::default();
        shadow.reset(lo, span, 32);
        let inside = |s: &mut u64| rotate(lo, rng(s) * span);
        for _ in 0..1 + (rng(&mut s) * 12.0) as usize {
            let at = p + inside(&mut s) * (0.5 + rng(&mut s) * 5.0);
            shadow.add(p, at, 0.05 + rng(&mut s) * 2.0);
        }
        shadow.finish();
        let center = p + inside(&mut s) * (1.0 + rng(&mut s) * 30.0);
        let radius = 0.01 + rng(&mut s) * 1.5;
        tried += 1;
        if shadow.hides_disc(p, center, radius) {
            whole += 1;
            for k in 0..96 {
                let q = center + dir(TAU * k as f64 / 96.0) * radius;
                let u = q - p;
                assert!(shadow.hides(u, norm(u)), "{p:?} {center:?} {radius} {k}");
            }
        }
    }
    assert!(whole > 100 && whole < tried, "{whole} of {tried}");
}
