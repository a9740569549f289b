//! Reading a route to check: GPX (routes and track segments), RTZ, GeoJSON (LineStrings)
//! and seafield's route CSV.

use std::path::Path;

use quick_xml::XmlVersion;
use quick_xml::events::{BytesStart, Event};
use seafield::Vec2;

use super::RouteError;
use crate::text::quote;

/// The format of a route file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RouteFormat {
    /// GPX 1.0 or 1.1: every `<rte>` and every `<trkseg>`.
    Gpx,
    /// RTZ (IEC 61174): the `<waypoint>`s' positions.
    Rtz,
    /// GeoJSON: every LineString and MultiLineString part.
    GeoJson,
    /// The CSV `seafield plan --csv` writes: `lat_deg,lon_deg` when it has them, else
    /// `x_nm,y_nm` in the plane.
    Csv,
}

impl RouteFormat {
    /// The format a file name's extension names (`.gpx`, `.rtz`, `.geojson` or `.json`,
    /// `.csv`, any case); `None` for any other.
    pub fn from_path(path: &Path) -> Option<RouteFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "gpx" => Some(RouteFormat::Gpx),
            "rtz" => Some(RouteFormat::Rtz),
            "geojson" | "json" => Some(RouteFormat::GeoJson),
            "csv" => Some(RouteFormat::Csv),
            _ => None,
        }
    }
}

/// The positions of one line of a route.
#[derive(Clone, Debug, PartialEq)]
pub enum RouteCoords {
    /// `(lat, lon)`, WGS84 degrees.
    Geo(Vec<(f64, f64)>),
    /// Positions in the local plane, Nm (a CSV without latitudes and longitudes).
    Plane(Vec<Vec2>),
}

impl RouteCoords {
    /// The number of positions.
    pub fn len(&self) -> usize {
        match self {
            RouteCoords::Geo(v) => v.len(),
            RouteCoords::Plane(v) => v.len(),
        }
    }

    /// True without positions.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One line of a route file (a GPX route or track segment, an RTZ route, a GeoJSON
/// LineString), at least 2 positions long.
#[derive(Clone, Debug, PartialEq)]
pub struct RouteLine {
    /// What it is, for messages: `route 1 "Bergen"`, `track 1 segment 1`,
    /// `features[0] "name"`, `route`.
    pub label: String,
    /// Its positions.
    pub coords: RouteCoords,
}

/// The lines of a route file, in the file's order; at least one.
#[derive(Clone, Debug, PartialEq)]
pub struct RouteFile {
    /// Every line.
    pub lines: Vec<RouteLine>,
}

/// Reads the route in `path`, in the format its extension names ([`RouteFormat`]).
///
/// # Errors
/// An extension that names no route format, a file that cannot be read or is not UTF-8,
/// and what [`parse_route`] refuses; the error names the file.
pub fn read_route(path: &Path) -> Result<RouteFile, RouteError> {
    let at = |e: RouteError| e.with_path(path);
    let format = RouteFormat::from_path(path).ok_or_else(|| {
        at(RouteError::new(
            "",
            "unknown route format: the name must end in .gpx, .rtz, .geojson (or .json) or .csv",
        ))
    })?;
    let bytes = crate::read_input(path).map_err(|e| {
        let text = crate::error::io_message(&e);
        at(RouteError::new("", format!("cannot read: {text}")))
    })?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = line_of(bytes, e.valid_up_to());
        at(RouteError::new(format!("line {line}"), "not UTF-8 text"))
    })?;
    parse_route(text, format).map_err(at)
}

/// Parses a route from text.
///
/// # Errors
/// Text that is not the format, a position that is missing, not a number or out of
/// range, a line of fewer than 2 positions, or no line at all; the error says where
/// (`line 12` for XML and CSV, `features[2]` for GeoJSON).
pub fn parse_route(text: &str, format: RouteFormat) -> Result<RouteFile, RouteError> {
    let lines = match format {
        RouteFormat::Gpx => read_xml(text, Xml::Gpx)?,
        RouteFormat::Rtz => read_xml(text, Xml::Rtz)?,
        RouteFormat::GeoJson => read_geojson(text)?,
        RouteFormat::Csv => read_csv(text)?,
    };
    if lines.is_empty() {
        let what = match format {
            RouteFormat::Gpx => "no <rte> or <trkseg> with points",
            RouteFormat::Rtz => "no <waypoint>",
            RouteFormat::GeoJson => "no LineString or MultiLineString",
            RouteFormat::Csv => "no rows",
        };
        return Err(RouteError::new("", what));
    }
    Ok(RouteFile { lines })
}

/// The 1-based line of byte `offset`.
/// Line numbers of offsets that only grow, each counted on from the last: one pass over
/// the text in all (counting from the start for every element made a file of 30 000
/// points take seconds).
struct Lines<'t> {
    text: &'t [u8],
    offset: usize,
    line: usize,
}

impl<'t> Lines<'t> {
    fn new(text: &'t [u8]) -> Self {
        Lines {
            text,
            offset: 0,
            line: 1,
        }
    }

    /// The line of `offset`; an offset before the last one asked counts from the start.
    fn at(&mut self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        if offset < self.offset {
            (self.offset, self.line) = (0, 1);
        }
        self.line += self.text[self.offset..offset]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.offset = offset;
        self.line
    }
}

fn line_of(text: &[u8], offset: usize) -> usize {
    1 + text[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

fn check_lat_lon(lat: f64, lon: f64) -> Result<(), String> {
    if !(lat.is_finite() && (-90.0..=90.0).contains(&lat)) {
        return Err(format!("latitude {lat} is not within [-90, 90]"));
    }
    if !(lon.is_finite() && (-180.0..=180.0).contains(&lon)) {
        return Err(format!("longitude {lon} is not within [-180, 180]"));
    }
    Ok(())
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Xml {
    Gpx,
    Rtz,
}

/// A line being read from XML, with the line of the file it starts on.
struct Open {
    label: String,
    name: Option<String>,
    file_line: usize,
    points: Vec<(f64, f64)>,
}

fn finish(open: Open, out: &mut Vec<RouteLine>) -> Result<(), RouteError> {
    let label = match &open.name {
        Some(n) if !n.trim().is_empty() => format!("{} {}", open.label, quote(n.trim())),
        _ => open.label,
    };
    if open.points.len() < 2 {
        return Err(RouteError::new(
            format!("line {}", open.file_line),
            format!(
                "{label} has {} point{}: a route needs at least 2",
                open.points.len(),
                if open.points.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    out.push(RouteLine {
        label,
        coords: RouteCoords::Geo(open.points),
    });
    Ok(())
}

/// The `lat` and `lon` attributes of `e`.
fn lat_lon(e: &BytesStart, what: &str) -> Result<(f64, f64), String> {
    let mut lat = None;
    let mut lon = None;
    for a in e.attributes() {
        let a = a.map_err(|e| format!("<{what}>: {e}"))?;
        let key = a.key.local_name();
        let slot = match key.as_ref().as_bytes() {
            b"lat" => &mut lat,
            b"lon" => &mut lon,
            _ => continue,
        };
        let v = a
            .normalized_value(XmlVersion::Implicit1_0)
            .map_err(|e| format!("<{what}>: {e}"))?;
        let name = if key.as_ref().as_bytes() == b"lat" {
            "lat"
        } else {
            "lon"
        };
        let x: f64 = v
            .trim()
            .parse()
            .map_err(|_| format!("<{what}> {name} = {}: not a number", quote(&v)))?;
        *slot = Some(x);
    }
    let (Some(lat), Some(lon)) = (lat, lon) else {
        let missing = if lat.is_none() { "lat" } else { "lon" };
        return Err(format!("<{what}> has no {missing} attribute"));
    };
    check_lat_lon(lat, lon).map_err(|m| format!("<{what}>: {m}"))?;
    Ok((lat, lon))
}

fn read_xml(text: &str, kind: Xml) -> Result<Vec<RouteLine>, RouteError> {
    let bytes = text.as_bytes();
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut out = Vec::new();
    let mut stack: Vec<Vec<u8>> = Vec::new();
    let mut open: Option<Open> = None;
    let (mut routes, mut tracks, mut segments) = (0usize, 0usize, 0usize);
    let mut track_name: Option<String> = None;
    let mut route_name: Option<String> = None;
    let mut waypoint_open: Option<(usize, Option<(f64, f64)>)> = None;
    let mut root_seen = false;
    let mut text_target: Option<Vec<u8>> = None;
    let mut lines = Lines::new(bytes);
    loop {
        let event = reader.read_event().map_err(|e| {
            let line = line_of(bytes, reader.error_position() as usize);
            RouteError::new(format!("line {line}"), format!("not well-formed XML: {e}"))
        })?;
        // An element's '<' is the last before its end ('<' cannot stand in an attribute).
        let end = (reader.buffer_position() as usize).min(bytes.len());
        let start = bytes[..end].iter().rposition(|&b| b == b'<').unwrap_or(0);
        let line = lines.at(start);
        let at = |m: String| RouteError::new(format!("line {line}"), m);
        let (e, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            _ => (None, false),
        };
        if let Some(e) = e {
            let name = e.local_name().as_ref().as_bytes().to_vec();
            if !root_seen {
                root_seen = true;
                let want: &[u8] = if kind == Xml::Gpx { b"gpx" } else { b"route" };
                if name != want {
                    let (fmt, root) = if kind == Xml::Gpx {
                        ("GPX", "<gpx>")
                    } else {
                        ("RTZ", "<route>")
                    };
                    return Err(at(format!(
                        "not {fmt}: the root element is <{}>, not {root}",
                        String::from_utf8_lossy(&name)
                    )));
                }
            }
            let parent = stack.last().map(Vec::as_slice);
            match (kind, name.as_slice()) {
                (Xml::Gpx, b"rte") if parent == Some(b"gpx") => {
                    routes += 1;
                    open = Some(Open {
                        label: format!("route {routes}"),
                        name: None,
                        file_line: line,
                        points: vec![],
                    });
                }
                (Xml::Gpx, b"trk") if parent == Some(b"gpx") => {
                    tracks += 1;
                    segments = 0;
                    track_name = None;
                }
                (Xml::Gpx, b"trkseg") if parent == Some(b"trk") => {
                    segments += 1;
                    open = Some(Open {
                        label: format!("track {tracks} segment {segments}"),
                        name: track_name.clone(),
                        file_line: line,
                        points: vec![],
                    });
                }
                (Xml::Gpx, b"rtept") | (Xml::Gpx, b"trkpt") => {
                    let what = String::from_utf8_lossy(&name).into_owned();
                    let p = lat_lon(&e, &what).map_err(at)?;
                    match &mut open {
                        Some(o) => o.points.push(p),
                        None => return Err(at(format!("<{what}> outside a route or track"))),
                    }
                }
                (Xml::Gpx, b"name") if matches!(parent, Some(b"rte") | Some(b"trk")) => {
                    text_target = parent.map(<[u8]>::to_vec);
                }
                (Xml::Rtz, b"routeInfo") if parent == Some(b"route") => {
                    for a in e.attributes().flatten() {
                        if a.key.local_name().as_ref().as_bytes() == b"routeName" {
                            route_name = a
                                .normalized_value(XmlVersion::Implicit1_0)
                                .ok()
                                .map(|v| v.into_owned());
                        }
                    }
                }
                (Xml::Rtz, b"waypoints") if parent == Some(b"route") => {
                    open = Some(Open {
                        label: "route".into(),
                        name: route_name.clone(),
                        file_line: line,
                        points: vec![],
                    });
                }
                (Xml::Rtz, b"waypoint") if parent == Some(b"waypoints") => {
                    if empty {
                        return Err(at("<waypoint> without a <position>".into()));
                    }
                    waypoint_open = Some((line, None));
                }
                (Xml::Rtz, b"position") if parent == Some(b"waypoint") => {
                    let p = lat_lon(&e, "position").map_err(at)?;
                    if let Some(w) = &mut waypoint_open {
                        w.1 = Some(p);
                    }
                }
                _ => {}
            }
            if !empty {
                stack.push(name);
            }
            continue;
        }
        match event {
            Event::Text(t) => {
                if let (Some(target), Some(b"name")) =
                    (&text_target, stack.last().map(Vec::as_slice))
                {
                    let s = t.xml_content(XmlVersion::Implicit1_0).into_owned();
                    if target == b"rte" {
                        if let Some(o) = &mut open {
                            o.name = Some(o.name.take().unwrap_or_default() + &s);
                        }
                    } else {
                        track_name = Some(track_name.take().unwrap_or_default() + &s);
                    }
                }
            }
            Event::End(e) => {
                let name = e.local_name().as_ref().as_bytes().to_vec();
                stack.pop();
                match (kind, name.as_slice()) {
                    (Xml::Gpx, b"rte") | (Xml::Gpx, b"trkseg") | (Xml::Rtz, b"waypoints") => {
                        if let Some(o) = open.take() {
                            finish(o, &mut out)?;
                        }
                    }
                    (Xml::Gpx, b"name") => text_target = None,
                    (Xml::Rtz, b"waypoint") => {
                        if let Some((wline, p)) = waypoint_open.take() {
                            let p = p.ok_or_else(|| {
                                RouteError::new(
                                    format!("line {wline}"),
                                    "<waypoint> without a <position>",
                                )
                            })?;
                            if let Some(o) = &mut open {
                                o.points.push(p);
                            }
                        }
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !root_seen {
        return Err(RouteError::new(
            "",
            if kind == Xml::Gpx {
                "not GPX: no <gpx> element"
            } else {
                "not RTZ: no <route> element"
            },
        ));
    }
    Ok(out)
}

fn read_geojson(text: &str) -> Result<Vec<RouteLine>, RouteError> {
    if text.trim().is_empty() {
        return Err(RouteError::new("", "empty file"));
    }
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        RouteError::new(
            format!("line {}, column {}", e.line(), e.column()),
            format!("not valid JSON: {}", strip_position(&e.to_string())),
        )
    })?;
    let gj: geojson::GeoJson = serde_json::from_value(value)
        .map_err(|e| RouteError::new("", format!("not valid GeoJSON: {e}")))?;
    let mut out = Vec::new();
    match gj {
        geojson::GeoJson::FeatureCollection(fc) => {
            for (i, f) in fc.features.iter().enumerate() {
                let name = f
                    .properties
                    .as_ref()
                    .and_then(|p| p.get("name"))
                    .and_then(|n| n.as_str());
                let label = match name {
                    Some(n) => format!("features[{i}] {}", quote(n)),
                    None => format!("features[{i}]"),
                };
                if let Some(g) = &f.geometry {
                    lines_of(g, &format!("features[{i}].geometry"), &label, &mut out)?;
                }
            }
        }
        geojson::GeoJson::Feature(f) => {
            if let Some(g) = &f.geometry {
                lines_of(g, "geometry", "feature", &mut out)?;
            }
        }
        geojson::GeoJson::Geometry(g) => lines_of(&g, "geometry", "geometry", &mut out)?,
    }
    Ok(out)
}

/// serde_json's message without its " at line L column C" (the location is given apart).
fn strip_position(s: &str) -> String {
    match s.rfind(" at line ") {
        Some(i) => s[..i].to_owned(),
        None => s.to_owned(),
    }
}

fn lines_of(
    g: &geojson::Geometry,
    at: &str,
    label: &str,
    out: &mut Vec<RouteLine>,
) -> Result<(), RouteError> {
    use geojson::GeometryValue as G;
    let line = |coords: &[geojson::Position], at: String| -> Result<RouteLine, RouteError> {
        if coords.len() < 2 {
            return Err(RouteError::new(
                at,
                format!(
                    "a LineString has {} position{}: a route needs at least 2",
                    coords.len(),
                    if coords.len() == 1 { "" } else { "s" }
                ),
            ));
        }
        let mut pts = Vec::with_capacity(coords.len());
        for (k, p) in coords.iter().enumerate() {
            let s = p.as_slice();
            if s.len() < 2 {
                return Err(RouteError::new(
                    format!("{at}.coordinates[{k}]"),
                    "a position needs [lon, lat]",
                ));
            }
            check_lat_lon(s[1], s[0])
                .map_err(|m| RouteError::new(format!("{at}.coordinates[{k}]"), m))?;
            pts.push((s[1], s[0]));
        }
        Ok(RouteLine {
            label: label.to_owned(),
            coords: RouteCoords::Geo(pts),
        })
    };
    match &g.value {
        G::LineString { coordinates } => out.push(line(coordinates, at.to_owned())?),
        G::MultiLineString { coordinates } => {
            for (k, c) in coordinates.iter().enumerate() {
                let mut l = line(c, format!("{at}.coordinates[{k}]"))?;
                l.label = format!("{label} part {}", k + 1);
                out.push(l);
            }
        }
        G::GeometryCollection { geometries } => {
            for (k, g) in geometries.iter().enumerate() {
                lines_of(g, &format!("{at}.geometries[{k}]"), label, out)?;
            }
        }
        _ => {}
    }
    Ok(())
}

fn read_csv(text: &str) -> Result<Vec<RouteLine>, RouteError> {
    let mut rows = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = rows.next() else {
        return Err(RouteError::new("", "empty file"));
    };
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &str| cols.iter().position(|c| *c == name);
    let (a, b, geo) = match (find("lat_deg"), find("lon_deg"), find("x_nm"), find("y_nm")) {
        (Some(la), Some(lo), _, _) => (la, lo, true),
        (_, _, Some(x), Some(y)) => (x, y, false),
        _ => {
            return Err(RouteError::new(
                "line 1",
                "not a seafield route CSV: the header needs x_nm,y_nm or lat_deg,lon_deg",
            ));
        }
    };
    let mut geo_pts = Vec::new();
    let mut plane_pts = Vec::new();
    for (i, row) in rows {
        let at = format!("line {}", i + 1);
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != cols.len() {
            return Err(RouteError::new(
                at,
                format!(
                    "{} cells, the header has {} columns",
                    cells.len(),
                    cols.len()
                ),
            ));
        }
        let num = |k: usize| -> Result<f64, RouteError> {
            match cells[k].parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(RouteError::new(
                    at.clone(),
                    format!("{} = {}: not a number", cols[k], quote(cells[k])),
                )),
            }
        };
        let (u, v) = (num(a)?, num(b)?);
        if geo {
            check_lat_lon(u, v).map_err(|m| RouteError::new(at.clone(), m))?;
            geo_pts.push((u, v));
        } else {
            plane_pts.push(Vec2::new(u, v));
        }
    }
    let n = geo_pts.len().max(plane_pts.len());
    if n == 0 {
        return Ok(vec![]);
    }
    if n < 2 {
        return Err(RouteError::new(
            "",
            "the CSV has 1 row: a route needs at least 2",
        ));
    }
    Ok(vec![RouteLine {
        label: "route".into(),
        coords: if geo {
            RouteCoords::Geo(geo_pts)
        } else {
            RouteCoords::Plane(plane_pts)
        },
    }])
}

#[cfg(test)]
mod line_tests {
    use super::*;

    #[test]
    fn lines_counted_on_agree_with_counting_from_the_start() {
        let text = b"<gpx>\n<rte>\n\n<rtept lat=\"1\" lon=\"2\"/>\r\n</rte>\n</gpx>";
        let mut lines = Lines::new(text);
        // Growing offsets, a repeat, then one going back.
        for offset in [0, 3, 6, 6, 11, 12, 13, 40, 45, 1000, 7, 50] {
            assert_eq!(lines.at(offset), line_of(text, offset), "offset {offset}");
        }
    }
}
