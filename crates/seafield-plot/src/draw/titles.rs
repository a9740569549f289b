//! The title, subtitle, note and north arrow above and on the chart.

use super::style::{INK, MUTED, Scale, fit, quantity, text, text_size};
use super::ticks::duration_label;
use super::{Area, Px, err};
use crate::geom;
use crate::view::{self, Frame, Selection};
use crate::{PlotError, PlotOptions};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use seafield::metrics::{self, RouteMetrics};
use seafield::{Obstacle, Plan, Scenario};

/// The route's metrics. The smallest clearance is found among the obstacles near the
/// route first (cheap for huge scenarios); all obstacles are searched only if none is near.
pub(super) fn route_metrics(
    points: &[seafield::TrajectoryPoint],
    scenario: &Scenario,
) -> RouteMetrics {
    let mut core = geom::BBox::EMPTY;
    for p in points {
        core.add(p.position);
    }
    if points.is_empty() || core.is_empty() || scenario.obstacles.len() < 1000 {
        return metrics::evaluate(points, &scenario.obstacles);
    }
    let reach = 2.0 * view::detection_range(scenario).max(1.0);
    let area = core.expand(reach);
    let near: Vec<Obstacle> = scenario
        .obstacles
        .iter()
        .filter(|o| view::obstacle_box(o).intersects(&area))
        .cloned()
        .collect();
    let m = metrics::evaluate(points, &near);
    // An obstacle outside `area` is at least `reach` from every point of the route.
    match m.min_clearance {
        Some(c) if c.clearance_nm < reach => m,
        _ => metrics::evaluate(points, &scenario.obstacles),
    }
}

/// The figure's title: the option, else the scenario's name, else "seafield route".
pub(crate) fn title_of(scenario: &Scenario, opts: &PlotOptions) -> String {
    opts.title
        .clone()
        .filter(|t| !t.trim().is_empty())
        .or_else(|| scenario.name.clone().filter(|t| !t.trim().is_empty()))
        .unwrap_or_else(|| "seafield route".to_string())
}

/// The status line: outcome, length, duration, smallest clearance.
fn subtitle(scenario: &Scenario, plan: &Plan, m: &RouteMetrics) -> Vec<String> {
    let mut parts = vec![plan.outcome.status().replace('_', " ")];
    parts.push(format!("length {} Nm", quantity(m.path_length_nm, 2)));
    if m.duration_s > 0.0 {
        parts.push(duration_label(m.duration_s));
    }
    if let Some(c) = m.min_clearance {
        let safety = view::safety_distance(scenario);
        let mut s = format!("min clearance {} Nm", quantity(c.clearance_nm, 2));
        if c.clearance_nm + 1e-9 < safety {
            s.push_str(&format!(" < safety {} Nm", quantity(safety, 2)));
        }
        parts.push(s);
    }
    if !plan.escapes.is_empty() {
        parts.push(format!(
            "{} escape{}",
            plan.escapes.len(),
            if plan.escapes.len() == 1 { "" } else { "s" }
        ));
    }
    parts
}

/// "12 of 40 obstacles in view", "3 000 of 200 000 drawn (nearest the route)".
fn obstacle_note(scenario: &Scenario, sel: &Selection) -> Option<String> {
    let total = scenario.obstacles.len();
    let drawn = sel.drawn.len();
    let group = |n: usize| {
        let s = n.to_string();
        let mut out = String::new();
        for (i, c) in s.chars().enumerate() {
            if i > 0 && (s.len() - i) % 3 == 0 {
                out.push('\u{2009}');
            }
            out.push(c);
        }
        out
    };
    let mut parts = Vec::new();
    if drawn < sel.in_view {
        parts.push(format!(
            "{} of {} obstacles in view drawn (nearest the route), {} in all",
            group(drawn),
            group(sel.in_view),
            group(total)
        ));
    } else if drawn < total {
        parts.push(format!(
            "{} of {} obstacles in view",
            group(drawn),
            group(total)
        ));
    }
    if drawn > 0 && !sel.separate_rings {
        parts.push("rings: outline of the union".into());
    }
    (!parts.is_empty()).then(|| parts.join("; "))
}

/// The north arrow with its "N", its tip at `top`.
fn draw_north_arrow(root: &Area, top: Px, k: Scale) -> Result<(), PlotError> {
    let (x, y) = top;
    let len = k.px(40.0);
    let head = k.px(7.0);
    root.draw(&PathElement::new(
        vec![(x, y + len), (x, y + head)],
        INK.stroke_width(k.w(1.6)),
    ))
    .map_err(err)?;
    root.draw(&Polygon::new(
        vec![
            (x, y),
            (x + head / 2 + 1, y + head + 2),
            (x - head / 2 - 1, y + head + 2),
        ],
        INK.filled(),
    ))
    .map_err(err)?;
    let style = text(12.0 * k.0, true, INK, Pos::new(HPos::Right, VPos::Center));
    root.draw(&Text::new(
        "N",
        (x - k.px(7.0), y + len / 2 + k.px(4.0)),
        style,
    ))
    .map_err(err)
}

/// The title and the parts of the status line.
pub(super) struct Heading {
    /// The title as asked for (before it is cut to fit).
    pub title: String,
    /// The status line's parts, in order.
    pub sub: Vec<String>,
}

impl Heading {
    /// The heading of the figure of `plan`.
    pub(super) fn new(
        scenario: &Scenario,
        plan: &Plan,
        opts: &PlotOptions,
        m: &RouteMetrics,
    ) -> Heading {
        Heading {
            title: title_of(scenario, opts),
            sub: subtitle(scenario, plan, m),
        }
    }
}

/// Draws the title, the status line (as many parts as fit; the rest go on the note line
/// with the outcome's reason and the obstacle note) and the north arrow. Returns the title
/// as drawn.
pub(super) fn draw_titles(
    heading: &Heading,
    scenario: &Scenario,
    plan: &Plan,
    sel: &Selection,
    frame: &Frame,
    k: Scale,
    root: &Area,
) -> Result<String, PlotError> {
    let w = root.dim_in_pixel().0 as i32;
    let centre_x = (frame.x0 + frame.x1) / 2;
    let max_w = w - 2 * k.px(70.0);
    let ts = text(20.0 * k.0, true, INK, Pos::new(HPos::Center, VPos::Top));
    let title_fit = fit(root, &heading.title, &ts, max_w);
    root.draw(&Text::new(title_fit.clone(), (centre_x, k.px(12.0)), ts))
        .map_err(err)?;
    let ss = text(13.5 * k.0, false, MUTED, Pos::new(HPos::Center, VPos::Top));
    // As many parts as fit on the subtitle line; the rest go first on the note line.
    let sep = "  ·  ";
    let mut line = String::new();
    let mut rest: Vec<String> = Vec::new();
    for part in &heading.sub {
        let longer = if line.is_empty() {
            part.clone()
        } else {
            format!("{line}{sep}{part}")
        };
        if rest.is_empty() && (line.is_empty() || text_size(root, &longer, &ss).0 <= max_w) {
            line = longer;
        } else {
            rest.push(part.clone());
        }
    }
    let line = fit(root, &line, &ss, max_w);
    root.draw(&Text::new(line, (centre_x, k.px(42.0)), ss))
        .map_err(err)?;
    let reason = plan
        .outcome
        .reason()
        .map(|r| format!("{}: {r}", plan.outcome.status()));
    let note = rest
        .into_iter()
        .chain([reason, obstacle_note(scenario, sel)].into_iter().flatten())
        .collect::<Vec<_>>()
        .join(sep);
    if !note.is_empty() {
        let ns = text(11.5 * k.0, false, MUTED, Pos::new(HPos::Center, VPos::Top));
        let note = fit(root, &note, &ns, max_w);
        root.draw(&Text::new(note, (centre_x, k.px(62.0)), ns))
            .map_err(err)?;
    }
    draw_north_arrow(root, (frame.x1 - k.px(14.0), k.px(16.0)), k)?;
    Ok(title_fit)
}
