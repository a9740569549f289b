//! Routes that do not chatter (issue 9): generated scenarios whose routes once alternated
//! their course from side to side, planned again: no chattering step, and total turning
//! near the shortest safe path's.

use seafield::Planner;
use seafield::generate::{Category, generate};
use seafield::geometry::polyline_length_nm;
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

#[test]
fn a_manoeuvre_in_a_bend_passes_amidships_between_its_turns() {
    // A turn-limited ship (34°/min) whose manoeuvre search held hard turns one way and
    // then the other with no step between: 7 chattering steps and 621° of turning. Now
    // every reversal of the search's scripts takes a straight step first: none, and 247°.
    let (chatter, turning, reference) =
        turning_of(Category::BendChannel, 7_580_608_680_796_878_140);
    assert_eq!(chatter, 0);
    assert!((20.0..40.0).contains(&reference), "{reference}");
    assert!(turning < 300.0, "{turning}");
}

#[test]
fn a_manoeuvre_beside_a_v_trap_does_not_zigzag() {
    // The manoeuvre search's zigzag beside a V trap: 13 chattering steps and 3 030° of
    // turning (the shortest path's: 100°); now none, and 280°.
    let (chatter, turning, reference) = turning_of(Category::VTrap, 13_723_026_602_742_584_326);
    assert_eq!(chatter, 0);
    assert!((90.0..110.0).contains(&reference), "{reference}");
    assert!(turning < 3.0 * reference, "{turning} against {reference}");
}

#[test]
fn a_sharp_turn_at_a_corner_of_the_guide_is_not_turned_back_at_once() {
    // A ship without a turn limit in a dense field turned 73° at a corner of the guide
    // into a place where straight on was blocked, and had to turn 50° back: one
    // chattering step. The look-ahead takes the turn that leaves a straight step.
    let (chatter, _, _) = turning_of(Category::DenseField, 17_409_897_750_488_655_038);
    assert_eq!(chatter, 0);
}

#[test]
fn a_withdrawal_to_the_first_pending_point_remembers_the_turn_into_it() {
    // After a withdrawal to the earliest point still pending, the turn into that point
    // was taken as 0 (the point before it was handed out), so a turn of 83° into it was
    // reversed by 85° at once. Now the course handed out before it is kept.
    let (chatter, _, _) = turning_of(Category::DenseField, 16_131_993_832_862_154_598);
    assert_eq!(chatter, 0);
}

#[test]
fn a_turn_limited_ship_on_a_guide_makes_the_turns_of_a_bend_in_full() {
    // A ship of 14°/min in a bend channel: the look-ahead, cutting the guide's turns to
    // leave a straight step after them, missed the bend three times and the plan ended
    // stuck. On a guide followed from the start, or out of a second stall near the same
    // place, a turn-limited ship makes its turns in full.
    let (chatter, _, _) = turning_of(Category::BendChannel, 2_007_193_962_141_557_834);
    assert_eq!(chatter, 0);
}

#[test]
fn a_turn_limited_ship_takes_a_bays_final_approach_from_within_landing_range() {
    // Four bays of seed 1 (turn limits 11.7 to 22.4°/min) that the field brought to the
    // mouth at an angle: the admissible courses there (straight on to the goal, there is
    // no room to turn) narrowed to one edge and then the other, one chattering step each,
    // and 69 to 443° of turning. Now within landing range of the final approach's entry
    // the ship lands on it: none, and 11 to 31°.
    for (seed, most) in [
        (14_566_615_765_970_480_614, 20.0),
        (7_070_276_404_848_540_517, 25.0),
        (16_884_728_041_266_831_877, 15.0),
        (16_960_259_921_314_502_407, 35.0),
    ] {
        let (chatter, turning, _) = turning_of(Category::Bay, seed);
        assert_eq!(chatter, 0, "seed {seed}");
        assert!(turning <= most, "seed {seed}: {turning}°");
    }
}

#[test]
fn a_turn_limited_ship_joining_a_local_guide_out_of_a_stall_does_not_turn_back_at_once() {
    // Five routes of `bench --random 10000 --seed 1` (turn limits 23 to 77°/min) with one
    // chattering step each where a stall's local guide took over: turning onto its path
    // in full (the look-ahead was skipped on every guide for a turn-limited ship) left
    // only a turn back (−38.6° twice, then +16.7°). The look-ahead now settles the turns
    // onto any guide's path out of a stall (the bends of one followed from the start are
    // still turned in full, above).
    for (category, seed) in [
        (Category::CircleField, 7_028_165_227_358_808_092),
        (Category::CircleField, 17_477_391_288_931_755_164),
        (Category::BendChannel, 14_222_651_705_281_637_445),
        (Category::BendChannel, 1_243_813_981_103_644_046),
        (Category::Channel, 2_140_388_415_271_762_085),
    ] {
        let (chatter, _, _) = turning_of(category, seed);
        assert_eq!(chatter, 0, "{} #{seed}", category.name());
    }
}

#[test]
fn a_turn_limited_ship_turned_towards_a_channel_wall_turns_away_in_time() {
    // A turn-limited ship (71°/min) that the field turned 5° a step towards a channel's
    // wall until only a turn of 25° back was safe: one chattering step. The look-ahead
    // now also tries a turn the other way, which leaves a calm step after.
    let (chatter, _, _) = turning_of(Category::Channel, 13_172_976_146_616_785_134);
    assert_eq!(chatter, 0);
}

#[test]
fn a_chord_onto_the_guide_leaves_a_calm_step_after_it() {
    // A ship without a turn limit taking the chord onto the guide's path before a thin
    // gap turned sharply into a place where straight on was blocked, then back: one
    // chattering step. The chord's step is now settled as the nearest admissible one is.
    let (chatter, _, _) = turning_of(Category::OffsetGap, 8_748_959_968_289_032_485);
    assert_eq!(chatter, 0);
}

#[test]
fn a_stall_among_a_few_dozen_obstacles_follows_the_global_guide_to_the_goal() {
    // A stall's local guide held every obstacle of these charts, yet its path was followed
    // for half the local radius only, and the field that took over wandered: 827° of
    // turning in a circle field (the shortest path's: 64°), 1 113° beside a U trap (45°).
    // A local guide holding more than an eighth of the chart now gives way to the global
    // one, whose path is followed to the goal: 68° and 77°.
    for (category, seed) in [
        (Category::CircleField, 8_034_006_224_735_100_167),
        (Category::UTrap, 14_703_382_101_945_203_154),
    ] {
        let (chatter, turning, reference) = turning_of(category, seed);
        assert_eq!(chatter, 0, "{category:?}");
        assert!(
            turning <= 2.0 * reference,
            "{category:?}: {turning}° against {reference}°"
        );
    }
}

#[test]
fn a_field_that_turns_the_ship_round_in_circles_makes_a_stall() {
    // In a pocket between circles the field turned a ship without a turn limit by 120° to
    // 180° a step one way, with calm 5° steps between (no chattering step by the
    // definition): 1 860° of turning and 28.3 Nm for a shortest safe path of 23.6 Nm. A
    // net turn of 270° within a stall window is now a stall, and the guide takes over.
    let (chatter, turning, reference) =
        turning_of(Category::CircleField, 3_071_519_742_919_767_751);
    assert_eq!(chatter, 0);
    assert!(
        turning <= 2.0 * reference,
        "{turning}° against {reference}°"
    );
}

#[test]
fn a_corner_of_a_narrow_passage_is_cut_by_its_chord() {
    // Ships without a turn limit in thin offset gaps (margins of 0.2 to 2 m): at a corner
    // of the passage's path, the chord that cuts it was refused by the look-ahead (straight
    // on after it leaves the passage), so the ship turned twice as far, overshot, and
    // jogged back: one chattering step each. The look-ahead now also accepts the step
    // along the path after the chord, or the turn going on the same way (either alone
    // fixes these three).
    for seed in [
        12_417_734_878_204_607_322,
        9_267_070_957_063_384_870,
        12_965_565_272_496_505_802,
    ] {
        let (chatter, _, _) = turning_of(Category::OffsetGap, seed);
        assert_eq!(chatter, 0, "seed {seed}");
    }
}

#[test]
fn a_reversal_forced_on_a_guide_is_repaired_from_a_step_back() {
    // A turn-limited ship (37°/min) on a bay's final approach turned hard to port into a
    // place where only starboard turns were safe: 18.6° to port, then 15.2° to
    // starboard, and 19.1 Nm. A manoeuvre search from one step back now finds calm steps
    // along the guide's path: none, and 12.5 Nm.
    let seed = 9_405_662_856_982_661_468;
    let (chatter, _, _) = turning_of(Category::Bay, seed);
    assert_eq!(chatter, 0);
    let (route, shortest) = lengths_of(Category::Bay, seed);
    assert!(route < 13.0, "{route} Nm (shortest safe {shortest} Nm)");
}

#[test]
fn a_reversal_forced_by_the_field_is_a_stall() {
    // A turn-limited ship (60°/min) that the field turned 30° a step towards a channel's
    // wall until only a turn of 18.7° back was safe, with progress all the while (so no
    // stall by progress). A chattering step in the field is now a stall: the escape cuts
    // the dead end, and the guide takes the ship on.
    let (chatter, _, _) = turning_of(Category::Channel, 16_293_827_063_018_594_898);
    assert_eq!(chatter, 0);
}

#[test]
fn a_ship_on_a_guide_turns_back_towards_its_path_rather_than_on_away() {
    // Dense fields at a 60 s step (0.23 Nm, more than twice the safety distance): going on
    // turning the same way in place of a reversal took a ship without a turn limit off the
    // global guide's path until it stalled there three times, stuck. On a guide the
    // reversal towards the path stands now (the repair from a step back may still answer
    // it): both reached.
    for seed in [15_103_731_858_953_505_791, 5_905_238_245_806_446_239] {
        let mut g = generate(Category::DenseField, seed);
        g.scenario.planner.time_step_s = 60.0;
        let plan = Planner::new(&g.scenario).expect("valid").plan();
        assert!(plan.outcome.is_reached(), "seed {seed}: {:?}", plan.outcome);
    }
}

#[test]
fn a_manoeuvre_ends_on_a_straight_step() {
    // A turn-limited ship (25°/min) in a bend channel whose manoeuvre search ended on a
    // turn of 12.7° to port, where the field's next step turned 11.1° to starboard: one
    // chattering step, which no withdrawal could cut (a manoeuvre's end is committed), and
    // 27.1 Nm for a shortest safe path of 15.9. Short of the goal a search now ends on a
    // straight step: none, and 15.8 Nm.
    let seed = 12_889_123_188_689_425_751;
    let (chatter, _, _) = turning_of(Category::BendChannel, seed);
    assert_eq!(chatter, 0);
    let (route, shortest) = lengths_of(Category::BendChannel, seed);
    assert!(route < 1.05 * shortest, "{route} Nm against {shortest} Nm");
}

#[test]
fn a_repair_searches_a_step_at_a_time() {
    // Turn-limited ships forced to reverse a hard turn on a guide: 39.2° to starboard and
    // 39.2° back in a circle field (78°/min), 14° and 36° back at micro scale. The
    // repair's search, holding its turns for three steps, found only an orbit and was
    // refused; searched a step at a time it finds the calm steps past the reversal.
    for (category, seed) in [
        (Category::CircleField, 15_276_939_851_322_105_222),
        (Category::BoundaryStart, 3_678_103_294_735_343_752),
    ] {
        let (chatter, _, _) = turning_of(category, seed);
        assert_eq!(chatter, 0, "{category:?} #{seed}");
    }
}

/// Plans the generated scenario; returns the route's length and the shortest safe path's,
/// Nm.
fn lengths_of(category: Category, seed: u64) -> (f64, f64) {
    let g = generate(category, seed);
    let planner = Planner::new(&g.scenario).expect("valid");
    let mut plan = planner.plan();
    assert!(plan.outcome.is_reached(), "{:?}", plan.outcome);
    planner.fill_guide(&mut plan);
    let route: Vec<seafield::Vec2> = plan.points.iter().map(|p| p.position).collect();
    (
        polyline_length_nm(&route),
        polyline_length_nm(plan.guide.as_deref().expect("a guide")),
    )
}

#[test]
fn a_ship_without_a_turn_limit_takes_no_wide_detour_out_of_a_stall() {
    // The stall's guide took the path with room to spare (half a step more clearance)
    // unless it was 1.25 times the exact one plus 1 Nm: 26.9 Nm for a shortest safe path
    // of 21.1 in a circle field, 17.2 for 13.7 beside a V trap, sailed to the goal once
    // the global guide answered. A ship without a turn limit needs the room only to cut
    // corners: for her the wide path must now be within 1.02 times the exact one.
    for (category, seed) in [
        (Category::CircleField, 16_724_916_510_853_634_470),
        (Category::VTrap, 14_056_348_988_736_336_315),
    ] {
        let (route, shortest) = lengths_of(category, seed);
        assert!(
            route <= 1.02 * shortest,
            "{category:?}: {route} Nm against {shortest} Nm"
        );
    }
}
