//! Draws the figure with plotters onto an SVG backend.
//!
//! Everything inside the plotting area is computed in Nm, clipped to the view and mapped
//! to backend pixels by [`Frame`] (exactly as plotters maps the chart's coordinates), then
//! drawn in pixels: plotters rounds to whole pixels, and its `Circle` radius is in pixels,
//! so obstacles and rings are polygons computed in Nm.

use crate::fieldmap::{self, FieldMap};
use crate::fonts::FAMILY;
use crate::geom::{self, NodeGrid};
use crate::view::{self, Frame, Selection};
use crate::{PlotError, PlotOptions};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle};
use seafield::index::ObstacleIndex;
use seafield::metrics::{self, RouteMetrics};
use seafield::units::course_to_unit;
use seafield::{Obstacle, Plan, Scenario, Vec2};

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type Px = (i32, i32);

/// Backend units per output pixel (see [`crate::SUPERSAMPLE`]).
const SS: f64 = crate::SUPERSAMPLE as f64;

// Colours.
const ROUTE: RGBColor = RGBColor(0xC6, 0x28, 0x28);
const LAND: RGBColor = RGBColor(0xD8, 0xC6, 0x9A);
const LAND_EDGE: RGBColor = RGBColor(0x7A, 0x65, 0x3A);
const SAFETY: RGBColor = RGBColor(0x4E, 0x34, 0x2E);
/// The safety ring over the field map, where it lies on the edge of the dark infinite area.
const SAFETY_ON_FIELD: RGBColor = RGBColor(0xF2, 0xA9, 0x00);
/// The detection ring over the field map.
const DETECTION_ON_FIELD: RGBColor = RGBColor(0x4A, 0x5A, 0x66);
const DETECTION: RGBColor = RGBColor(0x9A, 0xA5, 0xB1);
const START: RGBColor = RGBColor(0x2E, 0x7D, 0x32);
const GOAL: RGBColor = RGBColor(0x6A, 0x1B, 0x9A);
const ESCAPE: RGBColor = RGBColor(0xEF, 0x6C, 0x00);
const GUIDE: RGBColor = RGBColor(0x55, 0x55, 0x55);
const INK: RGBColor = RGBColor(0x21, 0x21, 0x21);
const MUTED: RGBColor = RGBColor(0x55, 0x55, 0x55);
const FRAME: RGBColor = RGBColor(0x60, 0x60, 0x60);

/// What was drawn, for tests and callers that want to check the figure.
#[derive(Debug)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) struct Drawn {
    /// The Nm-to-pixel mapping.
    pub frame: Frame,
    /// Pixels per Nm along x and y as plotters maps the chart's coordinates.
    pub chart_px_per_nm: (f64, f64),
    /// Largest difference in pixels between plotters' mapping and [`Frame::px_i`].
    pub mapping_error_px: i32,
    /// Obstacles drawn.
    pub obstacles_drawn: usize,
    /// Legend texts, top to bottom.
    pub legend: Vec<String>,
    /// The title drawn.
    pub title: String,
}

fn err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Sizes scaled to the figure: 1.0 for 900 px.
#[derive(Clone, Copy)]
struct Scale(f64);

impl Scale {
    fn px(self, v: f64) -> i32 {
        (v * self.0).round() as i32
    }
    fn w(self, v: f64) -> u32 {
        (v * self.0).round().max(1.0) as u32
    }
}

/// A text style: `px` is the font size in pixels as it appears in the SVG.
fn text(px: f64, bold: bool, colour: RGBColor, pos: Pos) -> TextStyle<'static> {
    let style = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    // plotters writes font-size = size / 1.24.
    TextStyle {
        font: FontDesc::new(FontFamily::Name(FAMILY), px * 1.24, style),
        color: colour.to_backend_color(),
        pos,
    }
}

fn text_size(area: &Area, s: &str, style: &TextStyle) -> (i32, i32) {
    match area.estimate_text_size(s, style) {
        Ok((w, h)) => (w as i32, h as i32),
        Err(_) => (
            (s.chars().count() as f64 * style.font.get_size() * 0.5) as i32,
            style.font.get_size() as i32,
        ),
    }
}

/// Points mapped to pixels, consecutive duplicates removed.
fn path_px(frame: &Frame, pts: &[Vec2]) -> Vec<Px> {
    let mut out: Vec<Px> = Vec::with_capacity(pts.len());
    for p in pts {
        let q = frame.px_i(*p);
        if out.last() != Some(&q) {
            out.push(q);
        }
    }
    out
}

/// A coarse grid over the plotting area counting what is drawn where, to place labels and
/// the legend where they hide the least.
struct Occupancy {
    x0: i32,
    y0: i32,
    cell: i32,
    nx: i32,
    ny: i32,
    w: Vec<f32>,
}

impl Occupancy {
    fn new(frame: &Frame) -> Self {
        let cell = 4 * crate::SUPERSAMPLE as i32;
        let nx = (frame.x1 - frame.x0) / cell + 1;
        let ny = (frame.y1 - frame.y0) / cell + 1;
        Occupancy {
            x0: frame.x0,
            y0: frame.y0,
            cell,
            nx,
            ny,
            w: vec![0.0; (nx * ny) as usize],
        }
    }
    fn mark_rect(&mut self, a: Px, b: Px, weight: f32) {
        let i0 = ((a.0.min(b.0) - self.x0) / self.cell).clamp(0, self.nx - 1);
        let i1 = ((a.0.max(b.0) - self.x0) / self.cell).clamp(0, self.nx - 1);
        let j0 = ((a.1.min(b.1) - self.y0) / self.cell).clamp(0, self.ny - 1);
        let j1 = ((a.1.max(b.1) - self.y0) / self.cell).clamp(0, self.ny - 1);
        for j in j0..=j1 {
            for i in i0..=i1 {
                self.w[(j * self.nx + i) as usize] += weight;
            }
        }
    }
    fn mark_path(&mut self, pts: &[Px], half_width: i32, weight: f32) {
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = (f64::from(b.0 - a.0)).hypot(f64::from(b.1 - a.1));
            let steps = (len / f64::from(self.cell)).ceil().max(1.0) as i32;
            for k in 0..=steps {
                let t = f64::from(k) / f64::from(steps);
                let x = a.0 + (f64::from(b.0 - a.0) * t).round() as i32;
                let y = a.1 + (f64::from(b.1 - a.1) * t).round() as i32;
                self.mark_rect(
                    (x - half_width, y - half_width),
                    (x + half_width, y + half_width),
                    weight,
                );
            }
        }
    }
    fn score(&self, a: Px, b: Px) -> f32 {
        let i0 = ((a.0 - self.x0) / self.cell).clamp(0, self.nx - 1);
        let i1 = ((b.0 - self.x0) / self.cell).clamp(0, self.nx - 1);
        let j0 = ((a.1 - self.y0) / self.cell).clamp(0, self.ny - 1);
        let j1 = ((b.1 - self.y0) / self.cell).clamp(0, self.ny - 1);
        let mut s = 0.0;
        for j in j0..=j1 {
            for i in i0..=i1 {
                s += self.w[(j * self.nx + i) as usize];
            }
        }
        s
    }
}

/// Numbers as written in the figure: at most `dec` decimals, trailing zeros dropped.
fn num(v: f64, dec: usize) -> String {
    let s = format!("{v:.dec$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// A duration as "12 min", "1 h 30 min", "2 h", or seconds below a minute.
pub(crate) fn duration_label(seconds: f64) -> String {
    let minutes = (seconds / 60.0).round() as i64;
    if seconds < 59.5 {
        format!("{} s", seconds.round() as i64)
    } else if minutes < 60 {
        format!("{minutes} min")
    } else if minutes % 60 == 0 {
        format!("{} h", minutes / 60)
    } else {
        format!("{} h {} min", minutes / 60, minutes % 60)
    }
}

/// The time between ticks, minutes: the smallest nice interval giving at most 12 ticks.
pub(crate) fn tick_interval_min(duration_s: f64) -> f64 {
    const NICE: [f64; 16] = [
        1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 60.0, 120.0, 180.0, 240.0, 360.0, 720.0, 1440.0,
        2880.0, 10080.0,
    ];
    let minutes = duration_s / 60.0;
    NICE.iter()
        .copied()
        .find(|n| minutes / n <= 12.0)
        .unwrap_or_else(|| (minutes / 12.0).ceil())
}

/// A nice axis step (1, 2 or 5 times a power of ten) of at least `min_step`.
fn nice_step(min_step: f64) -> f64 {
    let p = 10f64.powf(min_step.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= min_step * (1.0 - 1e-9))
        .unwrap_or(10.0 * p)
}

/// The position on the route at time `t` and the index of its segment.
fn at_time(plan: &Plan, t: f64) -> Option<(Vec2, usize)> {
    let pts = &plan.points;
    let k = pts.partition_point(|p| p.t_s < t);
    if k == 0 || k >= pts.len() {
        return None;
    }
    let (a, b) = (&pts[k - 1], &pts[k]);
    let f = if b.t_s > a.t_s {
        (t - a.t_s) / (b.t_s - a.t_s)
    } else {
        0.0
    };
    Some((a.position + (b.position - a.position) * f, k - 1))
}

/// The route's metrics. The smallest clearance is found among the obstacles near the
/// route first (cheap for huge scenarios); all obstacles are searched only if none is near.
fn route_metrics(points: &[seafield::TrajectoryPoint], scenario: &Scenario) -> RouteMetrics {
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
    parts.push(format!("length {} Nm", num(m.path_length_nm, 2)));
    if m.duration_s > 0.0 {
        parts.push(duration_label(m.duration_s));
    }
    if let Some(c) = m.min_clearance {
        let safety = view::safety_distance(scenario);
        let mut s = format!("min clearance {} Nm", num(c.clearance_nm, 2));
        if c.clearance_nm + 1e-9 < safety {
            s.push_str(&format!(" < safety {} Nm", num(safety, 2)));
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

/// Cuts `s` with an ellipsis until it fits `max_w` pixels.
fn fit(area: &Area, s: &str, style: &TextStyle, max_w: i32) -> String {
    if text_size(area, s, style).0 <= max_w {
        return s.to_string();
    }
    let mut chars: Vec<char> = s.chars().collect();
    while chars.len() > 1 {
        chars.pop();
        let t: String = chars.iter().chain(['…'].iter()).collect();
        if text_size(area, &t, style).0 <= max_w {
            return t;
        }
    }
    s.to_string()
}

/// Draws the whole figure onto `root`.
pub(crate) fn draw(
    scenario: &Scenario,
    plan: &Plan,
    opts: &PlotOptions,
    root: &Area,
) -> Result<Drawn, PlotError> {
    let w = (opts.width_px * crate::SUPERSAMPLE) as i32;
    let k = Scale((f64::from(opts.width_px.min(opts.height_px)) / 900.0).clamp(0.6, 3.0) * SS);
    root.fill(&WHITE).map_err(err)?;

    // Metrics of the finite part of the route (the spatial index cannot take NaN).
    let finite: Vec<_> = plan
        .points
        .iter()
        .copied()
        .filter(|p| p.position.is_finite() && p.t_s.is_finite())
        .collect();
    let metrics = route_metrics(&finite, scenario);
    let title = title_of(scenario, opts);
    let sub = subtitle(scenario, plan, &metrics);

    // Layout: a title band, then the chart with its axis labels.
    let title_h = k.px(84.0);
    let (_, body) = root.split_vertically(title_h);
    let mut builder = ChartBuilder::on(&body);
    builder
        .margin_top(k.px(4.0))
        .margin_bottom(k.px(10.0))
        .margin_left(k.px(10.0))
        .margin_right(k.px(26.0))
        .x_label_area_size(k.px(52.0))
        .y_label_area_size(k.px(66.0));
    let rect = {
        let probe = builder
            .build_cartesian_2d(0f64..1f64, 0f64..1f64)
            .map_err(err)?;
        probe.plotting_area().get_pixel_range()
    };
    let frame = Frame::new(view::data_extent(scenario, plan), rect);
    let v = frame.view;
    let chart = builder
        .build_cartesian_2d(v.min.x..v.max.x, v.min.y..v.max.y)
        .map_err(err)?;

    // Check our mapping against plotters'.
    let c0 = chart.backend_coord(&(v.min.x, v.min.y));
    let c1 = chart.backend_coord(&(v.max.x, v.max.y));
    let chart_px_per_nm = (
        f64::from(c1.0 - c0.0) / v.width(),
        f64::from(c0.1 - c1.1) / v.height(),
    );
    let mut mapping_error_px = 0;
    for (fx, fy) in [
        (0.0, 0.0),
        (0.37, 0.81),
        (0.5, 0.5),
        (0.93, 0.12),
        (1.0, 1.0),
    ] {
        let p = Vec2::new(v.min.x + fx * v.width(), v.min.y + fy * v.height());
        let a = chart.backend_coord(&(p.x, p.y));
        let b = frame.px_i(p);
        mapping_error_px = mapping_error_px
            .max((a.0 - b.0).abs())
            .max((a.1 - b.1).abs());
    }

    let sel = view::select_obstacles(scenario, plan, &frame);
    let mut occ = Occupancy::new(&frame);

    // 1. The potential field, under everything.
    if opts.field {
        draw_field(scenario, &sel, &frame, k, root)?;
    }

    // 2. Grid, axes, tick labels and axis titles, with one tick step on both axes.
    let step = nice_step(f64::from(k.px(75.0)) / frame.scale());
    let count = |lo: f64, hi: f64| ((hi / step).floor() - (lo / step).ceil()) as usize + 1;
    let dec = (-step.log10().floor()).max(0.0) as usize;
    let fmt = move |x: &f64| num(*x, dec);
    let grid = if opts.field {
        RGBColor(0xFF, 0xFF, 0xFF).mix(0.35)
    } else {
        RGBColor(0, 0, 0).mix(0.08)
    };
    let mut chart = chart;
    chart
        .configure_mesh()
        .x_desc("x (Nm, east)")
        .y_desc("y (Nm, north)")
        .x_labels(count(v.min.x, v.max.x))
        .y_labels(count(v.min.y, v.max.y))
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .label_style(text(
            13.0 * k.0,
            false,
            INK,
            Pos::new(HPos::Center, VPos::Top),
        ))
        .axis_desc_style(text(
            14.5 * k.0,
            false,
            INK,
            Pos::new(HPos::Center, VPos::Top),
        ))
        .bold_line_style(grid.stroke_width(k.w(1.0)))
        .light_line_style(TRANSPARENT)
        .max_light_lines(0)
        .axis_style(FRAME.stroke_width(k.w(1.0)))
        .set_all_tick_mark_size(k.px(5.0))
        .draw()
        .map_err(err)?;
    drop(chart);

    // 3. Rings, then the obstacles on top.
    let colours = if opts.field {
        (SAFETY_ON_FIELD, DETECTION_ON_FIELD)
    } else {
        (SAFETY, DETECTION)
    };
    let drawn_obstacles = draw_obstacles(scenario, &sel, &frame, k, colours, root, &mut occ)?;

    // 4. The global guide.
    let guide_drawn = match &plan.guide {
        Some(g) if g.len() >= 2 => {
            let mut any = false;
            for run in geom::clip_polyline(g, &v) {
                let px = path_px(&frame, &run);
                if px.len() >= 2 {
                    any = true;
                    occ.mark_path(&px, k.px(2.0), 2.0);
                    root.draw(&DashedPathElement::new(
                        px,
                        k.w(2.0),
                        k.w(3.5),
                        GUIDE.stroke_width(k.w(1.5)),
                    ))
                    .map_err(err)?;
                }
            }
            any
        }
        _ => false,
    };

    // 5. The goal circle d1.
    let goal = scenario.goal.position;
    let d1 = if scenario.goal.radius_nm.is_finite() {
        scenario.goal.radius_nm.max(0.0)
    } else {
        0.0
    };
    if d1 * frame.scale() / SS >= 1.5 {
        let ring = geom::circle_ring(goal, d1, geom::circle_segments(d1 * frame.scale() / SS));
        let fill = geom::clip_ring(&ring, &v);
        if fill.len() >= 3 {
            root.draw(&Polygon::new(
                path_px(&frame, &fill),
                GOAL.mix(0.12).filled(),
            ))
            .map_err(err)?;
        }
        for run in geom::clip_ring_outline(&ring, &v) {
            root.draw(&PathElement::new(
                path_px(&frame, &run),
                GOAL.stroke_width(k.w(1.6)),
            ))
            .map_err(err)?;
        }
    }

    // 6. The route.
    let route: Vec<Vec2> = plan.points.iter().map(|p| p.position).collect();
    let route_w = k.w(2.6);
    for run in geom::clip_polyline(&route, &v) {
        let px = path_px(&frame, &run);
        occ.mark_path(&px, k.px(3.0), 10.0);
        if opts.field {
            root.draw(&PathElement::new(
                px.clone(),
                WHITE.mix(0.7).stroke_width(route_w + k.w(3.0)),
            ))
            .map_err(err)?;
        }
        root.draw(&PathElement::new(px, ROUTE.stroke_width(route_w)))
            .map_err(err)?;
    }

    // 7. Markers (reserve their space before the time labels).
    let start = scenario.ship.position;
    let start_px = frame.px(start);
    let goal_px = frame.px(goal);
    let marker_r = f64::from(k.px(14.0));
    let goal_r = (d1 * frame.scale()).max(f64::from(k.px(6.0)));
    for (p, r) in [(start_px, marker_r), (goal_px, goal_r)] {
        let (x, y) = (p.0 as i32, p.1 as i32);
        let r = r as i32 + k.px(2.0);
        occ.mark_rect((x - r, y - r), (x + r, y + r), 50.0);
    }
    for e in &plan.escapes {
        let (x, y) = frame.px_i(e.position);
        let m = k.px(8.0);
        occ.mark_rect((x - m, y - m), (x + m, y + m), 30.0);
    }

    // 8. Time ticks.
    draw_time_ticks(plan, &frame, k, root, &mut occ)?;

    // 9. Escapes, start, goal.
    for e in &plan.escapes {
        if v.contains(e.position) {
            draw_diamond(root, frame.px(e.position), f64::from(k.px(6.5)), ESCAPE, k)?;
        }
    }
    if v.contains(goal) {
        let (x, y) = frame.px_i(goal);
        root.draw(&Circle::new((x, y), k.w(4.0), GOAL.filled()))
            .map_err(err)?;
        root.draw(&Circle::new((x, y), k.w(4.0), WHITE.stroke_width(k.w(1.0))))
            .map_err(err)?;
    }
    if v.contains(start) {
        draw_ship(
            root,
            start_px,
            course_to_unit(scenario.ship.course_deg),
            marker_r,
            k,
        )?;
    }

    // 10. Frame around the plotting area.
    root.draw(&Rectangle::new(
        [(frame.x0, frame.y0), (frame.x1 - 1, frame.y1 - 1)],
        FRAME.stroke_width(k.w(1.0)),
    ))
    .map_err(err)?;

    // 11. Legend.
    let legend = draw_legend(
        scenario,
        plan,
        opts,
        drawn_obstacles,
        guide_drawn,
        &frame,
        k,
        root,
        &occ,
    )?;

    // 12. Title, subtitle, note, north arrow.
    let centre_x = (frame.x0 + frame.x1) / 2;
    let max_w = w - 2 * k.px(70.0);
    let ts = text(20.0 * k.0, true, INK, Pos::new(HPos::Center, VPos::Top));
    let title_fit = fit(root, &title, &ts, max_w);
    root.draw(&Text::new(title_fit.clone(), (centre_x, k.px(12.0)), ts))
        .map_err(err)?;
    let ss = text(13.5 * k.0, false, MUTED, Pos::new(HPos::Center, VPos::Top));
    // As many parts as fit on the subtitle line; the rest go first on the note line.
    let sep = "  ·  ";
    let mut line = String::new();
    let mut rest: Vec<String> = Vec::new();
    for part in sub {
        let longer = if line.is_empty() {
            part.clone()
        } else {
            format!("{line}{sep}{part}")
        };
        if rest.is_empty() && (line.is_empty() || text_size(root, &longer, &ss).0 <= max_w) {
            line = longer;
        } else {
            rest.push(part);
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
        .chain(
            [reason, obstacle_note(scenario, &sel)]
                .into_iter()
                .flatten(),
        )
        .collect::<Vec<_>>()
        .join(sep);
    if !note.is_empty() {
        let ns = text(11.5 * k.0, false, MUTED, Pos::new(HPos::Center, VPos::Top));
        let note = fit(root, &note, &ns, max_w);
        root.draw(&Text::new(note, (centre_x, k.px(62.0)), ns))
            .map_err(err)?;
    }
    draw_north_arrow(root, (frame.x1 - k.px(14.0), k.px(16.0)), k)?;

    Ok(Drawn {
        frame,
        chart_px_per_nm,
        mapping_error_px,
        obstacles_drawn: drawn_obstacles,
        legend,
        title: title_fit,
    })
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

fn draw_field(
    scenario: &Scenario,
    sel: &Selection,
    frame: &Frame,
    k: Scale,
    root: &Area,
) -> Result<(), PlotError> {
    let map = FieldMap::sample(scenario, frame, crate::SUPERSAMPLE as i32);
    // Where the potential is infinite: the obstacles grown by the offset of rho. Drawn as
    // exact shapes over the cells when every shape is known, so their edge is not blocky.
    let offset = seafield::field::FieldParams::new(&scenario.planner)
        .offset_nm
        .max(0.0);
    let exact: Vec<Option<Vec<Vec2>>> = if sel.separate_rings && sel.drawn.len() == sel.in_view {
        sel.drawn
            .iter()
            .map(|&i| grown(&scenario.obstacles[i], offset, frame))
            .collect()
    } else {
        Vec::new()
    };
    // An infinite cell takes the top colour when the obstacle making it infinite is drawn
    // exactly on top, else the dark colour.
    let subset: Vec<Obstacle> = sel
        .drawn
        .iter()
        .map(|&i| scenario.obstacles[i].clone())
        .collect();
    let index = (!exact.is_empty()).then(|| ObstacleIndex::new(&subset));
    let c = f64::from(map.cell_px);
    let infinite_level = |i: usize, j: usize| -> usize {
        let Some(index) = &index else {
            return fieldmap::LEVELS;
        };
        let p = frame.nm_at(
            f64::from(frame.x0) + (i as f64 + 0.5) * c,
            f64::from(frame.y0) + (j as f64 + 0.5) * c,
        );
        match index.nearest(p) {
            Some(n) if exact[n.obstacle].is_some() => fieldmap::LEVELS - 1,
            _ => fieldmap::LEVELS,
        }
    };
    let levels: Vec<Option<usize>> = (0..map.ny)
        .flat_map(|j| (0..map.nx).map(move |i| (i, j)))
        .map(|(i, j)| match fieldmap::level(map.t[j * map.nx + i]) {
            Some(l) if l == fieldmap::LEVELS => Some(infinite_level(i, j)),
            other => other,
        })
        .collect();
    // Horizontal runs of one colour level become one rectangle, overlapping the next by
    // a pixel so that anti-aliasing leaves no seams.
    let overlap = SS as i32;
    for j in 0..map.ny {
        let mut i = 0;
        while i < map.nx {
            let Some(lv) = levels[j * map.nx + i] else {
                i += 1;
                continue;
            };
            let mut e = i + 1;
            while e < map.nx && levels[j * map.nx + e] == Some(lv) {
                e += 1;
            }
            let (a, _) = map.cell_rect(frame, i, j);
            let (_, b) = map.cell_rect(frame, e - 1, j);
            let b = ((b.0 + overlap).min(frame.x1), (b.1 + overlap).min(frame.y1));
            root.draw(&Rectangle::new([a, b], fieldmap::level_colour(lv).filled()))
                .map_err(err)?;
            i = e;
        }
    }
    for ring in exact.iter().flatten() {
        let fill = geom::clip_ring(ring, &frame.view);
        if fill.len() >= 3 {
            root.draw(&Polygon::new(
                path_px(frame, &fill),
                fieldmap::INFINITE.filled(),
            ))
            .map_err(err)?;
        }
    }
    let style = RGBColor(0x1B, 0x2A, 0x49).mix(0.35).stroke_width(k.w(1.0));
    for line in map.contours(frame) {
        let px = path_px(frame, &line);
        if px.len() >= 2 {
            root.draw(&PathElement::new(px, style)).map_err(err)?;
        }
    }
    Ok(())
}

/// An obstacle grown by `d` (its Minkowski sum with a disc) as a ring, when known exactly.
fn grown(o: &Obstacle, d: f64, frame: &Frame) -> Option<Vec<Vec2>> {
    match o {
        Obstacle::Circle(c) => {
            let r = c.radius_nm + d;
            Some(geom::circle_ring(
                c.center,
                r,
                geom::circle_segments(r * frame.scale() / SS),
            ))
        }
        Obstacle::Polygon(p) if d == 0.0 => Some(p.vertices().to_vec()),
        Obstacle::Polygon(_) => {
            let mut loops = polygon_grown(o, d, frame);
            if loops.len() != 1 || loops[0].first() != loops[0].last() {
                return None;
            }
            let mut ring = loops.remove(0);
            ring.pop();
            Some(ring)
        }
    }
}

/// Draws the detection and safety rings and the obstacles; returns how many obstacles.
fn draw_obstacles(
    scenario: &Scenario,
    sel: &Selection,
    frame: &Frame,
    k: Scale,
    (safety_colour, detection_colour): (RGBColor, RGBColor),
    root: &Area,
    occ: &mut Occupancy,
) -> Result<usize, PlotError> {
    if sel.drawn.is_empty() {
        return Ok(0);
    }
    let v = frame.view;
    let s = frame.scale();
    let det = view::detection_range(scenario);
    let safety = view::safety_distance(scenario);
    let det_style = detection_colour.stroke_width(k.w(1.0));
    let safety_style = safety_colour.mix(0.9).stroke_width(k.w(1.25));
    let (dash, gap) = (k.w(5.0), k.w(3.5));
    let mut rings: Vec<(f64, bool)> = Vec::new();
    if det > 0.0 {
        rings.push((det, false));
    }
    if safety > 0.0 {
        rings.push((safety, true));
    }
    let draw_line = |pts: &[Vec2], dashed: bool| -> Result<(), PlotError> {
        let px = path_px(frame, pts);
        if px.len() < 2 {
            return Ok(());
        }
        if dashed {
            root.draw(&DashedPathElement::new(px, dash, gap, safety_style))
                .map_err(err)
        } else {
            root.draw(&PathElement::new(px, det_style)).map_err(err)
        }
    };
    if sel.separate_rings {
        for &(d, dashed) in &rings {
            for &i in &sel.drawn {
                let o = &scenario.obstacles[i];
                for line in obstacle_ring(o, d, frame) {
                    draw_line(&line, dashed)?;
                }
            }
        }
    } else {
        // The outline of the union: iso-lines of the clearance to the drawn obstacles.
        let subset: Vec<Obstacle> = sel
            .drawn
            .iter()
            .map(|&i| scenario.obstacles[i].clone())
            .collect();
        let index = ObstacleIndex::new(&subset);
        let step_px = 3.0 * SS;
        let step = step_px / s;
        let nx = ((v.width() / step).ceil() as usize + 3).min(2000);
        let ny = ((v.height() / step).ceil() as usize + 3).min(2000);
        let origin = v.min - Vec2::new(step, step);
        let mut values = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let p = origin + Vec2::new(i as f64 * step, j as f64 * step);
                values.push(index.nearest(p).map_or(f64::INFINITY, |c| c.clearance_nm));
            }
        }
        let grid = NodeGrid {
            nx,
            ny,
            origin,
            step: Vec2::new(step, step),
            values,
        };
        for &(d, dashed) in &rings {
            for line in grid.contours(d) {
                for run in geom::clip_polyline(&line, &v) {
                    draw_line(&run, dashed)?;
                }
            }
        }
    }
    // The obstacles.
    let edge = LAND_EDGE.stroke_width(k.w(1.0));
    for &i in &sel.drawn {
        let o = &scenario.obstacles[i];
        let (ring, outline) = match o {
            Obstacle::Circle(c) => {
                let r_px = c.radius_nm * s / SS;
                let r = c.radius_nm.max(1.2 * SS / s);
                (
                    geom::circle_ring(c.center, r, geom::circle_segments(r_px)),
                    r_px >= 3.0,
                )
            }
            Obstacle::Polygon(p) => (p.vertices().to_vec(), true),
        };
        let fill = geom::clip_ring(&ring, &v);
        if fill.len() >= 3 {
            let px = path_px(frame, &fill);
            if let (Some(lo), Some(hi)) = (
                px.iter()
                    .copied()
                    .reduce(|a, b| (a.0.min(b.0), a.1.min(b.1))),
                px.iter()
                    .copied()
                    .reduce(|a, b| (a.0.max(b.0), a.1.max(b.1))),
            ) {
                occ.mark_rect(lo, hi, 2.0);
            }
            root.draw(&Polygon::new(px, LAND.filled())).map_err(err)?;
        }
        if outline {
            for run in geom::clip_ring_outline(&ring, &v) {
                let px = path_px(frame, &run);
                if px.len() >= 2 {
                    root.draw(&PathElement::new(px, edge)).map_err(err)?;
                }
            }
        }
    }
    Ok(sel.drawn.len())
}

/// The ring at clearance `d` around one obstacle, clipped to the view, as polylines.
fn obstacle_ring(o: &Obstacle, d: f64, frame: &Frame) -> Vec<Vec<Vec2>> {
    let v = frame.view;
    let s = frame.scale();
    match o {
        Obstacle::Circle(c) => {
            let r = c.radius_nm + d;
            let ring = geom::circle_ring(c.center, r, geom::circle_segments(r * s / SS));
            geom::clip_ring_outline(&ring, &v)
        }
        Obstacle::Polygon(_) => polygon_grown(o, d, frame)
            .iter()
            .flat_map(|l| geom::clip_polyline(l, &v))
            .collect(),
    }
}

/// The outline of a polygon obstacle grown by `d`, as closed polylines (first point
/// repeated at the end), not clipped: the offset outline when it is simple, else the
/// iso-line of the clearance sampled on a local grid around the view. The grid's border
/// counts as far away, so a region cut by the view still closes (outside the view).
fn polygon_grown(o: &Obstacle, d: f64, frame: &Frame) -> Vec<Vec<Vec2>> {
    let Obstacle::Polygon(p) = o else {
        return Vec::new();
    };
    let v = frame.view;
    let s = frame.scale();
    let max_step = (3.0 * SS / (d * s).max(1.0)).clamp(0.03, 0.5);
    if let Some(mut ring) = geom::offset_polygon(p.vertices(), d, max_step) {
        ring.push(ring[0]);
        return vec![ring];
    }
    // A bay narrower than 2·d: contour the clearance on a local grid instead.
    let index = ObstacleIndex::new(std::slice::from_ref(o));
    let bounds = view::obstacle_box(o).expand(d * 1.05);
    let area = bounds.intersection(&v.expand(4.0 / s));
    if area.is_empty() {
        return Vec::new();
    }
    let step = (area.width().max(area.height()) / 400.0).max(2.0 * SS / s);
    let nx = (area.width() / step).ceil() as usize + 3;
    let ny = (area.height() / step).ceil() as usize + 3;
    let origin = area.min - Vec2::new(step, step);
    let mut values = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let border = i == 0 || j == 0 || i + 1 == nx || j + 1 == ny;
            let q = origin + Vec2::new(i as f64 * step, j as f64 * step);
            let c = if border { None } else { index.nearest(q) };
            values.push(c.map_or(f64::INFINITY, |c| c.clearance_nm));
        }
    }
    let grid = NodeGrid {
        nx,
        ny,
        origin,
        step: Vec2::new(step, step),
        values,
    };
    grid.contours(d)
}

fn draw_time_ticks(
    plan: &Plan,
    frame: &Frame,
    k: Scale,
    root: &Area,
    occ: &mut Occupancy,
) -> Result<(), PlotError> {
    let pts = &plan.points;
    let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
        return Ok(());
    };
    let (t0, t1) = (first.t_s, last.t_s);
    if t1 <= t0 || !t0.is_finite() || !t1.is_finite() {
        return Ok(());
    }
    let every_s = tick_interval_min(t1 - t0) * 60.0;
    let style = text(11.5 * k.0, false, INK, Pos::new(HPos::Center, VPos::Center));
    let half = f64::from(k.px(5.0));
    let gap = f64::from(k.px(4.0));
    let mut prev_side = 1.0;
    let mut n = 1;
    loop {
        let t = t0 + f64::from(n) * every_s;
        n += 1;
        if t >= t1 - 0.05 * every_s || n > 1000 {
            break;
        }
        let Some((p, seg)) = at_time(plan, t) else {
            continue;
        };
        if !frame.view.contains(p) {
            continue;
        }
        let c = frame.px(p);
        let a = frame.px(pts[seg].position);
        let b = frame.px(pts[seg + 1].position);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        let dir = if len > 1e-9 {
            (dx / len, dy / len)
        } else {
            (0.0, -1.0)
        };
        let normal = (-dir.1, dir.0);
        let tick = [
            (
                (c.0 - normal.0 * half).round() as i32,
                (c.1 - normal.1 * half).round() as i32,
            ),
            (
                (c.0 + normal.0 * half).round() as i32,
                (c.1 + normal.1 * half).round() as i32,
            ),
        ];
        root.draw(&PathElement::new(tick.to_vec(), INK.stroke_width(k.w(2.0))))
            .map_err(err)?;

        let label = duration_label(t - t0);
        let (tw, th) = text_size(root, &label, &style);
        let (hw, hh) = (f64::from(tw) / 2.0 + 2.0 * k.0, f64::from(th) / 2.0 + k.0);
        // The box's centre, out along the normal until its nearest edge is past the tick.
        let reach = half + gap + normal.0.abs() * hw + normal.1.abs() * hh;
        let candidate = |side: f64| -> (Px, Px, (f64, f64)) {
            let cx = c.0 + side * normal.0 * reach;
            let cy = c.1 + side * normal.1 * reach;
            (
                ((cx - hw) as i32, (cy - hh) as i32),
                ((cx + hw) as i32, (cy + hh) as i32),
                (cx, cy),
            )
        };
        let score = |side: f64| {
            let (lo, hi, _) = candidate(side);
            let outside =
                lo.0 < frame.x0 || lo.1 < frame.y0 || hi.0 >= frame.x1 || hi.1 >= frame.y1;
            occ.score(lo, hi) + if outside { 1e6 } else { 0.0 }
                - if side == prev_side { 0.5 } else { 0.0 }
        };
        let side = if score(prev_side) <= score(-prev_side) {
            prev_side
        } else {
            -prev_side
        };
        prev_side = side;
        let (lo, hi, (cx, cy)) = candidate(side);
        occ.mark_rect(lo, hi, 20.0);
        root.draw(&Rectangle::new([lo, hi], WHITE.mix(0.72).filled()))
            .map_err(err)?;
        root.draw(&Text::new(
            label,
            (cx.round() as i32, cy.round() as i32),
            style.clone(),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// The start marker: a ship-like arrowhead at `p` pointing along `course` (x east, y north).
fn draw_ship(
    root: &Area,
    p: (f64, f64),
    course: Vec2,
    size: f64,
    k: Scale,
) -> Result<(), PlotError> {
    // Pixel space has y down.
    let u = (course.x, -course.y);
    let n = (-u.1, u.0);
    let pt = |a: f64, b: f64| {
        (
            (p.0 + u.0 * a + n.0 * b).round() as i32,
            (p.1 + u.1 * a + n.1 * b).round() as i32,
        )
    };
    let shape = vec![
        pt(size, 0.0),
        pt(-0.6 * size, 0.55 * size),
        pt(-0.3 * size, 0.0),
        pt(-0.6 * size, -0.55 * size),
    ];
    draw_outlined(root, shape, START, RGBColor(0x1B, 0x4D, 0x1E), k)
}

fn draw_diamond(
    root: &Area,
    p: (f64, f64),
    r: f64,
    colour: RGBColor,
    k: Scale,
) -> Result<(), PlotError> {
    let pt = |dx: f64, dy: f64| ((p.0 + dx).round() as i32, (p.1 + dy).round() as i32);
    let shape = vec![pt(0.0, -r), pt(r, 0.0), pt(0.0, r), pt(-r, 0.0)];
    draw_outlined(root, shape, colour, RGBColor(0x5A, 0x2A, 0x00), k)
}

/// A filled marker polygon with a thin closed outline.
fn draw_outlined(
    root: &Area,
    shape: Vec<(i32, i32)>,
    fill: RGBColor,
    line: RGBColor,
    k: Scale,
) -> Result<(), PlotError> {
    root.draw(&Polygon::new(shape.clone(), fill.filled()))
        .map_err(err)?;
    let mut outline = shape;
    outline.push(outline[0]);
    root.draw(&PathElement::new(outline, line.stroke_width(k.w(1.0))))
        .map_err(err)
}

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
}

#[allow(clippy::too_many_arguments)]
fn draw_legend(
    scenario: &Scenario,
    plan: &Plan,
    opts: &PlotOptions,
    drawn_obstacles: usize,
    guide_drawn: bool,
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
    if drawn_obstacles > 0 {
        entries.push((Swatch::Land, "obstacle".into()));
        let safety = view::safety_distance(scenario);
        let det = view::detection_range(scenario);
        if safety > 0.0 {
            entries.push((
                Swatch::Dashed(if opts.field { SAFETY_ON_FIELD } else { SAFETY }),
                format!("safety distance ({} Nm)", num(safety, 2)),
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
                format!("detection range ({} Nm)", num(det, 2)),
            ));
        }
    }
    entries.push((Swatch::Ship, "start".into()));
    entries.push((
        Swatch::Goal,
        format!("goal (d1 = {} Nm)", num(scenario.goal.radius_nm, 2)),
    ));
    if !plan.escapes.is_empty() {
        let mut names: Vec<&str> = plan.escapes.iter().map(|e| e.strategy.name()).collect();
        names.dedup();
        names.sort_unstable();
        names.dedup();
        entries.push((Swatch::Diamond, format!("escape ({})", names.join(", "))));
    }
    if guide_drawn {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_intervals_give_five_to_twelve_ticks() {
        for minutes in [6.0, 9.0, 20.0, 45.0, 75.0, 130.0, 300.0, 1000.0, 5000.0] {
            let n = tick_interval_min(minutes * 60.0);
            let ticks = (minutes / n).floor();
            assert!(
                (4.0..=12.0).contains(&ticks),
                "{minutes} min every {n}: {ticks}"
            );
        }
        assert_eq!(duration_label(720.0), "12 min");
        assert_eq!(duration_label(5400.0), "1 h 30 min");
        assert_eq!(duration_label(7200.0), "2 h");
        assert_eq!(duration_label(30.0), "30 s");
    }

    #[test]
    fn numbers_and_steps() {
        assert_eq!(num(1.0, 2), "1");
        assert_eq!(num(1.25, 2), "1.25");
        assert_eq!(num(-0.0001, 2), "0");
        assert_eq!(nice_step(0.7), 1.0);
        assert_eq!(nice_step(1.2), 2.0);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(0.03), 0.05);
    }
}
