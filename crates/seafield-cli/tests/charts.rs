//! `seafield plan --chart FILE.geojson` and `charts = [...]`: GeoJSON hazards in a
//! geographic scenario, checked through the real binary on real files.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{assert_one_line, read_json, run_in};
use serde_json::Value;

/// A scenario about 60° N, 5° E: from the origin 6 Nm due north (0.1°), safety 0.3 Nm.
fn scenario(extra_top: &str, ship_extra: &str) -> String {
    format!(
        "{extra_top}
[frame]
origin = {{ lat = 60.0, lon = 5.0 }}
[ship]
position = {{ lat = 60.0, lon = 5.0 }}
course = 0
speed = 10
{ship_extra}
[goal]
position = {{ lat = 60.1, lon = 5.0 }}
[planner]
safety_distance = 0.3
detection_range = 0.6
"
    )
}

/// A FeatureCollection of the given features (JSON texts).
fn collection(features: &[String]) -> String {
    format!(
        "{{\"type\": \"FeatureCollection\", \"features\": [{}]}}",
        features.join(",")
    )
}

fn feature(geometry: &str, properties: &str) -> String {
    format!("{{\"type\": \"Feature\", \"properties\": {{{properties}}}, \"geometry\": {geometry}}}")
}

/// A square island: `[lon, lat]` corners `lon0..lon1` × `lat0..lat1`, counter-clockwise
/// or clockwise.
fn square(lon0: f64, lat0: f64, lon1: f64, lat1: f64, ccw: bool) -> String {
    let mut c = vec![[lon0, lat0], [lon1, lat0], [lon1, lat1], [lon0, lat1]];
    if !ccw {
        c.reverse();
    }
    c.push(c[0]);
    let s: Vec<String> = c.iter().map(|p| format!("[{}, {}]", p[0], p[1])).collect();
    format!("[{}]", s.join(", "))
}

/// A square island as a Polygon feature without properties (see [`square`]).
fn island(lon0: f64, lat0: f64, lon1: f64, lat1: f64, ccw: bool) -> String {
    feature(
        &format!(
            "{{\"type\": \"Polygon\", \"coordinates\": [{}]}}",
            square(lon0, lat0, lon1, lat1, ccw)
        ),
        "",
    )
}

/// An island across the straight route, from 4.99° to 5.01° E, 60.05° N to 60.052° N.
fn blocking(ccw: bool) -> String {
    island(4.99, 60.05, 5.01, 60.052, ccw)
}

struct Dir {
    _tmp: tempfile::TempDir,
    path: PathBuf,
}

fn dir_with(files: &[(&str, &str)]) -> Dir {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().to_owned();
    for (name, text) in files {
        fs::write(path.join(name), text).unwrap();
    }
    Dir { _tmp: tmp, path }
}

fn plan(dir: &Path, extra: &[&str]) -> common::Run {
    let mut args = vec!["plan", "s.toml", "-o", "r.json"];
    args.extend_from_slice(extra);
    run_in(dir, &args)
}

/// The least distance, Nm, from the report's route (every segment) to a polygon given in
/// the local plane: brute force over every pair of segments, and 0 when a route point is
/// inside.
fn route_distance_to(report: &Value, ring: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = report["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap()))
        .collect();
    let seg_pt = |p: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let l = dx * dx + dy * dy;
        let t = if l == 0.0 {
            0.0
        } else {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l).clamp(0.0, 1.0)
        };
        (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
    };
    let cross = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
    };
    let mut best = f64::INFINITY;
    let n = ring.len();
    for w in pts.windows(2) {
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let (p, q) = (w[0], w[1]);
            let d1 = cross(p, q, a);
            let d2 = cross(p, q, b);
            let d3 = cross(a, b, p);
            let d4 = cross(a, b, q);
            if (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0) {
                return 0.0;
            }
            best = best
                .min(seg_pt(a, p, q))
                .min(seg_pt(b, p, q))
                .min(seg_pt(p, a, b))
                .min(seg_pt(q, a, b));
        }
    }
    best
}

/// How far the report's route strays from the meridian of the start, Nm.
fn farthest_east_or_west(report: &Value) -> f64 {
    report["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["x"].as_f64().unwrap().abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_polygon_either_winding_is_land_in_lon_lat_order() {
    for ccw in [true, false] {
        let d = dir_with(&[
            ("s.toml", &scenario("", "")),
            ("c.geojson", &collection(&[blocking(ccw)])),
        ]);
        let r = plan(&d.path, &["--chart", "c.geojson"]);
        assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
        assert!(
            r.stdout
                .contains("chart c.geojson: 1 hazards from 1 features"),
            "{}",
            r.stdout
        );
        let report = read_json(&d.path.join("r.json"));
        // The island in the plane, as the frame projects it: straight across the route.
        let min = report["min_clearance_nm"].as_f64().unwrap();
        assert!(min >= 0.3, "{min}");
        // The route went round it: it left the meridian by more than half the island.
        let max_x = farthest_east_or_west(&report);
        assert!(max_x > 0.3, "the route did not go round: {max_x}");
    }
}

#[test]
fn lat_lon_swapped_is_refused_naming_the_feature() {
    // [lat, lon] instead of [lon, lat]: latitude 4.99 is fine but 60 as a longitude puts
    // the island far away; a latitude of 60.05 given as the second... write a clearly
    // swapped position out of range instead: [60.05, 95].
    let bad = feature(
        "{\"type\": \"Point\", \"coordinates\": [5.0, 95.0]}",
        "\"radius_nm\": 0.1",
    );
    let d = dir_with(&[
        ("s.toml", &scenario("", "")),
        ("c.geojson", &collection(&[blocking(true), bad])),
    ]);
    let r = plan(&d.path, &["--chart", "c.geojson"]);
    assert_eq!(r.code, 2);
    assert_eq!(
        assert_one_line(&r),
        "seafield: c.geojson: features[1]: [5, 95]: the latitude (second) must be within [-90, 90] degrees (GeoJSON is [lon, lat])"
    );
    // And an island given [lat, lon] lands 3000 Nm away: nothing is in the way.
    let swapped = feature(
        &format!(
            "{{\"type\": \"Polygon\", \"coordinates\": [{}]}}",
            square(60.05, 4.99, 60.052, 5.01, true)
        ),
        "",
    );
    let d = dir_with(&[
        ("s.toml", &scenario("", "")),
        ("c.geojson", &collection(&[swapped])),
    ]);
    let r = plan(&d.path, &["--chart", "c.geojson"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout
            .contains("0 hazards from 1 features (0 deep enough, 1 outside"),
        "{}",
        r.stdout
    );
}

#[test]
fn points_with_radius_and_multi_geometries() {
    let rock = feature(
        "{\"type\": \"Point\", \"coordinates\": [5.0, 60.05]}",
        "\"radius_nm\": 0.2, \"name\": \"rock\"",
    );
    let rocks = feature(
        "{\"type\": \"MultiPoint\", \"coordinates\": [[5.0, 60.03], [5.0, 60.07]]}",
        "",
    );
    let islands = feature(
        &format!(
            "{{\"type\": \"MultiPolygon\", \"coordinates\": [[{}], [{}]]}}",
            square(5.02, 60.02, 5.03, 60.03, true),
            square(4.97, 60.06, 4.98, 60.07, false)
        ),
        "",
    );
    let d = dir_with(&[
        ("s.toml", &scenario("", "")),
        ("c.geojson", &collection(&[rock, rocks, islands])),
    ]);
    let r = plan(&d.path, &["--chart", "c.geojson"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout.contains("5 hazards from 3 features"),
        "{}",
        r.stdout
    );
    let report = read_json(&d.path.join("r.json"));
    assert!(report["min_clearance_nm"].as_f64().unwrap() >= 0.3);
}

#[test]
fn depths_filter_hazards_by_draught_and_under_keel_clearance() {
    // A shoal of 8 m (depth), a DEPARE area from 5 m (DRVAL1), a wreck at 12 m (VALSOU)
    // and an area without depth; the ship draws 6 m with 2.5 m under the keel: 8.5 m.
    let area = |lat: f64, props: &str| {
        feature(
            &format!(
                "{{\"type\": \"Polygon\", \"coordinates\": [{}]}}",
                square(4.99, lat, 5.01, lat + 0.002, true)
            ),
            props,
        )
    };
    let features = [
        area(60.02, "\"depth\": 8"),
        area(60.04, "\"OBJL\": 42, \"DRVAL1\": 5.0, \"DRVAL2\": 10.0"),
        area(60.06, "\"VALSOU\": 12.0"),
        area(60.08, "\"depth\": null"),
    ];
    let chart = collection(&features);
    let d = dir_with(&[
        (
            "s.toml",
            &scenario("charts = [\"c.geojson\"]", "draught = 6.0")
                .replace("[planner]\n", "[planner]\nunder_keel_clearance = 2.5\n"),
        ),
        ("c.geojson", &chart),
    ]);
    let r = plan(&d.path, &[]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout
            .contains("3 hazards from 4 features (1 deep enough"),
        "{}",
        r.stdout
    );
    // Without under-keel clearance the 8 m shoal is deep enough too.
    let d2 = dir_with(&[
        (
            "s.toml",
            &scenario("charts = [\"c.geojson\"]", "draught = 6.0"),
        ),
        ("c.geojson", &chart),
    ]);
    let r = plan(&d2.path, &[]);
    assert!(
        r.stdout
            .contains("2 hazards from 4 features (2 deep enough"),
        "{}",
        r.stdout
    );
    // Depths without a draught: refused, naming the feature.
    let d3 = dir_with(&[
        ("s.toml", &scenario("charts = [\"c.geojson\"]", "")),
        ("c.geojson", &chart),
    ]);
    let r = plan(&d3.path, &[]);
    assert_eq!(r.code, 2);
    let line = assert_one_line(&r);
    assert!(
        line.contains("c.geojson: features[0]: has a depth (depth = 8), so the chart needs the ship's draught: set ship.draught (m)"),
        "{line}"
    );
}

#[test]
fn a_ring_across_the_antimeridian_stays_one_island() {
    // Frame at 16.5° S, 179.95° E (Fiji); an island whose ring jumps 179.99 → -180 →
    // -179.99 lies across the straight route from (179.95, -16.55) to (-179.95, -16.45).
    let s = "
[frame]
origin = { lat = -16.5, lon = 179.95 }
[ship]
position = { lat = -16.6, lon = 180.0 }
course = 0
speed = 10
[goal]
position = { lat = -16.4, lon = -180.0 }
[planner]
safety_distance = 0.3
detection_range = 0.6
";
    let ring = "[[179.98, -16.51], [-179.98, -16.51], [-179.98, -16.49], [-180.0, -16.49], [179.98, -16.49], [179.98, -16.51]]";
    let island = feature(
        &format!("{{\"type\": \"Polygon\", \"coordinates\": [{ring}]}}"),
        "",
    );
    let d = dir_with(&[("s.toml", s), ("c.geojson", &collection(&[island]))]);
    let r = plan(&d.path, &["--chart", "c.geojson"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout.contains("1 hazards from 1 features"),
        "{}",
        r.stdout
    );
    let report = read_json(&d.path.join("r.json"));
    // The island is 2.3 Nm wide, not 21 000 Nm: the route goes round it, close by.
    let len = report["path_length_nm"].as_f64().unwrap();
    assert!(len > 12.0 && len < 15.0, "{len}");
    assert!(report["min_clearance_nm"].as_f64().unwrap() >= 0.3);
}

#[test]
fn bad_charts_are_one_line_naming_the_file_and_feature() {
    let good = blocking(true);
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "not json",
            "{\"type\": \"FeatureCollection\", \"features\": [".into(),
            "seafield: c.geojson: not valid JSON: line 1, column 43: EOF while parsing a list",
        ),
        (
            "not a collection",
            "{\"type\": \"Feature\", \"geometry\": null}".into(),
            "seafield: c.geojson: a chart must be a GeoJSON FeatureCollection, not a \"Feature\"",
        ),
        (
            "unknown geometry",
            collection(&[
                good.clone(),
                feature("{\"type\": \"Circle\", \"coordinates\": [5, 60]}", ""),
            ]),
            "seafield: c.geojson: features[1]: unknown geometry type \"Circle\": a chart has Point, MultiPoint, LineString, MultiLineString, Polygon or MultiPolygon",
        ),
        (
            "short ring",
            collection(&[feature(
                "{\"type\": \"Polygon\", \"coordinates\": [[[5, 60], [5.1, 60], [5, 60]]]}",
                "",
            )]),
            "seafield: c.geojson: features[0]: outer ring has 3 positions: a ring needs at least 4 (3 corners and the first repeated)",
        ),
        (
            "a position of one number",
            collection(&[feature(
                "{\"type\": \"Polygon\", \"coordinates\": [[[5, 60], [5.1], [5.1, 60.1], [5, 60]]]}",
                "",
            )]),
            "seafield: c.geojson: features[0]: outer ring, position 1: a position needs [lon, lat], found 1 number",
        ),
        (
            "an empty point",
            collection(&[feature(
                "{\"type\": \"Point\", \"coordinates\": []}",
                "\"radius_nm\": 0.5",
            )]),
            "seafield: c.geojson: features[0]: not a valid GeoJSON Feature: A position must contain two or more elements, but got `0`",
        ),
        (
            "empty polygon",
            collection(&[feature("{\"type\": \"Polygon\", \"coordinates\": []}", "")]),
            "seafield: c.geojson: features[0]: a polygon needs an outer ring (it has none)",
        ),
        (
            "flat ring",
            collection(&[feature(
                "{\"type\": \"Polygon\", \"coordinates\": [[[5, 60], [5.1, 60], [5.2, 60], [5, 60]]]}",
                "",
            )]),
            "seafield: c.geojson: features[0]: outer ring has no area (its positions are on a line)",
        ),
        (
            "repeated ring",
            collection(&[feature(
                "{\"type\": \"Polygon\", \"coordinates\": [[[5, 60], [5.1, 60], [5.1, 60], [5, 60]]]}",
                "",
            )]),
            "seafield: c.geojson: features[0]: outer ring has 2 distinct positions: a ring needs 3",
        ),
        (
            "open ring",
            collection(&[feature(
                "{\"type\": \"Polygon\", \"coordinates\": [[[5, 60], [5.1, 60], [5.1, 60.1], [5, 60.1]]]}",
                "",
            )]),
            "seafield: c.geojson: features[0]: outer ring is not closed: its last position must repeat the first (RFC 7946)",
        ),
        (
            "longitude out of range",
            collection(&[
                good.clone(),
                good.clone(),
                feature(
                    "{\"type\": \"MultiPolygon\", \"coordinates\": [[[[5, 60], [5.1, 60], [185, 60.1], [5, 60]]]]}",
                    "",
                ),
            ]),
            "seafield: c.geojson: features[2]: polygon 0, outer ring, position 2: [185, 60.1]: the longitude (first) must be within [-180, 180] degrees",
        ),
        (
            "one-number position",
            collection(&[feature("{\"type\": \"Point\", \"coordinates\": [5]}", "")]),
            "seafield: c.geojson: features[0]: not a valid GeoJSON Feature:",
        ),
        (
            "bow tie",
            collection(&[feature(
                "{\"type\": \"Polygon\", \"coordinates\": [[[4.99, 60.05], [5.01, 60.053], [5.01, 60.05], [4.99, 60.052], [4.99, 60.05]]]}",
                "",
            )]),
            "seafield: c.geojson: features[0]: the outer ring crosses itself",
        ),
        (
            "line of one point",
            collection(&[feature(
                "{\"type\": \"LineString\", \"coordinates\": [[5, 60.05]]}",
                "",
            )]),
            "seafield: c.geojson: features[0]: a LineString needs two or more distinct positions, found 1",
        ),
        (
            "bad depth",
            collection(&[feature(
                "{\"type\": \"Point\", \"coordinates\": [5, 60.05]}",
                "\"depth\": \"shallow\"",
            )]),
            "seafield: c.geojson: features[0]: property depth = \"shallow\": a depth must be a number (metres)",
        ),
        (
            "start on land",
            collection(&[feature(
                &format!(
                    "{{\"type\": \"Polygon\", \"coordinates\": [{}]}}",
                    square(4.99, 59.99, 5.01, 60.01, true)
                ),
                "",
            )]),
            "seafield: ship.position = [0, 0]: is inside obstacles[0] (features[0] of c.geojson)",
        ),
    ];
    for (what, text, expected) in cases {
        let d = dir_with(&[("s.toml", &scenario("", "")), ("c.geojson", &text)]);
        let r = plan(&d.path, &["--chart", "c.geojson"]);
        assert_eq!(r.code, 2, "{what}: {}", r.stderr);
        let line = assert_one_line(&r);
        assert!(line.starts_with(expected), "{what}: {line}");
        assert!(
            !d.path.join("r.json").exists(),
            "{what}: a report was written"
        );
    }
    // Start on land: the validation names the chart's feature.
    let d = dir_with(&[
        ("s.toml", &scenario("", "")),
        (
            "c.geojson",
            &collection(&[feature(
                &format!(
                    "{{\"type\": \"Polygon\", \"coordinates\": [{}]}}",
                    square(4.99, 59.99, 5.01, 60.01, true)
                ),
                "",
            )]),
        ),
    ]);
    let line = assert_one_line(&plan(&d.path, &["--chart", "c.geojson"])).to_owned();
    assert!(
        line.contains("is inside obstacles[0] (features[0] of c.geojson)"),
        "{line}"
    );
    // Unreadable, and without a frame.
    let d = dir_with(&[("s.toml", &scenario("", ""))]);
    let r = plan(&d.path, &["--chart", "missing.geojson"]);
    assert_eq!(r.code, 2);
    assert_eq!(
        assert_one_line(&r),
        "seafield: missing.geojson: cannot read: No such file or directory"
    );
    let plane = "[ship]\nposition = [0, 0]\ncourse = 0\nspeed = 10\n[goal]\nposition = [0, 5]\n";
    let d = dir_with(&[("s.toml", plane), ("c.geojson", &collection(&[good]))]);
    let r = plan(&d.path, &["--chart", "c.geojson"]);
    assert_eq!(r.code, 2);
    assert!(
        assert_one_line(&r)
            .contains("c.geojson: a chart needs a geographic scenario, with a [frame]"),
        "{}",
        r.stderr
    );
    // In the scenario's charts, the scenario file is named too.
    let d = dir_with(&[("s.toml", &scenario("charts = [\"nope.geojson\"]", ""))]);
    let r = plan(&d.path, &[]);
    assert_eq!(
        assert_one_line(&r),
        format!(
            "seafield: s.toml: {}: cannot read: No such file or directory",
            Path::new("nope.geojson").display()
        )
    );
}

/// A breakwater given as a line across the route, from 4.99° to 5.01° E at 60.05° N: the
/// route goes round an end of it, and no segment comes within the safety distance of the
/// line (brute force over the line as the frame projects it).
#[test]
fn a_line_is_a_hazard_kept_at_the_safety_distance() {
    let breakwater = feature(
        "{\"type\": \"LineString\", \"coordinates\": [[4.99, 60.05], [5.0, 60.0502], [5.01, 60.05]]}",
        "",
    );
    let d = dir_with(&[
        ("s.toml", &scenario("", "")),
        ("c.geojson", &collection(&[breakwater])),
    ]);
    let r = plan(&d.path, &["--chart", "c.geojson"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout
            .contains("chart c.geojson: 1 hazards from 1 features"),
        "{}",
        r.stdout
    );
    let report = read_json(&d.path.join("r.json"));
    assert!(report["min_clearance_nm"].as_f64().unwrap() >= 0.3);
    // The line, projected by an independent equirectangular approximation accurate to
    // well under 1 % over these 0.6 Nm (cos 60° = 0.5: 0.01° of longitude = 0.3 Nm).
    let nm = |lon: f64, lat: f64| ((lon - 5.0) * 60.0 * 0.5, (lat - 60.0) * 60.0);
    let line = [nm(4.99, 60.05), nm(5.0, 60.0502), nm(5.01, 60.05)];
    // A closed ring of the line there and back: its edges are the line's, twice.
    let ring = [line[0], line[1], line[2], line[1]];
    let least = route_distance_to(&report, &ring);
    assert!(least >= 0.3 * 0.99, "{least} Nm from the breakwater");
    let max_x = farthest_east_or_west(&report);
    assert!(max_x > 0.3, "the route did not go round: {max_x}");
}

/// An atoll: a ring of land round a lagoon. A goal in the lagoon is water, not land: with
/// no way in it is unreachable (proved), with a channel through the ring it is reached.
#[test]
fn a_hole_is_water_reachable_only_through_a_gap() {
    // Goal at 60.1° N, 5° E in a lagoon 0.02° × 0.02° (about 0.6 × 1.2 Nm); land 0.01° wide.
    let outer = square(4.97, 60.08, 5.03, 60.12, true);
    let hole = square(4.985, 60.09, 5.015, 60.11, false);
    let closed = feature(
        &format!("{{\"type\": \"Polygon\", \"coordinates\": [{outer}, {hole}]}}"),
        "",
    );
    let d = dir_with(&[
        ("s.toml", &scenario("", "")),
        ("c.geojson", &collection(&[closed])),
    ]);
    let r = plan(&d.path, &["--chart", "c.geojson"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let report = read_json(&d.path.join("r.json"));
    assert_eq!(report["status"], "unreachable", "{report}");
    // The same atoll cut in two by a channel 0.03° of longitude wide (0.9 Nm) along the
    // meridian: two C-shaped islands whose holes open into it.
    let west = "[[4.97, 60.08], [4.985, 60.08], [4.985, 60.09], [4.985, 60.11], [4.985, 60.12], [4.97, 60.12], [4.97, 60.08]]";
    let east = "[[5.015, 60.08], [5.03, 60.08], [5.03, 60.12], [5.015, 60.12], [5.015, 60.11], [5.015, 60.09], [5.015, 60.08]]";
    let open = [west, east]
        .iter()
        .map(|r| {
            feature(
                &format!("{{\"type\": \"Polygon\", \"coordinates\": [{r}]}}"),
                "",
            )
        })
        .collect::<Vec<_>>();
    let d = dir_with(&[
        ("s.toml", &scenario("", "")),
        ("c.geojson", &collection(&open)),
    ]);
    let r = plan(&d.path, &["--chart", "c.geojson"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let report = read_json(&d.path.join("r.json"));
    assert_eq!(report["status"], "reached");
    assert!(report["min_clearance_nm"].as_f64().unwrap() >= 0.3);
}

/// The bundled example: through Hjeltefjorden into Bergen, reached, and every segment of
/// the route keeps the safety distance from every polygon of the chart as loaded
/// (brute force over the plane's polygons, independent of the planner's index).
#[test]
fn the_bergen_example_is_reached_and_keeps_off_the_land() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r.json");
    let r = run_in(
        &root,
        &[
            "plan",
            "examples/geo/bergen-hjeltefjorden.toml",
            "-o",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let report = read_json(&out);
    assert_eq!(report["status"], "reached");
    // Every polygon of the chart within the region, as the library loads it.
    let file =
        seafield_io::read_scenario_file(&root.join("examples/geo/bergen-hjeltefjorden.toml"))
            .unwrap();
    let (polygons, least, safety) = land_clearance(&file, &report);
    assert!(polygons > 200, "{polygons}");
    assert!(least >= safety, "{least} < {safety}");
}

/// The number of the scenario's polygons (its chart's land, as loaded), the route's least
/// distance to them (brute force over every ring, independent of the planner's index) and
/// the safety distance as written.
fn land_clearance(file: &seafield_io::ScenarioFile, report: &Value) -> (usize, f64, f64) {
    let safety = file
        .framed
        .as_ref()
        .unwrap()
        .earth
        .planner
        .safety_distance_nm;
    let polygons: Vec<Vec<(f64, f64)>> = file
        .scenario
        .obstacles
        .iter()
        .filter_map(|o| match o {
            seafield::Obstacle::Polygon(p) => {
                Some(p.vertices().iter().map(|v| (v.x, v.y)).collect())
            }
            _ => None,
        })
        .collect();
    let least = polygons
        .iter()
        .map(|ring| route_distance_to(report, ring))
        .fold(f64::INFINITY, f64::min);
    (polygons.len(), least, safety)
}

/// A turn-limited ship through the narrows of a real archipelago (tests/data: Chile's
/// Chonos islands, 81 polygons). At her first stall the global guide's path was followed
/// with settled turns, which missed the narrows; the next path, with settled turns again,
/// missed them too, and the third went round the islands: 33.06 Nm against a shortest
/// safe path of 21.09. A path out of a stall on a guide's path is now turned in full:
/// 21.04 Nm. Found by a check of 150 real-coast routes against an independent program.
#[test]
fn a_turn_limited_ship_takes_the_narrows_of_an_archipelago() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r.json");
    let r = run_in(
        &data,
        &["plan", "chonos-narrows.toml", "-o", out.to_str().unwrap()],
    );
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let report = read_json(&out);
    assert_eq!(report["status"], "reached");
    let ratio = report["length_ratio"].as_f64().unwrap();
    assert!(ratio < 1.1, "length ratio {ratio}");
    let file = seafield_io::read_scenario_file(&data.join("chonos-narrows.toml")).unwrap();
    let (polygons, least, safety) = land_clearance(&file, &report);
    assert!(polygons > 50, "{polygons}");
    assert!(least >= safety, "{least} < {safety}");
}

/// An island 9 Nm east of the route (5.3° E at 60.05° N).
fn island_to_the_east() -> String {
    island(5.3, 60.05, 5.31, 60.052, true)
}

#[test]
fn a_goal_cut_off_by_the_charts_fence_says_a_wider_margin_may_help() {
    // Land from 4.5° to 5.5° E (about 30 Nm) across the route at 60.05° N: within 2 Nm of
    // start and goal the region's fence closes it on both sides, so no way round is left.
    let d = dir_with(&[
        ("s.toml", &scenario("charts = [\"c.geojson\"]", "")),
        (
            "c.geojson",
            &collection(&[island(4.5, 60.05, 5.5, 60.052, true)]),
        ),
    ]);
    let r = plan(&d.path, &["--chart-margin", "2"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let line = assert_one_line(&r);
    assert!(line.contains("not reached (unreachable)"), "{line}");
    assert!(line.contains("--chart-margin"), "{line}");
    // With the whole of the land in the region the ship goes round its end.
    let r = plan(&d.path, &["--chart-margin", "25"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    // An enclosed goal without charts: the proof alone, no word of margins.
    let enclosed =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/traps/enclosed-goal.toml");
    let r = run_in(
        &d.path,
        &["plan", enclosed.to_str().unwrap(), "-o", "e.json"],
    );
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let line = assert_one_line(&r);
    assert!(line.contains("not reached (unreachable)"), "{line}");
    assert!(!line.contains("margin"), "{line}");
}

#[test]
fn chart_margin_on_the_command_line_overrides_the_scenarios() {
    // The scenario's own chart, loaded within its chart_margin of 12 Nm: the island is in.
    let d = dir_with(&[
        (
            "s.toml",
            &scenario("charts = [\"c.geojson\"]\nchart_margin = 12", ""),
        ),
        ("c.geojson", &collection(&[island_to_the_east()])),
    ]);
    let r = plan(&d.path, &[]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout.contains(
            "1 hazards from 1 features (0 deep enough, 0 outside the region within 12 Nm"
        ),
        "{}",
        r.stdout
    );
    // --chart-margin 2: the same chart, the island beyond the region.
    let r = plan(&d.path, &["--chart-margin", "2"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout
            .contains("0 hazards from 1 features (0 deep enough, 1 outside the region within 2 Nm"),
        "{}",
        r.stdout
    );
    // And for --chart files too.
    let d = dir_with(&[
        ("s.toml", &scenario("", "")),
        ("c.geojson", &collection(&[island_to_the_east()])),
    ]);
    let r = plan(&d.path, &["--chart", "c.geojson", "--chart-margin", "2"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout.contains("1 outside the region within 2 Nm"),
        "{}",
        r.stdout
    );
    // A margin that is no length: one line, exit 2.
    for bad in ["nan", "-3", "0", "1001", "1e5"] {
        let r = plan(&d.path, &["--chart", "c.geojson", "--chart-margin", bad]);
        assert_eq!(r.code, 2, "{bad}: {}{}", r.stdout, r.stderr);
        let line = assert_one_line(&r);
        assert!(line.contains("--chart-margin"), "{line}");
    }
}

#[test]
fn no_output_overwrites_a_chart_of_the_scenario_or_an_input_under_another_name() {
    let chart = collection(&[island(4.99, 60.05, 5.01, 60.06, true)]);
    let d = dir_with(&[
        ("s.toml", &scenario("charts = [\"c.geojson\"]", "")),
        ("c.geojson", &chart),
    ]);
    // The scenario's own chart, as the report or as the CSV.
    for args in [
        &["plan", "s.toml", "-o", "c.geojson"][..],
        &["plan", "s.toml", "-o", "r.json", "--csv", "./c.geojson"],
    ] {
        let r = run_in(&d.path, args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(
            assert_one_line(&r).contains("would overwrite the chart"),
            "{}",
            r.stderr
        );
        assert_eq!(fs::read_to_string(d.path.join("c.geojson")).unwrap(), chart);
    }
    // A hard link to the scenario is the scenario.
    fs::hard_link(d.path.join("s.toml"), d.path.join("same.toml")).unwrap();
    let before = fs::read_to_string(d.path.join("s.toml")).unwrap();
    let r = run_in(&d.path, &["plan", "s.toml", "-o", "same.toml"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(assert_one_line(&r).contains("would overwrite the scenario file"));
    assert_eq!(fs::read_to_string(d.path.join("s.toml")).unwrap(), before);
}

#[test]
fn an_empty_chart_name_is_refused_naming_its_key() {
    let d = dir_with(&[("s.toml", &scenario("charts = [\"a.geojson\", \" \"]", ""))]);
    let r = plan(&d.path, &[]);
    assert_eq!(r.code, 2, "{}", r.stdout);
    let line = assert_one_line(&r);
    assert!(
        line.contains("s.toml: charts[1] = \" \": must name a GeoJSON file"),
        "{line}"
    );
}
