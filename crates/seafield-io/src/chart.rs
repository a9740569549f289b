//! Charts: the hazards of a GeoJSON file (RFC 7946, longitude then latitude, WGS84) as
//! obstacles of a geographic scenario.
//!
//! A chart is a `FeatureCollection`, read with the `geojson` crate feature by feature (so
//! that an error can name the feature). Its geometries become obstacles in the scenario's
//! [`Frame`]:
//!
//! | geometry | obstacle |
//! | --- | --- |
//! | `Polygon`, `MultiPolygon` | one polygon per outer ring, with its holes (land with its lakes, an atoll with its lagoon) |
//! | `Point`, `MultiPoint` | a circle of the feature's `radius_nm` property (Nm; 0 when absent: a point kept at the safety distance) |
//! | `LineString`, `MultiLineString` | a line (a breakwater, a cable, a coastline given as a line): kept at the safety distance, no inside |
//!
//! # Depths
//! A feature with a depth, in metres, is a hazard only when it is shallower than the ship's
//! draught plus the under-keel clearance ([`ChartOptions`]); the depth is its `depth`
//! property, else S-57's `DRVAL1` (the shallowest depth of a `DEPARE` area), else `VALSOU`
//! (the sounding over a wreck, rock or obstruction). A feature without one (or with `null`)
//! is always a hazard. A chart with depths needs the ship's draught.
//!
//! # Only the region about the route
//! A chart may be far larger than a passage (a country's coast, the world): only its part
//! within a [`ChartRegion`] is loaded, the rectangle about the start and goal widened by
//! [`ChartOptions::margin_nm`] in the frame's plane. Features are first tested by their
//! bounding box in longitude and latitude (nothing is projected for most of a world file),
//! then clipped: in longitude and latitude to a box well outside the region (so that
//! nothing is projected from the far side of the Earth), then exactly to the region in the
//! plane (`geo`'s boolean operations), where edges are straight lines as for every polygon.
//! The cut edges lie on the region's border: land beyond it is not known, so a route must
//! stay inside the region less the safety distance ([`ChartRegion::first_outside`]).
//!
//! # Holes
//! A hole (a lake, a lagoon) is water: a route may be planned into it through a gap in its
//! polygon, and a start or goal in it is in open water. A hole the clip leaves as a sliver
//! (under 3 vertices or no area) is filled, the safe side.
//!
//! # Units
//! Degrees in the file, metres for depths and draughts, Nm in the plane.

use std::path::Path;

use geo::BooleanOps;
use seafield::{Circle, Frame, Obstacle, Polygon, Polyline, Vec2};
use serde::Deserialize;
use serde_json::value::RawValue;

/// The default [`ChartOptions::margin_nm`]: 10 Nm about the start and the goal.
pub const DEFAULT_CHART_MARGIN_NM: f64 = 10.0;

/// The width of the strips that fence a chart's region in ([`ChartRegion::fence`]), Nm.
pub const FENCE_WIDTH_NM: f64 = 0.5;

/// Geometry types a chart may hold.
const GEOMETRY_TYPES: [&str; 7] = [
    "Point",
    "MultiPoint",
    "LineString",
    "MultiLineString",
    "Polygon",
    "MultiPolygon",
    "GeometryCollection",
];

/// How a chart is read.
///
/// # Units
/// Nm for the margin, metres for the draught and the clearance.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartOptions {
    /// How far beyond the start–goal rectangle the chart is loaded, Nm (`chart_margin`).
    pub margin_nm: f64,
    /// The ship's draught, m (`ship.draught`); needed for features with a depth.
    pub draught_m: Option<f64>,
    /// The least water under the keel, m (`planner.under_keel_clearance`), default 0.
    pub under_keel_clearance_m: f64,
}

impl Default for ChartOptions {
    fn default() -> Self {
        ChartOptions {
            margin_nm: DEFAULT_CHART_MARGIN_NM,
            draught_m: None,
            under_keel_clearance_m: 0.0,
        }
    }
}

impl ChartOptions {
    /// The least depth that is safe water, m: the draught plus the under-keel clearance.
    pub fn least_depth_m(&self) -> Option<f64> {
        self.draught_m.map(|d| d + self.under_keel_clearance_m)
    }
}

/// The rectangle of the frame's plane within which charts are loaded.
///
/// # Units
/// Nm, x east, y north.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChartRegion {
    /// South-west corner.
    pub min: Vec2,
    /// North-east corner.
    pub max: Vec2,
}

impl ChartRegion {
    /// The bounding rectangle of `points` widened by `margin_nm` on every side.
    pub fn about(points: &[Vec2], margin_nm: f64) -> ChartRegion {
        let mut min = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut max = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in points {
            min = Vec2::new(min.x.min(p.x), min.y.min(p.y));
            max = Vec2::new(max.x.max(p.x), max.y.max(p.y));
        }
        ChartRegion {
            min: Vec2::new(min.x - margin_nm, min.y - margin_nm),
            max: Vec2::new(max.x + margin_nm, max.y + margin_nm),
        }
    }

    /// True when `p` is inside the region shrunk by `inset_nm` (borders included).
    pub fn contains(&self, p: Vec2, inset_nm: f64) -> bool {
        p.x >= self.min.x + inset_nm
            && p.x <= self.max.x - inset_nm
            && p.y >= self.min.y + inset_nm
            && p.y <= self.max.y - inset_nm
    }

    /// The index of the first of `points` outside the region shrunk by `inset_nm`: from
    /// there on the route may be near land that was not loaded. The shrunk region is
    /// convex, so a route whose points are all inside it lies inside it.
    pub fn first_outside(&self, points: &[Vec2], inset_nm: f64) -> Option<usize> {
        points.iter().position(|&p| !self.contains(p, inset_nm))
    }

    /// Four strips of [`FENCE_WIDTH_NM`] just outside the region, on its four sides
    /// (overlapping at the corners): obstacles that keep a route inside the region, less
    /// the safety distance, since nothing of a chart is known beyond it.
    pub fn fence(&self) -> Vec<Polygon> {
        let w = FENCE_WIDTH_NM;
        let (a, b) = (self.min, self.max);
        let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
            Polygon::new(vec![
                Vec2::new(x0, y0),
                Vec2::new(x1, y0),
                Vec2::new(x1, y1),
                Vec2::new(x0, y1),
            ])
        };
        vec![
            rect(a.x - w, a.y - w, b.x + w, a.y),
            rect(a.x - w, b.y, b.x + w, b.y + w),
            rect(a.x - w, a.y, a.x, b.y),
            rect(b.x, a.y, b.x + w, b.y),
        ]
    }

    fn corners(&self) -> [Vec2; 4] {
        [
            self.min,
            Vec2::new(self.max.x, self.min.y),
            self.max,
            Vec2::new(self.min.x, self.max.y),
        ]
    }
}

/// What a chart gave.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Chart {
    /// The hazards within the region, in the frame's plane.
    pub obstacles: Vec<Obstacle>,
    /// For each obstacle, the index of the feature it came from.
    pub feature_of: Vec<usize>,
    /// The features in the file.
    pub features: usize,
    /// Features left out as deep enough (their depth at least the draught plus the
    /// under-keel clearance).
    pub deep: usize,
    /// Features left out as wholly outside the region.
    pub outside: usize,
}

/// A chart that cannot be used. Displays as one line naming the file and, for a feature,
/// its 0-based index: `x.geojson: features[3]: ...`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ChartError {
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Read {
        /// The file, as given.
        file: String,
        /// The system's message.
        message: String,
    },
    /// Not JSON, or not a GeoJSON FeatureCollection.
    #[error("{file}: {message}")]
    Document {
        /// The file, as given.
        file: String,
        /// What is wrong, with a line and column where JSON's syntax is broken.
        message: String,
    },
    /// One feature is wrong.
    #[error("{file}: features[{index}]: {problem}")]
    Feature {
        /// The file, as given.
        file: String,
        /// 0-based index in `features`.
        index: usize,
        /// What is wrong.
        problem: String,
    },
}

/// Reads the chart in `path` for a scenario in `frame`: the hazards within `region`.
///
/// # Errors
/// An unreadable file, and everything [`parse_chart`] refuses.
pub fn read_chart(
    path: &Path,
    frame: &Frame,
    region: &ChartRegion,
    opts: &ChartOptions,
) -> Result<Chart, ChartError> {
    let file = path.display().to_string();
    let text = crate::read_input(path).map_err(|e| ChartError::Read {
        file: file.clone(),
        message: crate::error::io_message(&e),
    })?;
    let text = std::str::from_utf8(&text).map_err(|e| ChartError::Document {
        file: file.clone(),
        message: format!(
            "not UTF-8 text (invalid byte at offset {}): GeoJSON is UTF-8",
            e.valid_up_to()
        ),
    })?;
    parse_chart(text, &file, frame, region, opts)
}

#[derive(Deserialize)]
struct RawCollection<'a> {
    #[serde(rename = "type")]
    ty: Option<String>,
    #[serde(borrow)]
    features: Option<Vec<&'a RawValue>>,
}

/// Parses a chart from GeoJSON text; `file` names it in errors.
///
/// # Errors
/// Text that is not JSON, a document that is not a FeatureCollection, and, naming the
/// feature: a feature the `geojson` crate cannot read (an unknown geometry type, a position
/// of fewer than two numbers), a `GeometryCollection`, a line, a longitude outside
/// [-180, 180] or a latitude outside [-90, 90], a ring of fewer than four positions, not
/// closed, with fewer than three distinct positions or no area, a polygon that crosses
/// itself, a depth or radius that is not a number, and a depth without
/// [`ChartOptions::draught_m`].
pub fn parse_chart(
    text: &str,
    file: &str,
    frame: &Frame,
    region: &ChartRegion,
    opts: &ChartOptions,
) -> Result<Chart, ChartError> {
    let doc_err = |message: String| ChartError::Document {
        file: file.to_owned(),
        message,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let raw: RawCollection<'_> = serde_json::from_str(text).map_err(|e| {
        if e.is_syntax() || e.is_eof() {
            doc_err(format!(
                "not valid JSON: line {}, column {}: {}",
                e.line(),
                e.column(),
                json_message(&e)
            ))
        } else {
            doc_err(format!(
                "not a GeoJSON FeatureCollection: {}",
                json_message(&e)
            ))
        }
    })?;
    match raw.ty.as_deref() {
        Some("FeatureCollection") => {}
        Some(other) => {
            return Err(doc_err(format!(
                "a chart must be a GeoJSON FeatureCollection, not a {}",
                crate::text::quote(other)
            )));
        }
        None => {
            return Err(doc_err(
                "a chart must be a GeoJSON FeatureCollection (no \"type\")".into(),
            ));
        }
    }
    let features = raw
        .features
        .ok_or_else(|| doc_err("a FeatureCollection needs \"features\" (an array)".into()))?;
    let clip = Clip::new(frame, region);
    let mut chart = Chart {
        features: features.len(),
        ..Chart::default()
    };
    for (index, raw) in features.iter().enumerate() {
        let at = |problem: String| ChartError::Feature {
            file: file.to_owned(),
            index,
            problem,
        };
        let feature: geojson::Feature =
            serde_json::from_str(raw.get()).map_err(|e| at(feature_problem(raw.get(), &e)))?;
        read_feature(&feature, &clip, opts, &mut chart, index).map_err(at)?;
    }
    Ok(chart)
}

/// Why the `geojson` crate could not read a feature, in the user's terms.
fn feature_problem(raw: &str, e: &serde_json::Error) -> String {
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(raw) {
        if v.get("type").and_then(|t| t.as_str()) != Some("Feature") {
            return "not a GeoJSON Feature (\"type\" must be \"Feature\")".into();
        }
        if let Some(t) = v
            .get("geometry")
            .and_then(|g| g.get("type"))
            .and_then(|t| t.as_str())
            && !GEOMETRY_TYPES.contains(&t)
        {
            return format!(
                "unknown geometry type {}: a chart has Point, MultiPoint, LineString, MultiLineString, Polygon or MultiPolygon",
                crate::text::quote(t)
            );
        }
    }
    format!("not a valid GeoJSON Feature: {}", json_message(e))
}

fn json_message(e: &serde_json::Error) -> String {
    let s = e.to_string();
    let s = match s.rfind(" at line ") {
        Some(i) if e.line() > 0 => &s[..i],
        _ => &s,
    };
    crate::text::one_line(s)
}

/// The feature's depth property (m): `depth`, else `DRVAL1`, else `VALSOU`.
fn depth_of(feature: &geojson::Feature) -> Result<Option<(&'static str, f64)>, String> {
    for key in ["depth", "DRVAL1", "VALSOU"] {
        match feature.property(key) {
            None | Some(serde_json::Value::Null) => continue,
            Some(v) => {
                return match v.as_f64().filter(|d| d.is_finite()) {
                    Some(d) => Ok(Some((key, d))),
                    None => Err(format!(
                        "property {key} = {v}: a depth must be a number (metres)"
                    )),
                };
            }
        }
    }
    Ok(None)
}

fn radius_of(feature: &geojson::Feature) -> Result<f64, String> {
    match feature.property("radius_nm") {
        None | Some(serde_json::Value::Null) => Ok(0.0),
        Some(v) => v
            .as_f64()
            .filter(|r| r.is_finite() && *r >= 0.0)
            .ok_or_else(|| {
                format!("property radius_nm = {v}: must be a number >= 0 (nautical miles)")
            }),
    }
}

fn read_feature(
    feature: &geojson::Feature,
    clip: &Clip,
    opts: &ChartOptions,
    chart: &mut Chart,
    index: usize,
) -> Result<(), String> {
    use geojson::GeometryValue as G;
    let Some(geometry) = &feature.geometry else {
        // A feature without a geometry marks nothing.
        return Ok(());
    };
    // Every position is checked, hazard or not: a broken file is refused as a whole.
    check_geometry(&geometry.value)?;
    if let Some((key, depth)) = depth_of(feature)? {
        let Some(least) = opts.least_depth_m() else {
            return Err(format!(
                "has a depth ({key} = {}), so the chart needs the ship's draught: set ship.draught (m)",
                seafield::model::fmt_num(depth)
            ));
        };
        if depth >= least {
            chart.deep += 1;
            return Ok(());
        }
    }
    let before = chart.obstacles.len();
    let mut near = false;
    match &geometry.value {
        G::Point { coordinates } => {
            near |= point(coordinates, radius_of(feature)?, clip, chart);
        }
        G::MultiPoint { coordinates } => {
            let r = radius_of(feature)?;
            for p in coordinates {
                near |= point(p, r, clip, chart);
            }
        }
        G::Polygon { coordinates } => {
            near |= polygon(coordinates, clip, chart).map_err(|e| e.to_string())?;
        }
        G::MultiPolygon { coordinates } => {
            for (k, p) in coordinates.iter().enumerate() {
                near |= polygon(p, clip, chart).map_err(|e| format!("polygon {k}: {e}"))?;
            }
        }
        G::LineString { coordinates } => {
            near |= line(coordinates, clip, chart);
        }
        G::MultiLineString { coordinates } => {
            for l in coordinates {
                near |= line(l, clip, chart);
            }
        }
        G::GeometryCollection { .. } => {
            return Err(
                "GeometryCollection is not supported: give each geometry its own feature".into(),
            );
        }
    }
    if !near {
        chart.outside += 1;
    }
    let added = chart.obstacles.len() - before;
    chart.feature_of.extend(std::iter::repeat_n(index, added));
    Ok(())
}

/// Checks every position of `g`: two or more numbers, longitude in [-180, 180], latitude
/// in [-90, 90]; and every ring of a polygon.
fn check_geometry(g: &geojson::GeometryValue) -> Result<(), String> {
    use geojson::GeometryValue as G;
    let positions = |ps: &[geojson::Position], what: &str| -> Result<(), String> {
        for (j, p) in ps.iter().enumerate() {
            check_position(p).map_err(|e| format!("{what}position {j}: {e}"))?;
        }
        Ok(())
    };
    match g {
        G::Point { coordinates } => check_position(coordinates),
        G::MultiPoint { coordinates } => positions(coordinates, ""),
        G::LineString { coordinates } => check_line(coordinates, "", positions),
        G::MultiLineString { coordinates } => {
            for (k, l) in coordinates.iter().enumerate() {
                check_line(l, &format!("line {k}, "), positions)?;
            }
            Ok(())
        }
        G::Polygon { coordinates } => check_polygon(coordinates, ""),
        G::MultiPolygon { coordinates } => {
            for (k, p) in coordinates.iter().enumerate() {
                check_polygon(p, &format!("polygon {k}, "))?;
            }
            Ok(())
        }
        G::GeometryCollection { .. } => Ok(()),
    }
}

/// A line's positions, and at least two distinct ones (RFC 7946, 3.1.4).
fn check_line(
    ps: &[geojson::Position],
    what: &str,
    positions: impl Fn(&[geojson::Position], &str) -> Result<(), String>,
) -> Result<(), String> {
    positions(ps, what)?;
    let distinct = ps.iter().any(|p| p[0] != ps[0][0] || p[1] != ps[0][1]);
    if ps.len() < 2 || !distinct {
        return Err(format!(
            "{what}a LineString needs two or more distinct positions, found {}",
            ps.len()
        ));
    }
    Ok(())
}

fn check_position(p: &geojson::Position) -> Result<(), String> {
    let &[lon, lat, ..] = p.as_slice() else {
        return Err(format!(
            "a position needs [lon, lat], found {} number{}",
            p.as_slice().len(),
            if p.as_slice().len() == 1 { "" } else { "s" }
        ));
    };
    let shown = || {
        format!(
            "[{}, {}]",
            seafield::model::fmt_num(lon),
            seafield::model::fmt_num(lat)
        )
    };
    if !(lon.is_finite() && (-180.0..=180.0).contains(&lon)) {
        return Err(format!(
            "{}: the longitude (first) must be within [-180, 180] degrees",
            shown()
        ));
    }
    if !(lat.is_finite() && (-90.0..=90.0).contains(&lat)) {
        return Err(format!(
            "{}: the latitude (second) must be within [-90, 90] degrees (GeoJSON is [lon, lat])",
            shown()
        ));
    }
    Ok(())
}

fn check_polygon(rings: &[Vec<geojson::Position>], what: &str) -> Result<(), String> {
    if rings.is_empty() {
        return Err(format!("{what}a polygon needs an outer ring (it has none)"));
    }
    for (k, ring) in rings.iter().enumerate() {
        let name = if k == 0 {
            format!("{what}outer ring")
        } else {
            format!("{what}hole {}", k - 1)
        };
        for (j, p) in ring.iter().enumerate() {
            check_position(p).map_err(|e| format!("{name}, position {j}: {e}"))?;
        }
        if ring.len() < 4 {
            return Err(format!(
                "{name} has {} positions: a ring needs at least 4 (3 corners and the first repeated)",
                ring.len()
            ));
        }
        let (first, last) = (&ring[0], &ring[ring.len() - 1]);
        if first[0] != last[0] || first[1] != last[1] {
            return Err(format!(
                "{name} is not closed: its last position must repeat the first (RFC 7946)"
            ));
        }
        let mut distinct: Vec<(f64, f64)> = Vec::with_capacity(4);
        for p in &ring[..ring.len() - 1] {
            let q = (p[0], p[1]);
            if !distinct.contains(&q) {
                distinct.push(q);
                if distinct.len() == 3 {
                    break;
                }
            }
        }
        if distinct.len() < 3 {
            return Err(format!(
                "{name} has {} distinct positions: a ring needs 3",
                distinct.len()
            ));
        }
        let lons = unwrap_lons(ring, ring[0][0]);
        let area: f64 = (0..ring.len() - 1)
            .map(|i| lons[i] * ring[i + 1][1] - lons[i + 1] * ring[i][1])
            .sum();
        if area == 0.0 {
            return Err(format!("{name} has no area (its positions are on a line)"));
        }
    }
    Ok(())
}

/// The longitudes of `ring` made continuous: the first within 180° of `about`, each next
/// one within 180° of the one before (a ring across the antimeridian stays whole).
fn unwrap_lons(ring: &[geojson::Position], about: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(ring.len());
    let mut prev = about;
    for p in ring {
        let l = prev + seafield::frame::wrap_lon(p[0] - prev);
        out.push(l);
        prev = l;
    }
    out
}

/// The region, in the plane and as a box of longitude (relative to the frame's origin,
/// continuous) and latitude well outside it.
struct Clip<'a> {
    frame: &'a Frame,
    region: ChartRegion,
    /// West, south, east, north: longitudes relative to the origin's.
    boxed: [f64; 4],
    /// The box covers every longitude (the region is near a pole).
    all_lons: bool,
}

impl<'a> Clip<'a> {
    fn new(frame: &'a Frame, region: &ChartRegion) -> Clip<'a> {
        let (mut w, mut s, mut e, mut n) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        let c = region.corners();
        const PER_SIDE: usize = 32;
        for k in 0..4 {
            let (a, b) = (c[k], c[(k + 1) % 4]);
            for j in 0..PER_SIDE {
                let t = j as f64 / PER_SIDE as f64;
                let p = a + (b - a) * t;
                let (lat, lon) = frame.to_geo(p);
                let dl = seafield::frame::wrap_lon(lon - frame.origin_lon_deg);
                w = w.min(dl);
                e = e.max(dl);
                s = s.min(lat);
                n = n.max(lat);
            }
        }
        // Half the span again on every side (and a little for tiny regions): the box's
        // sides, and the edges a clip leaves along them, stay far outside the region.
        let (pw, ph) = (0.5 * (e - w) + 0.01, 0.5 * (n - s) + 0.01);
        let mut boxed = [w - pw, (s - ph).max(-90.0), e + pw, (n + ph).min(90.0)];
        let pole_near = |lat: f64| {
            let p = frame.to_local(lat, frame.origin_lon_deg);
            let margin = (region.max - region.min).norm();
            p.x >= region.min.x - margin
                && p.x <= region.max.x + margin
                && p.y >= region.min.y - margin
                && p.y <= region.max.y + margin
        };
        let all_lons = boxed[2] - boxed[0] >= 180.0 || pole_near(90.0) || pole_near(-90.0);
        if all_lons {
            boxed = [-540.0, boxed[1], 540.0, boxed[3]];
            if pole_near(90.0) {
                boxed[3] = 90.0;
            }
            if pole_near(-90.0) {
                boxed[1] = -90.0;
            }
        }
        Clip {
            frame,
            region: *region,
            boxed,
            all_lons,
        }
    }

    /// Whether a longitude range (relative, continuous) and latitude range meet the box,
    /// trying the range shifted by whole turns.
    fn meets(&self, lon: (f64, f64), lat: (f64, f64)) -> bool {
        if lat.1 < self.boxed[1] || lat.0 > self.boxed[3] {
            return false;
        }
        if self.all_lons || lon.1 - lon.0 >= 360.0 {
            return true;
        }
        [-360.0, 0.0, 360.0]
            .iter()
            .any(|s| lon.1 + s >= self.boxed[0] && lon.0 + s <= self.boxed[2])
    }

    fn local(&self, lon_rel: f64, lat: f64) -> Vec2 {
        self.frame
            .to_local(lat, self.frame.origin_lon_deg + lon_rel)
    }
}

/// Adds the circle of a point near the region; true when it was near.
fn point(p: &geojson::Position, radius_nm: f64, clip: &Clip, chart: &mut Chart) -> bool {
    let rel = seafield::frame::wrap_lon(p[0] - clip.frame.origin_lon_deg);
    if !clip.meets((rel, rel), (p[1], p[1])) {
        return false;
    }
    let center = clip.local(rel, p[1]);
    let r = &clip.region;
    let near = center.x + radius_nm >= r.min.x
        && center.x - radius_nm <= r.max.x
        && center.y + radius_nm >= r.min.y
        && center.y - radius_nm <= r.max.y;
    if near {
        chart
            .obstacles
            .push(Obstacle::Circle(Circle { center, radius_nm }));
    }
    near
}

/// A ring in relative longitude and latitude.
type GeoRing = Vec<(f64, f64)>;

/// Adds the parts of a polygon within the region; true when any was.
fn polygon(
    rings: &[Vec<geojson::Position>],
    clip: &Clip,
    chart: &mut Chart,
) -> Result<bool, String> {
    let origin = clip.frame.origin_lon_deg;
    let outer = geo_ring(&rings[0], origin);
    let (lon, lat) = bounds(&outer);
    if !clip.meets(lon, lat) {
        return Ok(false);
    }
    if (outer[0].0 - outer[outer.len() - 1].0).abs() > 1.0 {
        return Err(
            "the outer ring goes round a pole: split it at the antimeridian (RFC 7946, 3.1.9)"
                .into(),
        );
    }
    // Shift the ring by a whole turn to where it meets the box.
    let shift = [0.0, -360.0, 360.0]
        .into_iter()
        .find(|s| lon.1 + s >= clip.boxed[0] && lon.0 + s <= clip.boxed[2])
        .unwrap_or(0.0);
    let project = |ring: &GeoRing| -> Option<Vec<Vec2>> {
        let ring = clip_to_box(ring, shift, clip)?;
        Some(ring.iter().map(|&(l, p)| clip.local(l, p)).collect())
    };
    let Some(exterior) = project(&outer) else {
        return Ok(false);
    };
    let holes: Vec<Vec<Vec2>> = rings[1..]
        .iter()
        .filter_map(|h| project(&geo_ring(h, origin)))
        .collect();
    let r = &clip.region;
    let inside = |ps: &[Vec2]| ps.iter().all(|&p| clip.region.contains(p, 0.0));
    let parts: Vec<(Vec<Vec2>, Vec<Vec<Vec2>>)> = if inside(&exterior) {
        vec![(exterior, holes)]
    } else {
        let to_ls = |ps: &[Vec2]| {
            geo::LineString::from(ps.iter().map(|p| (p.x, p.y)).collect::<Vec<(f64, f64)>>())
        };
        let shape = geo::Polygon::new(to_ls(&exterior), holes.iter().map(|h| to_ls(h)).collect());
        let rect = geo::Rect::new((r.min.x, r.min.y), (r.max.x, r.max.y)).to_polygon();
        let from_ls = |ls: &geo::LineString<f64>| -> Vec<Vec2> {
            ls.coords().map(|c| Vec2::new(c.x, c.y)).collect()
        };
        shape
            .intersection(&rect)
            .into_iter()
            .map(|p| {
                (
                    from_ls(p.exterior()),
                    p.interiors().iter().map(from_ls).collect(),
                )
            })
            .collect()
    };
    let mut any = false;
    for (exterior, holes) in parts {
        let poly = Polygon::new(exterior);
        if poly.vertices().len() < 3 || poly.area_nm2() <= 0.0 {
            // A sliver the clip left on the region's border: nothing to keep away from.
            continue;
        }
        if let Some((a, b)) = poly.self_intersection() {
            return Err(format!(
                "the outer ring crosses itself (edges {} and {} as projected)",
                poly.written_edge(a),
                poly.written_edge(b)
            ));
        }
        // A hole the clip left as a sliver is filled: the safe side.
        let holes: Vec<Vec<Vec2>> = holes
            .into_iter()
            .filter(|h| {
                let p = Polygon::new(h.clone());
                p.vertices().len() >= 3 && p.area_nm2() > 0.0
            })
            .collect();
        let poly = if holes.is_empty() {
            poly
        } else {
            Polygon::with_holes(poly.vertices().to_vec(), holes)
        };
        chart.obstacles.push(Obstacle::Polygon(poly));
        any = true;
    }
    Ok(any)
}

/// Adds the parts of a line within the region; true when any was. The line is projected
/// whole when its bounding box meets the clip's box, then cut to the region in the plane.
fn line(positions: &[geojson::Position], clip: &Clip, chart: &mut Chart) -> bool {
    let origin = clip.frame.origin_lon_deg;
    let pts = geo_ring(positions, origin);
    let (lon, lat) = bounds(&pts);
    let Some(shift) = [0.0, -360.0, 360.0]
        .into_iter()
        .find(|s| clip.meets((lon.0 + s, lon.1 + s), lat))
    else {
        return false;
    };
    let local: Vec<(f64, f64)> = pts
        .iter()
        .map(|&(l, p)| {
            let v = clip.local(l + shift, p);
            (v.x, v.y)
        })
        .collect();
    let r = &clip.region;
    let rect = geo::Rect::new((r.min.x, r.min.y), (r.max.x, r.max.y)).to_polygon();
    let lines = geo::MultiLineString::new(vec![geo::LineString::from(local)]);
    let mut any = false;
    for part in rect.clip(&lines, false) {
        let points: Vec<Vec2> = part.coords().map(|c| Vec2::new(c.x, c.y)).collect();
        let mut distinct = points.clone();
        distinct.dedup();
        if distinct.len() < 2 {
            continue;
        }
        chart.obstacles.push(Obstacle::Line(Polyline::new(points)));
        any = true;
    }
    any
}

fn geo_ring(ring: &[geojson::Position], origin_lon: f64) -> GeoRing {
    let lons = unwrap_lons(ring, origin_lon);
    let mut out: GeoRing = lons
        .iter()
        .zip(ring)
        .map(|(&l, p)| (l - origin_lon, p[1]))
        .collect();
    // A ring closed as written stays closed exactly: the unwrapping adds the longitude
    // steps one by one, and its rounding could leave the last vertex a few 1e-15° from
    // the first (as projected, two vertices 1e-12 Nm apart, whose edges "cross").
    if ring.len() > 1 && ring[0] == ring[ring.len() - 1] {
        let last = out.len() - 1;
        out[last] = out[0];
    }
    out
}

fn bounds(ring: &GeoRing) -> ((f64, f64), (f64, f64)) {
    let mut lon = (f64::INFINITY, f64::NEG_INFINITY);
    let mut lat = (f64::INFINITY, f64::NEG_INFINITY);
    for &(l, p) in ring {
        lon = (lon.0.min(l), lon.1.max(l));
        lat = (lat.0.min(p), lat.1.max(p));
    }
    (lon, lat)
}

/// The ring (shifted by `shift` degrees of longitude) clipped to the clip's box
/// (Sutherland–Hodgman, one side at a time), with the edges along the box's sides cut in
/// pieces of at most a 64th of the box so that, projected, they stay near the sides; the
/// ring as it is when inside; `None` when nothing is left.
fn clip_to_box(ring: &GeoRing, shift: f64, clip: &Clip) -> Option<GeoRing> {
    let [w, s, e, n] = clip.boxed;
    let mut pts: GeoRing = ring.iter().map(|&(l, p)| (l + shift, p)).collect();
    if pts.len() > 1 && pts[0] == pts[pts.len() - 1] {
        pts.pop();
    }
    let (lon, lat) = bounds(&pts);
    if lon.0 >= w && lon.1 <= e && lat.0 >= s && lat.1 <= n {
        return Some(pts);
    }
    type Side = (fn(&(f64, f64), f64) -> bool, f64, bool);
    let sides: [Side; 4] = [
        (|p, v| p.0 >= v, w, true),
        (|p, v| p.0 <= v, e, true),
        (|p, v| p.1 >= v, s, false),
        (|p, v| p.1 <= v, n, false),
    ];
    for (inside, v, is_lon) in sides {
        if pts.is_empty() {
            return None;
        }
        let cut = |a: (f64, f64), b: (f64, f64)| {
            if is_lon {
                let t = (v - a.0) / (b.0 - a.0);
                (v, a.1 + t * (b.1 - a.1))
            } else {
                let t = (v - a.1) / (b.1 - a.1);
                (a.0 + t * (b.0 - a.0), v)
            }
        };
        let mut out = Vec::with_capacity(pts.len());
        let mut prev = pts[pts.len() - 1];
        for &cur in &pts {
            if inside(&cur, v) {
                if !inside(&prev, v) {
                    out.push(cut(prev, cur));
                }
                out.push(cur);
            } else if inside(&prev, v) {
                out.push(cut(prev, cur));
            }
            prev = cur;
        }
        pts = out;
    }
    if pts.len() < 3 {
        return None;
    }
    // Edges along a side of the box: in pieces.
    let step = ((e - w).min(n - s) / 64.0).max(1e-9);
    let on_side = |a: (f64, f64), b: (f64, f64)| {
        (a.0 == b.0 && (a.0 == w || a.0 == e)) || (a.1 == b.1 && (a.1 == s || a.1 == n))
    };
    let mut dense = Vec::with_capacity(pts.len());
    for i in 0..pts.len() {
        let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
        dense.push(a);
        if on_side(a, b) {
            let len = (b.0 - a.0).abs().max((b.1 - a.1).abs());
            let k = (len / step).ceil() as usize;
            for j in 1..k {
                let t = j as f64 / k as f64;
                dense.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            }
        }
    }
    Some(dense)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ring_closed_as_written_stays_closed_exactly() {
        // An islet of the OpenStreetMap coast of Norway (61.06° N), in a frame at 4.7° E:
        // unwrapped step by step, its closing longitude came out 1e-15° off the first,
        // and the projected ring was refused as crossing itself.
        let ring: Vec<geojson::Position> = [
            [4.907296, 61.059942],
            [4.910788, 61.058165],
            [4.911995, 61.056385],
            [4.91162, 61.054034],
            [4.907296, 61.059942],
        ]
        .iter()
        .map(|p| geojson::Position::from(p.to_vec()))
        .collect();
        let g = geo_ring(&ring, 4.7);
        assert_eq!(g.len(), 5);
        assert_eq!(g[0], g[4]);
        // Across the antimeridian the unwrapping still makes one island.
        let across: Vec<geojson::Position> =
            [[179.9, 0.0], [-179.9, 0.0], [-179.9, 0.1], [179.9, 0.0]]
                .iter()
                .map(|p| geojson::Position::from(p.to_vec()))
                .collect();
        let g = geo_ring(&across, 180.0);
        assert!((g[1].0 - g[0].0 - 0.2).abs() < 1e-9, "{g:?}");
        assert_eq!(g[0], g[3]);
    }
}
