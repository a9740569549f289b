//! Routes that do not chatter (issue 9): generated scenarios whose routes once alternated
//! their course from side to side, planned again: no chattering step, and total turning
//! near the shortest safe path's.

use seafield::Planner;
use seafield::generate::{Category, generate};
use seafield::metrics::{chattering_steps, polyline_turning_deg, total_turning_deg};

/// Plans the generated scenario; returns (chattering steps, route turning, shortest safe
/// path's turning), degrees.
fn turning_of(category: Category, seed: u64) -> (usize, f64, f64) {
    let g = generate(category, seed);
    let planner = Planner::new(&g.scenario).expect("valid");
    let mut plan = planner.plan();
    assert!(plan.outcome.is_reached(), "{:?}", plan.outcome);
    planner.fill_guide(&mut plan);
    let reference = polyline_turning_deg(plan.guide.as_deref().expect("a guide"));
    (
        chattering_steps(&plan.points),
        total_turning_deg(&plan.points),
        reference,
    )
}

#[test]
fn a_ship_swung_between_a_v_trap_and_its_islets_follows_the_guide_through() {
    // A turn-limited ship (64°/min) that the field swung from side to side beside a V trap:
    // 4 chattering steps and 1 004° of turning against the shortest path's 74°. Now the
    // second swing hands over to the guide: none, and 102°.
    let (chatter, turning, reference) = turning_of(Category::VTrap, 239_675_982_102_982_066);
    assert_eq!(chatter, 0);
    assert!((70.0..80.0).contains(&reference), "{reference}");
    assert!(turning <= 1.5 * reference, "{turning} against {reference}");
}

#[test]
fn a_turn_limited_ship_in_a_circle_field_does_not_wobble() {
    // 2 chattering steps and 321° of turning (the shortest path's: 99°); now none, and
    // 166°.
    let (chatter, turning, reference) =
        turning_of(Category::CircleField, 13_411_870_204_678_794_183);
    assert_eq!(chatter, 0);
    assert!((90.0..110.0).contains(&reference), "{reference}");
    assert!(turning <= 1.8 * reference, "{turning} against {reference}");
}
