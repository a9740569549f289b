//! Figures of a plan, through `seafield-plot`.

use std::path::Path;

use anyhow::{Context, Result};
use seafield::{Plan, Scenario};

use seafield_plot as backend;

/// The figure formats, chosen by the file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlotFormat {
    /// `.svg`
    Svg,
    /// `.png`
    Png,
}

impl PlotFormat {
    /// The format for `path`'s extension (any case), or why there is none.
    pub fn from_path(path: &Path) -> Result<PlotFormat, String> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") => Ok(PlotFormat::Svg),
            Some("png") => Ok(PlotFormat::Png),
            Some(other) => Err(format!(
                "unknown plot format '.{other}': the file name must end in .svg or .png"
            )),
            None => Err("the plot file name must end in .svg or .png".into()),
        }
    }
}

/// Draws the plan: the figure's file content for `path` (named in errors).
pub fn render_plot(
    path: &Path,
    format: PlotFormat,
    scenario: &Scenario,
    plan: &Plan,
    field: bool,
    title: Option<String>,
    frame: Option<seafield::Frame>,
) -> Result<Vec<u8>> {
    let opts = backend::PlotOptions {
        field,
        title,
        frame,
        ..Default::default()
    };
    let shown = path.display();
    let bytes = match format {
        PlotFormat::Svg => backend::render_svg(scenario, plan, &opts).map(String::into_bytes),
        PlotFormat::Png => backend::render_png(scenario, plan, &opts),
    }
    .with_context(|| format!("{shown}: cannot draw the plot"))?;
    Ok(bytes)
}

/// Checks that the animation's file name ends in `.svg` (any case): it is always an SVG.
pub fn check_animation_path(path: &Path) -> Result<(), String> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => Ok(()),
        _ => Err("the animation is an SVG: its file name must end in .svg".into()),
    }
}

/// Draws the animated figure of the voyage: the file content for `path` (named in errors).
/// The title is the scenario's name, else the scenario file's stem, as the plot's.
pub fn render_animation(
    path: &Path,
    scenario: &Scenario,
    scenario_file: &Path,
    plan: &Plan,
    field: bool,
) -> Result<Vec<u8>> {
    let title = scenario.name.clone().or_else(|| {
        scenario_file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
    });
    let opts = backend::PlotOptions {
        field,
        title,
        ..Default::default()
    };
    let svg = backend::render_animated_svg(scenario, plan, &opts)
        .with_context(|| format!("{}: cannot draw the animation", path.display()))?;
    Ok(svg.into_bytes())
}
