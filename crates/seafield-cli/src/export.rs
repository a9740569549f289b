//! `seafield plan … --geojson FILE --gpx FILE --rtz FILE [--start-time TIME]`: the planned
//! route for charts and ECDIS, for a scenario with a geographic `[frame]`.
//!
//! The track is the trajectory, timed from `--start-time` (default: `--at` when given,
//! else 1970-01-01T00:00:00Z, so that the same scenario always gives the same files). The
//! legs are [`seafield::legs::simplify`]'s waypoints: every leg, as the rhumb line it is
//! sailed on, keeps the planned safety distance plus [`seafield::legs::DEFAULT_SLACK_NM`] from every
//! obstacle, or is a step of the trajectory. Legs are checked against obstacles only:
//! timing against vessels is in the track.
//!
//! # Units
//! UNIX seconds for times, Nm, degrees.

use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow, bail};
use seafield::metrics::RouteMetrics;
use seafield::{FramedScenario, Plan, Scenario};
use seafield_io::ScenarioFile;
use seafield_io::Staged;
use seafield_io::export::{ExportRoute, route_legs, write_geojson, write_gpx, write_rtz};

use crate::shown;

/// The export files asked for, checked before planning.
pub(crate) struct Exports {
    geojson: Option<PathBuf>,
    gpx: Option<PathBuf>,
    rtz: Option<PathBuf>,
    start_time_s: f64,
}

impl Exports {
    /// The exports of `seafield plan`'s flags; none when no flag asks for one.
    ///
    /// # Errors
    /// An export asked for a scenario without a `[frame]`, or a bad `--start-time`
    /// (or `--at`).
    pub(crate) fn new(
        scenario_path: &Path,
        read: &ScenarioFile,
        geojson: Option<&Path>,
        gpx: Option<&Path>,
        rtz: Option<&Path>,
        start_time: Option<&str>,
        at: Option<&str>,
    ) -> Result<Option<Exports>> {
        let flag = [("--geojson", geojson), ("--gpx", gpx), ("--rtz", rtz)]
            .into_iter()
            .find_map(|(f, p)| p.map(|_| f));
        let Some(flag) = flag else {
            if start_time.is_some() {
                bail!("--start-time is for --geojson, --gpx or --rtz, and none was given");
            }
            return Ok(None);
        };
        if read.framed.is_none() {
            bail!(
                "{}: {flag} needs a geographic scenario, with a [frame] (origin = {{ lat, lon }}), to give latitudes and longitudes",
                shown(scenario_path)
            );
        }
        let start_time_s = match (start_time, at) {
            (Some(t), _) => {
                seafield_io::ais::parse_utc_time(t).map_err(|e| anyhow!("--start-time {e}"))?
            }
            (None, Some(t)) => {
                seafield_io::ais::parse_utc_time(t).map_err(|e| anyhow!("--at {e}"))?
            }
            (None, None) => 0.0,
        };
        Ok(Some(Exports {
            geojson: geojson.map(Path::to_owned),
            gpx: gpx.map(Path::to_owned),
            rtz: rtz.map(Path::to_owned),
            start_time_s,
        }))
    }

    /// The output files, named for messages.
    pub(crate) fn outputs(&self) -> Vec<(&'static str, &Path)> {
        let mut v: Vec<(&'static str, &Path)> = Vec::new();
        if let Some(p) = &self.geojson {
            v.push(("GeoJSON file", p));
        }
        if let Some(p) = &self.gpx {
            v.push(("GPX file", p));
        }
        if let Some(p) = &self.rtz {
            v.push(("RTZ file", p));
        }
        v
    }

    /// Simplifies the plan to legs and stages every export (put in place with the
    /// command's other outputs); returns the summary's line.
    ///
    /// # Errors
    /// A file that cannot be written, or a route that cannot be (fewer than 2 points).
    pub(crate) fn stage(
        &self,
        staged: &mut Staged,
        scenario_path: &Path,
        scenario: &Scenario,
        framed: &FramedScenario,
        plan: &Plan,
        metrics: &RouteMetrics,
    ) -> Result<String> {
        let found = route_legs(scenario, framed.frame, &plan.points);
        let stem = |p: &Path| {
            p.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "route".into())
        };
        let name = scenario.name.clone().unwrap_or_else(|| stem(scenario_path));
        let mut route = ExportRoute {
            name,
            status: plan.outcome.status(),
            frame: framed.frame,
            track: &plan.points,
            waypoints: &found.positions,
            length_nm: metrics.path_length_nm,
            duration_s: metrics.duration_s,
            start_time_s: self.start_time_s,
        };
        if found.positions.len() < 2 && (self.gpx.is_some() || self.rtz.is_some()) {
            let p = self
                .gpx
                .as_deref()
                .or(self.rtz.as_deref())
                .unwrap_or(scenario_path);
            bail!(
                "{}: cannot write the route: the plan has {} point(s), a route needs 2",
                shown(p),
                found.positions.len()
            );
        }
        if let Some(p) = &self.geojson {
            let r = &route;
            staged
                .stage(p, |w| write_geojson(w, r).map_err(Into::into))
                .map_err(|e| anyhow!("{e}"))?;
        }
        if let Some(p) = &self.gpx {
            let r = &route;
            staged
                .stage(p, |w| write_gpx(w, r).map_err(Into::into))
                .map_err(|e| anyhow!("{e}"))?;
        }
        if let Some(p) = &self.rtz {
            // RTZ's routeName is the file's own name, as ECDIS expect.
            route.name = stem(p);
            let r = &route;
            staged
                .stage(p, |w| write_rtz(w, r).map_err(Into::into))
                .map_err(|e| anyhow!("{e}"))?;
        }
        let least = found
            .clearances
            .iter()
            .flatten()
            .map(|c| c.clearance_nm)
            .fold(f64::INFINITY, f64::min);
        let k = 1.0 + framed.scale_error;
        let clearance = if least.is_finite() {
            format!(", least clearance {:.3} Nm", least / k)
        } else {
            String::new()
        };
        Ok(format!(
            "  legs: {} waypoints, {:.3} Nm{clearance} (rhumb lines, checked against the obstacles; timing against vessels is in the track)\n",
            found.positions.len(),
            found.length_nm(),
        ))
    }
}
