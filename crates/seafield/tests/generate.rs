//! Generated scenarios: valid, repeatable, and with the feasibility the grid proves; the
//! grid itself on hand-built passages just wider and just narrower than twice the safety
//! distance; the witnessed categories' routes, re-checked by brute force with `geo`.

use seafield::generate::{
    Category, ENDPOINT_MARGIN_NM, Feasibility, Generated, WitnessFault, check_witness,
    feasibility_by_grid, generate, generate_all_mixed, generate_mixed, generation_cell_nm,
};
use seafield::units::{distance_nm, turn_deg, unit_to_course_deg};
use seafield::{Circle, Obstacle, PlannerConfig, Polygon, Scenario, Vec2};

mod common;
use common::{geo_clearance, scenario};

const SEEDS: u64 = 30;

fn opposite(f: Feasibility) -> Feasibility {
    match f {
        Feasibility::Feasible => Feasibility::Infeasible,
        Feasibility::Infeasible => Feasibility::Feasible,
    }
}

#[test]
fn every_category_validates_repeats_and_is_proven() {
    for category in Category::GRID_PROVEN {
        for seed in 0..SEEDS {
            let g = generate(category, seed);
            let s = &g.scenario;
            let what = format!("{category} #{seed}");
            assert_eq!(g.category, category);
            assert_eq!(g.seed, seed);
            assert_eq!(g.feasibility, category.feasibility(), "{what}");
            assert_eq!(s.validate(), Ok(()), "{what}");
            assert_eq!(generate(category, seed), g, "{what} is not repeatable");
            assert_eq!(s.name.as_deref(), Some(what.as_str()));

            // Start and goal keep the safety distance plus the margin.
            let need = s.planner.safety_distance_nm + ENDPOINT_MARGIN_NM;
            for p in [s.ship.position, s.goal.position] {
                for o in &s.obstacles {
                    assert!(
                        o.clearance_nm(p) >= need,
                        "{what}: {p:?} is {} Nm from {o:?}",
                        o.clearance_nm(p)
                    );
                }
            }

            // Ship, goal and settings as specified.
            let track = s.goal.position - s.ship.position;
            assert!(
                (10.0 - 1e-9..=25.0 + 1e-9).contains(&track.norm()),
                "{what}: {} Nm",
                track.norm()
            );
            assert!((8.0..=16.0).contains(&s.ship.speed_kn), "{what}");
            assert!(
                turn_deg(unit_to_course_deg(track), s.ship.course_deg).abs() <= 60.0 + 1e-9,
                "{what}"
            );
            if let Some(r) = s.ship.max_turn_rate_deg_per_min {
                assert!((30.0..=90.0).contains(&r), "{what}: turn rate {r}");
            }
            assert_eq!(s.goal.radius_nm, 0.2);
            assert_eq!(s.planner, PlannerConfig::default());
            assert!(s.vessels.is_empty());
            assert!(!s.obstacles.is_empty(), "{what}");

            assert_eq!(
                feasibility_by_grid(s, generation_cell_nm(s)),
                Some(category.feasibility()),
                "{what}"
            );
        }
    }
}

/// Both answers are proofs, so a finer grid may be undecided but can never contradict.
#[test]
fn a_finer_grid_never_contradicts() {
    let mut decided = 0;
    let mut total = 0;
    for category in Category::GRID_PROVEN {
        for seed in 0..SEEDS {
            let g = generate(category, seed);
            let fine = feasibility_by_grid(&g.scenario, 0.05);
            assert_ne!(fine, Some(opposite(g.feasibility)), "{category} #{seed}");
            total += 1;
            if fine == Some(g.feasibility) {
                decided += 1;
            }
        }
    }
    // A finer grid is only more precise for these shapes.
    assert_eq!(decided, total);
}

#[test]
fn enclosed_goals_are_infeasible() {
    for seed in 0..SEEDS {
        let g = generate(Category::Enclosed, seed);
        assert_eq!(g.feasibility, Feasibility::Infeasible);
        assert_eq!(
            feasibility_by_grid(&g.scenario, 0.1),
            Some(Feasibility::Infeasible),
            "enclosed #{seed}"
        );
    }
}

#[test]
fn mixed_sequences_cycle_the_categories_and_repeat() {
    for index in 0..20 {
        let g = generate_mixed(index, 7);
        assert_eq!(g.category, Category::GRID_PROVEN[(index % 5) as usize]);
        assert_eq!(generate(g.category, g.seed), g);
        assert_eq!(generate_mixed(index, 7), g);
        let a = generate_all_mixed(index, 7);
        assert_eq!(a.category, Category::ALL[(index % 10) as usize]);
        assert_eq!(generate(a.category, a.seed), a);
        // The same seeds: the two sequences agree on the grid-proven categories.
        assert_eq!(a.seed, g.seed);
        if index % 10 < 5 {
            assert_eq!(a, g);
        }
    }
    assert_ne!(generate_mixed(0, 7).seed, generate_mixed(5, 7).seed);
    assert_ne!(generate_mixed(0, 7).seed, generate_mixed(0, 8).seed);
}

#[test]
fn the_generated_mix_varies() {
    let mut turn_limited = 0;
    let mut polygons = 0;
    let mut chains = 0;
    let mut n = 0;
    for category in [Category::UTrap, Category::VTrap, Category::Channel] {
        for seed in 0..SEEDS {
            let s = generate(category, seed).scenario;
            n += 1;
            turn_limited += usize::from(s.ship.max_turn_rate_deg_per_min.is_some());
            if s.obstacles
                .iter()
                .any(|o| matches!(o, Obstacle::Polygon(_)))
            {
                polygons += 1;
            } else {
                chains += 1;
            }
        }
    }
    assert!(
        turn_limited * 10 >= n && turn_limited * 10 <= n * 5,
        "{turn_limited} of {n} turn-limited"
    );
    assert!(
        polygons >= n / 4 && chains >= n / 8,
        "{polygons} polygon and {chains} circle-chain scenarios"
    );
    for seed in 0..SEEDS {
        let k = generate(Category::CircleField, seed)
            .scenario
            .obstacles
            .len();
        assert!((5..=40).contains(&k), "circle-field #{seed}: {k} circles");
    }
}

fn turn(p: Vec2, deg: f64) -> Vec2 {
    let (s, c) = deg.to_radians().sin_cos();
    Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
}

/// A square harbour (10 Nm outside, 6 Nm inside) around the goal at the origin, one polygon
/// with a slot `gap` wide through its southern wall, the whole turned by `deg`; the start is
/// 12 Nm south (turned too). The slot is the only way in.
fn harbour(gap: f64, deg: f64) -> Scenario {
    let g = gap / 2.0;
    let ring = [
        (g, -5.0),
        (5.0, -5.0),
        (5.0, 5.0),
        (-5.0, 5.0),
        (-5.0, -5.0),
        (-g, -5.0),
        (-g, -3.0),
        (-3.0, -3.0),
        (-3.0, 3.0),
        (3.0, 3.0),
        (3.0, -3.0),
        (g, -3.0),
    ];
    let poly = Polygon::new(
        ring.iter()
            .map(|&(x, y)| turn(Vec2::new(x, y), deg))
            .collect(),
    );
    scenario(
        turn(Vec2::new(0.0, -12.0), deg),
        Vec2::ZERO,
        vec![Obstacle::Polygon(poly)],
    )
}

/// The same harbour made of circles of radius 0.5 along the ring, 0.6 Nm apart, except
/// across the gap, where the two nearest circles are `gap` apart (surface to surface).
fn circle_harbour(gap: f64) -> Scenario {
    let mut obstacles = Vec::new();
    let r = 0.5;
    let circle = |x: f64, y: f64| {
        Obstacle::Circle(Circle {
            center: Vec2::new(x, y),
            radius_nm: r,
        })
    };
    let mut k = 0.0;
    while k <= 8.0 {
        let t = -4.0 + k;
        obstacles.push(circle(t, 4.0));
        obstacles.push(circle(-4.0, t));
        obstacles.push(circle(4.0, t));
        k += 0.6;
    }
    // The southern side, from each corner towards the gap.
    let edge = gap / 2.0 + r;
    let mut x = edge;
    while x <= 4.0 {
        obstacles.push(circle(x, -4.0));
        obstacles.push(circle(-x, -4.0));
        x += 0.6;
    }
    obstacles.push(circle(4.0, -4.0));
    obstacles.push(circle(-4.0, -4.0));
    scenario(Vec2::new(0.0, -12.0), Vec2::ZERO, obstacles)
}

#[test]
fn a_gap_just_wider_than_twice_the_safety_distance_is_feasible() {
    let wide = 2.0 * PlannerConfig::default().safety_distance_nm + 0.3;
    let s = harbour(wide, 0.0);
    assert_eq!(s.validate(), Ok(()));
    assert_eq!(feasibility_by_grid(&s, 0.1), Some(Feasibility::Feasible));
    assert_eq!(feasibility_by_grid(&s, 0.05), Some(Feasibility::Feasible));
    assert_eq!(
        feasibility_by_grid(&harbour(wide, 33.0), 0.05),
        Some(Feasibility::Feasible)
    );
    let c = circle_harbour(wide);
    assert_eq!(c.validate(), Ok(()));
    assert_eq!(feasibility_by_grid(&c, 0.05), Some(Feasibility::Feasible));
}

#[test]
fn a_gap_just_narrower_than_twice_the_safety_distance_is_infeasible() {
    let narrow = 2.0 * PlannerConfig::default().safety_distance_nm - 0.3;
    let s = harbour(narrow, 0.0);
    assert_eq!(s.validate(), Ok(()));
    assert_eq!(feasibility_by_grid(&s, 0.1), Some(Feasibility::Infeasible));
    assert_eq!(feasibility_by_grid(&s, 0.05), Some(Feasibility::Infeasible));
    assert_eq!(
        feasibility_by_grid(&harbour(narrow, 33.0), 0.05),
        Some(Feasibility::Infeasible)
    );
    let c = circle_harbour(narrow);
    assert_eq!(c.validate(), Ok(()));
    assert_eq!(feasibility_by_grid(&c, 0.05), Some(Feasibility::Infeasible));
}

#[test]
fn a_gap_of_exactly_twice_the_safety_distance_is_undecided() {
    // The one safe line through the slot is thinner than any cell: neither proof holds.
    let s = harbour(2.0 * PlannerConfig::default().safety_distance_nm, 0.0);
    assert_eq!(feasibility_by_grid(&s, 0.1), None);
}

/// Coarse grids are undecided more often but never wrong: a slot a hair wider than twice
/// the safety distance is never called infeasible, one a hair narrower never feasible.
#[test]
fn coarse_grids_are_never_wrong() {
    let two_s = 2.0 * PlannerConfig::default().safety_distance_nm;
    for cell in [0.1, 0.17, 0.3, 0.5] {
        for deg in [0.0, 10.0, 45.0, 71.0] {
            let wide = feasibility_by_grid(&harbour(two_s + 0.05, deg), cell);
            assert_ne!(wide, Some(Feasibility::Infeasible), "cell {cell}, {deg}°");
            let narrow = feasibility_by_grid(&harbour(two_s - 0.05, deg), cell);
            assert_ne!(narrow, Some(Feasibility::Feasible), "cell {cell}, {deg}°");
        }
    }
}

#[test]
fn going_around_a_long_wall_is_feasible() {
    // A 40 Nm wall across the track with no gap: the only way is round an end, near the
    // edge of the grid's box.
    let wall = Polygon::new(vec![
        Vec2::new(-20.0, 5.0),
        Vec2::new(20.0, 5.0),
        Vec2::new(20.0, 6.0),
        Vec2::new(-20.0, 6.0),
    ]);
    let s = scenario(
        Vec2::ZERO,
        Vec2::new(0.0, 12.0),
        vec![Obstacle::Polygon(wall)],
    );
    assert_eq!(feasibility_by_grid(&s, 0.1), Some(Feasibility::Feasible));
}

#[test]
fn an_endpoint_inside_the_safety_distance_is_infeasible() {
    let s = scenario(
        Vec2::ZERO,
        Vec2::new(0.0, 12.0),
        vec![Obstacle::Circle(Circle {
            center: Vec2::new(0.0, 12.5),
            radius_nm: 0.2,
        })],
    );
    assert_eq!(feasibility_by_grid(&s, 0.1), Some(Feasibility::Infeasible));
    assert_eq!(feasibility_by_grid(&s, -1.0), None);
}

// ---------------------------------------------------------------------------------------
// Witnessed categories.

const WITNESS_SEEDS: u64 = 20;

/// The step, the largest turn per step (if limited) and the tightest turn's radius.
fn ship_limits(s: &Scenario) -> (f64, Option<f64>, Option<f64>) {
    let step = distance_nm(s.ship.speed_kn, s.planner.time_step_s);
    let turn = s
        .ship
        .max_turn_rate_deg_per_min
        .map(|r| r * s.planner.time_step_s / 60.0);
    let radius = turn.map(|t| step / (2.0 * (t.to_radians() / 2.0).sin()));
    (step, turn, radius)
}

/// Smallest clearance of every segment of `route`, by `geo`, over every obstacle that a
/// bounding-box test does not rule out.
fn brute_route_clearance(s: &Scenario, route: &[Vec2]) -> f64 {
    let reach = s.planner.safety_distance_nm * 2.0;
    let mut best = f64::INFINITY;
    for w in route.windows(2) {
        let lo = Vec2::new(w[0].x.min(w[1].x) - reach, w[0].y.min(w[1].y) - reach);
        let hi = Vec2::new(w[0].x.max(w[1].x) + reach, w[0].y.max(w[1].y) + reach);
        for o in &s.obstacles {
            let (ol, oh) = o.bounds();
            if ol.x > hi.x || ol.y > hi.y || oh.x < lo.x || oh.y < lo.y {
                continue;
            }
            best = best.min(geo_clearance(o, w[0], w[1]));
        }
    }
    best
}

fn witnessed(category: Category) -> Vec<Generated> {
    (0..WITNESS_SEEDS)
        .map(|seed| generate(category, seed))
        .collect()
}

/// Every witnessed scenario validates, repeats, and its witness passes the proof and an
/// independent brute-force re-check: steps of V·dt, turns within the limit from the
/// initial course, every segment at least the safety distance from every obstacle.
#[test]
fn witnessed_scenarios_validate_repeat_and_their_witness_holds() {
    for category in Category::WITNESSED {
        for g in witnessed(category) {
            let s = &g.scenario;
            let what = format!("{category} #{}", g.seed);
            assert_eq!(g.feasibility, Feasibility::Feasible, "{what}");
            assert_eq!(s.validate(), Ok(()), "{what}");
            assert_eq!(s.name.as_deref(), Some(what.as_str()));
            assert!(s.vessels.is_empty());
            assert_eq!(generate(category, g.seed), g, "{what} is not repeatable");
            let route = g.witness.as_deref().expect("a witness");
            assert_eq!(check_witness(s, route), Ok(()), "{what}");

            let (step, turn, _) = ship_limits(s);
            assert_eq!(route[0], s.ship.position, "{what}");
            assert!(
                route.last().unwrap().distance(s.goal.position) <= s.goal.radius_nm,
                "{what}"
            );
            let mut course = s.ship.course_deg;
            for w in route.windows(2) {
                let d = w[1] - w[0];
                assert!((d.norm() - step).abs() <= 1e-9 * step, "{what}");
                let c = unit_to_course_deg(d);
                if let Some(t) = turn {
                    assert!(turn_deg(course, c).abs() <= t, "{what}: {course} to {c}");
                }
                course = c;
            }
            let safety = s.planner.safety_distance_nm;
            let clear = brute_route_clearance(s, route);
            // geo's own rounding may put a start exactly on the boundary an ulp below.
            assert!(
                clear >= safety * (1.0 - 1e-12),
                "{what}: {clear} < {safety}"
            );
        }
    }
}

/// The proof is not a formality: a witness moved, stretched or turned too sharply fails.
#[test]
fn a_broken_witness_fails_the_proof() {
    let g = generate(Category::BendChannel, 3);
    let route = g.witness.clone().unwrap();
    let s = &g.scenario;
    assert_eq!(check_witness(s, &route), Ok(()));
    let mut moved = route.clone();
    moved[0].x += 1e-9;
    assert!(matches!(
        check_witness(s, &moved),
        Err(WitnessFault::StartsOffShip { .. })
    ));
    let mut tight = s.clone();
    tight.ship.max_turn_rate_deg_per_min = Some(s.ship.max_turn_rate_deg_per_min.unwrap() / 10.0);
    assert!(matches!(
        check_witness(&tight, &route),
        Err(WitnessFault::TurnTooSharp { turn_deg, max_deg, .. }) if turn_deg.abs() > max_deg
    ));
    let mut far = s.clone();
    far.ship.speed_kn *= 1.01;
    assert!(matches!(
        check_witness(&far, &route),
        Err(WitnessFault::StepLength { step: 0, length_nm, expected_nm }) if length_nm < expected_nm
    ));
    let mut wide = s.clone();
    // Wider than the channel is (its free width is at most 4 Nm).
    wide.planner.safety_distance_nm *= 3.1;
    wide.planner.detection_range_nm *= 3.1;
    assert!(matches!(
        check_witness(&wide, &route),
        Err(WitnessFault::StartTooClose { .. } | WitnessFault::TooClose { .. })
    ));
    assert!(matches!(
        check_witness(s, &route[..route.len() / 2]),
        Err(WitnessFault::EndsOffGoal { .. })
    ));
    assert_eq!(check_witness(s, &[]), Err(WitnessFault::Empty));
}

/// The gap: the point of the witness nearest the obstacles is on the gap's bisector, and
/// the free width there is 2·safety + ε, ε from 1e-7·safety to 0.5 Nm.
#[test]
fn offset_gaps_are_barely_wider_than_twice_the_safety_distance() {
    let mut thin = 0;
    let mut limited = 0;
    for g in witnessed(Category::OffsetGap) {
        let s = &g.scenario;
        let safety = s.planner.safety_distance_nm;
        assert_eq!(safety, 1.0);
        let route = g.witness.as_deref().unwrap();
        let nearest = |p: Vec2| {
            let mut c: Vec<f64> = s.obstacles.iter().map(|o| o.clearance_nm(p)).collect();
            c.sort_by(f64::total_cmp);
            (c[0], c[1])
        };
        let at = *route
            .iter()
            .min_by(|a, b| nearest(**a).0.total_cmp(&nearest(**b).0))
            .unwrap();
        let (c1, c2) = nearest(at);
        let width = c1 + c2;
        let what = format!("offset-gap #{}: {c1} + {c2}", g.seed);
        assert!(c1 >= safety && c1 <= safety + 0.25 + 1e-9, "{what}");
        assert!(width >= 2.0 * safety * (1.0 + 1e-7) - 1e-12, "{what}");
        assert!(width <= 2.0 * safety + 0.5 + 1e-9, "{what}");
        thin += usize::from(width < 2.0 * safety + 1e-3);
        limited += usize::from(s.ship.max_turn_rate_deg_per_min.is_some());
        let track = s.goal.position - s.ship.position;
        assert!(
            (10.0 - 1e-9..=25.0 + 1e-9).contains(&track.norm()),
            "{what}"
        );
    }
    assert!(thin >= 3, "{thin} gaps within 1e-3 Nm of 2·safety");
    assert!((1..=10).contains(&limited), "{limited} turn-limited");
}

/// Bend channels and bays are for turn-limited ships with a tightest turn of 0.3–1.5 Nm;
/// the channel turns the route by 30–120°, and the end of the bay is too narrow to turn in.
#[test]
fn bends_and_bays_are_for_turn_limited_ships() {
    for g in witnessed(Category::BendChannel) {
        let (_, _, radius) = ship_limits(&g.scenario);
        let r = radius.expect("turn-limited");
        assert!(
            (0.3 - 1e-9..=1.5 + 1e-9).contains(&r),
            "bend-channel #{}: R {r}",
            g.seed
        );
        let route = g.witness.as_deref().unwrap();
        let n = route.len();
        let first = unit_to_course_deg(route[1] - route[0]);
        let last = unit_to_course_deg(route[n - 1] - route[n - 2]);
        let bend = turn_deg(first, last).abs();
        assert!(
            (29.0..=121.0).contains(&bend),
            "bend-channel #{}: {bend}°",
            g.seed
        );
        assert!(turn_deg(g.scenario.ship.course_deg, first).abs() < 1e-6);
    }
    for g in witnessed(Category::Bay) {
        let s = &g.scenario;
        let (_, _, radius) = ship_limits(s);
        let r = radius.expect("turn-limited");
        assert!(
            (0.3 - 1e-9..=1.5 + 1e-9).contains(&r),
            "bay #{}: R {r}",
            g.seed
        );
        // In the last few steps the ship is within R (less the safety distance) of a wall:
        // half the free width is less than R.
        let route = g.witness.as_deref().unwrap();
        for p in &route[route.len() - 5..] {
            let c = s
                .obstacles
                .iter()
                .map(|o| o.clearance_nm(*p))
                .fold(f64::INFINITY, f64::min);
            assert!(c < s.planner.safety_distance_nm + r, "bay #{}: {c}", g.seed);
        }
    }
}

/// Boundary starts: the start's clearance is the safety distance to the last bit, or
/// 1e-10–1e-6 Nm (times the scale) beyond it; half the ships turn-limited; some at a
/// millionth of the scale, with the step still about a twelfth of the safety distance.
#[test]
fn boundary_starts_are_on_the_safety_boundary() {
    let (mut exact, mut beyond, mut limited, mut micro) = (0, 0, 0, 0);
    for seed in 0..40 {
        let g = generate(Category::BoundaryStart, seed);
        let s = &g.scenario;
        let safety = s.planner.safety_distance_nm;
        let scale = safety;
        let c = s
            .obstacles
            .iter()
            .map(|o| o.clearance_nm(s.ship.position))
            .fold(f64::INFINITY, f64::min);
        let what = format!("boundary-start #{seed}: {c} vs {safety}");
        if c == safety {
            exact += 1;
        } else {
            let excess = (c - safety) / scale;
            assert!(
                (1e-10 * (1.0 - 1e-3)..=1e-6 * (1.0 + 1e-3)).contains(&excess),
                "{what}"
            );
            beyond += 1;
        }
        limited += usize::from(s.ship.max_turn_rate_deg_per_min.is_some());
        if safety < 1.0 {
            assert_eq!(safety, 1e-6, "{what}");
            micro += 1;
        }
        let (step, _, _) = ship_limits(s);
        assert!(
            (safety / 16.0..=safety / 7.0).contains(&step),
            "{what}: step {step}"
        );
        assert_eq!(s.planner.detection_range_nm, 1.5 * safety);
    }
    assert!(exact >= 8 && beyond >= 8, "{exact} exact, {beyond} beyond");
    assert!((8..=32).contains(&limited), "{limited} of 40 turn-limited");
    assert!(micro >= 2, "{micro} micro-scale");
}

/// Dense fields: 1 000–1 500 circles, a safety distance of 0.1–0.15 Nm, the detection range
/// 1.5 times it, a step of 1/12 to 1/2 of it, a track of 20–40 Nm that the circles block.
#[test]
fn dense_fields_are_dense() {
    for seed in 0..5 {
        let g = generate(Category::DenseField, seed);
        let s = &g.scenario;
        let what = format!("dense-field #{seed}");
        let safety = s.planner.safety_distance_nm;
        assert!(
            (1000..=1500).contains(&s.obstacles.len()),
            "{what}: {}",
            s.obstacles.len()
        );
        assert!((0.1..=0.15).contains(&safety), "{what}");
        assert!(
            (s.planner.detection_range_nm - 1.5 * safety).abs() < 1e-12,
            "{what}"
        );
        let (step, turn, _) = ship_limits(s);
        assert!(
            (safety / 12.0 - 1e-12..=safety / 2.0 + 1e-12).contains(&step),
            "{what}"
        );
        assert_eq!(turn, None);
        let track = s.goal.position - s.ship.position;
        assert!(
            (20.0 - 1e-9..=40.0 + 1e-9).contains(&track.norm()),
            "{what}"
        );
        let straight = brute_route_clearance(s, &[s.ship.position, s.goal.position]);
        assert!(straight < safety, "{what}: the straight track is open");
    }
}
