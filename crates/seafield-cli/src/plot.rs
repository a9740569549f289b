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

/// Draws the plan and writes the figure to `path` (replacing a file only once complete).
pub fn write_plot(
    path: &Path,
    format: PlotFormat,
    scenario: &Scenario,
    plan: &Plan,
    field: bool,
    title: Option<String>,
) -> Result<()> {
    let opts = backend::PlotOptions {
        field,
        title,
        ..Default::default()
    };
    let shown = path.display();
    let bytes = match format {
        PlotFormat::Svg => backend::render_svg(scenario, plan, &opts).map(String::into_bytes),
        PlotFormat::Png => backend::render_png(scenario, plan, &opts),
    }
    .with_context(|| format!("{shown}: cannot draw the plot"))?;
    seafield_io::write_file_atomic(path, &bytes)?;
    Ok(())
}
