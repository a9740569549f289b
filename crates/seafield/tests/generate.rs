//! Generated scenarios: valid, repeatable, and with the feasibility the grid proves; the
//! grid itself on hand-built passages just wider and just narrower than twice the safety
//! distance.

use seafield::generate::{
    Category, ENDPOINT_MARGIN_NM, Feasibility, feasibility_by_grid, generate, generate_mixed,
    generation_cell_nm,
};
use seafield::units::{turn_deg, unit_to_course_deg};
use seafield::{Circle, Goal, Obstacle, PlannerConfig, Polygon, Scenario, Ship, Vec2};

const SEEDS: u64 = 30;

fn opposite(f: Feasibility) -> Feasibility {
    match f {
        Feasibility::Feasible => Feasibility::Infeasible,
        Feasibility::Infeasible => Feasibility::Feasible,
    }
}

#[test]
fn every_category_validates_repeats_and_is_proven() {
    for category in Category::ALL {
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
    for category in Category::ALL {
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
    for index in 0..10 {
        let g = generate_mixed(index, 7);
        assert_eq!(g.category, Category::ALL[(index % 5) as usize]);
        assert_eq!(generate(g.category, g.seed), g);
        assert_eq!(generate_mixed(index, 7), g);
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

fn scenario(start: Vec2, goal: Vec2, obstacles: Vec<Obstacle>) -> Scenario {
    Scenario {
        name: None,
        ship: Ship {
            position: start,
            course_deg: 0.0,
            speed_kn: 10.0,
            max_turn_rate_deg_per_min: None,
        },
        goal: Goal {
            position: goal,
            radius_nm: 0.2,
        },
        obstacles,
        vessels: vec![],
        planner: PlannerConfig::default(),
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
