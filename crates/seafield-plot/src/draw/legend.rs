//! The legend, in the corner where it hides the least.

use super::markers::{draw_diamond, draw_ship};
use super::occupancy::Occupancy;
use super::style::{
    DETECTION, DETECTION_ON_FIELD, ESCAPE, GOAL, GUIDE, INK, LAND, LAND_EDGE, MUTED, ROUTE, SAFETY,
    SAFETY_ON_FIELD, Scale, quantity, text, text_size, vessel_colour,
};
use super::ticks::{duration_label, tick_interval_min};
use super::{Area, err};
use crate::fieldmap;
use crate::view::{self, Frame};
use crate::{PlotError, PlotOptions};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use seafield::{Plan, Scenario, Vec2};

/// What the figure shows that the legend names, as the drawing parts found it.
pub(super) struct Shown {
    /// Obstacles drawn.
    pub obstacles: usize,
    /// Whether any of the global guide is in view.
    pub guide: bool,
    /// The vessels: index into the scenario's vessels and the entry's text.
    pub vessels: Vec<(usize, String)>,
    /// The safety distance, Nm, when some vessel's ring at its CPA is drawn.
    pub vessel_rings: Option<f64>,
}

/// One legend entry: its sample and its text.
enum Swatch {
    Line(RGBColor, u32),
    Dashed(RGBColor),
    Land,
    Ship,
    Goal,
    Diamond,
    Dotted,
    Ramp,
    Solid(RGBColor),
    /// A short CPA segment between two dots, beside a dashed ring's arc.
    Cpa,
}

#[allow(clippy::too_many_arguments)]
/// Draws the legend; returns its texts, top to bottom.
pub(super) fn draw_legend(
    scenario: &Scenario,
    plan: &Plan,
    opts: &PlotOptions,
    shown: Shown,
    frame: &Frame,
    k: Scale,
    root: &Area,
    occ: &Occupancy,
) -> Result<Vec<String>, PlotError> {
    let mut entries: Vec<(Swatch, String)> = vec![(Swatch::Line(ROUTE, k.w(2.6)), "route".into())];
    if !plan.points.is_empty() {
        // The time ticks explain themselves; the legend names their interval.
        let (t0, t1) = (plan.points[0].t_s, plan.points[plan.points.len() - 1].t_s);
        if t1 > t0 {
            let every = tick_interval_min(t1 - t0);
            entries[0].1 = format!("route (ticks every {})", duration_label(every * 60.0));
        }
    }
    if shown.obstacles > 0 {
        entries.push((Swatch::Land, "obstacle".into()));
        let safety = view::safety_distance(scenario);
        let det = view::detection_range(scenario);
        if safety > 0.0 {
            entries.push((
                Swatch::Dashed(if opts.field { SAFETY_ON_FIELD } else { SAFETY }),
                format!("safety distance ({} Nm)", quantity(safety, 2)),
            ));
        }
        if det > 0.0 {
            entries.push((
                Swatch::Line(
                    if opts.field {
                        DETECTION_ON_FIELD
                    } else {
                        DETECTION
                    },
                    k.w(1.0),
                ),
                format!("detection range ({} Nm)", quantity(det, 2)),
            ));
        }
    }
    entries.push((Swatch::Ship, "start".into()));
    entries.push((
        Swatch::Goal,
        format!("goal (d1 = {} Nm)", quantity(scenario.goal.radius_nm, 2)),
    ));
    if !plan.escapes.is_empty() {
        let mut names: Vec<&str> = plan.escapes.iter().map(|e| e.strategy.name()).collect();
        names.dedup();
        names.sort_unstable();
        names.dedup();
        entries.push((Swatch::Diamond, format!("escape ({})", names.join(", "))));
    }
    for (index, label) in &shown.vessels {
        entries.push((Swatch::Line(vessel_colour(*index), k.w(1.8)), label.clone()));
    }
    if let Some(safety) = shown.vessel_rings {
        entries.push((
            Swatch::Cpa,
            format!(
                "CPA: DCPA, vessel ring {} Nm + its radius",
                quantity(safety, 2)
            ),
        ));
    }
    if shown.guide {
        entries.push((Swatch::Dotted, "global guide".into()));
    }
    if opts.field {
        entries.push((Swatch::Ramp, "potential, log scale (low → high)".into()));
        entries.push((
            Swatch::Solid(fieldmap::INFINITE),
            "infinite potential".into(),
        ));
    }

    let style = text(12.5 * k.0, false, INK, Pos::new(HPos::Left, VPos::Center));
    let line_h = k.px(21.0);
    let pad = k.px(9.0);
    let sw = k.px(30.0);
    let text_w = entries
        .iter()
        .map(|(_, s)| text_size(root, s, &style).0)
        .max()
        .unwrap_or(0);
    let bw = pad + sw + k.px(8.0) + text_w + pad;
    let bh = pad + line_h * entries.len() as i32 + pad - k.px(4.0);
    let inset = k.px(10.0);
    let corners = [
        (frame.x0 + inset, frame.y0 + inset),
        (frame.x1 - inset - bw, frame.y0 + inset),
        (frame.x0 + inset, frame.y1 - inset - bh),
        (frame.x1 - inset - bw, frame.y1 - inset - bh),
    ];
    let (x, y) = corners
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| {
            (
                occ.score((x, y), (x + bw, y + bh)) + i as f32 * 0.01,
                (x, y),
            )
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, p)| p)
        .unwrap_or(corners[0]);

    root.draw(&Rectangle::new(
        [(x, y), (x + bw, y + bh)],
        WHITE.mix(0.9).filled(),
    ))
    .map_err(err)?;
    root.draw(&Rectangle::new(
        [(x, y), (x + bw, y + bh)],
        RGBColor(0xB0, 0xB0, 0xB0).stroke_width(k.w(1.0)),
    ))
    .map_err(err)?;
    let mut texts = Vec::new();
    for (n, (swatch, label)) in entries.into_iter().enumerate() {
        let cy = y + pad + line_h * n as i32 + (line_h - k.px(4.0)) / 2;
        let (sx0, sx1) = (x + pad, x + pad + sw);
        let mid = (sx0 + sx1) / 2;
        match swatch {
            Swatch::Line(c, w) => {
                root.draw(&PathElement::new(
                    vec![(sx0, cy), (sx1, cy)],
                    c.stroke_width(w),
                ))
                .map_err(err)?;
            }
            Swatch::Dashed(c) => {
                root.draw(&DashedPathElement::new(
                    vec![(sx0, cy), (sx1, cy)],
                    k.w(5.0),
                    k.w(3.5),
                    c.mix(0.85).stroke_width(k.w(1.25)),
                ))
                .map_err(err)?;
            }
            Swatch::Dotted => {
                root.draw(&DashedPathElement::new(
                    vec![(sx0, cy), (sx1, cy)],
                    k.w(2.0),
                    k.w(3.5),
                    GUIDE.stroke_width(k.w(1.5)),
                ))
                .map_err(err)?;
            }
            Swatch::Land => {
                let r = k.px(6.0);
                root.draw(&Rectangle::new(
                    [(mid - 2 * r, cy - r), (mid + 2 * r, cy + r)],
                    LAND.filled(),
                ))
                .map_err(err)?;
                root.draw(&Rectangle::new(
                    [(mid - 2 * r, cy - r), (mid + 2 * r, cy + r)],
                    LAND_EDGE.stroke_width(k.w(1.0)),
                ))
                .map_err(err)?;
            }
            Swatch::Ship => {
                draw_ship(
                    root,
                    (f64::from(mid), f64::from(cy)),
                    Vec2::new(1.0, 0.0),
                    f64::from(k.px(9.0)),
                    k,
                )?;
            }
            Swatch::Goal => {
                let r = k.w(7.0);
                root.draw(&Circle::new((mid, cy), r, GOAL.mix(0.12).filled()))
                    .map_err(err)?;
                root.draw(&Circle::new((mid, cy), r, GOAL.stroke_width(k.w(1.6))))
                    .map_err(err)?;
                root.draw(&Circle::new((mid, cy), k.w(3.0), GOAL.filled()))
                    .map_err(err)?;
            }
            Swatch::Diamond => draw_diamond(
                root,
                (f64::from(mid), f64::from(cy)),
                f64::from(k.px(6.0)),
                ESCAPE,
                k,
            )?,
            Swatch::Ramp => {
                let n = 12;
                let r = k.px(6.0);
                for s in 0..n {
                    let a = sx0 + (sx1 - sx0) * s / n;
                    let b = sx0 + (sx1 - sx0) * (s + 1) / n;
                    let c = fieldmap::ramp((f64::from(s) + 0.5) / f64::from(n));
                    root.draw(&Rectangle::new([(a, cy - r), (b, cy + r)], c.filled()))
                        .map_err(err)?;
                }
                root.draw(&Rectangle::new(
                    [(sx0, cy - r), (sx1, cy + r)],
                    MUTED.stroke_width(k.w(1.0)),
                ))
                .map_err(err)?;
            }
            Swatch::Cpa => {
                let c = vessel_colour(0);
                root.draw(&DashedPathElement::new(
                    vec![(sx0, cy - k.px(6.0)), (sx1, cy - k.px(6.0))],
                    k.w(5.0),
                    k.w(3.5),
                    c.mix(0.85).stroke_width(k.w(1.25)),
                ))
                .map_err(err)?;
                let (a, b) = (
                    (sx0 + k.px(4.0), cy + k.px(3.0)),
                    (sx1 - k.px(4.0), cy + k.px(3.0)),
                );
                root.draw(&PathElement::new(vec![a, b], c.stroke_width(k.w(1.6))))
                    .map_err(err)?;
                root.draw(&Circle::new(a, k.w(3.5), ROUTE.filled()))
                    .map_err(err)?;
                root.draw(&Circle::new(b, k.w(3.5), c.filled()))
                    .map_err(err)?;
            }
            Swatch::Solid(c) => {
                let r = k.px(6.0);
                root.draw(&Rectangle::new([(sx0, cy - r), (sx1, cy + r)], c.filled()))
                    .map_err(err)?;
            }
        }
        root.draw(&Text::new(
            label.clone(),
            (sx1 + k.px(8.0), cy),
            style.clone(),
        ))
        .map_err(err)?;
        texts.push(label);
    }
    Ok(texts)
}
