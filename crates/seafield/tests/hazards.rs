//! Hazards as charts have them: open polylines (breakwaters, cables) and polygons with holes
//! (lagoons). Clearances against an independent brute force, and the planner and guide
//! among them.

mod common;

use geo::{Contains, LineString, Polygon as GeoPolygon, coord};
use seafield::guide::{Guide, GuidePath};
use seafield::{Circle, Obstacle, Outcome, Polygon, Polyline, Scenario, Vec2, plan};

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn pts(p: &[(f64, f64)]) -> Vec<Vec2> {
    p.iter().map(|&(x, y)| v(x, y)).collect()
}

/// Seeded numbers in [0, 1) (xorshift).
fn rng(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// Points every `step` along each segment of `line` (closed when `ring`).
fn sample(line: &[Vec2], ring: bool, step: f64, out: &mut Vec<Vec2>) {
    let n = line.len();
    let count = if ring { n } else { n - 1 };
    for k in 0..count {
        let (a, b) = (line[k], line[(k + 1) % n]);
        let m = (a.distance(b) / step).ceil().max(1.0) as usize;
        for j in 0..=m {
            out.push(a + (b - a) * (j as f64 / m as f64));
        }
    }
}

fn geo_ring(v: &[Vec2]) -> LineString {
    v.iter().map(|p| coord! { x: p.x, y: p.y }).collect()
}

/// Checks the clearance of points and segments around `o` against the boundary sampled
/// every `step` (the brute force is at most `step / 2` above the true distance) and, for
/// polygons, containment by `geo`.
fn check_against_brute_force(o: &Obstacle, step: f64, seed: u64) {
    let mut samples = Vec::new();
    let geo_poly = match o {
        Obstacle::Polygon(p) => {
            sample(p.vertices(), true, step, &mut samples);
            for h in p.holes() {
                sample(h.vertices(), true, step, &mut samples);
            }
            Some(GeoPolygon::new(
                geo_ring(p.vertices()),
                p.holes().iter().map(|h| geo_ring(h.vertices())).collect(),
            ))
        }
        Obstacle::Line(l) => {
            sample(l.points(), false, step, &mut samples);
            None
        }
        Obstacle::Circle(_) => unreachable!(),
    };
    let (lo, hi) = o.bounds();
    let mut s = seed;
    let mut inside_seen = 0;
    let mut hole_seen = 0;
    for _ in 0..400 {
        let p = v(
            lo.x - 2.0 + rng(&mut s) * (hi.x - lo.x + 4.0),
            lo.y - 2.0 + rng(&mut s) * (hi.y - lo.y + 4.0),
        );
        let brute = samples
            .iter()
            .map(|q| q.distance(p))
            .fold(f64::INFINITY, f64::min);
        let inside = geo_poly
            .as_ref()
            .is_some_and(|g| g.contains(&geo::Point::new(p.x, p.y)));
        let got = o.clearance_nm(p);
        if inside {
            inside_seen += 1;
            assert_eq!(got, 0.0, "{p:?} is inside");
            assert!(o.contains(p));
        } else {
            if let Obstacle::Polygon(poly) = o {
                if poly.outer_contains(p) {
                    hole_seen += 1;
                }
            }
            assert!(!o.contains(p) || brute < 1e-9, "{p:?} is not inside");
            assert!(
                got <= brute + 1e-12 && brute - got <= step / 2.0 + 1e-12,
                "{p:?}: {got} vs brute force {brute}"
            );
        }
        // A segment from p: its clearance is that of geo, and no more than its points'.
        let q = p + v(rng(&mut s) * 4.0 - 2.0, rng(&mut s) * 4.0 - 2.0);
        let seg = o.segment_clearance_nm(p, q);
        let reference = common::geo_clearance(o, p, q);
        assert!(
            (seg - reference).abs() < 1e-9,
            "{p:?}-{q:?}: {seg} vs geo {reference}"
        );
        assert!(seg <= got.min(o.clearance_nm(q)) + 1e-12);
    }
    if geo_poly.is_some() {
        assert!(inside_seen > 10, "too few samples inside");
    }
    if matches!(o, Obstacle::Polygon(p) if !p.holes().is_empty()) {
        assert!(hole_seen > 5, "too few samples in the holes");
    }
}

fn comb() -> Vec<Vec2> {
    // A concave comb: three teeth pointing north.
    pts(&[
        (0.0, 0.0),
        (7.0, 0.0),
        (7.0, 5.0),
        (6.0, 5.0),
        (6.0, 1.0),
        (4.0, 1.0),
        (4.0, 5.0),
        (3.0, 5.0),
        (3.0, 1.0),
        (1.0, 1.0),
        (1.0, 5.0),
        (0.0, 5.0),
    ])
}

#[test]
fn clearance_of_a_concave_polygon_matches_the_brute_force() {
    check_against_brute_force(&Obstacle::Polygon(Polygon::new(comb())), 0.002, 1);
}

#[test]
fn clearance_of_a_polygon_with_holes_matches_the_brute_force() {
    let island = Polygon::with_holes(
        pts(&[(0.0, 0.0), (10.0, 0.0), (10.0, 8.0), (0.0, 8.0)]),
        vec![
            // Clockwise as written: stored counter-clockwise all the same.
            pts(&[(1.0, 1.0), (1.0, 5.0), (4.0, 5.0), (4.0, 1.0)]),
            // A concave hole.
            pts(&[
                (5.0, 1.0),
                (9.0, 1.0),
                (9.0, 7.0),
                (7.5, 7.0),
                (7.5, 3.0),
                (6.5, 3.0),
                (6.5, 7.0),
                (5.0, 7.0),
            ]),
        ],
    );
    assert_eq!(island.holes().len(), 2);
    assert!((island.area_nm2() - (80.0 - 12.0 - 20.0)).abs() < 1e-12);
    let o = Obstacle::Polygon(island);
    // In a hole is water: the distance to the hole's ring.
    assert!((o.clearance_nm(v(2.0, 3.0)) - 1.0).abs() < 1e-12);
    assert_eq!(o.clearance_nm(v(0.5, 0.5)), 0.0);
    check_against_brute_force(&o, 0.002, 2);
}

#[test]
fn clearance_of_lines_matches_the_brute_force() {
    let zigzag = Polyline::new(pts(&[
        (0.0, 0.0),
        (2.0, 3.0),
        (2.0, 3.0),
        (4.0, 0.0),
        (6.0, 3.0),
        (9.0, 3.5),
    ]));
    assert_eq!(zigzag.points().len(), 5);
    assert_eq!(zigzag.written_len(), 6);
    let o = Obstacle::Line(zigzag);
    assert!(!o.contains(v(2.0, 2.0)));
    assert!((o.clearance_nm(v(9.0, 5.5)) - 2.0).abs() < 1e-12);
    check_against_brute_force(&o, 0.002, 3);
    check_against_brute_force(
        &Obstacle::Line(Polyline::new(pts(&[(0.0, 0.0), (5.0, 1.0)]))),
        0.002,
        4,
    );
}

fn circle(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle::Circle(Circle {
        center: v(x, y),
        radius_nm: r,
    })
}

fn line(p: &[(f64, f64)]) -> Obstacle {
    Obstacle::Line(Polyline::new(pts(p)))
}

fn reached_safely(s: &Scenario) -> seafield::Plan {
    s.validate().unwrap();
    let p = plan(s).unwrap();
    assert!(p.outcome.is_reached(), "{:?}", p.outcome);
    let c = common::route_clearance(&p.points, &s.obstacles);
    assert!(
        c >= s.planner.safety_distance_nm,
        "clearance {c} below the safety distance"
    );
    p
}

#[test]
fn the_ship_passes_between_a_line_and_a_circle() {
    // A cable from the west to x = -1.3 and an islet east of the track: the gap is 2.6 Nm
    // less the islet's 0.2 (2.4 > 2 × safety).
    let obstacles = vec![
        line(&[(-20.0, 6.0), (-8.0, 6.5), (-1.3, 6.0)]),
        circle(1.3, 6.0, 0.2),
        line(&[(1.5, 6.0), (20.0, 6.2)]),
    ];
    let s = common::scenario(v(0.0, 0.0), v(0.0, 12.0), obstacles);
    let p = reached_safely(&s);
    // Through the gap, not round the ends 20 Nm away.
    assert!(p.points.iter().all(|q| q.position.x.abs() < 5.0));
}

#[test]
fn the_ship_goes_round_a_breakwater() {
    // An L-shaped breakwater with the harbour (the goal) behind it, open to the west.
    let obstacles = vec![line(&[(-4.0, 6.0), (4.0, 6.0), (4.0, 12.0)])];
    let s = common::scenario(v(1.0, 0.0), v(1.0, 9.0), obstacles.clone());
    let p = reached_safely(&s);
    assert!(p.points.iter().any(|q| q.position.x < -4.0));
    // The guide's path is as short as round the western end at the safety distance.
    let g = Guide::new(&obstacles, 1.0).path(v(1.0, 0.0), v(1.0, 9.0));
    let len = g.length_nm().unwrap();
    let around = v(1.0, 0.0).distance(v(-4.0, 6.0)) + v(-4.0, 6.0).distance(v(1.0, 9.0));
    assert!(len > around && len < around + 2.0, "{len} vs {around}");
}

/// Land all round a dumbbell-shaped sea: the start in its southern basin, a channel
/// `width` wide, and the lagoon to the north.
fn dumbbell(width: f64) -> Obstacle {
    let hw = width / 2.0;
    Obstacle::Polygon(Polygon::with_holes(
        pts(&[(-20.0, -10.0), (20.0, -10.0), (20.0, 30.0), (-20.0, 30.0)]),
        vec![pts(&[
            (-8.0, -6.0),
            (8.0, -6.0),
            (8.0, 6.0),
            (hw, 6.0),
            (hw, 14.0),
            (6.0, 14.0),
            (6.0, 24.0),
            (-6.0, 24.0),
            (-6.0, 14.0),
            (-hw, 14.0),
            (-hw, 6.0),
            (-8.0, 6.0),
        ])],
    ))
}

#[test]
fn the_ship_enters_a_lagoon_through_its_channel() {
    let s = common::scenario(v(0.0, -3.0), v(2.0, 20.0), vec![dumbbell(3.0)]);
    let p = reached_safely(&s);
    assert!(
        p.points
            .iter()
            .filter(|q| (6.0..14.0).contains(&q.position.y))
            .all(|q| q.position.x.abs() <= 0.5 + 1e-9)
    );
    // With the channel narrower than twice the safety distance: a proof that it is closed.
    let s = common::scenario(v(0.0, -3.0), v(2.0, 20.0), vec![dumbbell(1.8)]);
    let p = plan(&s).unwrap();
    assert!(
        matches!(p.outcome, Outcome::Unreachable { .. }),
        "{:?}",
        p.outcome
    );
}

fn atoll() -> Obstacle {
    Obstacle::Polygon(Polygon::with_holes(
        pts(&[(-6.0, 4.0), (6.0, 4.0), (6.0, 16.0), (-6.0, 16.0)]),
        vec![pts(&[(-4.0, 6.0), (4.0, 6.0), (4.0, 14.0), (-4.0, 14.0)])],
    ))
}

#[test]
fn a_goal_in_a_closed_lagoon_is_unreachable_with_a_proof() {
    let obstacles = vec![atoll()];
    let (s, g) = (v(0.0, 0.0), v(0.0, 10.0));
    // The guide's separation test proves it at once.
    let guide = Guide::new(&obstacles, 1.0);
    let (path, stats) = guide.path_with_stats(s, g);
    assert!(!path.is_path());
    assert!(stats.separated, "{stats:?}");
    // ... and from inside the lagoon, the sea is as unreachable.
    let (path, stats) = guide.path_with_stats(g, s);
    assert!(!path.is_path() && stats.separated);
    // Within the lagoon a path exists, and it keeps the clearance from the lagoon's shore.
    match guide.path(v(-2.5, 7.5), v(2.5, 12.5)) {
        GuidePath::Path(p) => {
            for w in p.windows(2) {
                assert!(obstacles[0].segment_clearance_nm(w[0], w[1]) >= 1.0);
            }
        }
        other => panic!("{other:?}"),
    }
    let scenario = common::scenario(s, g, obstacles.clone());
    let p = plan(&scenario).unwrap();
    assert!(
        matches!(p.outcome, Outcome::Unreachable { .. }),
        "{:?}",
        p.outcome
    );
    // Start and goal in the lagoon: reached, without leaving it.
    let scenario = common::scenario(v(-2.0, 7.5), v(2.0, 12.5), obstacles);
    let p = reached_safely(&scenario);
    assert!(
        p.points
            .iter()
            .all(|q| q.position.x.abs() < 4.0 && (6.0..14.0).contains(&q.position.y))
    );
}

#[test]
fn a_ring_of_lines_closes_like_a_polygon() {
    // Four breakwaters whose gaps are narrower than twice the safety distance.
    let obstacles = vec![
        line(&[(-5.0, 5.0), (4.2, 5.0)]),
        line(&[(5.0, 4.0), (5.0, 15.0)]),
        line(&[(5.0, 15.0), (-4.2, 15.0)]),
        line(&[(-5.0, 15.8), (-5.0, 5.8)]),
    ];
    let (s, g) = (v(0.0, 0.0), v(0.0, 10.0));
    let p = Guide::new(&obstacles, 1.0).path(s, g);
    assert!(!p.is_path(), "{p:?}");
    // One gap widened to 2.4 Nm: the guide finds it and keeps the clearance.
    let mut open = obstacles.clone();
    open[0] = line(&[(-5.0, 5.0), (2.6, 5.0)]);
    match Guide::new(&open, 1.0).path(s, g) {
        GuidePath::Path(p) => {
            for w in p.windows(2) {
                for o in &open {
                    assert!(o.segment_clearance_nm(w[0], w[1]) >= 1.0);
                }
            }
        }
        other => panic!("{other:?}"),
    }
}

/// A round island of `n` vertices, radius 5 Nm with a ripple of ±0.05 Nm, about (0, 10).
fn rippled_island(n: usize) -> Obstacle {
    let ring = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 5.0 + 0.05 * (37.0 * a).sin();
            v(r * a.cos(), 10.0 + r * a.sin())
        })
        .collect();
    Obstacle::Polygon(Polygon::new(ring))
}

#[test]
fn following_the_guide_round_a_large_island_keeps_its_reference_within_one_percent() {
    // 4 000 edges: above the local_whole_edges of the defaults, so the start-to-goal guide
    // is searched on the coarse outline first (exactly safe, a little longer; the exact
    // graph of a 10⁶-vertex coast took 40 s). What is checked is what that may cost: the
    // route still safe and the reference within 1 % of the exact guide's, not the time.
    let island = rippled_island(4000);
    let mut s = common::scenario(v(0.0, 0.0), v(0.0, 20.0), vec![island]);
    s.planner.follow_guide = true;
    let p = reached_safely(&s);
    let reference = seafield::Planner::new(&s)
        .unwrap()
        .shortest_safe_path()
        .length_nm()
        .expect("a path round the island");
    let exact = Guide::new(&s.obstacles, s.planner.safety_distance_nm)
        .path(s.ship.position, s.goal.position)
        .length_nm()
        .expect("the exact guide's path");
    assert!(
        reference >= exact - 1e-9 && reference <= 1.01 * exact,
        "reference {reference} Nm against the exact guide's {exact} Nm"
    );
    let route = seafield::metrics::length_to_goal_nm(&p.points, s.goal.position);
    assert!(
        route >= exact - 1e-6,
        "route {route} Nm shorter than {exact} Nm"
    );
}
