//! Helpers shared by the integration tests.

use geo::{Distance, Euclidean, Line, LineString, Polygon as GeoPolygon, coord};
use seafield::{Obstacle, Vec2};

/// Smallest distance from segment `a`–`b` to the obstacle, computed with `geo`.
pub fn geo_clearance(o: &Obstacle, a: Vec2, b: Vec2) -> f64 {
    let line = Line::new(coord! { x: a.x, y: a.y }, coord! { x: b.x, y: b.y });
    match o {
        Obstacle::Circle(c) => {
            let center = geo::Point::new(c.center.x, c.center.y);
            (Euclidean.distance(&line, &center) - c.radius_nm).max(0.0)
        }
        Obstacle::Polygon(p) => {
            let ring: LineString = p
                .vertices()
                .iter()
                .map(|v| coord! { x: v.x, y: v.y })
                .collect();
            Euclidean.distance(&line, &GeoPolygon::new(ring, vec![]))
        }
    }
}

/// Smallest clearance of the route `points` over all `obstacles`, with `geo`.
#[allow(dead_code)]
pub fn route_clearance(points: &[seafield::TrajectoryPoint], obstacles: &[Obstacle]) -> f64 {
    points
        .windows(2)
        .flat_map(|w| {
            obstacles
                .iter()
                .map(move |o| geo_clearance(o, w[0].position, w[1].position))
        })
        .fold(f64::INFINITY, f64::min)
}
