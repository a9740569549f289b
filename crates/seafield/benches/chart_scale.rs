//! Charts at scale: synthetic coasts of 10 to 10⁶ vertices (one fractal-ish island, or
//! many small islands). `cargo bench -p seafield --bench chart_scale`.
//!
//! - `load/*`: validation and the obstacle index (`Planner::new`), of polygons never
//!   validated before.
//! - `route/*`: the same, plus a route planned past the coast.
//! - `step/*`: 50 steps sailed 1.5 Nm off the coast, against the same 50 steps in open sea.

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use seafield::index::ObstacleIndex;
use seafield::{Goal, Obstacle, Planner, PlannerConfig, Polygon, Scenario, Ship, Vec2};

/// A star-shaped island of `n` vertices about `c`, mean radius `r`: the radius is a sum of
/// sines of doubling frequencies with amplitudes falling as 1/f (a Weierstrass-like,
/// fractal-ish coast), so the ring is simple whatever `n`.
fn fractal_island(c: Vec2, r: f64, n: usize, seed: u64) -> Vec<Vec2> {
    let mut phases = Vec::new();
    let mut f = 2.0_f64;
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    while f < n as f64 / 4.0 {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        phases.push((f, (s >> 11) as f64 / (1u64 << 53) as f64 * TAU));
        f *= 2.0;
    }
    (0..n)
        .map(|k| {
            let t = TAU * k as f64 / n as f64;
            let wobble: f64 = phases.iter().map(|&(f, p)| (f * t + p).sin() / f).sum();
            c + Vec2::new(t.cos(), t.sin()) * (r * (1.0 + 0.3 * wobble))
        })
        .collect()
}

/// A chart of `vertices` vertices: one island (radius 30 Nm, centre (0, 40)), or islands
/// of 100 vertices on a grid north of the start.
fn chart(vertices: usize, many: bool) -> Vec<Obstacle> {
    if !many || vertices < 1000 {
        return vec![Obstacle::Polygon(Polygon::new(fractal_island(
            Vec2::new(0.0, 40.0),
            30.0,
            vertices.max(3),
            1,
        )))];
    }
    let count = vertices / 100;
    let side = (count as f64).sqrt().ceil() as usize;
    (0..count)
        .map(|k| {
            let (i, j) = (k % side, k / side);
            let c = Vec2::new(
                (i as f64 - side as f64 / 2.0) * 6.0 + 3.0,
                10.0 + j as f64 * 6.0,
            );
            Obstacle::Polygon(Polygon::new(fractal_island(c, 1.5, 100, k as u64)))
        })
        .collect()
}

fn scenario(obstacles: Vec<Obstacle>, start: Vec2, course: f64, goal: Vec2) -> Scenario {
    Scenario {
        name: None,
        ship: Ship {
            position: start,
            course_deg: course,
            speed_kn: 12.0,
            max_turn_rate_deg_per_min: None,
        },
        goal: Goal {
            position: goal,
            radius_nm: 0.2,
        },
        obstacles,
        vessels: vec![],
        colregs: Default::default(),
        planner: PlannerConfig::default(),
    }
}

/// `s` with its polygons made again from their vertices, so that nothing computed of them
/// (their crossing searches) is carried over.
fn fresh(s: &Scenario) -> Scenario {
    let mut s = s.clone();
    for o in &mut s.obstacles {
        if let Obstacle::Polygon(p) = o {
            *p = Polygon::new(p.vertices().to_vec());
        }
    }
    s
}

/// The point of the island's coast nearest due south of its centre, and `off` Nm south
/// of it (through the index: a scan of a million-vertex ring per probe would make the
/// set-up cost minutes).
fn off_the_coast(obstacles: &[Obstacle], off: f64) -> Vec2 {
    let index = ObstacleIndex::new(obstacles);
    let mut y = 40.0;
    while index.containing(Vec2::new(0.0, y)).is_some() {
        y -= 0.01;
    }
    let mut p = Vec2::new(0.0, y);
    while index.nearest(p).is_some_and(|n| n.clearance_nm < off) {
        p.y -= 0.01;
    }
    p
}

fn bench(c: &mut Criterion) {
    let sizes = [10usize, 1_000, 100_000, 1_000_000];
    let mut load = c.benchmark_group("load");
    load.sample_size(10);
    for &n in &sizes {
        for many in [false, true] {
            if many && n < 1000 {
                continue;
            }
            let s = scenario(
                chart(n, many),
                Vec2::new(0.0, -40.0),
                0.0,
                Vec2::new(0.0, 140.0),
            );
            let name = if many { "islands" } else { "island" };
            // A fresh copy of the polygons each time: a polygon remembers its crossing
            // search, and a load is the first one.
            load.bench_with_input(BenchmarkId::new(name, n), &s, |b, s| {
                b.iter_batched(
                    || fresh(s),
                    |s| {
                        black_box(Planner::new(&s).unwrap());
                        s
                    },
                    BatchSize::PerIteration,
                )
            });
        }
    }
    load.finish();

    let mut route = c.benchmark_group("route");
    route.sample_size(10);
    for &n in &sizes {
        // From 5 Nm south of the island's coast to 5 Nm north of it: round the island.
        let obstacles = chart(n, false);
        let start = off_the_coast(&obstacles, 5.0);
        let s = scenario(
            obstacles,
            start,
            0.0,
            Vec2::new(0.0, 40.0 + 30.0 * 1.3 + 5.0),
        );
        route.bench_with_input(BenchmarkId::new("round the island", n), &s, |b, s| {
            b.iter(|| {
                let p = Planner::new(s).unwrap().plan();
                assert!(p.outcome.is_reached(), "{:?}", p.outcome);
                black_box(p)
            })
        });
    }
    route.finish();

    let mut step = c.benchmark_group("step");
    for &n in &sizes {
        // 1.5 Nm off the coast, sailing east along it (the goal far to the east, so the
        // field keeps the ship beside the coast for the first steps).
        let obstacles = chart(n, false);
        let start = off_the_coast(&obstacles, 1.5);
        let near = scenario(obstacles, start, 90.0, start + Vec2::new(60.0, 0.0));
        let planner = Planner::new(&near).unwrap();
        step.bench_function(BenchmarkId::new("50 steps near the coast", n), |b| {
            b.iter(|| black_box(planner.steps().take(51).count()))
        });
        // The same chart, the ship 40 Nm off it.
        let far = start - Vec2::new(0.0, 40.0);
        let open = scenario(
            near.obstacles.clone(),
            far,
            90.0,
            far + Vec2::new(60.0, 0.0),
        );
        let planner = Planner::new(&open).unwrap();
        step.bench_function(BenchmarkId::new("50 steps in open sea", n), |b| {
            b.iter(|| black_box(planner.steps().take(51).count()))
        });
    }
    step.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
