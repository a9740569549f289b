//! The layouts of the [`Category::GRID_PROVEN`] categories (circle fields, U and V traps,
//! channels and harbours, enclosures) and their fallbacks, right by construction.

use std::f64::consts::{PI, TAU};

use super::Category;
use super::rng::Rng;
use super::shapes::{
    Frame, Layout, between, chain, circle, keep_off, polar, safety, scatter, transform, v,
};
use crate::geometry::Vec2;
use crate::obstacle::{Obstacle, Polygon};

/// The smallest width of a generated channel beyond twice the safety distance, Nm: more
/// than 1.5 cells (the conservative grid's loss on both banks) plus a diagonal cell, at
/// the cell sizes [`super::generation_cell_nm`] chooses.
const CHANNEL_MIN_EXCESS_NM: f64 = 0.45;

/// Widest gap of an enclosure is twice the safety distance less this, Nm.
const ENCLOSURE_GAP_DEFICIT_NM: f64 = 0.3;

pub(super) fn draw(category: Category, rng: &mut Rng) -> Option<Layout> {
    match category {
        Category::CircleField => Some(circle_field(rng)),
        Category::UTrap => u_trap(rng),
        Category::VTrap => v_trap(rng),
        Category::Channel => channel(rng),
        Category::Enclosed => enclosed(rng),
        // The witnessed categories are drawn by `witnessed_draw`.
        _ => None,
    }
}

pub(super) fn circle_field(rng: &mut Rng) -> Layout {
    let mut layout = Layout {
        length: rng.range(10.0, 25.0),
        obstacles: Vec::new(),
    };
    let n = rng.int(5, 40);
    scatter(rng, &mut layout, 1, 1.0);
    scatter(rng, &mut layout, n - 1, 0.25);
    layout
}

/// A U-shaped polygon open towards −x: `depth` deep along x, `hw` half wide, walls `t`
/// thick, Nm.
pub(super) fn u_polygon(depth: f64, hw: f64, t: f64) -> Obstacle {
    Obstacle::Polygon(Polygon::new(vec![
        v(0.0, -hw),
        v(depth, -hw),
        v(depth, hw),
        v(0.0, hw),
        v(0.0, hw - t),
        v(depth - t, hw - t),
        v(depth - t, -hw + t),
        v(0.0, -hw + t),
    ]))
}

/// The U in its own frame: x from the opening (x = 0) to the bottom, y across. The walls
/// are thinned where needed (down to 0.3 Nm, or circles of 0.15 Nm) so that the pocket is
/// wide enough for the ship to enter, as in a real trap.
pub(super) fn u_shape(rng: &mut Rng) -> Vec<Obstacle> {
    let width = rng.range(3.0, 8.0);
    let depth = width * rng.range(0.7, 1.1);
    let hw = width / 2.0;
    let wall_room = width - 2.0 * safety() - 0.4;
    if rng.chance(0.5) {
        let t = rng.range(0.3, 1.0).min((wall_room / 2.0).max(0.3));
        vec![u_polygon(depth, hw, t)]
    } else {
        let r = rng.range(0.25, 0.6).min((wall_room / 4.0).max(0.15));
        chain(
            &[
                v(0.0, hw - r),
                v(depth - r, hw - r),
                v(depth - r, -hw + r),
                v(0.0, -hw + r),
            ],
            r,
            1.2 * r,
        )
    }
}

/// A trap in its own frame (`local`, opening towards −x) placed across the track, turned
/// by up to 40° and shifted by up to 0.5 Nm, with up to four circles scattered about.
fn across_track(rng: &mut Rng, local: &[Obstacle]) -> Option<Layout> {
    let phi = rng.range(-40.0, 40.0).to_radians();
    let offset = rng.range(-0.5, 0.5);
    let mut layout = between(rng, local, phi, offset)?;
    let n = rng.int(0, 4);
    scatter(rng, &mut layout, n, 0.0);
    Some(layout)
}

pub(super) fn u_trap(rng: &mut Rng) -> Option<Layout> {
    let local = u_shape(rng);
    across_track(rng, &local)
}

/// The V in its own frame: inner apex at the origin pointing along +x, arms `arm` long
/// back towards −x, walls `t` thick.
pub(super) fn v_shape(apex_deg: f64, arm: f64, t: f64, polygon: bool, r: f64) -> Vec<Obstacle> {
    let h = (apex_deg / 2.0).to_radians();
    let (s, c) = h.sin_cos();
    let a1 = v(-c, s) * arm;
    let a2 = v(-c, -s) * arm;
    if polygon {
        let n1 = v(s, c) * t;
        let n2 = v(s, -c) * t;
        vec![Obstacle::Polygon(Polygon::new(vec![
            a1,
            Vec2::ZERO,
            a2,
            a2 + n2,
            v(t / s, 0.0),
            a1 + n1,
        ]))]
    } else {
        chain(&[a1, Vec2::ZERO, a2], r, 1.2 * r)
    }
}

pub(super) fn v_trap(rng: &mut Rng) -> Option<Layout> {
    let apex = rng.range(40.0, 100.0);
    let arm = rng.range(3.0, 8.0);
    let t = rng.range(0.3, 1.0);
    let polygon = rng.chance(0.5);
    let r = rng.range(0.25, 0.6);
    let local = v_shape(apex, arm, t, polygon, r);
    across_track(rng, &local)
}

/// An island beside a channel: its channel-facing edge (three points, increasing x), and a
/// ragged far coast `reach` beyond it (positive: to the left, negative: to the right).
pub(super) fn island(rng: &mut Rng, edge: [Vec2; 3], reach: f64) -> Obstacle {
    let ys = edge.iter().map(|p| p.y);
    let far = if reach > 0.0 {
        ys.fold(f64::NEG_INFINITY, f64::max)
    } else {
        ys.fold(f64::INFINITY, f64::min)
    } + reach;
    let mut pts = edge.to_vec();
    pts.push(v(edge[2].x, far));
    let bumps = rng.int(1, 4);
    for b in 1..=bumps {
        let t = b as f64 / (bumps + 1) as f64;
        let jitter = rng.range(-0.3, 0.6) * reach.abs().min(2.0);
        pts.push(v(
            edge[2].x + (edge[0].x - edge[2].x) * t,
            far + reach.signum() * jitter,
        ));
    }
    pts.push(v(edge[0].x, far));
    Obstacle::Polygon(Polygon::new(pts))
}

/// Two islands in the channel's own frame (x along it, centred on the origin): a passage
/// `width` wide and `h` long, its centre line kinked at `kink`, coasts `reach` long.
pub(super) fn channel_islands(
    rng: &mut Rng,
    width: f64,
    h: f64,
    kink: Vec2,
    reach: f64,
) -> Option<Vec<Obstacle>> {
    let hw = width / 2.0;
    let c = [v(-h / 2.0, 0.0), kink, v(h / 2.0, 0.0)];
    let n0 = (c[1] - c[0]).normalized()?.perp();
    let n1 = (c[2] - c[1]).normalized()?.perp();
    let m = (n0 + n1).normalized()?;
    // The mitre keeps the width on both legs.
    let miter = hw / m.dot(n0);
    let left = [c[0] + n0 * hw, c[1] + m * miter, c[2] + n1 * hw];
    let right = [c[0] - n0 * hw, c[1] - m * miter, c[2] - n1 * hw];
    Some(vec![island(rng, left, reach), island(rng, right, -reach)])
}

pub(super) fn channel(rng: &mut Rng) -> Option<Layout> {
    let width = 2.0 * safety() + rng.range(CHANNEL_MIN_EXCESS_NM, 3.0);
    if rng.chance(0.25) {
        // A harbour: the goal in a bay, the channel the only way in.
        let (local, outer, room) = bay(rng, width);
        return around_goal(rng, &local, outer, room);
    }
    let long = rng.chance(0.5);
    let reach = if long {
        rng.range(15.0, 25.0)
    } else {
        rng.range(2.0, 6.0)
    };
    let psi = if long {
        rng.range(-8.0, 8.0)
    } else {
        rng.range(-25.0, 25.0)
    }
    .to_radians();
    let local = if rng.chance(0.3) {
        // Coasts of overlapping circles; the passage is between the innermost two.
        let r = rng.range(0.4, 1.0);
        let spacing = 1.2 * r;
        let n = (reach / spacing).ceil() as usize;
        let mut out = Vec::with_capacity(2 * n + 2);
        for k in 0..=n {
            let y = width / 2.0 + r + k as f64 * spacing;
            out.push(circle(v(0.0, y), r));
            out.push(circle(v(0.0, -y), r));
        }
        out
    } else {
        let h = rng.range(1.5, 6.0);
        let kink = if rng.chance(0.5) {
            v(
                rng.range(-h / 8.0, h / 8.0),
                rng.sign() * rng.range(0.2, 0.6) * h / 2.0,
            )
        } else {
            Vec2::ZERO
        };
        channel_islands(rng, width, h, kink, reach)?
    };
    let mut layout = between(rng, &local, psi, 0.0)?;
    let n = rng.int(0, 3);
    scatter(rng, &mut layout, n, 0.0);
    Some(layout)
}

/// Points on a circle of radius `r` from angle `a0` to `a1`, at most 8° apart.
pub(super) fn arc(r: f64, a0: f64, a1: f64) -> Vec<Vec2> {
    let n = ((a1 - a0).abs() / 8f64.to_radians()).ceil().max(1.0) as usize;
    (0..=n)
        .map(|k| polar(r, a0 + (a1 - a0) * k as f64 / n as f64))
        .collect()
}

/// The part of the annulus `ri`..`ro` counter-clockwise from the gap on the axis at angle
/// `from` (`g_from` wide) to the gap on the axis at angle `to` (`to > from`), each end cut
/// parallel to its gap's axis at half the gap's width, so that the gap is a strip of
/// constant width.
pub(super) fn c_shape(
    ri: f64,
    ro: f64,
    (from, g_from): (f64, f64),
    (to, g_to): (f64, f64),
) -> Obstacle {
    let mut pts = arc(
        ro,
        from + (g_from / (2.0 * ro)).asin(),
        to - (g_to / (2.0 * ro)).asin(),
    );
    pts.extend(arc(
        ri,
        to - (g_to / (2.0 * ri)).asin(),
        from + (g_from / (2.0 * ri)).asin(),
    ));
    Obstacle::Polygon(Polygon::new(pts))
}

/// The goal enclosed. The structure is drawn around its own centre; the goal sits at most
/// `room` from it.
pub(super) fn enclosed(rng: &mut Rng) -> Option<Layout> {
    let narrow = 2.0 * safety() - ENCLOSURE_GAP_DEFICIT_NM;
    let pick = rng.unit();
    let (local, outer, room) = if pick < 0.4 {
        // A ring of circles, gaps at most `narrow` (the larger radii only close them).
        let r = rng.range(0.3, 0.9);
        let ring = rng.range((r + 2.0).max(2.5), 5.0);
        let gap = rng.range(0.0, narrow);
        let n = ((TAU * ring / (2.0 * r + gap)).ceil() as usize).max(6);
        let phase = rng.range(0.0, TAU);
        let local: Vec<Obstacle> = (0..n)
            .map(|k| {
                circle(
                    polar(ring, phase + TAU * k as f64 / n as f64),
                    r * rng.range(1.0, 1.25),
                )
            })
            .collect();
        (local, ring + 1.25 * r, ring - 1.25 * r - keep_off())
    } else if pick < 0.7 {
        // Two C-shaped polygons with two narrow gaps.
        let ri = rng.range(2.3, 4.5);
        let ro = ri + rng.range(0.3, 1.0);
        let (g1, g2) = (rng.range(0.6, narrow), rng.range(0.6, narrow));
        let a1 = rng.range(0.0, TAU);
        let a2 = a1 + PI + rng.range(-0.7, 0.7);
        let local = vec![
            c_shape(ri, ro, (a1, g1), (a2, g2)),
            c_shape(ri, ro, (a2, g2), (a1 + TAU, g1)),
        ];
        (local, ro, ri * 4f64.to_radians().cos() - keep_off())
    } else {
        let g = rng.range(1.0, narrow);
        bay(rng, g)
    };
    around_goal(rng, &local, outer, room)
}

/// A bay around its own centre whose only way in is a channel `gap` wide through its wall
/// (1–3 Nm thick), the mouth within about 57° of the direction of the start (−x): the
/// obstacle, its outer radius and the room for the goal (see [`around_goal`]).
pub(super) fn bay(rng: &mut Rng, gap: f64) -> (Vec<Obstacle>, f64, f64) {
    let ri = rng.range(2.3, 4.5).max(gap);
    let ro = ri + rng.range(1.0, 3.0);
    let a = PI + rng.range(-1.0, 1.0);
    let local = vec![c_shape(ri, ro, (a, gap), (a + TAU, gap))];
    (local, ro, ri * 4f64.to_radians().cos() - keep_off())
}

/// Places a structure drawn around its own centre so that the goal is at most `room` from
/// that centre (and `outer` bounds the structure), on a track of 10–25 Nm; adds up to 3
/// circles.
pub(super) fn around_goal(
    rng: &mut Rng,
    local: &[Obstacle],
    outer: f64,
    room: f64,
) -> Option<Layout> {
    if room <= 0.0 {
        return None;
    }
    let offset = polar(rng.range(0.0, room), rng.range(0.0, TAU));
    let shortest = (outer + offset.norm() + keep_off() + 0.1).max(10.0);
    let length = rng.range(shortest, 25.0);
    let mut layout = Layout {
        length,
        obstacles: transform(local, Frame::new(v(length, 0.0) - offset, 0.0)),
    };
    let n = rng.int(0, 3);
    scatter(rng, &mut layout, n, 0.0);
    Some(layout)
}

/// The simple layouts used when no draw could be confirmed: right by construction.
pub(super) fn fallback(category: Category) -> Layout {
    let obstacles = match category {
        // Four small circles on the track, 3 Nm apart: the ship passes them on either side.
        Category::CircleField => (0..4)
            .map(|k| circle(v(4.0 + 3.0 * k as f64, 0.0), 0.5))
            .collect(),
        // A 5 Nm U, walls 0.5 Nm thick, from 6 to 10 Nm along the track.
        Category::UTrap => {
            let (hw, d, t) = (2.5, 4.0, 0.5);
            transform(&[u_polygon(d, hw, t)], Frame::new(v(6.0, 0.0), 0.0))
        }
        // A 70° V with 5 Nm arms, apex at 11 Nm.
        Category::VTrap => transform(
            &v_shape(70.0, 5.0, 0.5, true, 0.5),
            Frame::new(v(11.0, 0.0), 0.0),
        ),
        // A straight passage 1.5 Nm wider than needed between 3 Nm islands, at 9 Nm.
        Category::Channel => {
            let w = 2.0 * safety() + 1.5;
            let hw = w / 2.0;
            let island = |s: f64| {
                Obstacle::Polygon(Polygon::new(vec![
                    v(7.5, s * hw),
                    v(10.5, s * hw),
                    v(10.5, s * (hw + 3.0)),
                    v(7.5, s * (hw + 3.0)),
                ]))
            };
            vec![island(1.0), island(-1.0)]
        }
        // A closed ring of 24 overlapping circles (0.8 Nm, 0.91 Nm apart) around the goal.
        Category::Enclosed => (0..24)
            .map(|k| circle(v(18.0, 0.0) + polar(3.5, TAU * k as f64 / 24.0), 0.8))
            .collect(),
        // The witnessed categories have their own fallback.
        _ => Vec::new(),
    };
    Layout {
        length: 18.0,
        obstacles,
    }
}
