//! Routes for charts and ECDIS: a planned route written as GeoJSON, GPX 1.1 or RTZ 1.1, and
//! any route read back from those (and from seafield's CSV) to be checked.
//!
//! Every export needs a geographic [`Frame`]: positions go out as WGS84 latitudes and
//! longitudes at full `f64` precision. Each file holds two lines:
//!
//! - the **track**: the trajectory as planned, one point per time step, with times from a
//!   start time (GPX `<trk>` with `<time>`; a GeoJSON LineString). Only the track is timed,
//!   so only the track carries what was planned against other vessels.
//! - the **legs**: the waypoints of [`seafield::legs::simplify`], each leg a rhumb line
//!   checked against the obstacles (GPX `<rte>`, what OpenCPN imports as a route; RTZ
//!   waypoints with `geometryType="Loxodrome"` legs; a second GeoJSON LineString).
//!
//! # Units
//! Degrees (WGS84) in the files; Nm and seconds in the properties.

mod geojson_format;
mod gpx_format;
mod read;
mod rtz;

use std::fmt;
use std::path::{Path, PathBuf};

use seafield::index::ObstacleIndex;
use seafield::legs::{self, DEFAULT_SLACK_NM, LegGeometry, Legs, LegsOptions};
use seafield::{Frame, Scenario, TrajectoryPoint, Vec2};

pub use geojson_format::write_geojson;
pub use gpx_format::write_gpx;
pub use read::{RouteCoords, RouteFile, RouteFormat, RouteLine, parse_route, read_route};
pub use rtz::{RTZ_NAMESPACE, RTZ_VERSION, write_rtz};

/// A planned route, ready to be written in a chart format.
///
/// # Units
/// Nm and seconds in the local plane of `frame`; `start_time_s` in UNIX seconds.
#[derive(Clone, Debug)]
pub struct ExportRoute<'a> {
    /// The route's name (the RTZ `routeName`, GPX `<name>`, GeoJSON `name`).
    pub name: String,
    /// The plan's status word (`reached`, `stuck`, ...).
    pub status: &'a str,
    /// The frame the plane positions are in.
    pub frame: Frame,
    /// The trajectory, one point per step, times from its start.
    pub track: &'a [TrajectoryPoint],
    /// The legs' waypoints, from the track's first point to its last.
    pub waypoints: &'a [Vec2],
    /// The track's length, Nm.
    pub length_nm: f64,
    /// The track's duration, s.
    pub duration_s: f64,
    /// The time of the track's first point, UNIX seconds (1970-01-01T00:00:00Z is 0).
    pub start_time_s: f64,
}

impl ExportRoute<'_> {
    /// The track's points as `(lat, lon)`, degrees.
    fn track_geo(&self) -> Vec<(f64, f64)> {
        self.track
            .iter()
            .map(|p| self.frame.to_geo(p.position))
            .collect()
    }

    /// The waypoints as `(lat, lon)`, degrees.
    fn waypoints_geo(&self) -> Vec<(f64, f64)> {
        self.waypoints
            .iter()
            .map(|&p| self.frame.to_geo(p))
            .collect()
    }

    /// The legs' length in the plane, Nm.
    fn legs_length_nm(&self) -> f64 {
        self.waypoints.windows(2).map(|w| w[0].distance(w[1])).sum()
    }
}

/// The legs of a route planned for `scenario` (the planned one, in `frame`):
/// [`legs::simplify`] of the track's positions, rhumb lines of `frame` that keep the
/// scenario's safety distance plus [`DEFAULT_SLACK_NM`] from its obstacles.
pub fn route_legs(scenario: &Scenario, frame: Frame, track: &[TrajectoryPoint]) -> Legs {
    let index = ObstacleIndex::new(&scenario.obstacles);
    let points: Vec<Vec2> = track.iter().map(|p| p.position).collect();
    let options = LegsOptions {
        required_nm: scenario.planner.safety_distance_nm,
        slack_nm: DEFAULT_SLACK_NM,
        geometry: LegGeometry::Loxodrome(frame),
    };
    legs::simplify(&points, &index, &options)
}

/// A route that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// Fewer than two waypoints: RTZ and a GPX route need a leg.
    #[error("a route needs at least 2 waypoints, this one has {0}")]
    TooFewWaypoints(usize),
    /// A time outside what the formats can write (years 1 to 9999 in UTC).
    #[error("time {0} s after 1970-01-01T00:00:00Z cannot be written (years 1 to 9999)")]
    TimeOutOfRange(f64),
    /// The writer failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The format's library refused the content.
    #[error("{0}")]
    Format(String),
}

impl From<ExportError> for std::io::Error {
    fn from(e: ExportError) -> Self {
        match e {
            ExportError::Io(e) => e,
            other => std::io::Error::other(other.to_string()),
        }
    }
}

/// A route file that cannot be read: displays as one line naming the file (when read
/// from one), where in it (`line 12`, `features[2]`) and what is wrong.
#[derive(Debug, thiserror::Error)]
pub struct RouteError {
    /// The file, when read from one.
    pub path: Option<PathBuf>,
    /// Where in the file: `line 12`, `features[2].geometry`; empty for the whole file.
    pub location: String,
    /// What is wrong, on one line.
    pub message: String,
}

impl RouteError {
    /// An error at `location` (may be empty).
    pub fn new(location: impl Into<String>, message: impl Into<String>) -> Self {
        RouteError {
            path: None,
            location: location.into(),
            message: crate::text::one_line(&message.into()),
        }
    }

    /// The same error, naming the file.
    pub fn with_path(mut self, path: &Path) -> Self {
        self.path = Some(path.to_owned());
        self
    }
}

impl fmt::Display for RouteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(p) = &self.path {
            write!(f, "{}: ", crate::text::one_line(&p.display().to_string()))?;
        }
        if !self.location.is_empty() {
            write!(f, "{}: ", self.location)?;
        }
        write!(f, "{}", self.message)
    }
}

/// UNIX seconds as ISO 8601 UTC with milliseconds when not whole.
fn iso_time(t_s: f64) -> Result<time::OffsetDateTime, ExportError> {
    let out = || ExportError::TimeOutOfRange(t_s);
    if !t_s.is_finite() {
        return Err(out());
    }
    let ms = (t_s * 1000.0).round();
    if ms.abs() > 1e15 {
        return Err(out());
    }
    time::OffsetDateTime::from_unix_timestamp_nanos(ms as i128 * 1_000_000).map_err(|_| out())
}

/// `t` as `2024-05-01T12:00:00Z` or `2024-05-01T12:00:00.500Z`.
fn format_time(t: time::OffsetDateTime) -> String {
    let ms = t.millisecond();
    let frac = if ms == 0 {
        String::new()
    } else {
        format!(".{ms:03}")
    };
    format!(
        "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}{frac}Z",
        t.year(),
        u8::from(t.month()),
        t.day(),
        t.hour(),
        t.minute(),
        t.second()
    )
}

#[cfg(test)]
mod tests;
