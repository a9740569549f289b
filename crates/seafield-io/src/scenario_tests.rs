//! Tests of scenario parsing: every error path with its exact message.

use super::*;
use crate::schema::{COLREGS, FRAME, GEO_POINT, GOAL, OBSTACLE, PLANNER, SHIP, TOP, VESSEL};
use seafield::traffic::colregs::ColregsConfig;

const GOOD: &str = "\
[ship]
position = [0, 0]
course = 0
speed = 10
[goal]
position = [0, 12]
";

fn toml_err(text: &str) -> String {
    match parse_scenario(text, Format::Toml) {
        Ok(s) => panic!("parsed: {s:?}"),
        Err(e) => e.to_string(),
    }
}

fn json_err(text: &str) -> String {
    match parse_scenario(text, Format::Json) {
        Ok(s) => panic!("parsed: {s:?}"),
        Err(e) => e.to_string(),
    }
}

/// GOOD with `extra` appended.
fn with(extra: &str) -> String {
    format!("{GOOD}{extra}")
}

/// GOOD with the first `from` replaced by `to`.
fn replaced(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

const FULL: &str = r#"
name = "all keys"
charts = ["coast.geojson"]
chart_margin = 5
[ship]
position = [0.0, 0.0]
course = 10
speed = 10.5
max_turn_rate = 60
draught = 7.5
[goal]
position = [0.0, 12.0]
radius = 0.3
[planner]
attraction = 2
repulsion = 3.5
detection_range = 2.0
safety_distance = 0.5
time_step = 10
max_steps = 500
escape = "wall-follow"
follow_guide = true
repulsion_from = "obstacle"
circulation = 0
seed = 7
under_keel_clearance = 1.5
[colregs]
head_on_bearing = 8
head_on_course = 12.5
overtaking_abaft_beam = 20
min_alteration = 35
horizon = 900
stand_on_act_tcpa = 300
stand_on_act_range = 1.5
[[obstacles]]
kind = "circle"
center = [3, 4.0]
radius = 0.25
[[obstacles]]
kind = "polygon"
vertices = [[5.0, 5.0], [6.0, 5.0], [6.0, 6.0], [5.0, 5.0]]
[[obstacles]]
kind = "polygon"
vertices = [[10, 0], [14, 0], [14, 4], [10, 4]]
holes = [[[11, 1], [11, 3], [13, 3], [13, 1]]]
[[obstacles]]
kind = "line"
points = [[-5, 6], [-3, 7], [-3, 7], [-2, 9]]
[[vessels]]
position = [0.0, 20.0]
course = 180.0
speed = 12.0
radius = 0.1
[[vessels]]
position = [1, 20]
course = 0
speed = 0
"#;

#[test]
fn every_key_is_read_and_integers_are_numbers() {
    let s = parse_scenario(FULL, Format::Toml).unwrap();
    assert_eq!(s.name.as_deref(), Some("all keys"));
    assert_eq!(s.ship.position, Vec2::new(0.0, 0.0));
    assert_eq!(s.ship.course_deg, 10.0);
    assert_eq!(s.ship.speed_kn, 10.5);
    assert_eq!(s.ship.max_turn_rate_deg_per_min, Some(60.0));
    assert_eq!(s.goal.position, Vec2::new(0.0, 12.0));
    assert_eq!(s.goal.radius_nm, 0.3);
    let p = &s.planner;
    assert_eq!(
        (
            p.attraction,
            p.repulsion,
            p.detection_range_nm,
            p.safety_distance_nm,
            p.time_step_s
        ),
        (2.0, 3.5, 2.0, 0.5, 10.0)
    );
    assert_eq!(p.max_steps, 500);
    assert_eq!(p.escape, EscapeStrategy::WallFollow);
    assert!(p.follow_guide);
    assert_eq!(p.repulsion_from, RepulsionFrom::Obstacle);
    assert_eq!(p.circulation, 0.0);
    assert_eq!(p.seed, 7);
    assert_eq!(s.obstacles.len(), 4);
    let Obstacle::Polygon(holed) = &s.obstacles[2] else {
        panic!("not a polygon")
    };
    assert_eq!(holed.holes().len(), 1);
    assert_eq!(holed.holes()[0].vertices().len(), 4);
    assert!(
        holed.holes()[0].area_nm2() > 0.0,
        "a hole is stored counter-clockwise"
    );
    let Obstacle::Line(line) = &s.obstacles[3] else {
        panic!("not a line")
    };
    assert_eq!(line.points().len(), 3, "a repeated point is dropped");
    assert_eq!(
        s.obstacles[0],
        Obstacle::Circle(Circle {
            center: Vec2::new(3.0, 4.0),
            radius_nm: 0.25
        })
    );
    let Obstacle::Polygon(poly) = &s.obstacles[1] else {
        panic!("not a polygon")
    };
    assert_eq!(poly.vertices().len(), 3, "a closed ring is stored open");
    assert_eq!(s.vessels.len(), 2);
    assert_eq!(s.vessels[0].radius_nm, 0.1);
    assert_eq!(s.vessels[1].radius_nm, 0.0, "vessel radius defaults to 0");
    let c = parse_scenario_file(FULL, Format::Toml).unwrap().charts;
    assert_eq!(c.files, vec!["coast.geojson".to_owned()]);
    assert_eq!(c.options.margin_nm, 5.0);
    assert_eq!(c.options.draught_m, Some(7.5));
    assert_eq!(c.options.under_keel_clearance_m, 1.5);
    assert_eq!(c.options.least_depth_m(), Some(9.0));
    assert!(c.loaded.is_empty(), "parsing text loads no chart");
    assert_eq!(
        s.colregs,
        ColregsConfig {
            head_on_bearing_deg: 8.0,
            head_on_course_deg: 12.5,
            overtaking_abaft_beam_deg: 20.0,
            min_alteration_deg: 35.0,
            horizon_s: 900.0,
            stand_on_act_tcpa_s: 300.0,
            stand_on_act_range_nm: 1.5,
        }
    );
}

#[test]
fn colregs_keys_are_optional_and_checked_by_name() {
    assert_eq!(
        parse_scenario(GOOD, Format::Toml).unwrap().colregs,
        ColregsConfig::default()
    );
    assert_eq!(
        parse_scenario(&with("[colregs]\n"), Format::Toml)
            .unwrap()
            .colregs,
        ColregsConfig::default()
    );
    let s = parse_scenario(&with("[colregs]\nhorizon = 600\n"), Format::Toml).unwrap();
    assert_eq!(
        s.colregs,
        ColregsConfig {
            horizon_s: 600.0,
            ..ColregsConfig::default()
        }
    );
    assert_eq!(
        toml_err(&with("[colregs]\nhorizn = 600\n")),
        "colregs.horizn: unknown key (did you mean 'horizon'?)"
    );
    assert_eq!(
        toml_err(&with("[colregs]\nfoo = 1\n")),
        "colregs.foo: unknown key (known keys: head_on_bearing, head_on_course, \
         overtaking_abaft_beam, min_alteration, horizon, stand_on_act_tcpa, stand_on_act_range)"
    );
    assert_eq!(
        toml_err(&with("[colregs]\nhead_on_bearing = \"six\"\n")),
        r#"colregs.head_on_bearing: expected a number, found a string "six""#
    );
    assert_eq!(
        toml_err(&with("[colregs]\nhorizon = -5\n")),
        "colregs.horizon = -5: must be greater than 0"
    );
    assert_eq!(
        toml_err(&with("[colregs]\nhead_on_course = 120\n")),
        "colregs.head_on_course = 120: must be at most 90 degrees"
    );
    assert_eq!(
        toml_err(&with("[colregs]\nstand_on_act_range = nan\n")),
        "colregs.stand_on_act_range = NaN: must be a finite number"
    );
    assert_eq!(
        toml_err(&format!("colregs = 3\n{GOOD}")),
        "colregs: expected a table, found an integer 3"
    );
    let json = r#"{"ship": {"position": [0, 0], "course": 0, "speed": 10},
        "goal": {"position": [0, 12]}, "colregs": {"min_alteration": 45, "horizon": null}}"#;
    let s = parse_scenario(json, Format::Json).unwrap();
    assert_eq!(s.colregs.min_alteration_deg, 45.0);
    assert_eq!(s.colregs.horizon_s, ColregsConfig::default().horizon_s);
    assert_eq!(
        json_err(&json.replace("45", "0")),
        "colregs.min_alteration = 0: must be greater than 0"
    );
    assert_eq!(
        json_err(&json.replace("min_alteration", "min_alter")),
        "colregs.min_alter: unknown key (did you mean 'min_alteration'?)"
    );
}

#[test]
fn defaults_fill_optional_keys() {
    let s = parse_scenario(GOOD, Format::Toml).unwrap();
    assert_eq!(s.name, None);
    assert_eq!(s.ship.max_turn_rate_deg_per_min, None);
    assert_eq!(s.goal.radius_nm, DEFAULT_GOAL_RADIUS_NM);
    assert_eq!(s.planner, PlannerConfig::default());
    assert!(s.obstacles.is_empty() && s.vessels.is_empty());
    let s = parse_scenario(&with("[planner]\n"), Format::Toml).unwrap();
    assert_eq!(s.planner, PlannerConfig::default());
}

#[test]
fn json_reads_the_same_scenario() {
    let toml_s = parse_scenario(FULL, Format::Toml).unwrap();
    let value: toml::Value = toml::from_str(FULL).unwrap();
    let json = serde_json::to_string(&value).unwrap();
    assert_eq!(parse_scenario(&json, Format::Json).unwrap(), toml_s);
    // null is an absent key.
    let s = parse_scenario(
        r#"{"name": null, "ship": {"position": [0, 0], "course": 0, "speed": 10, "max_turn_rate": null},
            "goal": {"position": [0, 12]}, "planner": null, "obstacles": null}"#,
        Format::Json,
    )
    .unwrap();
    assert_eq!(s.planner, PlannerConfig::default());
}

#[test]
fn null_for_a_required_key_is_found_null_not_missing() {
    let ship = r#""ship": {"position": [0, 0], "course": 0, "speed": 10}"#;
    let goal = r#""goal": {"position": [0, 12]}"#;
    for (text, message) in [
        (
            r#"{"ship": {"position": [0, 0], "course": 0, "speed": null}, GOAL}"#.to_owned(),
            "ship.speed: expected a number, found null",
        ),
        (
            r#"{"ship": {"position": [0, 0], "course": null, "speed": 10}, GOAL}"#.to_owned(),
            "ship.course: expected a number, found null",
        ),
        (
            r#"{"ship": {"position": null, "course": 0, "speed": 10}, GOAL}"#.to_owned(),
            "ship.position: expected [x, y] (an array of 2 numbers), found null",
        ),
        (
            r#"{SHIP, "goal": {"position": null}}"#.to_owned(),
            "goal.position: expected [x, y] (an array of 2 numbers), found null",
        ),
        (
            r#"{"ship": null, GOAL}"#.to_owned(),
            "ship: expected an object, found null",
        ),
        (r#"{SHIP, "goal": null}"#.to_owned(), "goal: expected an object, found null"),
        (
            r#"{SHIP, GOAL, "obstacles": [{"kind": "circle", "center": [5, 5], "radius": 1}, {"kind": null}]}"#.to_owned(),
            "obstacles[1].kind: expected a string, found null",
        ),
        (
            r#"{SHIP, GOAL, "obstacles": [{"kind": "circle", "center": null, "radius": 1}]}"#.to_owned(),
            "obstacles[0].center: expected [x, y] (an array of 2 numbers), found null",
        ),
        (
            r#"{SHIP, GOAL, "obstacles": [{"kind": "circle", "center": [5, 5], "radius": null}]}"#.to_owned(),
            "obstacles[0].radius: expected a number, found null",
        ),
        (
            r#"{SHIP, GOAL, "obstacles": [{"kind": "polygon", "vertices": null}]}"#.to_owned(),
            "obstacles[0].vertices: expected an array of [x, y] points, found null",
        ),
        (
            r#"{SHIP, GOAL, "vessels": [{"position": null, "course": 0, "speed": 1}]}"#.to_owned(),
            "vessels[0].position: expected [x, y] (an array of 2 numbers), found null",
        ),
        (
            r#"{SHIP, GOAL, "vessels": [{"position": [1, 1], "course": null, "speed": 1}]}"#.to_owned(),
            "vessels[0].course: expected a number, found null",
        ),
        (
            r#"{SHIP, GOAL, "vessels": [{"position": [1, 1], "course": 0, "speed": null}]}"#.to_owned(),
            "vessels[0].speed: expected a number, found null",
        ),
    ] {
        let text = text.replace("SHIP", ship).replace("GOAL", goal);
        assert_eq!(json_err(&text), message, "{text}");
    }
    // Absent is still missing, and null for an optional key is still absent.
    assert_eq!(
        json_err(&format!(
            r#"{{"ship": {{"position": [0, 0], "course": 0}}, {goal}}}"#
        )),
        "ship.speed: required key is missing"
    );
    assert_eq!(json_err(&format!("{{{goal}}}")), r#"missing "ship" object"#);
    let s = parse_scenario(
        &format!(
            r#"{{{ship}, "goal": {{"position": [0, 12], "radius": null}},
                "planner": {{"time_step": null, "escape": null}}, "vessels": [{{"position": [1, 1], "course": 0, "speed": 1, "radius": null}}]}}"#
        ),
        Format::Json,
    )
    .unwrap();
    assert_eq!(s.goal.radius_nm, DEFAULT_GOAL_RADIUS_NM);
    assert_eq!(s.planner, PlannerConfig::default());
    assert_eq!(s.vessels[0].radius_nm, 0.0);
}

#[test]
fn the_schema_and_the_raw_structs_agree() {
    // Every key of the schema is accepted by the typed parse (FULL and its frame have them
    // all)...
    let full = format!("{FULL}[frame]\norigin = {{ lat = 0, lon = 0 }}\n");
    for (table, keys) in [
        ("", TOP),
        ("frame", FRAME),
        ("ship", SHIP),
        ("goal", GOAL),
        ("planner", PLANNER),
        ("obstacles", OBSTACLE),
        ("vessels", VESSEL),
        ("colregs", COLREGS),
    ] {
        for (k, _) in keys {
            let in_full = match table {
                "" => full.contains(&format!("\n{k} =")) || full.contains(&format!("[{k}]")),
                _ => full.contains(&format!("\n{k} =")),
            };
            assert!(in_full, "FULL lacks {table}.{k}");
        }
    }
    for (k, _) in GEO_POINT {
        assert!(
            full.contains(&format!(" {k} = ")),
            "FULL lacks a position's {k}"
        );
    }
    // ...and the walk finds nothing wrong with it, so a type error after it is the one
    // reported.
    assert!(parse_scenario(&full, Format::Toml).is_ok());
    let v: toml::Table = toml::from_str(&full).unwrap();
    assert!(schema::find_problem(&Node::from(v), Format::Toml).is_none());
    let bad = format!("{FULL}[[vessels]]\nposition = [0, 1]\ncourse = 0\nspeed = \"slow\"\n");
    assert_eq!(
        toml_err(&bad),
        r#"vessels[2].speed: expected a number, found a string "slow""#
    );
}

#[test]
fn text_that_is_not_a_scenario() {
    assert_eq!(toml_err(""), "empty file");
    assert_eq!(toml_err(" \n\t\n"), "empty file");
    assert_eq!(json_err("\u{feff}  "), "empty file");
    assert_eq!(toml_err("a = 1\0"), "not a text file (binary data)");
    let e = parse_scenario_bytes(&[0x89, b'P', b'N', b'G', 0, 0, 0xff, 0xfe], Format::Toml)
        .unwrap_err();
    assert_eq!(e.to_string(), "not a text file (binary data)");
    let e = parse_scenario_bytes(
        b"name = \"caf\xe9 au lait, a long enough line of text\"\n",
        Format::Toml,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "not UTF-8 text (invalid byte at line 1, column 12)"
    );
    // A UTF-8 byte-order mark is ignored.
    let mut bom = b"\xEF\xBB\xBF".to_vec();
    bom.extend_from_slice(GOOD.as_bytes());
    assert!(parse_scenario_bytes(&bom, Format::Toml).is_ok());
}

#[test]
fn syntax_errors_give_line_and_column_on_one_line() {
    assert_eq!(
        toml_err("[ship\n"),
        "not valid TOML: line 1, column 6: unclosed table, expected `]`"
    );
    assert_eq!(
        toml_err("a = 1\nb = \"x\n"),
        "not valid TOML: line 2, column 7: invalid basic string, expected `\"`"
    );
    assert_eq!(
        toml_err(&with("[ship]\n")),
        "not valid TOML: line 7, column 2: duplicate key 'ship'"
    );
    assert_eq!(
        toml_err(&replaced("speed = 10", "speed = 10\nspeed = 11")),
        "not valid TOML: line 5, column 1: duplicate key 'speed'"
    );
    assert_eq!(
        json_err("{"),
        "not valid JSON: line 1, column 1: EOF while parsing an object"
    );
    assert_eq!(
        json_err("{\"ship\": [1,]}"),
        "not valid JSON: line 1, column 13: trailing comma"
    );
    assert_eq!(
        json_err("name = 1"),
        "not valid JSON: line 1, column 2: expected ident"
    );
}

#[test]
fn unknown_keys_suggest_the_nearest() {
    assert_eq!(
        toml_err("planer = 1\n"),
        "unknown key 'planer' in the top level (did you mean 'planner'?)"
    );
    assert_eq!(
        toml_err(&with("[planner]\ntime_stp = 3\n")),
        "planner.time_stp: unknown key (did you mean 'time_step'?)"
    );
    assert_eq!(
        toml_err(&with("[planner]\nfoo = 3\n")),
        "planner.foo: unknown key (known keys: attraction, repulsion, detection_range, safety_distance, \
         time_step, max_steps, escape, follow_guide, repulsion_from, circulation, seed, under_keel_clearance)"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"circle\"\ncenter = [5, 5]\nradus = 1\n"
        )),
        "obstacles[0].radus: unknown key (did you mean 'radius'?)"
    );
    assert_eq!(
        toml_err(&with("[[vessels]]\nposition = [5, 5]\nheading = 1\n")),
        "vessels[0].heading: unknown key (known keys: position, course, speed, radius)"
    );
    assert_eq!(
        toml_err("zzz = 1\n"),
        "unknown key 'zzz' in the top level (known keys: name, ship, goal, planner, obstacles, vessels, frame, colregs, charts, chart_margin)"
    );
    assert_eq!(
        toml_err(&replaced("speed = 10", "speed_kn = 10")),
        "ship.speed_kn: unknown key (did you mean 'speed'?)"
    );
    assert_eq!(
        toml_err(&with("[ship.extra]\n")),
        "ship.extra: unknown key (known keys: position, course, speed, max_turn_rate, draught)"
    );
    assert_eq!(
        toml_err("\"a\\nb\" = 1\n"),
        "unknown key 'a\\nb' in the top level (known keys: name, ship, goal, planner, obstacles, vessels, frame, colregs, charts, chart_margin)"
    );
    assert_eq!(
        json_err(r#"{"ship": {"position": [0, 0], "course": 0, "speed": 1}, "gaol": {}}"#),
        "unknown key 'gaol' in the top level (did you mean 'goal'?)"
    );
}

#[test]
fn wrong_types_name_the_field_and_the_value() {
    assert_eq!(
        toml_err("[ship]\nspeed = \"fast\"\n"),
        r#"ship.speed: expected a number, found a string "fast""#
    );
    assert_eq!(
        toml_err(&replaced("speed = 10", "speed = true")),
        "ship.speed: expected a number, found a boolean true"
    );
    assert_eq!(
        toml_err(&replaced("speed = 10", "speed = 1979-05-27")),
        r#"ship.speed: expected a number, found a date-time "1979-05-27""#
    );
    assert_eq!(
        toml_err("ship = 3\n"),
        "ship: expected a table, found an integer 3"
    );
    assert_eq!(
        toml_err("name = 3\n"),
        "name: expected a string, found an integer 3"
    );
    assert_eq!(
        toml_err(&format!("obstacles = 3\n{GOOD}")),
        "obstacles: expected an array of tables, found an integer 3"
    );
    assert_eq!(
        toml_err(&format!("obstacles = [1]\n{GOOD}")),
        "obstacles[0]: expected a table, found an integer 1"
    );
    // A key after [goal] belongs to the goal table.
    assert_eq!(
        toml_err(&with("obstacles = 3\n")),
        "goal.obstacles: unknown key (known keys: position, radius)"
    );
    assert_eq!(
        toml_err(&replaced("position = [0, 0]", "position = [0, \"a\"]")),
        r#"ship.position[1]: expected a number, found a string "a""#
    );
    assert_eq!(
        toml_err(&replaced("position = [0, 0]", "position = \"0,0\"")),
        r#"ship.position: expected [x, y] (an array of 2 numbers), found a string "0,0""#
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = [[0, 5], 3]\n"
        )),
        "obstacles[0].vertices[1]: expected [x, y] (an array of 2 numbers), found an integer 3"
    );
    assert_eq!(
        toml_err(&with("[planner]\nmax_steps = 1.5\n")),
        "planner.max_steps: expected a whole number >= 0, found a float 1.5"
    );
    assert_eq!(
        toml_err(&with("[planner]\nmax_steps = 100.0\n")),
        "planner.max_steps: expected a whole number >= 0, found a float 100.0"
    );
    assert_eq!(
        toml_err(&with("[planner]\nfollow_guide = \"yes\"\n")),
        r#"planner.follow_guide: expected true or false, found a string "yes""#
    );
    assert_eq!(
        toml_err(&with("[planner]\nescape = 2\n")),
        "planner.escape: expected a string, found an integer 2"
    );
    assert_eq!(
        json_err("[]"),
        "the top level: expected an object, found an array"
    );
    assert_eq!(
        json_err(r#"{"ship": 1}"#),
        "ship: expected an object, found an integer 1"
    );
    assert_eq!(
        json_err(r#"{"obstacles": {}}"#),
        "obstacles: expected an array of objects, found an object"
    );
    assert_eq!(
        json_err(r#"{"ship": {"position": [0, null], "course": 0, "speed": 1}}"#),
        "ship.position[1]: expected a number, found null"
    );
    let long = "x".repeat(500);
    assert_eq!(
        toml_err(&format!("[ship]\nspeed = \"{long}\"\n")),
        format!(
            "ship.speed: expected a number, found a string \"{}...\"",
            "x".repeat(60)
        )
    );
}

#[test]
fn missing_tables_and_keys() {
    assert_eq!(toml_err("name = \"x\"\n"), "missing [ship] table");
    assert_eq!(
        toml_err("[goal]\nposition = [0, 1]\n"),
        "missing [ship] table"
    );
    assert_eq!(
        toml_err("[ship]\nposition = [0, 0]\ncourse = 0\nspeed = 10\n"),
        "missing [goal] table"
    );
    assert_eq!(json_err("{}"), "missing \"ship\" object");
    assert_eq!(
        toml_err(&replaced("speed = 10\n", "")),
        "ship.speed: required key is missing"
    );
    assert_eq!(
        toml_err(&replaced("course = 0\n", "")),
        "ship.course: required key is missing"
    );
    assert_eq!(
        toml_err(&replaced("position = [0, 0]\n", "")),
        "ship.position: required key is missing"
    );
    assert_eq!(
        toml_err(&replaced("position = [0, 12]\n", "")),
        "goal.position: required key is missing"
    );
    assert_eq!(
        toml_err(&with("[[obstacles]]\ncenter = [5, 5]\n")),
        "obstacles[0].kind: required key is missing"
    );
    assert_eq!(
        toml_err(&with("[[obstacles]]\nkind = \"circle\"\ncenter = [5, 5]\n")),
        "obstacles[0].radius: required key is missing"
    );
    assert_eq!(
        toml_err(&with("[[obstacles]]\nkind = \"circle\"\nradius = 1\n")),
        "obstacles[0].center: required key is missing"
    );
    assert_eq!(
        toml_err(&with("[[obstacles]]\nkind = \"polygon\"\n")),
        "obstacles[0].vertices: required key is missing"
    );
    assert_eq!(
        toml_err(&with("[[vessels]]\nposition = [1, 1]\ncourse = 0\n")),
        "vessels[0].speed: required key is missing"
    );
}

#[test]
fn a_repeated_vertex_is_the_same_polygon() {
    let rectangle = [[6.0, 4.0], [8.0, 4.0], [8.0, 8.0], [6.0, 8.0]].map(|[x, y]| Vec2::new(x, y));
    for vertices in [
        "[[6, 4], [8, 4], [8, 4], [8, 8], [6, 8]]",
        "[[6, 4], [8, 4], [8, 8], [8, 8.000000000001], [6, 8], [6, 4]]",
        "[[6, 4], [6, 4], [8, 4], [8, 8], [6, 8], [6, 4], [6, 4]]",
        // Clockwise.
        "[[6, 4], [6, 8], [6, 8], [8, 8], [8, 4]]",
    ] {
        let toml = with(&format!(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = {vertices}\n"
        ));
        let json = format!(
            r#"{{"ship": {{"position": [0, 0], "course": 0, "speed": 10}}, "goal": {{"position": [0, 12]}},
                "obstacles": [{{"kind": "polygon", "vertices": {vertices}}}]}}"#
        );
        for (text, format) in [(toml, Format::Toml), (json, Format::Json)] {
            let s = parse_scenario(&text, format).unwrap_or_else(|e| panic!("{vertices}: {e}"));
            let Obstacle::Polygon(p) = &s.obstacles[0] else {
                panic!("not a polygon")
            };
            assert_eq!(p.vertices().len(), 4, "{vertices}");
            for v in rectangle {
                assert!(p.vertices().contains(&v), "{vertices}: {:?}", p.vertices());
            }
            assert_eq!(p.area_nm2(), 8.0);
        }
    }
    // A straight edge split in two is accepted and kept.
    let s = parse_scenario(
        &with("[[obstacles]]\nkind = \"polygon\"\nvertices = [[6, 4], [7, 4], [8, 4], [8, 8], [6, 8]]\n"),
        Format::Toml,
    )
    .unwrap();
    let Obstacle::Polygon(p) = &s.obstacles[0] else {
        panic!("not a polygon")
    };
    assert_eq!(p.vertices().len(), 5);
}

#[test]
fn positions_need_two_components() {
    assert_eq!(
        toml_err(&replaced("position = [0, 0]", "position = [0, 0, 1]")),
        "ship.position: expected [x, y] (2 numbers), found 3 numbers"
    );
    assert_eq!(
        toml_err(&replaced("position = [0, 12]", "position = [12]")),
        "goal.position: expected [x, y] (2 numbers), found 1 number"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"circle\"\ncenter = []\nradius = 1\n"
        )),
        "obstacles[0].center: expected [x, y] (2 numbers), found 0 numbers"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = [[4, 4], [5, 4, 0], [5, 5]]\n"
        )),
        "obstacles[0].vertices[1]: expected [x, y] (2 numbers), found 3 numbers"
    );
    assert_eq!(
        toml_err(&with(
            "[[vessels]]\nposition = [1, 2, 3]\ncourse = 0\nspeed = 1\n"
        )),
        "vessels[0].position: expected [x, y] (2 numbers), found 3 numbers"
    );
}

#[test]
fn names_must_be_known_choices() {
    assert_eq!(
        toml_err(&with("[planner]\nescape = \"wallfollow\"\n")),
        r#"planner.escape = "wallfollow": unknown escape strategy (did you mean 'wall-follow'?); expected one of guide, wall-follow, random, none"#
    );
    assert_eq!(
        toml_err(&with("[planner]\nrepulsion_from = \"edge\"\n")),
        r#"planner.repulsion_from = "edge": unknown repulsion origin; expected one of safety-boundary, obstacle"#
    );
    assert_eq!(
        toml_err(&with("[[obstacles]]\nkind = \"circel\"\n")),
        r#"obstacles[0].kind = "circel": unknown obstacle kind (did you mean 'circle'?); expected one of circle, polygon, line"#
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"circle\"\ncenter = [5, 5]\nradius = 1\nvertices = []\n"
        )),
        "obstacles[0].vertices: not a key of a circle obstacle (a circle has kind, center, radius)"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = [[4, 4], [5, 4], [5, 5]]\nradius = 1\n"
        )),
        "obstacles[0].radius: not a key of a polygon obstacle (a polygon has kind, vertices, holes)"
    );
}

#[test]
fn values_the_planner_cannot_use() {
    assert_eq!(
        toml_err(&replaced("speed = 10", "speed = -3")),
        "ship.speed = -3: must be greater than 0"
    );
    assert_eq!(
        toml_err(&replaced("speed = 10", "speed = 0")),
        "ship.speed = 0: must be greater than 0"
    );
    assert_eq!(
        toml_err(&replaced("speed = 10", "speed = nan")),
        "ship.speed = NaN: must be a finite number"
    );
    assert_eq!(
        toml_err(&replaced("speed = 10", "speed = inf")),
        "ship.speed = inf: must be a finite number"
    );
    assert_eq!(
        toml_err(&replaced("course = 0", "course = -inf")),
        "ship.course = -inf: must be a finite number"
    );
    assert_eq!(
        toml_err(&replaced("position = [0, 0]", "position = [nan, 0]")),
        "ship.position = [NaN, 0]: must be finite numbers"
    );
    assert_eq!(
        toml_err(&with("[planner]\ntime_step = 0\n")),
        "planner.time_step = 0: must be greater than 0"
    );
    assert_eq!(
        toml_err(&with("[planner]\ntime_step = -30\n")),
        "planner.time_step = -30: must be greater than 0"
    );
    assert_eq!(
        toml_err(&with("[planner]\ntime_step = 1e-20\n")),
        "planner.time_step = 1e-20: gives a step of 2.78e-23 Nm at 10 kn; the step must be at \
         least 1.2e-8 Nm at these coordinates (1e-9 × the largest coordinate, at least 1 Nm): \
         time_step >= 0.00000432 s"
    );
    assert_eq!(
        json_err(
            r#"{"ship": {"position": [0, 0], "course": 0, "speed": 10}, "goal": {"position": [0, 1]},
                "planner": {"time_step": 1e300}}"#
        ),
        "planner.time_step = 1e300: gives a step of 2.78e297 Nm at 10 kn; the step must be at \
         most 2e6 Nm (the width of the plane): time_step <= 720000000 s"
    );
    assert_eq!(
        toml_err(&with("[planner]\nsafety_distance = -1\n")),
        "planner.safety_distance = -1: must not be negative"
    );
    assert_eq!(
        toml_err(&with("[planner]\ndetection_range = 1\n")),
        "planner.detection_range = 1: must be greater than planner.safety_distance (1 Nm)"
    );
    assert_eq!(
        toml_err(&with("[planner]\nmax_steps = 0\n")),
        "planner.max_steps = 0: must be at least 1"
    );
    assert_eq!(
        toml_err(&with("[planner]\nmax_steps = -1\n")),
        "planner.max_steps = -1: must not be negative"
    );
    assert_eq!(
        toml_err(&with("[planner]\nseed = -5\n")),
        "planner.seed = -5: must not be negative"
    );
    assert_eq!(
        toml_err(&replaced(
            "position = [0, 12]\n",
            "position = [0, 12]\nradius = 0\n"
        )),
        "goal.radius = 0: must be greater than 0"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"circle\"\ncenter = [5, 5]\nradius = -0.5\n"
        )),
        "obstacles[0].radius = -0.5: must not be negative"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = [[4, 4], [5, 5]]\n"
        )),
        "obstacles[0].vertices = 2 distinct vertices: a polygon needs at least 3"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = [[4, 4], [5, 5], [4, 4]]\n"
        )),
        "obstacles[0].vertices = 3 vertices, 2 distinct: a polygon needs at least 3"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = [[4, 4], [5, 5], [5, 5], [5, 5.0000000000005], [4, 4]]\n"
        )),
        "obstacles[0].vertices = 5 vertices, 2 distinct: a polygon needs at least 3"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = [[5, 3], [15, 3], [15, 13], [10, -2], [5, 13]]\n"
        )),
        "obstacles[0].vertices = 5 vertices: self-intersecting: the edge from vertices[0] to \
         vertices[1] crosses the edge from vertices[2] to vertices[3]"
    );
    // Edges are counted as written, repeats and a closing vertex included, whatever the
    // winding: written edges 1 ([10, 10] to [12, 12]) and 4 ([12, 10] to [10, 12]) cross.
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"polygon\"\nvertices = [[10, 10], [10, 10], [12, 12], [12, 12], [12, 10], [10, 12], [10, 10]]\n"
        )),
        "obstacles[0].vertices = 7 vertices: self-intersecting: the edge from vertices[1] to \
         vertices[2] crosses the edge from vertices[4] to vertices[5]"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"circle\"\ncenter = [0, 0.5]\nradius = 1\n"
        )),
        "ship.position = [0, 0]: is inside obstacles[0]"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"circle\"\ncenter = [0.5, 12]\nradius = 0.2\n"
        )),
        "goal.position = [0, 12]: is 0.300 Nm from obstacles[0], so no point within goal.radius \
         (0.2 Nm) of it keeps the safety distance (1 Nm)"
    );
    assert_eq!(
        toml_err(&with(
            "[[vessels]]\nposition = [1, 1]\ncourse = 0\nspeed = -1\n"
        )),
        "vessels[0].speed = -1: must not be negative"
    );
    assert_eq!(
        json_err(
            r#"{"ship": {"position": [0, 0], "course": 0, "speed": -3}, "goal": {"position": [0, 1]}}"#
        ),
        "ship.speed = -3: must be greater than 0"
    );
}

#[test]
fn read_scenario_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.toml");
    std::fs::write(&p, replaced("speed = 10", "speed = -3")).unwrap();
    let e = read_scenario(&p).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{}: ship.speed = -3: must be greater than 0", p.display())
    );
    assert_eq!(e.field(), Some("ship.speed"));
    let missing = dir.path().join("missing.toml");
    assert_eq!(
        read_scenario(&missing).unwrap_err().to_string(),
        format!(
            "{}: cannot read: No such file or directory",
            missing.display()
        )
    );
    assert!(
        read_scenario(dir.path())
            .unwrap_err()
            .to_string()
            .starts_with(&format!("{}: cannot read: ", dir.path().display()))
    );
    let j = dir.path().join("x.JSON");
    std::fs::write(&j, "{\"ship\": 1}").unwrap();
    assert_eq!(
        read_scenario(&j).unwrap_err().to_string(),
        format!(
            "{}: ship: expected an object, found an integer 1",
            j.display()
        )
    );
    let good = dir.path().join("good.toml");
    std::fs::write(&good, GOOD).unwrap();
    assert!(read_scenario(&good).is_ok());
}

#[test]
fn no_input_panics_and_every_message_is_one_line() {
    // A cheap fuzz: every prefix of a rich document, and byte flips in it.
    let doc = FULL.as_bytes();
    let mut seen = 0;
    for cut in 0..doc.len() {
        for fmt in [Format::Toml, Format::Json] {
            if let Err(e) = parse_scenario_bytes(&doc[..cut], fmt) {
                let m = e.to_string();
                assert!(!m.contains('\n') && !m.is_empty(), "{m:?}");
                seen += 1;
            }
        }
    }
    let mut state = 0x2545_f491_u32;
    for _ in 0..3000 {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        let mut d = doc.to_vec();
        let i = state as usize % d.len();
        d[i] = (state >> 8) as u8;
        if let Err(e) = parse_scenario_bytes(&d, Format::Toml) {
            assert!(!e.to_string().contains('\n'), "{e}");
        }
        // The batched fast path never disagrees with the whole parse.
        if let Ok(text) = std::str::from_utf8(&d) {
            if let Some(b) = crate::batched::parse_toml(text) {
                assert_eq!(Some(b), toml::from_str::<RawScenario>(text).ok(), "{text}");
            }
        }
    }
    assert!(seen > doc.len());
}

#[test]
fn large_documents_parse_in_linear_time() {
    use std::fmt::Write;
    let n = 20_000;
    let mut text = String::from(GOOD);
    for i in 0..n {
        let x = 10.0 + (i % 200) as f64;
        let y = 10.0 + (i / 200) as f64;
        write!(
            text,
            "[[obstacles]]\nkind = \"circle\"\ncenter = [{x}, {y}]\nradius = 0.1\n"
        )
        .unwrap();
    }
    let s = parse_scenario(&text, Format::Toml).unwrap();
    assert_eq!(s.obstacles.len(), n);
    assert_eq!(
        crate::batched::parse_toml(&text),
        toml::from_str::<RawScenario>(&text).ok()
    );
    // The error path (a generic parse and a walk) is linear too, and finds the last entry.
    let bad = text.replace("radius = 0.1\n", "radius = 0.1\nradius_x = 1\n");
    let bad = bad.replacen("radius_x = 1\n", "", n - 1);
    assert_eq!(
        toml_err(&bad),
        format!(
            "obstacles[{}].radius_x: unknown key (did you mean 'radius'?)",
            n - 1
        )
    );
}

/// A geographic scenario off the Norwegian coast: positions in latitude and longitude, one
/// polygon vertex in the plane.
const GEO: &str = r#"
[frame]
origin = { lat = 60.0, lon = 4.5 }
[ship]
position = { lat = 60.0, lon = 4.5 }
course = 0
speed = 10
[goal]
position = { lat = 60.2, lon = 4.5 }
[[obstacles]]
kind = "circle"
center = { lat = 60.1, lon = 4.52 }
radius = 0.5
[[obstacles]]
kind = "polygon"
vertices = [{ lat = 60.05, lon = 4.3 }, [-6.5, 3.5], { lat = 60.06, lon = 4.28 }]
[[vessels]]
position = { lat = 60.3, lon = 4.6 }
course = 180
speed = 12
radius = 0.1
"#;

const GEO_JSON: &str = r#"{
  "frame": {"origin": {"lat": 60.0, "lon": 4.5}},
  "ship": {"position": {"lat": 60.0, "lon": 4.5}, "course": 0, "speed": 10},
  "goal": {"position": {"lat": 60.2, "lon": 4.5}},
  "obstacles": [
    {"kind": "circle", "center": {"lat": 60.1, "lon": 4.52}, "radius": 0.5},
    {"kind": "polygon", "vertices": [{"lat": 60.05, "lon": 4.3}, [-6.5, 3.5], {"lat": 60.06, "lon": 4.28}]}
  ],
  "vessels": [{"position": {"lat": 60.3, "lon": 4.6}, "course": 180, "speed": 12, "radius": 0.1}]
}"#;

fn geo_with(from: &str, to: &str) -> String {
    assert!(GEO.contains(from), "{from}");
    GEO.replacen(from, to, 1)
}

#[test]
fn latitude_longitude_positions_are_projected_in_the_frame() {
    let file = parse_scenario_file(GEO, Format::Toml).unwrap();
    let framed = file.framed.as_ref().expect("a frame");
    let f = framed.frame;
    assert_eq!((f.origin_lat_deg, f.origin_lon_deg), (60.0, 4.5));
    let s = &framed.earth;
    assert_eq!(s.ship.position, Vec2::new(0.0, 0.0));
    let goal = s.goal.position;
    assert!(goal.x.abs() < 1e-9, "{goal:?}");
    // 0.2° of latitude at 60° N is 12.03 Nm.
    assert!((goal.y - 12.03).abs() < 0.01, "{goal:?}");
    assert_eq!(goal, f.to_local(60.2, 4.5));
    let Obstacle::Circle(c) = &s.obstacles[0] else {
        panic!()
    };
    assert_eq!(c.center, f.to_local(60.1, 4.52));
    assert_eq!(c.radius_nm, 0.5);
    let Obstacle::Polygon(poly) = &s.obstacles[1] else {
        panic!()
    };
    assert!(poly.vertices().contains(&Vec2::new(-6.5, 3.5)));
    assert!(poly.vertices().contains(&f.to_local(60.05, 4.3)));
    assert_eq!(s.vessels[0].position, f.to_local(60.3, 4.6));
    // Planned with the keep-away lengths inflated by the scale error over the extent.
    let k = 1.0 + framed.scale_error;
    assert!(framed.scale_error > 0.0 && framed.scale_error < 1e-5);
    assert_eq!(file.scenario, framed.planned);
    assert_eq!(file.scenario.planner.safety_distance_nm, k);
    let Obstacle::Circle(pc) = &file.scenario.obstacles[0] else {
        panic!()
    };
    assert_eq!(pc.radius_nm, 0.5 * k);
    assert_eq!(s.planner.safety_distance_nm, 1.0);
    // JSON reads the same.
    assert_eq!(parse_scenario_file(GEO_JSON, Format::Json).unwrap(), file);
    // A planar file has no frame, and reads as before.
    assert!(
        parse_scenario_file(GOOD, Format::Toml)
            .unwrap()
            .framed
            .is_none()
    );
}

#[test]
fn bad_latitudes_and_longitudes_are_one_line_errors_naming_the_field() {
    let cases = [
        (
            geo_with(
                "position = { lat = 60.0, lon = 4.5 }",
                "position = { lat = 91, lon = 4.5 }",
            ),
            "ship.position.lat = 91: a latitude must be within [-90, 90] degrees",
        ),
        (
            geo_with(
                "center = { lat = 60.1, lon = 4.52 }",
                "center = { lat = 60.1, lon = 181 }",
            ),
            "obstacles[0].center.lon = 181: a longitude must be within [-180, 180] degrees",
        ),
        (
            geo_with("{ lat = 60.06, lon = 4.28 }", "{ lat = -90.5, lon = 4.28 }"),
            "obstacles[1].vertices[2].lat = -90.5: a latitude must be within [-90, 90] degrees",
        ),
        (
            geo_with(
                "origin = { lat = 60.0, lon = 4.5 }",
                "origin = { lat = 60.0, lon = -200 }",
            ),
            "frame.origin.lon = -200: a longitude must be within [-180, 180] degrees",
        ),
        (
            geo_with("origin = { lat = 60.0, lon = 4.5 }", "origin = [0, 0]"),
            "frame.origin = [0, 0]: must be a latitude and longitude, { lat = .., lon = .. } (degrees)",
        ),
        (
            geo_with(
                "origin = { lat = 60.0, lon = 4.5 }",
                "origin = { lat = 60.0 }",
            ),
            "frame.origin.lon: required key is missing",
        ),
        (
            geo_with(
                "origin = { lat = 60.0, lon = 4.5 }",
                "orign = { lat = 60.0, lon = 4.5 }",
            ),
            "frame.orign: unknown key (did you mean 'origin'?)",
        ),
        (
            geo_with(
                "[ship]\nposition = { lat = 60.0, lon = 4.5 }",
                "[ship]\nposition = { lat = 60.0 }",
            ),
            "ship.position.lon: required key is missing",
        ),
        (
            geo_with(
                "position = { lat = 60.0, lon = 4.5 }",
                "position = { lat = 60.0, long = 4.5 }",
            ),
            "ship.position.long: unknown key (did you mean 'lon'?)",
        ),
        (
            geo_with(
                "position = { lat = 60.0, lon = 4.5 }",
                "position = { lat = \"60N\", lon = 4.5 }",
            ),
            "ship.position.lat: expected a number, found a string \"60N\"",
        ),
        (
            geo_with(
                "position = { lat = 60.0, lon = 4.5 }",
                "position = { x = 0, lat = 60.0, lon = 4.5 }",
            ),
            "ship.position: a position is either [x, y] (Nm) or { lat, lon } (degrees), not both",
        ),
        (
            geo_with(
                "position = { lat = 60.0, lon = 4.5 }",
                "position = [0, 0]\nlat = 60.0",
            ),
            "ship.lat: unknown key (known keys: position, course, speed, max_turn_rate, draught)",
        ),
        (
            geo_with(
                "position = { lat = 60.2, lon = 4.5 }",
                "position = { lat = 80, lon = 4.5 }",
            ),
            "goal.position = { lat = 80, lon = 4.5 }: 1204.7 Nm from the frame's origin; at most 1000 Nm",
        ),
        (
            geo_with(
                "position = { lat = 60.2, lon = 4.5 }",
                "position = [0, 1500]",
            ),
            "goal.position = [0, 1500]: 1500 Nm from the frame's origin; at most 1000 Nm",
        ),
        (
            GEO.replace("[frame]\norigin = { lat = 60.0, lon = 4.5 }\n", ""),
            "ship.position = { lat = 60, lon = 4.5 }: a latitude/longitude position needs a [frame] with an origin (frame.origin = { lat, lon })",
        ),
    ];
    for (text, want) in cases {
        assert_eq!(toml_err(&text), want);
    }
    // JSON names the same fields.
    let json = |from: &str, to: &str| {
        assert!(GEO_JSON.contains(from), "{from}");
        json_err(&GEO_JSON.replacen(from, to, 1))
    };
    assert_eq!(
        json(
            r#""lat": 60.0, "lon": 4.5}, "course""#,
            r#""lat": 91, "lon": 4.5}, "course""#
        ),
        "ship.position.lat = 91: a latitude must be within [-90, 90] degrees"
    );
    assert_eq!(
        json(r#""lon": 4.52}"#, r#""lon": 181}"#),
        "obstacles[0].center.lon = 181: a longitude must be within [-180, 180] degrees"
    );
    assert_eq!(
        json(
            r#"{"lat": 60.06, "lon": 4.28}"#,
            r#"{"lat": 60.06, "lon": 4.28, "y": 1}"#
        ),
        "obstacles[1].vertices[2]: a position is either [x, y] (Nm) or { lat, lon } (degrees), not both"
    );
    assert_eq!(
        json(r#""frame": {"origin": {"lat": 60.0, "lon": 4.5}},"#, ""),
        "ship.position = {\"lat\": 60, \"lon\": 4.5}: a latitude/longitude position needs a \"frame\" object with an origin (frame.origin = { lat, lon })"
    );
    assert_eq!(
        json(r#""lat": 60.2, "lon": 4.5"#, r#""lat": 60.2, "lon": null"#),
        "goal.position.lon: required key is missing"
    );
}

#[test]
fn the_start_keeps_the_inflated_safety_distance() {
    // 1 Nm (as written) east of a circle's edge is not enough once inflated.
    let text = "[frame]\norigin = { lat = 60, lon = 4.5 }\n[ship]\nposition = [0, 0]\ncourse = 0\n\
                speed = 10\n[goal]\nposition = [0, 12]\n[[obstacles]]\nkind = \"circle\"\n\
                center = [-1.5, 0]\nradius = 0.5\n";
    let m = toml_err(text);
    assert!(
        m.contains("with the frame's scale error, the safety distance is planned as 1.00000"),
        "{m}"
    );
    assert!(!m.contains('\n'));
    // Without the frame it is exactly enough.
    assert!(
        parse_scenario(
            &text.replace("[frame]\norigin = { lat = 60, lon = 4.5 }\n", ""),
            Format::Toml
        )
        .is_ok()
    );
}

#[test]
fn an_island_across_the_antimeridian_stays_one_polygon() {
    // Fiji's longitude: vertices jump from 179.99 to -180 and on.
    let text = "[frame]\norigin = { lat = -16.6, lon = 179.95 }\n[ship]\n\
                position = { lat = -16.7, lon = 179.95 }\ncourse = 0\nspeed = 10\n[goal]\n\
                position = { lat = -16.45, lon = 179.95 }\n[[obstacles]]\nkind = \"polygon\"\n\
                vertices = [{ lat = -16.62, lon = 179.99 }, { lat = -16.62, lon = -180 }, \
                { lat = -16.62, lon = -179.97 }, { lat = -16.58, lon = -179.97 }, \
                { lat = -16.58, lon = 179.99 }]\n";
    let file = parse_scenario_file(text, Format::Toml).unwrap();
    let Obstacle::Polygon(p) = &file.scenario.obstacles[0] else {
        panic!()
    };
    let xs: Vec<f64> = p.vertices().iter().map(|v| v.x).collect();
    // 0.04° to 0.08° east of the origin: 2.3 to 4.6 Nm at 16.6° S, all on one side.
    assert!(xs.iter().all(|&x| (2.0..5.0).contains(&x)), "{xs:?}");
    let plan = seafield::plan(&file.scenario).unwrap();
    assert!(plan.outcome.is_reached());
}

#[test]
fn lines_and_holes_read_in_toml_and_json_and_their_errors_name_the_field() {
    let line = with("[[obstacles]]\nkind = \"line\"\npoints = [[3, 3], [4, 4]]\n");
    let s = parse_scenario(&line, Format::Toml).unwrap();
    assert!(matches!(&s.obstacles[0], Obstacle::Line(l) if l.points().len() == 2));
    let json = r#"{"ship": {"position": [0, 0], "course": 0, "speed": 10},
        "goal": {"position": [0, 12]},
        "obstacles": [
            {"kind": "line", "points": [[3, 3], [4, 4], [5, 3]]},
            {"kind": "polygon", "vertices": [[10, 0], [14, 0], [14, 4], [10, 4]],
             "holes": [[[11, 1], [13, 1], [13, 3]]]}
        ]}"#;
    let s = parse_scenario(json, Format::Json).unwrap();
    assert!(matches!(&s.obstacles[0], Obstacle::Line(l) if l.points().len() == 3));
    assert!(matches!(&s.obstacles[1], Obstacle::Polygon(p) if p.holes().len() == 1));
    // The writer reads back the same.
    for (text, format) in [
        (crate::scenario_to_toml(&s), Format::Toml),
        (crate::scenario_to_json(&s), Format::Json),
    ] {
        assert_eq!(
            parse_scenario(&text, format).unwrap().obstacles,
            s.obstacles
        );
    }
    assert_eq!(
        toml_err(&with("[[obstacles]]\nkind = \"line\"\n")),
        "obstacles[0].points: required key is missing"
    );
    assert_eq!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"line\"\npoints = [[3, 3], [4, 4]]\nradius = 1\n"
        )),
        toml_err(&with(
            "[[obstacles]]\nkind = \"line\"\npoints = [[3, 3], [4, 4]]\nradius = 1\n"
        ))
    );
    assert!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"line\"\npoints = [[3, 3], [4, 4]]\nradius = 1\n"
        ))
        .starts_with("obstacles[0].radius")
    );
    assert!(
        toml_err(&with(
            "[[obstacles]]\nkind = \"circle\"\ncenter = [3, 3]\nradius = 1\nholes = []\n"
        ))
        .starts_with("obstacles[0].holes")
    );
    let bad_hole = with(
        "[[obstacles]]\nkind = \"polygon\"\nvertices = [[10, 0], [14, 0], [14, 4]]\n\
         holes = [[[11, 1], [\"x\", 2], [12, 2]]]\n",
    );
    assert!(
        toml_err(&bad_hole).starts_with("obstacles[0].holes[0][1][0]"),
        "{}",
        toml_err(&bad_hole)
    );
    let outside = with(
        "[[obstacles]]\nkind = \"polygon\"\nvertices = [[10, 0], [14, 0], [14, 4]]\n\
         holes = [[[21, 1], [22, 1], [22, 2]]]\n",
    );
    assert!(
        toml_err(&outside).contains(
            "obstacles[0].holes[0] = 3 vertices: is not inside the outer ring (vertices)"
        ),
        "{}",
        toml_err(&outside)
    );
    assert!(toml_err(&with("[[obstacles]]\nkind = \"lines\"\n")).contains("line"));
}
