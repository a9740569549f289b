//! Integration tests of the global guide against independent computations: brute-force
//! segment clearance for every returned path, and a conservative grid (flood fill and
//! Dijkstra) for reachability and for an upper bound on the shortest length.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::f64::consts::TAU;

use seafield::guide::{Guide, GuidePath, shortest_safe_path};
use seafield::{Circle, Obstacle, Polygon, Vec2};

fn circle(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle::Circle(Circle {
        center: Vec2::new(x, y),
        radius_nm: r,
    })
}

/// Seeded pseudo-random numbers in [0, 1) (xorshift).
fn rng(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// Smallest clearance of any segment of `path`, by brute force over all obstacles.
fn path_clearance(obstacles: &[Obstacle], path: &[Vec2]) -> f64 {
    path.windows(2)
        .flat_map(|w| {
            obstacles
                .iter()
                .map(move |o| o.segment_clearance_nm(w[0], w[1]))
        })
        .fold(f64::INFINITY, f64::min)
}

fn length(path: &[Vec2]) -> f64 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// A grid whose free cells have clearance >= c + h at their centre: two neighbouring free
/// centres (8-connected) are joined by a segment with clearance > c, so a grid path is a
/// safe path.
struct Grid {
    lo: Vec2,
    h: f64,
    nx: usize,
    ny: usize,
    free: Vec<bool>,
}

impl Grid {
    fn new(obstacles: &[Obstacle], lo: Vec2, hi: Vec2, h: f64, c: f64) -> Grid {
        let nx = ((hi.x - lo.x) / h) as usize;
        let ny = ((hi.y - lo.y) / h) as usize;
        let mut free = vec![true; nx * ny];
        // Each obstacle blocks the cells near it: those in its box grown by c + h.
        let grow = c + h;
        for o in obstacles {
            let (a, b) = o.bounds();
            let cell =
                |v: f64, lo: f64, n: usize| (((v - lo) / h).floor().max(0.0) as usize).min(n - 1);
            let (i0, i1) = (cell(a.x - grow, lo.x, nx), cell(b.x + grow, lo.x, nx));
            let (j0, j1) = (cell(a.y - grow, lo.y, ny), cell(b.y + grow, lo.y, ny));
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let k = j * nx + i;
                    if free[k] {
                        let p = Vec2::new(lo.x + (i as f64 + 0.5) * h, lo.y + (j as f64 + 0.5) * h);
                        free[k] = o.clearance_nm(p) >= grow;
                    }
                }
            }
        }
        Grid {
            lo,
            h,
            nx,
            ny,
            free,
        }
    }

    fn center(&self, k: usize) -> Vec2 {
        Vec2::new(
            self.lo.x + ((k % self.nx) as f64 + 0.5) * self.h,
            self.lo.y + ((k / self.nx) as f64 + 0.5) * self.h,
        )
    }

    /// Shortest 8-connected grid distances from cell `from` (infinite when unreachable).
    fn distances(&self, from: usize) -> Vec<f64> {
        let mut dist = vec![f64::INFINITY; self.free.len()];
        let mut heap = BinaryHeap::new();
        dist[from] = 0.0;
        heap.push(Reverse((0u64, from)));
        while let Some(Reverse((_, k))) = heap.pop() {
            let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
            for (di, dj) in [
                (-1, -1),
                (-1, 0),
                (-1, 1),
                (0, -1),
                (0, 1),
                (1, -1),
                (1, 0),
                (1, 1),
            ] {
                let (a, b) = (i + di, j + dj);
                if a < 0 || b < 0 || a >= self.nx as i64 || b >= self.ny as i64 {
                    continue;
                }
                let n = b as usize * self.nx + a as usize;
                if !self.free[n] {
                    continue;
                }
                let step = if di != 0 && dj != 0 {
                    self.h * std::f64::consts::SQRT_2
                } else {
                    self.h
                };
                let d = dist[k] + step;
                if d < dist[n] {
                    dist[n] = d;
                    heap.push(Reverse(((d * 1e9) as u64, n)));
                }
            }
        }
        dist
    }
}

/// Random free cells of `grid` (at least `min_apart` apart).
fn free_cells(grid: &Grid, seed: &mut u64, count: usize, min_apart: f64) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    let mut tries = 0;
    while out.len() < count && tries < 100_000 {
        tries += 1;
        let k = (rng(seed) * grid.free.len() as f64) as usize;
        if grid.free[k]
            && out
                .iter()
                .all(|&o| grid.center(o).distance(grid.center(k)) >= min_apart)
        {
            out.push(k);
        }
    }
    out
}

/// Checks the guide on every pair of `points` against the grid: a path must be safe and
/// no longer than the grid's path; "unreachable" must agree with the grid.
fn cross_check(obstacles: &[Obstacle], grid: &Grid, cells: &[usize], c: f64) -> (usize, usize) {
    let guide = Guide::new(obstacles, c);
    let (mut paths, mut unreachable) = (0, 0);
    for (a, &from) in cells.iter().enumerate() {
        let dist = grid.distances(from);
        for &to in &cells[a + 1..] {
            let (s, g) = (grid.center(from), grid.center(to));
            match guide.path(s, g) {
                GuidePath::Path(p) => {
                    paths += 1;
                    assert_eq!((p[0], p[p.len() - 1]), (s, g));
                    let cl = path_clearance(obstacles, &p);
                    assert!(cl >= c, "{s:?} -> {g:?}: path clearance {cl} < {c}");
                    let len = length(&p);
                    assert!(len >= s.distance(g) - 1e-9);
                    // A grid path is a safe path, so the shortest one is not longer (the
                    // guide's outline adds at most about 1 %).
                    assert!(
                        len <= dist[to] * 1.01 + 1e-6,
                        "{s:?} -> {g:?}: guide {len} > grid {}",
                        dist[to]
                    );
                }
                GuidePath::Unreachable { reason } => {
                    unreachable += 1;
                    assert!(
                        dist[to].is_infinite(),
                        "{s:?} -> {g:?}: guide says unreachable ({reason}) but the grid joins them ({})",
                        dist[to]
                    );
                }
            }
        }
    }
    (paths, unreachable)
}

#[test]
fn random_circle_fields_agree_with_a_grid() {
    // 300 circles in 30 × 30 Nm: dense enough to enclose some points, loose enough to join
    // most.
    let c = 0.5;
    let (mut paths, mut unreachable) = (0, 0);
    for seed in 1..=6u64 {
        let mut s = seed * 1_000_003;
        let obs: Vec<Obstacle> = (0..300)
            .map(|_| {
                circle(
                    rng(&mut s) * 30.0,
                    rng(&mut s) * 30.0,
                    0.2 + rng(&mut s) * 0.8,
                )
            })
            .collect();
        let grid = Grid::new(&obs, Vec2::new(-2.0, -2.0), Vec2::new(32.0, 32.0), 0.1, c);
        let cells = free_cells(&grid, &mut s, 6, 4.0);
        let (p, u) = cross_check(&obs, &grid, &cells, c);
        paths += p;
        unreachable += u;
    }
    assert!(
        paths > 20 && unreachable > 5,
        "paths {paths}, unreachable {unreachable}"
    );
}

/// A star-shaped (so simple), usually non-convex polygon.
fn star(center: Vec2, r: f64, n: usize, seed: &mut u64) -> Obstacle {
    let v = (0..n)
        .map(|i| {
            let a = i as f64 * TAU / n as f64;
            let rr = r * (0.35 + 0.65 * rng(seed));
            center + Vec2::new(a.cos(), a.sin()) * rr
        })
        .collect();
    Obstacle::Polygon(Polygon::new(v))
}

#[test]
fn random_polygons_and_circles_agree_with_a_grid() {
    let c = 0.4;
    let (mut paths, mut unreachable) = (0, 0);
    for seed in 1..=3u64 {
        let mut s = seed * 7_777_777;
        let mut obs = Vec::new();
        for k in 0..90 {
            let p = Vec2::new(rng(&mut s) * 30.0, rng(&mut s) * 30.0);
            if k % 3 == 0 {
                obs.push(star(
                    p,
                    1.0 + rng(&mut s) * 2.0,
                    5 + (rng(&mut s) * 10.0) as usize,
                    &mut s,
                ));
            } else {
                obs.push(circle(p.x, p.y, 0.2 + rng(&mut s) * 0.7));
            }
        }
        let grid = Grid::new(&obs, Vec2::new(-2.0, -2.0), Vec2::new(32.0, 32.0), 0.1, c);
        let cells = free_cells(&grid, &mut s, 6, 4.0);
        let (p, u) = cross_check(&obs, &grid, &cells, c);
        paths += p;
        unreachable += u;
    }
    assert!(paths > 10, "paths {paths}, unreachable {unreachable}");
}

#[test]
fn comb_shaped_coast_with_narrow_inlets() {
    // A coast with inlets of widths 0.7 (closed by c = 0.4) and 1.0 (open): goal in an inlet.
    let mut v = vec![Vec2::new(0.0, 0.0)];
    let mut x = 0.0;
    for w in [0.7, 1.0, 0.7, 1.0] {
        v.push(Vec2::new(x + 2.0, 0.0));
        v.push(Vec2::new(x + 2.0, -5.0));
        v.push(Vec2::new(x + 2.0 + w, -5.0));
        v.push(Vec2::new(x + 2.0 + w, 0.0));
        x += 2.0 + w;
    }
    v.push(Vec2::new(x + 2.0, 0.0));
    v.push(Vec2::new(x + 2.0, -10.0));
    v.push(Vec2::new(0.0, -10.0));
    let obs = vec![Obstacle::Polygon(Polygon::new(v))];
    let c = 0.4;
    let start = Vec2::new(1.0, 3.0);
    // Inside the first (0.7 wide) inlet: unreachable.
    let closed = Vec2::new(2.35, -4.0);
    // With c = 0.3 (2c = 0.6 < 0.7) it is open.
    let p = shortest_safe_path(&obs, start, closed, 0.3);
    assert!(path_clearance(&obs, p.points().unwrap_or_else(|| panic!("{p:?}"))) >= 0.3);
    match shortest_safe_path(&obs, start, closed, c) {
        GuidePath::Unreachable { .. } => {}
        GuidePath::Path(p) => panic!("went into a 0.7 Nm inlet with clearance 0.4: {p:?}"),
    }
    // Inside the second (1.0 wide) inlet: reachable.
    let open = Vec2::new(2.0 + 0.7 + 2.0 + 0.5, -4.0);
    let p = shortest_safe_path(&obs, start, open, c);
    let pts = p.points().unwrap_or_else(|| panic!("{p:?}"));
    assert!(path_clearance(&obs, pts) >= c);
}

#[test]
fn ring_of_a_thousand_circles() {
    let c = 1.0;
    let n = 1000;
    let obs: Vec<Obstacle> = (0..n)
        .map(|i| {
            let a = i as f64 * TAU / n as f64;
            circle(100.0 * a.cos(), 100.0 * a.sin(), 0.3)
        })
        .collect();
    let guide = Guide::new(&obs, c);
    let (out, inside) = (Vec2::new(-130.0, 5.0), Vec2::new(3.0, 2.0));
    let (p, stats) = guide.path_with_stats(out, inside);
    assert!(!p.is_path());
    assert!(stats.separated && stats.expansions == 0, "{stats:?}");
    // Outside to outside around the ring.
    let p = guide.path(out, Vec2::new(130.0, -5.0));
    let pts = p.points().unwrap_or_else(|| panic!("{p:?}"));
    assert!(path_clearance(&obs, pts) >= c);
    let len = length(pts);
    // Roughly half the circumference of the inflated ring plus the approaches.
    assert!(
        len > 100.0 * std::f64::consts::PI && len < 1.1 * (101.3 * std::f64::consts::PI + 60.0),
        "{len}"
    );
    // Inside to inside.
    let p = guide.path(inside, Vec2::new(-50.0, 40.0));
    assert!(p.is_path());
}

#[test]
fn replanning_from_positions_on_the_safety_boundary() {
    // The planner re-plans from where the ship stalled, which can be right at the safety
    // distance: every start on a fine ring at clearance c (plus a hair) must work.
    let c = 1.0;
    let obs = vec![
        circle(0.0, 0.0, 2.0),
        circle(5.0, 1.0, 1.0),
        Obstacle::Polygon(Polygon::new(vec![
            Vec2::new(-4.0, 4.0),
            Vec2::new(-1.0, 4.0),
            Vec2::new(-1.0, 7.0),
            Vec2::new(-2.5, 5.0),
            Vec2::new(-4.0, 7.0),
        ])),
    ];
    let guide = Guide::new(&obs, c);
    let goal = Vec2::new(0.0, 12.0);
    let mut seed = 3u64;
    for k in 0..200 {
        let a = k as f64 * TAU / 200.0 + rng(&mut seed) * 0.01;
        let start = Vec2::new(a.cos(), a.sin()) * (3.0 + c + 1e-9 + rng(&mut seed) * 1e-3);
        if obs.iter().any(|o| o.clearance_nm(start) < c) {
            continue;
        }
        let (p, stats) = guide.path_with_stats(start, goal);
        let pts = p
            .points()
            .unwrap_or_else(|| panic!("start {start:?}: {p:?}"));
        assert!(path_clearance(&obs, pts) >= c, "start {start:?}");
        assert!(
            stats.straight || stats.level == Some(0),
            "start {start:?}: {stats:?}"
        );
    }
}

/// Brute-force shortest path avoiding the interiors of regular `m`-gons about each circle
/// (radius `rho` = vertex radius), by a full visibility graph and Dijkstra.
fn polygon_world_shortest(circles: &[(Vec2, f64)], m: usize, s: Vec2, g: Vec2) -> f64 {
    let polys: Vec<Vec<Vec2>> = circles
        .iter()
        .map(|&(c, rho)| {
            (0..m)
                .map(|k| {
                    c + Vec2::new(
                        (k as f64 * TAU / m as f64).cos(),
                        (k as f64 * TAU / m as f64).sin(),
                    ) * rho
                })
                .collect()
        })
        .collect();
    let mut pts = vec![s, g];
    for p in &polys {
        pts.extend(p.iter().copied());
    }
    // Segment a-b enters the interior of convex CCW polygon `p` (Cyrus–Beck clipping).
    let enters = |a: Vec2, b: Vec2, p: &[Vec2], center: Vec2, rho: f64| {
        let ab = b - a;
        let t = ((center - a).dot(ab) / ab.norm_2().max(1e-300)).clamp(0.0, 1.0);
        if (a + ab * t).distance(center) >= rho {
            return false;
        }
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for k in 0..p.len() {
            let (u, v) = (p[k], p[(k + 1) % p.len()]);
            let e = v - u;
            // Inside: cross(e, x - u) > 0.
            let num = e.cross(a - u);
            let den = e.cross(ab);
            if den == 0.0 {
                if num <= 1e-12 {
                    return false;
                }
            } else {
                let t = -num / den;
                if den > 0.0 {
                    t0 = t0.max(t)
                } else {
                    t1 = t1.min(t)
                }
            }
        }
        t1 - t0 > 1e-9
    };
    let n = pts.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    for _ in 0..n {
        let Some(u) = (0..n)
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
        else {
            break;
        };
        done[u] = true;
        if u == 1 {
            break;
        }
        for v in 0..n {
            if done[v] || v == u {
                continue;
            }
            let d = dist[u] + pts[u].distance(pts[v]);
            if d < dist[v]
                && !polys
                    .iter()
                    .zip(circles)
                    .any(|(p, &(c, rho))| enters(pts[u], pts[v], p, c, rho))
            {
                dist[v] = d;
            }
        }
    }
    dist[1]
}

#[test]
fn circle_fields_match_brute_force_visibility_graphs() {
    // Inscribed 32-gons are inside the inflated circles (a lower bound on the shortest
    // length), circumscribed ones contain them (an upper bound); the guide lies between.
    let c = 0.5;
    let m = 32;
    let mut checked = 0;
    for seed in 1..=12u64 {
        let mut s = seed * 48_271;
        let circles: Vec<(Vec2, f64)> = (0..10)
            .map(|_| {
                (
                    Vec2::new(rng(&mut s) * 16.0, rng(&mut s) * 16.0),
                    0.2 + rng(&mut s),
                )
            })
            .collect();
        let obs: Vec<Obstacle> = circles.iter().map(|&(p, r)| circle(p.x, p.y, r)).collect();
        let (start, goal) = (
            Vec2::new(-1.5, rng(&mut s) * 16.0),
            Vec2::new(17.5, rng(&mut s) * 16.0),
        );
        if obs
            .iter()
            .any(|o| o.clearance_nm(start) < c || o.clearance_nm(goal) < c)
        {
            continue;
        }
        let inner: Vec<(Vec2, f64)> = circles
            .iter()
            .map(|&(p, r)| (p, (r + c) * (1.0 - 1e-9)))
            .collect();
        let outer: Vec<(Vec2, f64)> = circles
            .iter()
            .map(|&(p, r)| {
                (
                    p,
                    (r + c) * (1.0 + 1e-9) / (std::f64::consts::PI / m as f64).cos(),
                )
            })
            .collect();
        let lower = polygon_world_shortest(&inner, m, start, goal);
        let upper = polygon_world_shortest(&outer, m, start, goal);
        match shortest_safe_path(&obs, start, goal, c) {
            GuidePath::Path(p) => {
                assert!(path_clearance(&obs, &p) >= c);
                let len = length(&p);
                assert!(
                    len >= lower - 1e-9,
                    "seed {seed}: guide {len} < lower bound {lower}"
                );
                assert!(
                    len <= upper * 1.01,
                    "seed {seed}: guide {len} > upper bound {upper}"
                );
                checked += 1;
            }
            GuidePath::Unreachable { reason } => {
                // A path around the circumscribed polygons is a safe path.
                assert!(
                    upper.is_infinite(),
                    "seed {seed}: {reason}, but a safe path of {upper} exists"
                )
            }
        }
    }
    assert!(checked >= 6, "{checked}");
}

/// Many more random fields (circles and polygons, several clearances): run with
/// `cargo test --release -p seafield --test guide -- --ignored`.
#[test]
#[ignore = "slow stress test; run in release"]
fn stress_random_fields_agree_with_a_grid() {
    let (mut paths, mut unreachable) = (0, 0);
    for seed in 1..=200u64 {
        let mut s = seed * 2_654_435_761;
        let c = [0.3, 0.5, 1.0][(seed % 3) as usize];
        let side = 20.0 + rng(&mut s) * 20.0;
        let n = (side * side * (0.15 + rng(&mut s) * 0.35) / (1.0 + c)) as usize;
        let mut obs = Vec::new();
        for k in 0..n {
            let p = Vec2::new(rng(&mut s) * side, rng(&mut s) * side);
            if seed % 2 == 0 && k % 4 == 0 {
                obs.push(star(
                    p,
                    0.5 + rng(&mut s) * 2.5,
                    3 + (rng(&mut s) * 12.0) as usize,
                    &mut s,
                ));
            } else {
                obs.push(circle(p.x, p.y, rng(&mut s) * 1.2));
            }
        }
        let grid = Grid::new(
            &obs,
            Vec2::new(-2.0, -2.0),
            Vec2::new(side + 2.0, side + 2.0),
            0.1,
            c,
        );
        let cells = free_cells(&grid, &mut s, 5, 3.0);
        let (p, u) = cross_check(&obs, &grid, &cells, c);
        paths += p;
        unreachable += u;
    }
    println!("paths {paths}, unreachable {unreachable}");
}

/// `CircleField` seeds whose obstacles lie dead on the straight track (centres on the line
/// through start and goal, within rounding), which the separation test, with rounded cross
/// products, claimed to be enclosed.
const ON_TRACK_SEEDS: [u64; 10] = [
    14915911161672399116,
    4923270084832548438,
    11848789707788836170,
    5714186856534029326,
    5818935556554305296,
    12407914350990318149,
    3440886946190437306,
    13334086948361812053,
    3881964435971773917,
    1867872395487916378,
];

#[test]
fn circle_fields_with_obstacles_dead_on_the_track_are_not_claimed_separated() {
    use seafield::generate::{Category, Feasibility, generate};
    for seed in ON_TRACK_SEEDS {
        let g = generate(Category::CircleField, seed);
        assert_eq!(g.feasibility, Feasibility::Feasible);
        let s = &g.scenario;
        let (start, goal) = (s.ship.position, s.goal.position);
        for c in [1.0, 0.998, 0.99, 0.95] {
            let (p, stats) = Guide::new(&s.obstacles, c).path_with_stats(start, goal);
            assert!(!stats.separated, "seed {seed}, c {c}: {p:?}");
            let pts = p
                .points()
                .unwrap_or_else(|| panic!("seed {seed}, c {c}: {p:?}"));
            assert_eq!((pts[0], pts[pts.len() - 1]), (start, goal));
            let cl = path_clearance(&s.obstacles, pts);
            assert!(cl >= c, "seed {seed}, c {c}: clearance {cl}");
            // The one-shot function agrees.
            assert!(shortest_safe_path(&s.obstacles, start, goal, c).is_path());
        }
    }
}

/// Checks the guide against a generated scenario's ground truth (proven by a conservative
/// grid): a path only for a feasible scenario, and then safe by brute force; unreachable
/// only for an infeasible one, and then proven by the separation test.
fn agrees_with_ground_truth(g: &seafield::generate::Generated) -> Result<(), String> {
    use seafield::generate::Feasibility;
    let s = &g.scenario;
    let c = s.planner.safety_distance_nm;
    let (p, stats) = Guide::new(&s.obstacles, c).path_with_stats(s.ship.position, s.goal.position);
    let what = format!("{:?} #{} ({:?})", g.category, g.seed, g.feasibility);
    match (&p, g.feasibility) {
        (GuidePath::Path(pts), Feasibility::Feasible) => {
            let cl = path_clearance(&s.obstacles, pts);
            if cl < c
                || pts.first() != Some(&s.ship.position)
                || pts.last() != Some(&s.goal.position)
            {
                return Err(format!("{what}: bad path, clearance {cl} < {c}: {pts:?}"));
            }
        }
        (GuidePath::Unreachable { .. }, Feasibility::Infeasible) => {
            if !stats.separated {
                return Err(format!(
                    "{what}: unreachable, but not proven by separation: {p:?}"
                ));
            }
        }
        _ => return Err(format!("{what}: the guide says {p:?} ({stats:?})")),
    }
    Ok(())
}

#[test]
fn generated_scenarios_agree_with_their_ground_truth() {
    use seafield::generate::generate_mixed;
    // 400 of the mixed sequence (80 of each category), which includes five of the
    // on-track circle fields above; the stress test below runs many more.
    let failures: Vec<String> = (0..400)
        .filter_map(|i| agrees_with_ground_truth(&generate_mixed(i, 1)).err())
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `cargo test --release -p seafield --test guide -- --ignored`.
#[test]
#[ignore = "slow stress test; run in release"]
fn stress_generated_scenarios_agree_with_their_ground_truth() {
    use seafield::generate::generate_mixed;
    let mut failures = Vec::new();
    for base in 1..=4 {
        for i in 0..5000 {
            if let Err(e) = agrees_with_ground_truth(&generate_mixed(i, base)) {
                failures.push(e);
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
