//! Other ships: the planner's routes against moving vessels, judged from the route itself.
//!
//! Distances are sampled densely along every step with plain trigonometry (not through the
//! crate's closed-form CPA), and the alterations are read from the route's courses.

mod common;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use seafield::traffic::compliance::{Breach, Compliance};
use seafield::{Circle, Obstacle, Plan, Scenario, UnreachableReason, Vec2, Vessel, plan};

/// Own ship: (0, 0) heading north at 10 kn, goal 16 Nm north.
fn own(vessels: Vec<Vessel>, turn_rate: Option<f64>) -> Scenario {
    let mut s = common::scenario(Vec2::new(0.0, 0.0), Vec2::new(0.0, 16.0), vec![]);
    s.ship.max_turn_rate_deg_per_min = turn_rate;
    s.vessels = vessels;
    s
}

/// A vessel that, holding course and speed, reaches `meet` after `t_h` hours, coming from
/// the true bearing `from_deg` of it.
fn toward(meet: Vec2, from_deg: f64, speed_kn: f64, t_h: f64) -> Vessel {
    let b = from_deg.to_radians();
    let d = speed_kn * t_h;
    Vessel {
        position: Vec2::new(meet.x + b.sin() * d, meet.y + b.cos() * d),
        course_deg: (from_deg + 180.0).rem_euclid(360.0),
        speed_kn,
        radius_nm: 0.0,
    }
}

/// Where `v` is at `t_s`, by hand.
fn vessel_at(v: &Vessel, t_s: f64) -> Vec2 {
    let c = v.course_deg.to_radians();
    let h = t_s / 3600.0;
    Vec2::new(
        v.position.x + c.sin() * v.speed_kn * h,
        v.position.y + c.cos() * v.speed_kn * h,
    )
}

/// The least sampled distance between the route and `v` (40 samples a step), and when.
fn sampled_min(p: &Plan, v: &Vessel) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0);
    for w in p.points.windows(2) {
        for j in 0..=40 {
            let f = j as f64 / 40.0;
            let t = w[0].t_s + (w[1].t_s - w[0].t_s) * f;
            let pos = w[0].position + (w[1].position - w[0].position) * f;
            let d = pos.distance(vessel_at(v, t));
            if d < best.0 {
                best = (d, t);
            }
        }
    }
    best
}

/// The first alteration of the route: the time of the point where it begins and its
/// signed size (+ starboard), adding consecutive turns of one sign over 0.5°.
fn first_alteration(p: &Plan) -> Option<(f64, f64)> {
    let turn = |i: usize| {
        let d = (p.points[i + 1].course_deg - p.points[i].course_deg).rem_euclid(360.0);
        if d > 180.0 { d - 360.0 } else { d }
    };
    let n = p.points.len();
    let i = (1..n - 1).find(|&i| turn(i).abs() > 0.5)?;
    let sign = turn(i).signum();
    let mut total = 0.0;
    let mut j = i;
    while j < n - 1 && turn(j) * sign > 0.5 {
        total += turn(j);
        j += 1;
    }
    Some((p.points[i].t_s, total))
}

/// The generated encounter of a category (by its name) and seed.
fn generated(category: &str, seed: u64) -> Scenario {
    use seafield::generate::encounters::{EncounterCategory, generate_encounter};
    let c = EncounterCategory::from_name(category).expect("a category");
    generate_encounter(c, seed).scenario
}

/// The route's length, Nm.
fn route_length_nm(p: &Plan) -> f64 {
    seafield::metrics::evaluate(&p.points, &[]).path_length_nm
}

fn planned(s: &Scenario) -> Plan {
    let p = plan(s).expect("valid scenario");
    assert!(p.outcome.is_reached(), "not reached: {:?}", p.outcome);
    assert!(p.vessel_breaches.is_empty(), "{:?}", p.vessel_breaches);
    let safety = s.planner.safety_distance_nm;
    for e in &p.encounters {
        // Where the rules conflict (standing on for one ship while giving way to another),
        // the report must say so; every other breach fails.
        let explained = match &e.compliance {
            Compliance::Breached(list) => list.iter().all(|b| {
                matches!(
                    b,
                    Breach::StandOnAlteredEarly {
                        conflict: Some(_),
                        ..
                    }
                )
            }),
            _ => true,
        };
        assert!(
            explained,
            "vessel {} ({:?}): {:?}",
            e.vessel, e.encounter, e.compliance
        );
    }
    for v in &s.vessels {
        let (d, t) = sampled_min(&p, v);
        assert!(
            d >= safety + v.radius_nm - 1e-9,
            "{d} Nm from a vessel at t = {t} s"
        );
    }
    p
}

/// When own ship, holding north at 10 kn from the start, first has the vessel's DCPA below
/// 1.1 Nm and its TCPA within 20 minutes: the moment the rules make it dangerous.
fn onset_s(v: &Vessel) -> f64 {
    (0..7200)
        .map(|t| t as f64)
        .find(|&t| {
            let own = Vec2::new(0.0, 10.0 * t / 3600.0);
            let r = vessel_at(v, t) - own;
            let c = v.course_deg.to_radians();
            let w = Vec2::new(c.sin() * v.speed_kn, c.cos() * v.speed_kn - 10.0) * (1.0 / 3600.0);
            let tau = -r.dot(w) / w.dot(w);
            let dcpa = (r + w * tau).norm();
            tau > 0.0 && tau < 1200.0 && dcpa < 1.1
        })
        .expect("the vessel is a threat")
}

#[test]
fn head_on_alters_to_starboard_early_and_by_a_readily_apparent_amount() {
    let v = toward(Vec2::new(0.0, 8.0), 0.0, 10.0, 0.8);
    let s = own(vec![v.clone()], None);
    let p = planned(&s);
    let (t, size) = first_alteration(&p).expect("it alters");
    assert!(size >= 30.0, "alteration {size}°");
    let on = onset_s(&v);
    assert!(
        (t - on).abs() <= 30.0,
        "altered at {t} s, danger from {on} s"
    );
    let (d, _) = sampled_min(&p, &v);
    assert!(d < 2.0, "passes at {d} Nm: no needless detour");
}

#[test]
fn a_turn_limited_ship_also_alters_to_starboard_by_thirty_degrees() {
    let v = toward(Vec2::new(0.0, 8.0), 0.0, 12.0, 0.8);
    let s = own(vec![v], Some(20.0));
    let p = planned(&s);
    let (_, size) = first_alteration(&p).expect("it alters");
    assert!(size >= 30.0 - 1e-6, "alteration {size}°");
}

#[test]
fn crossing_from_starboard_gives_way_to_starboard_and_passes_astern() {
    let v = toward(Vec2::new(0.0, 8.0), 90.0, 10.0, 0.8);
    let s = own(vec![v.clone()], None);
    let p = planned(&s);
    let (t, size) = first_alteration(&p).expect("it alters");
    assert!(size >= 30.0, "alteration {size}°");
    assert!((t - onset_s(&v)).abs() <= 30.0);
    // Own ship crosses the other's track (the line y = 8) west of where the other is.
    let w = p
        .points
        .windows(2)
        .find(|w| w[0].position.y < 8.0 && w[1].position.y >= 8.0)
        .expect("crosses the track");
    let f = (8.0 - w[0].position.y) / (w[1].position.y - w[0].position.y);
    let t = w[0].t_s + (w[1].t_s - w[0].t_s) * f;
    let x = w[0].position.x + (w[1].position.x - w[0].position.x) * f;
    assert!(x > vessel_at(&v, t).x, "crossed ahead: own x {x}");
}

#[test]
fn crossing_from_port_stands_on_until_rule_17_a_ii_and_then_not_to_port() {
    let v = toward(Vec2::new(0.0, 8.0), 270.0, 10.0, 0.8);
    let s = own(vec![v.clone()], None);
    let p = planned(&s);
    let (t, size) = first_alteration(&p).expect("it acts in the end");
    // Holding course, the range is 2 Nm (the trigger) at 48 min − 2/(10·√2) h.
    let trigger = 0.8 * 3600.0 - 2.0 / (10.0 * 2f64.sqrt()) * 3600.0;
    assert!(
        t >= trigger - 31.0,
        "altered at {t} s, before the trigger {trigger} s"
    );
    assert!(
        size > 0.0,
        "altered to port ({size}°) for a ship on the port side"
    );
}

#[test]
fn overtaking_keeps_clear_of_the_slower_ship() {
    let v = Vessel {
        position: Vec2::new(0.0, 3.0),
        course_deg: 0.0,
        speed_kn: 4.0,
        radius_nm: 0.2,
    };
    let p = planned(&own(vec![v], None));
    assert!(first_alteration(&p).is_some());
}

#[test]
fn being_overtaken_stands_on_until_the_other_is_close() {
    let v = Vessel {
        position: Vec2::new(0.1, -4.0),
        course_deg: 0.0,
        speed_kn: 16.0,
        radius_nm: 0.0,
    };
    let p = planned(&own(vec![v.clone()], None));
    let (t, _) = first_alteration(&p).expect("acts when close");
    // Range 2 Nm (own ahead by 4 − 6·t) at t = 1/3 h; TCPA ≤ 6 min at t ≈ 0.567 h.
    assert!(
        t >= 1200.0 - 31.0,
        "altered at {t} s, while the other was far astern"
    );
}

#[test]
fn three_ships_at_once_are_all_passed_at_the_safety_distance() {
    let meet = Vec2::new(0.0, 8.0);
    let s = own(
        vec![
            toward(meet, 0.0, 10.0, 0.8),
            toward(meet, 80.0, 12.0, 0.8),
            toward(meet, 280.0, 9.0, 0.8),
        ],
        None,
    );
    planned(&s);
    let mut limited = s;
    limited.ship.max_turn_rate_deg_per_min = Some(30.0);
    planned(&limited);
}

#[test]
fn a_ship_run_down_in_a_channel_is_reported_not_hidden() {
    // A channel 2.4 Nm wide (1.2 Nm either side of the track, safety 1 Nm): no room to
    // get out of the way of a ship twice as fast coming up astern on the same track.
    let mut s = own(
        vec![Vessel {
            position: Vec2::new(0.0, -3.0),
            course_deg: 0.0,
            speed_kn: 25.0,
            radius_nm: 0.0,
        }],
        None,
    );
    for k in 0..40 {
        let y = -4.0 + 0.5 * k as f64;
        for x in [-2.2, 2.2] {
            s.obstacles.push(Obstacle::Circle(Circle {
                center: Vec2::new(x, y),
                radius_nm: 1.0,
            }));
        }
    }
    let p = plan(&s).expect("valid");
    let first = p.vessel_breaches.first().expect("the breach is reported");
    assert_eq!(first.vessel, 0);
    assert!(first.distance_nm < first.required_nm);
    assert_eq!(first.required_nm, 1.0);
    // The report's least distance is the route's own.
    let (d, _) = sampled_min(&p, &s.vessels[0]);
    let reported = p
        .vessel_breaches
        .iter()
        .map(|b| b.distance_nm)
        .fold(f64::INFINITY, f64::min);
    assert!(
        (d - reported).abs() < 0.01,
        "sampled {d}, reported {reported}"
    );
    // The static clearance still holds.
    assert!(common::route_clearance(&p.points, &s.obstacles) >= 1.0 - 1e-9);
}

#[test]
fn a_breach_a_vessel_forces_keeps_the_room_to_turn_from_the_obstacles() {
    // A turn-limited ship (11 deg/min, 6.2 kn) stands on for an 18.5 kn ship crossing from
    // port, an islet to the north: no step keeps the distance from the other ship at the
    // end. The steps that keep the most were once taken whether or not they left room to
    // turn from the islet, and the ship ended against it, stuck, once the other had
    // passed (bench --encounters 5000 --seed 2). The breach is said; the goal is reached.
    let s = generated("three-ship+obstacles", 5282706099396986941);
    let p = plan(&s).expect("valid");
    assert!(p.outcome.is_reached(), "not reached: {:?}", p.outcome);
    assert!(
        p.vessel_breaches.iter().all(|b| b.vessel == 2),
        "{:?}",
        p.vessel_breaches
    );
    assert!(common::route_clearance(&p.points, &s.obstacles) >= 1.0 - 1e-9);
}

#[test]
fn a_stand_on_ship_acting_alone_does_not_turn_through_islets_into_the_other_ships_way() {
    // A turn-limited stand-on ship (20 deg/min) beside a cluster of islets to the south,
    // a ship crossing from port at her own speed. No alteration suits; the one kept was
    // 140° to starboard, whose run was clear from where she was but whose turn went
    // through the islets: forced round to port by them, she crossed the other ship's bow
    // at 0.79 Nm (bench --encounters 5000 --seed 40). The fallback ranks the turn too.
    let s = generated("crossing-stand-on+obstacles", 166090362105345690);
    let p = plan(&s).expect("valid");
    assert!(p.outcome.is_reached(), "not reached: {:?}", p.outcome);
    assert!(p.vessel_breaches.is_empty(), "{:?}", p.vessel_breaches);
    let v = &s.vessels[0];
    let (d, t) = sampled_min(&p, v);
    assert!(
        d >= s.planner.safety_distance_nm + v.radius_nm - 1e-9,
        "{d} Nm from the vessel at t = {t} s"
    );
    assert!(common::route_clearance(&p.points, &s.obstacles) >= 1.0 - 1e-9);
}

#[test]
fn a_give_way_ship_does_not_run_ahead_of_a_slower_crossing_ship() {
    // A generated crossing from starboard with its safety distance and detection range
    // doubled: the give-way ship (14.6 kn) turned to starboard onto the other ship's course
    // (5.1 kn), ahead of her, and held it: the range opened, so the alteration suited,
    // and the route's course back crossed her bow, so the encounter never ended. 416 Nm
    // and 28 h for a 17 Nm route. An alteration that only opens the range no longer suits
    // while the route's course is a danger: she passes astern.
    let mut s = generated("crossing-give-way+obstacles", 12374446202716186432);
    s.planner.safety_distance_nm = 2.0;
    s.planner.detection_range_nm = 3.0;
    let p = planned(&s);
    let length = route_length_nm(&p);
    assert!(length < 60.0, "{length} Nm");
    assert!(matches!(p.encounters[0].compliance, Compliance::Complied));
}

#[test]
fn a_goal_covered_by_a_vessel_at_anchor_is_unreachable_at_once() {
    let anchored = Vessel {
        position: Vec2::new(0.0, 15.8),
        course_deg: 0.0,
        speed_kn: 0.0,
        radius_nm: 0.5,
    };
    let p = plan(&own(vec![anchored.clone()], None)).expect("valid");
    assert!(
        matches!(
            p.outcome,
            seafield::Outcome::Unreachable {
                reason: UnreachableReason::GoalCoveredByVessel { vessel: 0, .. }
            }
        ),
        "{:?}",
        p.outcome
    );
    assert_eq!(p.points.len(), 1);
    // Under way, the same vessel is no proof: the route waits for nothing but is planned.
    let moving = Vessel {
        speed_kn: 5.0,
        course_deg: 90.0,
        ..anchored
    };
    let p = plan(&own(vec![moving], None)).expect("valid");
    assert!(!matches!(p.outcome, seafield::Outcome::Unreachable { .. }));
}

#[test]
fn without_vessels_nothing_changes() {
    let s = own(vec![], None);
    let p = planned(&s);
    assert!(p.points.iter().all(|q| q.position.x.abs() < 1e-9));
    assert!(p.encounters.is_empty());
}

/// Generated encounters whose routes once came too near a vessel: a turn-limited ship
/// stood on (or turned away) until a coast or a second ship left no course that kept the
/// distance. With the look-ahead (planner/lookahead.rs) each keeps it at every moment.
#[test]
fn generated_encounters_that_once_broke_the_distance_keep_it() {
    for (category, seed) in [
        ("three-ship+obstacles", 10167863288173346746),
        ("being-overtaken+obstacles", 17660402877912192711),
        ("crossing-stand-on+obstacles", 8198481669602448603),
        ("two-ship", 929935526794227673),
        ("two-ship+obstacles", 13108499432361523981),
        ("crossing-stand-on+obstacles", 17068902101159481018),
        // Own ship at 5.1 kn overtaken by two ships at 17–20 kn, a third coming in at
        // 17 kn from 19 Nm ahead: the threats were gathered over the horizon only, so the
        // third joined them when the way out kept against the two ran into it (t = 660 s)
        // and no other was left. They are gathered over the whole way out now.
        ("three-ship+obstacles", 116),
        // Holding the present course after an alteration for another ship (instead of
        // the stand-on course of the onset) led this one to 0.015 Nm: kept as a guard.
        ("two-ship+obstacles", 1617734294307959012),
        // Overtaken beside islands, own ship kept a "way out" that ended where she had room
        // to turn round clear of the faster ship at that moment; the ship came on there, and
        // a step later there was none: 0.014 Nm inside the distance for 3 steps. A way out
        // now ends only where the vessels stay clear for the rest of the horizon.
        ("being-overtaken+obstacles", 5864791610405271765),
    ] {
        let s = generated(category, seed);
        let p = plan(&s).expect("valid scenario");
        let what = format!("{category} #{seed}");
        assert!(p.outcome.is_reached(), "{what}: {:?}", p.outcome);
        assert!(
            p.vessel_breaches.is_empty(),
            "{what}: {:?}",
            p.vessel_breaches
        );
        for v in &s.vessels {
            let (d, t) = sampled_min(&p, v);
            let required = s.planner.safety_distance_nm + v.radius_nm;
            assert!(
                d >= required - 1e-9,
                "{what}: {d} Nm < {required} Nm at t = {t} s"
            );
        }
    }
}

/// A stand-on ship crossing a slow ship that comes from ahead on the port bow: she held on
/// until only a turn to port was left (rule 17(c) forbids it), since her last-chance test
/// counted alterations to either side. It counts those to starboard now, and a way out
/// among them (the look-ahead), so she acts while one to starboard still keeps clear.
#[test]
fn a_stand_on_ship_acts_while_starboard_is_still_open() {
    let s = generated("crossing-stand-on", 18442798882172038530);
    let p = planned(&s);
    assert!(
        p.encounters[0].compliance.complied(),
        "{:?}",
        p.encounters[0]
    );
    let a = p.encounters[0].first_alteration.expect("an alteration");
    assert_eq!(
        a.side,
        seafield::traffic::compliance::Side::Starboard,
        "{a:?}"
    );
}

/// Overtaking at close quarters: the encounter was judged past and clear within the rules'
/// horizon while its danger was read without one, so own ship resumed, was in danger
/// again, altered again — 14° back and forth for ten steps, an alteration the judge (rightly)
/// found not readily apparent. Both are read over the same horizon now.
#[test]
fn overtaking_ships_are_altered_for_once_not_back_and_forth() {
    let s = generated("overtaking", 3141633120705534392);
    let p = planned(&s);
    assert_eq!(seafield::metrics::chattering_steps(&p.points), 0);
    assert!(
        p.encounters[0].compliance.complied(),
        "{:?}",
        p.encounters[0]
    );
    let a = p.encounters[0].first_alteration.expect("an alteration");
    assert!(a.size_deg >= 30.0 - 0.5, "{a:?}");
    // Three ships: the overtaken one 3.35 Nm off, on the edge of close quarters (3 × the
    // required 1.12 Nm), where the danger is read without a horizon. The encounter was
    // ended just outside it and began again just inside: 40 chattering steps. Ending it is
    // now read without a horizon out to the clear margin beyond close quarters.
    let s = generated("three-ship", 3551688655473597086);
    let p = planned(&s);
    assert!(seafield::metrics::chattering_steps(&p.points) <= 1);
}

proptest! {
    #![proptest_config(Config {
        cases: 40,
        rng_seed: RngSeed::Fixed(7),
        failure_persistence: None,
        ..Config::default()
    })]

    /// Generated encounters of one to three ships, from any side at any speed, with a turn
    /// limit or without: the route keeps the distance from every vessel at every sampled
    /// moment, or the planner says where it could not.
    #[test]
    fn every_moment_keeps_the_distance_or_says_so(
        ships in prop::collection::vec((0.0..360.0f64, 3.0..20.0f64, 0.5..1.2f64, -0.5..0.5f64), 1..=3),
        limited in any::<bool>(),
        rate in 10.0..40.0f64,
        radius in 0.0..0.3f64,
    ) {
        let vessels: Vec<Vessel> = ships
            .iter()
            .map(|&(from, kn, t_h, dx)| Vessel {
                radius_nm: radius,
                ..toward(Vec2::new(dx, 10.0 * t_h), from, kn, t_h)
            })
            .filter(|v| v.position.norm() > 1.0 + radius + 0.5)
            .collect();
        prop_assume!(!vessels.is_empty());
        let s = own(vessels, limited.then_some(rate));
        let p = plan(&s).expect("valid");
        for (k, v) in s.vessels.iter().enumerate() {
            let (d, t) = sampled_min(&p, v);
            let required = s.planner.safety_distance_nm + v.radius_nm;
            prop_assert!(
                d >= required - 1e-9 || p.vessel_breaches.iter().any(|b| b.vessel == k),
                "vessel {} at {} Nm at t = {} s, unreported", k, d, t
            );
        }
        prop_assert!(p.outcome.is_reached(), "{:?}", p.outcome);
    }
}

/// Standing on for two ships, own ship acts alone for one (rule 17(a)(ii)) before the
/// other's trigger: for that one the alteration is early, and the report says which duty
/// it answered.
#[test]
fn acting_alone_for_one_ship_explains_an_early_alteration_for_another() {
    use seafield::traffic::compliance::Conflict;
    let s = generated("three-ship", 149);
    let p = planned(&s);
    let Compliance::Breached(list) = &p.encounters[0].compliance else {
        panic!("{:?}", p.encounters[0]);
    };
    assert_eq!(
        list,
        &vec![Breach::StandOnAlteredEarly {
            t_s: 2220.0,
            conflict: Some(Conflict::ActingAloneFor(1)),
        }]
    );
    assert!(
        p.encounters[1].compliance.complied(),
        "{:?}",
        p.encounters[1]
    );
    assert_eq!(p.encounters[1].first_alteration.unwrap().t_s, 2220.0);
}

/// Being overtaken by one ship while a second crosses from port, own ship acted alone for
/// the first by turning 45° to port (either side is allowed for an overtaken ship): towards
/// the crossing one (rule 17(c)). While she stands on for a crossing ship on her port side,
/// her alterations for others are to starboard first.
#[test]
fn an_alteration_for_one_ship_is_not_to_port_towards_a_crossing_one() {
    let s = generated("two-ship", 55);
    let p = planned(&s);
    for e in &p.encounters {
        assert!(e.compliance.complied(), "{e:?}");
    }
}

/// A give-way ship that passed astern of a slow crossing ship and then ran north beside
/// her, faster, on the course she had altered to: the way back to the goal crossed the
/// other's track ahead of her within the horizon however far ahead own ship drew (the time
/// to the track stayed the same), so the encounter was never past and clear and she held
/// on for 54 Nm on an 18.7 Nm passage (once for 2 776 Nm, to the step limit). Crossing
/// ahead counts at close quarters only now, and an encounter whose ships open beyond them
/// is over: she turns for the goal.
#[test]
fn a_give_way_ship_resumes_once_the_other_is_past_and_clear() {
    let s = generated("three-ship+obstacles", 8997838849176845732);
    let p = planned(&s);
    let straight = s.ship.position.distance(s.goal.position);
    let length = route_length_nm(&p);
    assert!(
        length < 2.0 * straight,
        "{length} Nm for {straight} Nm in a straight line"
    );
    let e = &p.encounters[1];
    assert_eq!(
        e.encounter,
        seafield::traffic::colregs::Encounter::CrossingGiveWay
    );
    assert!(e.compliance.complied(), "{e:?}");
}

/// A stand-on ship at 5.1 kn acting alone for a crossing ship at 5.2 kn on her port side
/// turned 130° to starboard, onto the other's own course, and ran beside her 1.6 Nm off
/// for 16 h (175 Nm on an 8 Nm passage): once that alteration no longer suited (it never
/// ends the encounter), none from the course first altered from did, and the least bad of
/// them, the one alongside, was held. A second alteration from the course held now is
/// tried then, and she draws away and turns for the goal astern of the other.
#[test]
fn an_alteration_that_runs_alongside_the_other_ship_is_not_held() {
    let s = generated("crossing-stand-on+obstacles", 1458330674759533028);
    let p = planned(&s);
    let straight = s.ship.position.distance(s.goal.position);
    let length = route_length_nm(&p);
    assert!(
        length < 4.0 * straight,
        "{length} Nm for {straight} Nm in a straight line"
    );
    assert!(
        p.encounters[0].compliance.complied(),
        "{:?}",
        p.encounters[0]
    );
}

/// Being overtaken beside two islands, own ship acted alone at 28 min, when the islands
/// left no alteration that would still do if she held on a step longer: the judge read
/// rule 17(a)(ii)'s trigger in open water and called it early. It weighs the coast as the
/// planner does now (a straight run of the alteration's course clear of the obstacles).
#[test]
fn a_stand_on_ship_beside_a_coast_acts_sooner_and_is_not_early() {
    let s = generated("being-overtaken+obstacles", 17262337082767831278);
    let p = planned(&s);
    let e = &p.encounters[0];
    assert_eq!(
        e.encounter,
        seafield::traffic::colregs::Encounter::BeingOvertaken
    );
    assert_eq!(e.first_alteration.map(|a| a.t_s), Some(1680.0));
    assert!(e.compliance.complied(), "{e:?}");
}

/// Imazu case 16: two ships crossing from port (own ship stands on) and one from
/// starboard (she gives way, 30° to starboard). Once that one was past, she turned back to
/// port for the course she had stood on with, towards the two on her port side while they
/// still closed (rule 17(c)); the danger came back, she altered away again, five times over
/// (17.3 Nm for 12). She now stands on with the course she has while the turn back would be
/// towards them, and every breach left is the conflict of the rules, explained.
#[test]
fn a_stand_on_ship_does_not_turn_back_towards_ships_on_her_port_side() {
    let vessel = |x: f64, y: f64, course_deg: f64| Vessel {
        position: Vec2::new(x, y),
        course_deg,
        speed_kn: 10.0,
        radius_nm: 0.1,
    };
    let mut s = common::scenario(Vec2::new(0.0, 0.0), Vec2::new(0.0, 12.0), vec![]);
    s.ship.speed_kn = 10.0;
    s.ship.max_turn_rate_deg_per_min = Some(30.0);
    s.planner.safety_distance_nm = 0.5;
    s.planner.detection_range_nm = 1.5;
    s.planner.time_step_s = 30.0;
    s.vessels = vec![
        vessel(-2.946278, 1.220388, 45.0),
        vessel(-4.166667, 4.166667, 90.0),
        vessel(4.166667, 4.166667, 270.0),
    ];
    let p = planned(&s);
    for e in &p.encounters[..2] {
        assert_eq!(
            e.encounter,
            seafield::traffic::colregs::Encounter::CrossingStandOn
        );
    }
    assert!(
        p.encounters[2].compliance.complied(),
        "{:?}",
        p.encounters[2]
    );
}
