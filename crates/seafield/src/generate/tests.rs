use super::classic::{draw, fallback};
use super::grid::Grid;
use super::shapes::Layout;
use super::*;

#[test]
fn rng_is_repeatable_and_in_range() {
    let (mut a, mut b) = (Rng::new(42), Rng::new(42));
    for _ in 0..1000 {
        let x = a.range(3.0, 8.0);
        assert_eq!(x, b.range(3.0, 8.0));
        assert!((3.0..8.0).contains(&x));
        let k = a.int(5, 40);
        assert_eq!(k, b.int(5, 40));
        assert!((5..=40).contains(&k));
    }
    assert_ne!(mix(&[1, 2]), mix(&[2, 1]));
}

#[test]
fn names_round_trip() {
    for c in Category::ALL {
        assert_eq!(Category::from_name(c.name()), Some(c));
        assert_eq!(c.to_string(), c.name());
    }
    assert_eq!(Category::from_name("nonsense"), None);
}

/// The rasterized clearance is exact below the band and not below it elsewhere.
#[test]
fn grid_clearance_matches_brute_force() {
    for (k, category) in Category::GRID_PROVEN.into_iter().enumerate() {
        let g = generate(category, 1000 + k as u64);
        let cell = 0.25;
        let grid = Grid::build(&g.scenario, cell).unwrap();
        let band = g.scenario.planner.safety_distance_nm + cell;
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let p = grid.centre(i, j);
                let brute = g
                    .scenario
                    .obstacles
                    .iter()
                    .map(|o| o.clearance_nm(p))
                    .fold(f64::INFINITY, f64::min);
                let got = grid.clearance[j * grid.nx + i];
                if brute < band {
                    assert_eq!(got, brute, "{category} cell ({i}, {j}) at {p:?}");
                } else {
                    assert!(
                        got >= band,
                        "{category} cell ({i}, {j}) at {p:?}: {got} vs {brute}"
                    );
                }
            }
        }
    }
}

#[test]
fn fallbacks_are_proven() {
    for category in Category::GRID_PROVEN {
        for seed in 0..4 {
            let mut rng = Rng::new(seed);
            let s = realize(&mut rng, fallback(category), "fallback").unwrap();
            assert_eq!(
                feasibility_by_grid(&s, generation_cell_nm(&s)),
                Some(category.feasibility()),
                "{category}"
            );
        }
    }
}

#[test]
fn every_draw_shape_is_a_valid_polygon_or_circle() {
    // Draws that fail are redrawn; make sure most succeed, so generation stays fast.
    for category in Category::GRID_PROVEN {
        let mut ok = 0;
        for seed in 0..40 {
            let mut rng = Rng::new(mix(&[seed, category.index(), 0]));
            if draw(category, &mut rng)
                .and_then(|l| realize(&mut rng, l, "x"))
                .is_some()
            {
                ok += 1;
            }
        }
        assert!(ok >= 30, "{category}: only {ok} of 40 draws valid");
    }
}

/// The conservative grid's path, checked segment by segment with the obstacles' own
/// segment clearance: it keeps the safety distance everywhere.
#[test]
fn conservative_paths_are_safe() {
    for category in Category::GRID_PROVEN {
        for seed in 0..3 {
            let s = generate(category, seed).scenario;
            let cell = generation_cell_nm(&s);
            let grid = Grid::build(&s, cell).unwrap();
            let safety = s.planner.safety_distance_nm;
            let (from, to) = (grid.cell_of(s.ship.position), grid.cell_of(s.goal.position));
            let d1 = s.goal.radius_nm;
            let arrives = |k: usize| {
                k == to || grid.centre_of(k).distance(s.goal.position) <= d1 - 0.75 * cell
            };
            let Some(chain) = grid.search(safety + 0.75 * cell, from, to, false, arrives) else {
                assert_eq!(category, Category::Enclosed);
                continue;
            };
            let mut path = vec![s.ship.position];
            path.extend(chain.iter().map(|&k| grid.centre_of(k)));
            let last = *path.last().unwrap();
            if *chain.last().unwrap() == to {
                path.push(s.goal.position);
            } else {
                assert!(
                    last.distance(s.goal.position) < d1,
                    "{category} #{seed}: ends outside the goal's disc"
                );
            }
            for w in path.windows(2) {
                for o in &s.obstacles {
                    let c = o.segment_clearance_nm(w[0], w[1]);
                    assert!(
                        c > safety,
                        "{category} #{seed}: {:?}-{:?} is {c} Nm from {o:?}",
                        w[0],
                        w[1]
                    );
                }
            }
        }
    }
}

/// A 12 Nm scenario with no obstacles.
fn empty_scenario() -> crate::model::Scenario {
    let mut rng = Rng::new(3);
    realize(
        &mut rng,
        Layout {
            length: 12.0,
            obstacles: vec![],
        },
        "empty",
    )
    .unwrap()
}

#[test]
fn an_empty_scenario_is_feasible() {
    let s = empty_scenario();
    assert_eq!(feasibility_by_grid(&s, 0.1), Some(Feasibility::Feasible));
    assert_eq!(feasibility_by_grid(&s, 0.0), None);
    assert_eq!(feasibility_by_grid(&s, f64::NAN), None);
}

/// The fallback of the witnessed categories: the fixed seed's draws pass.
#[test]
fn witnessed_fallbacks_pass() {
    for category in Category::WITNESSED {
        let w = witnessed_draw(category, FALLBACK_SEED, "fallback").expect("a draw passes");
        assert_eq!(check_witness(&w.scenario, &w.route), Ok(()), "{category}");
    }
}

/// A goal within the safety distance of a circle is reached at a point of its disc that
/// keeps it, as the planner reaches it; a disc wholly within the distance is not.
#[test]
fn a_goal_near_an_obstacle_is_feasible_when_its_disc_holds_a_safe_point() {
    let mut s = empty_scenario();
    let safety = s.planner.safety_distance_nm;
    // The goal is 0.6·s from the circle: the points of its disc more than 0.4·s from it,
    // away from the circle, keep s.
    let g = s.goal.position;
    s.obstacles
        .push(circle(g + Vec2::new(1.6 * safety, 0.0), safety));
    s.goal.radius_nm = 0.8 * safety;
    assert_eq!(
        feasibility_by_grid(&s, 0.05 * safety),
        Some(Feasibility::Feasible)
    );
    let plan = crate::plan(&s).unwrap();
    assert!(plan.outcome.is_reached(), "{:?}", plan.outcome);
    s.goal.radius_nm = 0.35 * safety;
    assert_eq!(
        feasibility_by_grid(&s, 0.05 * safety),
        Some(Feasibility::Infeasible)
    );
}
