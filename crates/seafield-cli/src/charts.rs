//! `seafield plan SCENARIO --chart FILE.geojson`: the hazards of GeoJSON charts in a
//! geographic scenario, and the checks that go with them (see `seafield_io::chart`).

use std::path::PathBuf;

use anyhow::Result;
use seafield::{FramedScenario, Plan, Scenario};
use seafield_io::{ChartSet, ScenarioFile};

/// `read` with the hazards of the `--chart` files after the scenario's own charts.
///
/// # Errors
/// A scenario without a `[frame]`, and every chart error, on one line naming the chart
/// file and the feature.
pub(crate) fn add_charts(read: ScenarioFile, files: &[PathBuf]) -> Result<ScenarioFile> {
    let files: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    Ok(read.with_charts(&files)?)
}

/// The summary's line about the charts: hazards kept and features left out.
pub(crate) fn summary(charts: &ChartSet) -> String {
    if charts.loaded.is_empty() {
        return String::new();
    }
    let mut s = String::new();
    for l in &charts.loaded {
        let c = &l.chart;
        s += &format!(
            "  chart {}: {} hazards from {} features ({} deep enough, {} outside the region within {} Nm of the start and goal, which is fenced in)\n",
            l.file,
            c.obstacles.len(),
            c.features,
            c.deep,
            c.outside,
            charts.options.margin_nm,
        );
    }
    s
}

/// For a goal proven unreachable in a scenario with charts: the region they were loaded in
/// is fenced, and the fence may be what closes the barrier (land that runs beyond the
/// region, cut there), so a wider region may open a way. `None` without charts or for
/// another outcome.
pub(crate) fn unreachable_hint(charts: &ChartSet, plan: &Plan) -> Option<String> {
    let fenced = charts.fence_first.is_some() && !charts.loaded.is_empty();
    (fenced && matches!(plan.outcome, seafield::Outcome::Unreachable { .. })).then(|| {
        format!(
            " (the charts were loaded within {} Nm of the start and goal and fenced in there: \
             if land runs beyond that, a larger --chart-margin or chart_margin may open a way)",
            charts.options.margin_nm
        )
    })
}

/// The stderr line for a route that leaves the region the charts were loaded in, less the
/// safety distance: beyond it, land was not loaded, so the route is not known to be safe.
pub(crate) fn outside_line(
    file: &str,
    charts: &ChartSet,
    scenario: &Scenario,
    framed: Option<&FramedScenario>,
    plan: &Plan,
) -> Option<String> {
    let region = charts.region.filter(|_| !charts.loaded.is_empty())?;
    let points: Vec<seafield::Vec2> = plan.points.iter().map(|p| p.position).collect();
    let i = region.first_outside(&points, scenario.planner.safety_distance_nm)?;
    let p = &plan.points[i];
    let at = match framed {
        Some(f) => {
            let (lat, lon) = f.frame.to_geo(p.position);
            format!("{lat:.5}, {lon:.5}")
        }
        None => format!("{:.3}, {:.3} Nm", p.position.x, p.position.y),
    };
    Some(format!(
        "{file}: the route leaves the charts' region (within chart_margin = {} Nm of the start and goal, less the safety distance) at t = {} s ({at}): land beyond it was not loaded; raise chart_margin (or --chart-margin)",
        charts.options.margin_nm,
        seafield::model::fmt_num(p.t_s.round()),
    ))
}
