//! Completeness on generated scenarios with an independent ground truth
//! (`seafield::generate`, proven by a grid flood fill, not by the planner or its guide):
//! every feasible scenario is reached with the safety distance kept on every segment
//! (checked with `geo`), and no enclosed goal is ever reported reached.

mod common;

use common::route_clearance;
use seafield::generate::{Category, Feasibility, generate};
use seafield::{Outcome, Planner, UnreachableReason};

/// Seeds per category; a debug build plans each in milliseconds.
const SEEDS: u64 = 80;

fn check_feasible(category: Category) {
    check_seeds(category, 0..SEEDS);
}

fn check_seeds(category: Category, seeds: impl IntoIterator<Item = u64>) {
    check_seeds_with(category, seeds, |_| {});
}

/// [`check_seeds`] on the generated scenarios as `change` leaves them (a change that keeps
/// them feasible).
fn check_seeds_with(
    category: Category,
    seeds: impl IntoIterator<Item = u64>,
    change: impl Fn(&mut seafield::Scenario),
) {
    let mut failures = Vec::new();
    for seed in seeds {
        let mut g = generate(category, seed);
        assert_eq!(g.feasibility, Feasibility::Feasible);
        change(&mut g.scenario);
        let s = &g.scenario;
        let plan = Planner::new(s)
            .expect("generated scenarios validate")
            .plan();
        if !plan.outcome.is_reached() {
            failures.push(format!("seed {seed}: {:?}", plan.outcome));
            continue;
        }
        let end = plan.points.last().unwrap().position;
        assert!(
            end.distance(s.goal.position) <= s.goal.radius_nm + 1e-9,
            "seed {seed}"
        );
        let c = route_clearance(&plan.points, &s.obstacles);
        assert!(
            c >= s.planner.safety_distance_nm - 1e-9,
            "{} seed {seed}: clearance {c} below the safety distance",
            category.name()
        );
    }
    assert!(
        failures.is_empty(),
        "{}: not reached: {failures:#?}",
        category.name()
    );
}

/// Scenarios `seafield bench` once found stuck, each for a cause of its own (fixed since):
/// a micro-scale field (safety 1e-6 Nm) whose repulsion saturated at an absolute cap, and
/// a guide turning at a gap's neck, which the mid-line's entry (or exit) then doubled back
/// to, a loop a turn-limited ship had no room for; gaps in a dense field with no room for
/// an entry or an exit on one side, or on both; bays whose goal a very turn-limited ship
/// could not line up for; gaps 2e-4 Nm wider than twice the safety distance, whose
/// mid-line the calming of a turn at the entry left by 2e-3 Nm (the last three); a winding
/// gap of a dense field that only a search stepping along the guide's path gets through;
/// one whose guide hugged two obstacles 1e-3 Nm over the safety distance round a corner
/// that a step's chord cuts by more (the guide now keeps half a step more first); a bay
/// whose final approach had room at 6.35 band widths from the goal where the doubling of
/// its length tried 4 (no room) and 8 (behind the ship); a thin gap whose neck a ship
/// without a turn limit stalled at when a sharp turn there could be replaced by one the
/// other way (the last offset gap).
#[test]
fn scenarios_once_found_stuck_are_reached_safely() {
    check_seeds(
        Category::BoundaryStart,
        [10163350771913263225, 10330347636466102191],
    );
    check_seeds(
        Category::DenseField,
        [
            1204,
            1397,
            2175,
            5518,
            9322,
            8308640240107695323,
            4537825798560678645,
        ],
    );
    check_seeds(Category::Bay, [5124, 6659, 6708, 8334, 7435395080037568599]);
    check_seeds(
        Category::OffsetGap,
        [
            16186665224540095697,
            8793134244422449812,
            9227898385117312003,
            377145241850936338,
            2491091302646354534,
            4436692133298902349,
            5864913338003368164,
        ],
    );
}

/// Gaps 3e-7 Nm wider than twice the safety distance, at a 5 s step (a sixth of the
/// generator's): the mid-line's entries were tried at a few steps from the neck only, where
/// the guide's path still hugs the obstacles and no leg reaches them clear, and the ship
/// stalled at the neck (9 of 400). A ship without a turn limit; the time step's change
/// keeps the witness's proof, which is for any step of a ship without one.
#[test]
fn thin_gaps_are_passed_at_a_small_time_step() {
    check_seeds_with(
        Category::OffsetGap,
        [42, 126, 129, 183, 256, 273, 282, 355, 380],
        |s| {
            s.planner.time_step_s = 5.0;
            s.planner.max_steps = 200_000;
        },
    );
}

/// `s` with every length (and time) multiplied by `k`, and the repulsion by k⁴ so that
/// the field keeps its shape (attraction grows as k, Khatib's repulsion falls as k⁻³).
fn scaled(s: &seafield::Scenario, k: f64) -> seafield::Scenario {
    use seafield::obstacle::{Circle, Obstacle, Polygon, Polyline};
    let mut t = s.clone();
    t.ship.position = s.ship.position * k;
    t.ship.max_turn_rate_deg_per_min = s.ship.max_turn_rate_deg_per_min.map(|r| r / k);
    t.goal.position = s.goal.position * k;
    t.goal.radius_nm = s.goal.radius_nm * k;
    t.planner.detection_range_nm *= k;
    t.planner.safety_distance_nm *= k;
    t.planner.time_step_s *= k;
    t.planner.repulsion *= k.powi(4);
    let ring = |v: &[seafield::Vec2]| v.iter().map(|&p| p * k).collect::<Vec<_>>();
    t.obstacles = s
        .obstacles
        .iter()
        .map(|o| match o {
            Obstacle::Circle(c) => Obstacle::Circle(Circle {
                center: c.center * k,
                radius_nm: c.radius_nm * k,
            }),
            Obstacle::Polygon(p) => Obstacle::Polygon(Polygon::with_holes(
                ring(p.vertices()),
                p.holes().iter().map(|h| ring(h.vertices())).collect(),
            )),
            Obstacle::Line(l) => {
                Obstacle::Line(Polyline::new(l.points().iter().map(|&p| p * k).collect()))
            }
        })
        .collect();
    t
}

/// A micro-scale scenario (safety distance 1e-6 Nm) is planned as its full-size image
/// is: nothing in the planner is a fixed distance that the small one would find huge or
/// the large one tiny. Both are reached safely, by routes of about the same length (their
/// starts lie on the safety boundary, where a rounding error may change the first
/// steps); the first seed's routes are the same step for step, a millionth the size.
#[test]
fn a_micro_scale_scenario_is_planned_as_its_full_size_image() {
    for (seed, same_steps) in [(1582, true), (10163350771913263225, false)] {
        let micro = generate(Category::BoundaryStart, seed).scenario;
        assert!(micro.planner.safety_distance_nm < 1e-5);
        let k = 1.0 / micro.planner.safety_distance_nm;
        let big = scaled(&micro, k);
        let a = Planner::new(&micro).unwrap().plan();
        let b = Planner::new(&big).unwrap().plan();
        for (s, p) in [(&micro, &a), (&big, &b)] {
            assert!(p.outcome.is_reached(), "seed {seed}: {:?}", p.outcome);
            let c = route_clearance(&p.points, &s.obstacles);
            let safety = s.planner.safety_distance_nm;
            assert!(
                c >= safety * (1.0 - 1e-9),
                "seed {seed}: {c} below {safety}"
            );
        }
        let len = |p: &seafield::Plan| {
            p.points
                .windows(2)
                .map(|w| w[0].position.distance(w[1].position))
                .sum::<f64>()
        };
        let ratio = len(&a) * k / len(&b);
        assert!(
            (0.8..1.25).contains(&ratio),
            "seed {seed}: length ratio {ratio}"
        );
        if same_steps {
            assert_eq!(a.points.len(), b.points.len(), "seed {seed}");
            for (p, q) in a.points.iter().zip(&b.points) {
                let (p, q) = (p.position * k, q.position);
                assert!(p.distance(q) < 1e-6, "seed {seed}: {p:?} against {q:?}");
            }
        }
    }
}

#[test]
fn circle_fields_are_reached_safely() {
    check_feasible(Category::CircleField);
}

#[test]
fn u_traps_are_escaped_and_reached_safely() {
    check_feasible(Category::UTrap);
}

#[test]
fn v_traps_are_escaped_and_reached_safely() {
    check_feasible(Category::VTrap);
}

#[test]
fn channels_are_passed_and_reached_safely() {
    check_feasible(Category::Channel);
}

#[test]
fn enclosed_goals_are_reported_unreachable_never_reached() {
    for seed in 0..SEEDS {
        let g = generate(Category::Enclosed, seed);
        assert_eq!(g.feasibility, Feasibility::Infeasible);
        let plan = seafield::plan(&g.scenario).unwrap();
        // The proof is the guide's: a closed barrier, or no gap wide enough.
        assert!(
            matches!(
                plan.outcome,
                Outcome::Unreachable {
                    reason: UnreachableReason::Separated { .. } | UnreachableReason::NoGap { .. }
                }
            ),
            "enclosed seed {seed}: {:?}",
            plan.outcome
        );
        // Whatever was sailed before the proof kept the safety distance too.
        let c = route_clearance(&plan.points, &g.scenario.obstacles);
        assert!(
            c >= g.scenario.planner.safety_distance_nm - 1e-9,
            "seed {seed}: {c}"
        );
    }
}

/// The reference length a reached plan fills in from the obstacles near the ellipse its
/// route bounds is the one the guide over every obstacle gives (the oracle here).
#[test]
fn the_corridor_reference_length_is_the_whole_guides() {
    let mut checked = 0;
    for (category, seeds) in [(Category::CircleField, 0..12), (Category::DenseField, 0..4)] {
        for seed in seeds {
            let g = generate(category, seed);
            let planner = Planner::new(&g.scenario).expect("generated scenarios validate");
            let mut plan = planner.plan();
            if !plan.outcome.is_reached() || plan.guide.is_some() {
                continue;
            }
            planner.fill_guide(&mut plan);
            let corridor: f64 = plan.guide_length_nm().expect("filled");
            let whole = planner
                .shortest_safe_path()
                .length_nm()
                .expect("a reached goal is reachable");
            assert!(
                (corridor - whole).abs() <= 1e-9 * whole,
                "{category:?} #{seed}: corridor {corridor} Nm, whole guide {whole} Nm"
            );
            checked += 1;
        }
    }
    assert!(checked >= 8, "only {checked} plans filled their guide");
}

/// The reference of a plan that reached is no longer than its route: the route is a safe
/// path, so the shortest is at most as long. Generated scenarios where it was 1.2 to 2.7
/// times longer: a start on an obstacle's safety boundary, inside the guide's outline
/// there, from which the search found only the way round another obstacle (boundary
/// starts); a gap the coarsest graph's corners closed, where a finer one passes (the
/// offset gap); one that no graph of the guide passes, where the route stands for it.
#[test]
fn the_reference_is_no_longer_than_a_route_that_reached() {
    let cases = [
        (Category::BoundaryStart, 3656797839487059846),
        (Category::BoundaryStart, 10083454875132762757),
        (Category::BoundaryStart, 3040283014769588364),
        (Category::OffsetGap, 184802176842946496),
        // A gap within the finest graph's tolerance of twice the safety distance: the route
        // itself is the shortest safe path known (the guide's way round was 6 times longer).
        (Category::OffsetGap, 10694585903119360152),
    ];
    for (category, seed) in cases {
        let g = generate(category, seed);
        let s = &g.scenario;
        let planner = Planner::new(s).expect("generated scenarios validate");
        let mut plan = planner.plan();
        assert!(plan.outcome.is_reached(), "{} #{seed}", category.name());
        planner.fill_guide(&mut plan);
        let reference = seafield::geometry::polyline_length_nm(plan.guide.as_deref().unwrap());
        let route = seafield::metrics::length_to_goal_nm(&plan.points, s.goal.position);
        assert!(
            reference <= route + 1e-9,
            "{} #{seed}: reference {reference} Nm, route {route} Nm",
            category.name()
        );
        let c = route_clearance(
            &plan
                .guide
                .unwrap()
                .iter()
                .map(|&position| seafield::TrajectoryPoint {
                    t_s: 0.0,
                    position,
                    course_deg: 0.0,
                })
                .collect::<Vec<_>>(),
            &s.obstacles,
        );
        assert!(
            c >= s.planner.safety_distance_nm - 1e-9,
            "{} #{seed}: the reference comes within {c} Nm",
            category.name()
        );
    }
}
