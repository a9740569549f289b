//! What the figure shows: the data extent, the equal-scale mapping from Nm to pixels, and
//! which obstacles are drawn.
//!
//! # Units
//! Nm for data, pixels for the figure (y down).

use crate::geom::BBox;
use seafield::{Obstacle, Plan, Scenario, Vec2};
use std::ops::Range;

/// With at most this many obstacles, every obstacle near the route widens the view.
pub(crate) const EXTENT_OBSTACLE_LIMIT: usize = 2_000;
/// At most this many obstacles are drawn (those nearest the route).
pub(crate) const MAX_DRAWN_OBSTACLES: usize = 3_000;
/// Up to this many drawn obstacles get their own rings; beyond it the rings are the outline
/// of the union (sampled), which is both clearer and smaller.
pub(crate) const MAX_SEPARATE_RINGS: usize = 150;

/// The detection range, or 0 when it is not a usable number.
pub(crate) fn detection_range(s: &Scenario) -> f64 {
    let d = s.planner.detection_range_nm;
    if d.is_finite() && d > 0.0 { d } else { 0.0 }
}

/// The safety distance, or 0 when it is not a usable number.
pub(crate) fn safety_distance(s: &Scenario) -> f64 {
    let d = s.planner.safety_distance_nm;
    if d.is_finite() && d > 0.0 { d } else { 0.0 }
}

pub(crate) fn obstacle_box(o: &Obstacle) -> BBox {
    let (lo, hi) = o.bounds();
    if lo.is_finite() && hi.is_finite() {
        BBox::from_corners(lo, hi)
    } else {
        BBox::EMPTY
    }
}

/// The box of what must be seen: start, goal with its radius, route, guide, escapes, and
/// each vessel's track over the route's time span with its ring at the closest approach.
pub(crate) fn core_extent(s: &Scenario, plan: &Plan) -> BBox {
    let mut b = BBox::EMPTY;
    b.add(s.ship.position);
    let r = if s.goal.radius_nm.is_finite() {
        s.goal.radius_nm.max(0.0)
    } else {
        0.0
    };
    b.add(s.goal.position - Vec2::new(r, r));
    b.add(s.goal.position + Vec2::new(r, r));
    for p in &plan.points {
        b.add(p.position);
    }
    if let Some(g) = &plan.guide {
        for p in g {
            b.add(*p);
        }
    }
    for e in &plan.escapes {
        b.add(e.position);
    }
    let safety = safety_distance(s);
    for v in crate::traffic::vessel_tracks(s, plan) {
        for p in &v.track {
            b.add(*p);
        }
        if let Some(c) = v.cpa {
            let r = safety + v.radius_nm;
            b.add(c.other - Vec2::new(r, r));
            b.add(c.other + Vec2::new(r, r));
        }
    }
    if b.is_empty() {
        b = BBox::from_corners(Vec2::ZERO, Vec2::ZERO);
    }
    b
}

/// The data box of the figure (before it is widened to the pixel aspect): the core, the
/// obstacles near it (with their detection rings) when there are not too many, a margin.
pub(crate) fn data_extent(s: &Scenario, plan: &Plan) -> BBox {
    let core = core_extent(s, plan);
    let det = detection_range(s);
    // The smallest figure shows a few safety distances: a scale of the scenario's own, so
    // that a scenario drawn in micrometres is not a dot in a 0.2 Nm frame.
    let unit = det.max(safety_distance(s));
    let unit = if unit > 0.0 { unit } else { 1.0 };
    let size = core.width().max(core.height()).max(unit);
    let mut ext = core;
    if s.obstacles.len() <= EXTENT_OBSTACLE_LIMIT {
        // "Near": within one route size (and at least two detection ranges) of the core.
        let reach = core.expand(size.max(2.0 * det));
        for o in &s.obstacles {
            let b = obstacle_box(o).expand(det);
            if b.intersects(&reach) {
                ext.add_box(b.intersection(&reach));
            }
        }
    } else {
        ext = ext.expand(det);
    }
    let size = ext.width().max(ext.height()).max(unit);
    ext.expand(0.04 * size + 0.1 * unit)
}

/// The mapping from Nm to the plotting area, with one scale for both axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Frame {
    /// The data ranges shown, Nm.
    pub view: BBox,
    /// The plotting area in backend pixels, `x0..x1`, `y0..y1` (ends exclusive).
    pub x0: i32,
    pub x1: i32,
    pub y0: i32,
    pub y1: i32,
}

impl Frame {
    /// Widens `extent` about its centre so that 1 Nm is the same number of pixels on both
    /// axes of the plotting area `rect` (as plotters maps it: `x0..=x1-1`, `y1-1..=y0`).
    pub fn new(extent: BBox, rect: (Range<i32>, Range<i32>)) -> Frame {
        let (xr, yr) = rect;
        let w = f64::from((xr.end - 1 - xr.start).max(1));
        let h = f64::from((yr.end - 1 - yr.start).max(1));
        let ew = extent.width().max(1e-9);
        let eh = extent.height().max(1e-9);
        let scale = (w / ew).min(h / eh);
        let c = extent.center();
        let half = Vec2::new(w / scale / 2.0, h / scale / 2.0);
        Frame {
            view: BBox::from_corners(c - half, c + half),
            x0: xr.start,
            x1: xr.end,
            y0: yr.start,
            y1: yr.end,
        }
    }
    fn w(&self) -> f64 {
        f64::from(self.x1 - 1 - self.x0)
    }
    fn h(&self) -> f64 {
        f64::from(self.y1 - 1 - self.y0)
    }
    /// Pixels per Nm along x.
    pub fn px_per_nm_x(&self) -> f64 {
        self.w() / self.view.width()
    }
    /// Pixels per Nm along y.
    #[cfg_attr(not(test), allow(dead_code))]
    pub fn px_per_nm_y(&self) -> f64 {
        self.h() / self.view.height()
    }
    /// Pixels per Nm (the x value; equal to y by construction).
    pub fn scale(&self) -> f64 {
        self.px_per_nm_x()
    }
    /// Backend pixel position of a point, not rounded (y down).
    pub fn px(&self, p: Vec2) -> (f64, f64) {
        let tx = (p.x - self.view.min.x) / self.view.width();
        let ty = (p.y - self.view.min.y) / self.view.height();
        (
            f64::from(self.x0) + tx * self.w(),
            f64::from(self.y1 - 1) - ty * self.h(),
        )
    }
    /// Backend pixel position as plotters rounds it for this chart's coordinates.
    pub fn px_i(&self, p: Vec2) -> (i32, i32) {
        let tx = (p.x - self.view.min.x) / self.view.width();
        let ty = (p.y - self.view.min.y) / self.view.height();
        let clamp = |v: f64| v.clamp(-1e6, 1e6);
        let x = self.x0 + clamp(self.w() * tx + 1e-3).floor() as i32;
        let y = (self.y1 - 1) + clamp(-self.h() * ty - 1e-3).ceil() as i32;
        (x, y)
    }
    /// The point at a backend pixel position.
    pub fn nm_at(&self, x: f64, y: f64) -> Vec2 {
        let tx = (x - f64::from(self.x0)) / self.w();
        let ty = (f64::from(self.y1 - 1) - y) / self.h();
        Vec2::new(
            self.view.min.x + tx * self.view.width(),
            self.view.min.y + ty * self.view.height(),
        )
    }
}

/// Which obstacles are drawn.
#[derive(Debug)]
pub(crate) struct Selection {
    /// Indices into the scenario's obstacles, nearest the route first when capped.
    pub drawn: Vec<usize>,
    /// How many obstacles touch the view (drawn or not).
    pub in_view: usize,
    /// Rings per obstacle (`true`) or as the union outline (`false`).
    pub separate_rings: bool,
}

/// The obstacles whose rings reach into the view, capped to those nearest the route.
pub(crate) fn select_obstacles(s: &Scenario, plan: &Plan, frame: &Frame) -> Selection {
    let det = detection_range(s);
    let view = frame.view;
    let mut drawn: Vec<usize> = s
        .obstacles
        .iter()
        .enumerate()
        .filter(|(_, o)| obstacle_box(o).expand(det).intersects(&view))
        .map(|(i, _)| i)
        .collect();
    let in_view = drawn.len();
    if drawn.len() > MAX_DRAWN_OBSTACLES {
        let dist = RouteDistance::new(s, plan, &view);
        let mut keyed: Vec<(f64, usize)> = drawn
            .iter()
            .map(|&i| {
                let b = obstacle_box(&s.obstacles[i]);
                let r = 0.5 * b.width().max(b.height());
                (dist.at(b.center()) - r, i)
            })
            .collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        drawn = keyed
            .into_iter()
            .take(MAX_DRAWN_OBSTACLES)
            .map(|(_, i)| i)
            .collect();
    }
    let separate_rings = drawn.len() <= MAX_SEPARATE_RINGS;
    Selection {
        drawn,
        in_view,
        separate_rings,
    }
}

/// Approximate distance to the route (and start and goal) on a coarse grid over the view:
/// a chamfer distance transform of the cells the route passes through.
struct RouteDistance {
    n: usize,
    view: BBox,
    cell: f64,
    dist: Vec<f64>,
}

impl RouteDistance {
    fn new(s: &Scenario, plan: &Plan, view: &BBox) -> Self {
        let n = 128usize;
        let cell = view.width().max(view.height()) / n as f64;
        let mut dist = vec![f64::INFINITY; n * n];
        let seed = |p: Vec2, dist: &mut Vec<f64>| {
            let i = ((p.x - view.min.x) / cell).floor();
            let j = ((p.y - view.min.y) / cell).floor();
            if i >= 0.0 && j >= 0.0 && (i as usize) < n && (j as usize) < n {
                dist[j as usize * n + i as usize] = 0.0;
            }
        };
        let mut pts: Vec<Vec2> = plan.points.iter().map(|p| p.position).collect();
        if pts.is_empty() {
            pts = vec![s.ship.position, s.goal.position];
        }
        seed(s.ship.position, &mut dist);
        seed(s.goal.position, &mut dist);
        for w in pts.windows(2) {
            let steps = (w[0].distance(w[1]) / (0.5 * cell)).ceil().clamp(1.0, 1e5) as usize;
            for k in 0..=steps {
                seed(w[0] + (w[1] - w[0]) * (k as f64 / steps as f64), &mut dist);
            }
        }
        // Two-pass chamfer (1, √2) transform.
        let d2 = std::f64::consts::SQRT_2;
        for j in 0..n {
            for i in 0..n {
                let mut v = dist[j * n + i];
                if i > 0 {
                    v = v.min(dist[j * n + i - 1] + 1.0);
                }
                if j > 0 {
                    v = v.min(dist[(j - 1) * n + i] + 1.0);
                    if i > 0 {
                        v = v.min(dist[(j - 1) * n + i - 1] + d2);
                    }
                    if i + 1 < n {
                        v = v.min(dist[(j - 1) * n + i + 1] + d2);
                    }
                }
                dist[j * n + i] = v;
            }
        }
        for j in (0..n).rev() {
            for i in (0..n).rev() {
                let mut v = dist[j * n + i];
                if i + 1 < n {
                    v = v.min(dist[j * n + i + 1] + 1.0);
                }
                if j + 1 < n {
                    v = v.min(dist[(j + 1) * n + i] + 1.0);
                    if i + 1 < n {
                        v = v.min(dist[(j + 1) * n + i + 1] + d2);
                    }
                    if i > 0 {
                        v = v.min(dist[(j + 1) * n + i - 1] + d2);
                    }
                }
                dist[j * n + i] = v;
            }
        }
        RouteDistance {
            n,
            view: *view,
            cell,
            dist,
        }
    }

    /// Distance in Nm from `p` to the route, to within a cell or two.
    fn at(&self, p: Vec2) -> f64 {
        let i = ((p.x - self.view.min.x) / self.cell)
            .floor()
            .clamp(0.0, (self.n - 1) as f64) as usize;
        let j = ((p.y - self.view.min.y) / self.cell)
            .floor()
            .clamp(0.0, (self.n - 1) as f64) as usize;
        self.dist[j * self.n + i] * self.cell
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_has_one_scale_for_both_axes() {
        for (w, h) in [(900, 900), (1200, 700), (640, 1000), (333, 777)] {
            let ext = BBox::from_corners(Vec2::new(-1.0, -0.5), Vec2::new(1.5, 12.5));
            let f = Frame::new(ext, (70..70 + w, 80..80 + h));
            assert!(
                (f.px_per_nm_x() - f.px_per_nm_y()).abs() < 1e-9 * f.px_per_nm_x(),
                "{w}x{h}"
            );
            assert!(f.view.min.x <= ext.min.x && f.view.max.x >= ext.max.x);
            assert!(f.view.min.y <= ext.min.y + 1e-9 && f.view.max.y >= ext.max.y - 1e-9);
            // A 1 Nm square is as wide as it is tall in pixels.
            let (ax, ay) = f.px(Vec2::new(0.0, 0.0));
            let (bx, by) = f.px(Vec2::new(1.0, 1.0));
            assert!(((bx - ax) - (ay - by)).abs() < 1e-9);
            let back = f.nm_at(ax, ay);
            assert!(back.norm() < 1e-9);
        }
    }
}
