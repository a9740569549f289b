//! Geographic frames: latitude and longitude (WGS84) ↔ the local plane, and what planning in
//! the plane needs to keep the safety distance true on the Earth.
//!
//! A [`Frame`] is an origin on the WGS84 ellipsoid. A point's local position is its
//! **ellipsoidal azimuthal equidistant** projection about the origin: the geodesic distance
//! `s` from the origin and the azimuth `α` there (degrees true) give `x = s·sin α` (east),
//! `y = s·cos α` (north), in nautical miles (1852 m). Its inverse is the direct geodesic
//! problem. Both are solved by `geographiclib-rs` (Karney's algorithms, accurate to
//! nanometres), so nothing here is a hand-made series.
//!
//! # Scale
//! Distances from the origin are exact. Across them (along a circle about the origin) the
//! projection stretches lengths by `s/m12 ≥ 1` (m12 the geodesic's reduced length). With
//! the Gaussian curvature of WGS84 at most `1/b²` (b the semi-minor axis, reached on the
//! equator), the Jacobi comparison theorem gives `s/m12 ≤ c/sin c` with `c = s/b`, so
//! within a radius `R` of the origin every length in the plane is between 1 and
//! `1 + e(R)` times the length on the Earth, `e(R) = c/sin c − 1 ≈ c²/6`
//! ([`Frame::max_scale_error`]): 0.057 % at 200 Nm, 1.4 % at [`MAX_RADIUS_NM`].
//!
//! # Keeping the safety distance on the Earth
//! A planar distance d between two points within `R` of the origin means a distance on the
//! Earth of at least `d/(1 + e(R))`. [`Frame::for_planning`] therefore plans with the
//! safety distance, the circles' and vessels' radii and the detection range multiplied by
//! `1 + e(R)`, `R` being the extent of what must be kept away from (every circle's centre
//! distance plus its radius, every polygon vertex, every vessel) plus the safety distance.
//! A route point farther from the origin than that is more than the safety distance from
//! every obstacle on the Earth by the triangle inequality, since distances from the origin
//! are exact. Polygon edges are straight lines in the local plane.
//!
//! # Units
//! Degrees for latitudes, longitudes and azimuths; nautical miles in the plane.

use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};

use crate::geometry::Vec2;
use crate::model::{Scenario, ValidationError, fmt_num};
use crate::obstacle::Obstacle;
use crate::units::{course_to_unit, unit_to_course_deg};

/// Metres in one nautical mile.
pub const METRES_PER_NM: f64 = 1852.0;

/// The WGS84 semi-minor axis, metres: 1/b² bounds the ellipsoid's Gaussian curvature.
pub const WGS84_SEMI_MINOR_M: f64 = 6_356_752.314_245_179;

/// The farthest a scenario's position may be from its frame's origin, Nm. There the
/// projection's scale error is 1.4 % ([`Frame::max_scale_error`]); far beyond it the
/// azimuthal projection degrades and, at the antipode, breaks down.
pub const MAX_RADIUS_NM: f64 = 1000.0;

/// An origin on the WGS84 ellipsoid and the azimuthal equidistant projection about it.
///
/// # Units
/// Degrees; local positions in Nm, x east, y north.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Latitude of the origin, degrees north, in `[-90, 90]`.
    pub origin_lat_deg: f64,
    /// Longitude of the origin, degrees east, in `[-180, 180]`.
    pub origin_lon_deg: f64,
}

/// A scenario read in a frame, and the scenario the planner is given for it.
///
/// # Units
/// Nm in the local plane; `scale_error` is a ratio.
#[derive(Clone, Debug, PartialEq)]
pub struct FramedScenario {
    /// The frame the positions were projected in.
    pub frame: Frame,
    /// The scenario as written: positions in the local plane, every length (safety
    /// distance, radii, detection range) as measured on the Earth.
    pub earth: Scenario,
    /// What to plan with: `earth` with the safety distance, circle and vessel radii and
    /// detection range multiplied by `1 + scale_error`.
    pub planned: Scenario,
    /// The radius about the origin within which the planar route is checked against the
    /// obstacles ([`keep_away_extent_nm`]), Nm.
    pub extent_nm: f64,
    /// [`Frame::max_scale_error`] at `extent_nm`.
    pub scale_error: f64,
}

fn geodesic() -> Geodesic {
    Geodesic::wgs84()
}

/// `lat` is a latitude in `[-90, 90]`.
///
/// # Errors
/// NaN, infinite or out of range; the error names `field`.
///
/// # Units
/// Degrees.
pub fn check_lat(field: &str, lat: f64) -> Result<(), ValidationError> {
    if lat.is_finite() && (-90.0..=90.0).contains(&lat) {
        Ok(())
    } else {
        Err(ValidationError {
            field: field.to_owned(),
            value: fmt_num(lat),
            problem: "a latitude must be within [-90, 90] degrees".into(),
        })
    }
}

/// `lon` is a longitude as written, in `[-180, 180]`.
///
/// # Errors
/// NaN, infinite or out of range; the error names `field`.
///
/// # Units
/// Degrees.
pub fn check_lon(field: &str, lon: f64) -> Result<(), ValidationError> {
    if lon.is_finite() && (-180.0..=180.0).contains(&lon) {
        Ok(())
    } else {
        Err(ValidationError {
            field: field.to_owned(),
            value: fmt_num(lon),
            problem: "a longitude must be within [-180, 180] degrees".into(),
        })
    }
}

impl Frame {
    /// The frame with its origin at `lat`, `lon`.
    ///
    /// # Errors
    /// A latitude outside `[-90, 90]` or a longitude outside `[-180, 180]` (or not finite),
    /// named `frame.origin.lat` / `frame.origin.lon`.
    ///
    /// # Units
    /// Degrees.
    pub fn new(lat: f64, lon: f64) -> Result<Frame, ValidationError> {
        check_lat("frame.origin.lat", lat)?;
        check_lon("frame.origin.lon", lon)?;
        Ok(Frame {
            origin_lat_deg: lat,
            origin_lon_deg: lon,
        })
    }

    /// The local position of `lat`, `lon`: geodesic distance and azimuth from the origin.
    /// Longitudes are taken modulo 360 about the origin, so 179.99 and −180 are neighbours.
    ///
    /// # Units
    /// Degrees in; Nm out, x east, y north.
    pub fn to_local(&self, lat: f64, lon: f64) -> Vec2 {
        let (s_m, azi_deg, _azi2, _a12): (f64, f64, f64, f64) =
            geodesic().inverse(self.origin_lat_deg, self.origin_lon_deg, lat, lon);
        if s_m == 0.0 {
            return Vec2::new(0.0, 0.0);
        }
        course_to_unit(azi_deg) * (s_m / METRES_PER_NM)
    }

    /// The latitude and longitude of local position `p` (the direct geodesic problem from
    /// the origin); the longitude is in `[-180, 180)`.
    ///
    /// # Units
    /// Nm in (x east, y north); degrees out, `(lat, lon)`.
    pub fn to_geo(&self, p: Vec2) -> (f64, f64) {
        let s_nm = p.x.hypot(p.y);
        if s_nm == 0.0 {
            return (self.origin_lat_deg, wrap_lon(self.origin_lon_deg));
        }
        let azi = unit_to_course_deg(p);
        let (lat, lon): (f64, f64) = geodesic().direct(
            self.origin_lat_deg,
            self.origin_lon_deg,
            azi,
            s_nm * METRES_PER_NM,
        );
        (lat, wrap_lon(lon))
    }

    /// The largest relative scale error of the projection within `radius_nm` of the origin:
    /// every planar length there is between 1 and `1 + max_scale_error` times its length
    /// on the Earth. `c/sin c − 1` with `c = radius/b` (see the module's documentation);
    /// the same for every origin. Infinite from `π·b` on.
    ///
    /// # Units
    /// Nm in; a ratio out (0.000566 at 200 Nm).
    pub fn max_scale_error(&self, radius_nm: f64) -> f64 {
        let c = radius_nm.max(0.0) * METRES_PER_NM / WGS84_SEMI_MINOR_M;
        if c >= std::f64::consts::PI {
            return f64::INFINITY;
        }
        if c < 1e-4 {
            // c/sin c − 1 = c²/6 + 7c⁴/360 + …, without the cancellation.
            return c * c / 6.0 * (1.0 + 7.0 * c * c / 60.0);
        }
        c / c.sin() - 1.0
    }

    /// `scenario` (positions in this frame's plane, lengths on the Earth) made ready to plan:
    /// the safety distance, the circles' and vessels' radii and the detection range are
    /// multiplied by `1 + e`, `e` = [`max_scale_error`](Frame::max_scale_error) over
    /// [`keep_away_extent_nm`], so that a route that keeps the planned safety distance in
    /// the plane keeps the written one on the Earth. Nothing else changes.
    ///
    /// # Units
    /// Nm.
    pub fn for_planning(&self, scenario: Scenario) -> FramedScenario {
        let extent_nm = keep_away_extent_nm(&scenario);
        let scale_error = self.max_scale_error(extent_nm);
        let k = 1.0 + scale_error;
        let mut planned = scenario.clone();
        planned.planner.safety_distance_nm *= k;
        planned.planner.detection_range_nm *= k;
        for o in &mut planned.obstacles {
            if let Obstacle::Circle(c) = o {
                c.radius_nm *= k;
            }
        }
        for v in &mut planned.vessels {
            v.radius_nm *= k;
        }
        FramedScenario {
            frame: *self,
            earth: scenario,
            planned,
            extent_nm,
            scale_error,
        }
    }
}

/// The radius about the origin within which clearances matter: the farthest point of any
/// obstacle or vessel (a circle's centre distance plus its radius, a polygon's farthest
/// vertex), plus the safety distance; 0 when there is nothing to keep away from. Beyond it,
/// every point is more than the safety distance from everything, in the plane and on the
/// Earth alike (distances from the origin are exact).
///
/// # Units
/// Nm.
pub fn keep_away_extent_nm(scenario: &Scenario) -> f64 {
    let norm = |p: Vec2| p.x.hypot(p.y);
    let obstacles = scenario.obstacles.iter().map(|o| match o {
        Obstacle::Circle(c) => norm(c.center) + c.radius_nm,
        Obstacle::Polygon(_) | Obstacle::Line(_) => o.vertices().map(norm).fold(0.0, f64::max),
    });
    let vessels = scenario
        .vessels
        .iter()
        .map(|v| norm(v.position) + v.radius_nm);
    let far = obstacles
        .chain(vessels)
        .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))));
    far.map_or(0.0, |r| r + scenario.planner.safety_distance_nm.max(0.0))
}

/// The point `distance_nm` along the geodesic that leaves `lat`, `lon` on `azimuth_deg`
/// (the direct geodesic problem, geographiclib); a negative distance goes backwards. Over
/// the minutes a ship is dead-reckoned this is her track on a steady course: a geodesic
/// and a rhumb line part by metres over tens of miles away from the poles.
///
/// # Units
/// Degrees (latitude, longitude, azimuth true), Nm; the longitude out is in `[-180, 180)`.
pub fn geodesic_destination(lat: f64, lon: f64, azimuth_deg: f64, distance_nm: f64) -> (f64, f64) {
    let (lat2, lon2): (f64, f64) =
        geodesic().direct(lat, lon, azimuth_deg, distance_nm * METRES_PER_NM);
    (lat2, wrap_lon(lon2))
}

/// Half the base of the central difference in [`Frame::local_course_deg`], Nm (18.5 m):
/// the projection is accurate to nanometres, so the direction is good to about 1e-7°.
const LOCAL_COURSE_STEP_NM: f64 = 0.01;

impl Frame {
    /// The course in this frame's plane of a ship at `lat`, `lon` steering `azimuth_deg`
    /// true on the Earth: the direction of her projected track there (a central difference
    /// over ±18.5 m along the geodesic). It equals the azimuth at the origin and on any
    /// line through it; elsewhere it differs by the projection's convergence, up to a
    /// degree or more far from the origin at high latitudes.
    ///
    /// # Units
    /// Degrees in (latitude, longitude, azimuth true); degrees out, clockwise from the
    /// plane's y axis (north at the origin), in `[0, 360)`.
    pub fn local_course_deg(&self, lat: f64, lon: f64, azimuth_deg: f64) -> f64 {
        let (la, lo) = geodesic_destination(lat, lon, azimuth_deg, -LOCAL_COURSE_STEP_NM);
        let (lb, lob) = geodesic_destination(lat, lon, azimuth_deg, LOCAL_COURSE_STEP_NM);
        unit_to_course_deg(self.to_local(lb, lob) - self.to_local(la, lo))
    }
}

/// A longitude (or a difference of longitudes) in `[-180, 180)`, degrees: the one
/// wrapping every crate uses, so that an island across the antimeridian is one island.
pub fn wrap_lon(lon: f64) -> f64 {
    let l = (lon + 180.0).rem_euclid(360.0) - 180.0;
    if l >= 180.0 { -180.0 } else { l }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NM: f64 = METRES_PER_NM;

    /// Geodesic distance, Nm.
    fn geodesic_nm(a: (f64, f64), b: (f64, f64)) -> f64 {
        let s: f64 = geodesic().inverse(a.0, a.1, b.0, b.1);
        s / NM
    }

    fn dist(a: Vec2, b: Vec2) -> f64 {
        (a.x - b.x).hypot(a.y - b.y)
    }

    /// Longitude difference in (-180, 180].
    fn dlon(a: f64, b: f64) -> f64 {
        let d = (a - b).rem_euclid(360.0);
        if d > 180.0 { d - 360.0 } else { d }
    }

    /// Points on rings of 20..=200 Nm about the origin, every 15°.
    fn ring_points(f: &Frame) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for r in [20.0, 100.0, 150.0, 200.0] {
            for k in 0..24 {
                let az = f64::from(k) * 15.0;
                let (lat, lon): (f64, f64) =
                    geodesic().direct(f.origin_lat_deg, f.origin_lon_deg, az, r * NM);
                out.push((lat, lon));
            }
        }
        out
    }

    fn frames() -> [(&'static str, Frame); 4] {
        [
            ("equator", Frame::new(0.0, 10.0).unwrap()),
            ("60N", Frame::new(60.0, 5.0).unwrap()),
            ("80S", Frame::new(-80.0, -45.0).unwrap()),
            ("antimeridian", Frame::new(-16.5, 179.9).unwrap()),
        ]
    }

    #[test]
    fn destination_is_at_its_distance_and_azimuth() {
        for (name, f) in frames() {
            for (az, d) in [(0.0, 10.0), (77.0, 3.5), (200.0, 60.0), (315.0, 0.2)] {
                let (lat, lon) = geodesic_destination(f.origin_lat_deg, f.origin_lon_deg, az, d);
                // The inverse problem, solved independently of the direct one.
                let (s_m, azi1, _, _): (f64, f64, f64, f64) =
                    geodesic().inverse(f.origin_lat_deg, f.origin_lon_deg, lat, lon);
                assert!((s_m / NM - d).abs() < 1e-9, "{name} {az} {d}");
                assert!(crate::units::turn_deg(az, azi1).abs() < 1e-9, "{name} {az}");
                assert!((-180.0..180.0).contains(&lon));
                let same = geodesic_destination(lat, lon, az, 0.0);
                assert!((same.0 - lat).abs() < 1e-12 && (same.1 - lon).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn local_course_is_the_azimuth_along_lines_through_the_origin() {
        for (name, f) in frames() {
            for az in [0.0, 45.0, 135.0, 250.0] {
                assert!(
                    crate::units::turn_deg(
                        az,
                        f.local_course_deg(f.origin_lat_deg, f.origin_lon_deg, az)
                    )
                    .abs()
                        < 1e-6,
                    "{name} at the origin, {az}"
                );
                // 150 Nm out along the line, the ship heading on along it (its azimuth
                // there is the geodesic's forward azimuth), and heading back in.
                let (lat, lon, azi2): (f64, f64, f64) =
                    geodesic().direct(f.origin_lat_deg, f.origin_lon_deg, az, 150.0 * NM);
                let out = f.local_course_deg(lat, lon, azi2);
                let back = f.local_course_deg(lat, lon, azi2 + 180.0);
                assert!(
                    crate::units::turn_deg(az, out).abs() < 1e-6,
                    "{name} {az}: {out}"
                );
                assert!(
                    crate::units::turn_deg(az + 180.0, back).abs() < 1e-6,
                    "{name} {az}: {back}"
                );
            }
        }
    }

    #[test]
    fn round_trips_to_a_billionth_of_a_degree() {
        for (name, f) in frames() {
            for (lat, lon) in ring_points(&f) {
                let (lat2, lon2) = f.to_geo(f.to_local(lat, lon));
                assert!((lat2 - lat).abs() < 1e-9, "{name}: lat {lat} -> {lat2}");
                assert!(dlon(lon2, lon).abs() < 1e-9, "{name}: lon {lon} -> {lon2}");
                assert!((-180.0..180.0).contains(&lon2), "{name}: {lon2}");
            }
            // And the other way, from the plane.
            for p in [
                Vec2::new(0.0, 0.0),
                Vec2::new(123.4, -56.7),
                Vec2::new(-199.0, 3.0),
            ] {
                let (lat, lon) = f.to_geo(p);
                let q = f.to_local(lat, lon);
                assert!(dist(p, q) < 1e-9, "{name}: {p:?} -> {q:?}");
            }
        }
    }

    #[test]
    fn distances_from_the_origin_are_exact() {
        for (name, f) in frames() {
            let o = (f.origin_lat_deg, f.origin_lon_deg);
            for g in ring_points(&f) {
                let p = f.to_local(g.0, g.1);
                let s = geodesic_nm(o, g);
                let r = p.x.hypot(p.y);
                assert!((r - s).abs() < 1e-9, "{name}: {r} vs {s}");
            }
        }
    }

    /// The worst relative error of planar distances between pairs of points within 200 Nm,
    /// against geographiclib's geodesic distances: measured, then checked against the
    /// stated bound and the requirement (< 0.1 %).
    #[test]
    fn scale_error_within_200_nm_is_below_a_tenth_of_a_percent() {
        let bound = Frame::new(0.0, 0.0).unwrap().max_scale_error(200.0);
        assert!((bound - 5.661e-4).abs() < 1e-7, "bound {bound}");
        for (name, f) in frames() {
            let pts = ring_points(&f);
            let mut worst: f64 = 0.0;
            let mut least: f64 = f64::INFINITY;
            // Every pair, and pairs of close neighbours on the 200 Nm ring, where the
            // tangential stretch is largest.
            let mut pairs: Vec<((f64, f64), (f64, f64))> = Vec::new();
            for (i, &a) in pts.iter().enumerate() {
                for &b in &pts[i + 1..] {
                    pairs.push((a, b));
                }
            }
            for k in 0..8 {
                let az = f64::from(k) * 45.0 + 7.0;
                let at = |az: f64| -> (f64, f64) {
                    geodesic().direct(f.origin_lat_deg, f.origin_lon_deg, az, 200.0 * NM)
                };
                pairs.push((at(az), at(az + 0.05)));
            }
            for (a, b) in pairs {
                let planar = dist(f.to_local(a.0, a.1), f.to_local(b.0, b.1));
                let earth = geodesic_nm(a, b);
                let ratio = planar / earth;
                worst = worst.max(ratio - 1.0);
                least = least.min(ratio - 1.0);
            }
            println!(
                "{name}: planar/geodesic - 1 in [{least:.3e}, {worst:.4e}], bound {bound:.4e} (margin {:.2e})",
                bound - worst
            );
            assert!(worst < 1e-3, "{name}: {worst}");
            assert!(worst <= bound, "{name}: measured {worst} > bound {bound}");
            assert!(
                least > -1e-12,
                "{name}: a planar length shorter than on the Earth: {least}"
            );
            // The measured worst is close to the bound near the equator, less at the poles
            // (smaller curvature there).
            let measured = match name {
                "equator" => 5.661e-4,
                "60N" => 5.606e-4,
                "80S" => 5.589e-4,
                _ => 5.656e-4, // 16.5° S
            };
            assert!((worst - measured).abs() < 0.001e-4, "{name}: {worst}");
        }
    }

    #[test]
    fn an_equirectangular_plane_would_not_do() {
        // The requirement's example: 100 Nm north of 60° N, the local east-west scale of
        // an equirectangular plane about the origin is cos(60°)/cos(61.67°) ≈ 5 % off;
        // here the same east-west neighbours are within the bound.
        let f = Frame::new(60.0, 5.0).unwrap();
        let (lat, lon): (f64, f64) = geodesic().direct(60.0, 5.0, 0.0, 100.0 * NM);
        let (lat2, lon2): (f64, f64) = geodesic().direct(lat, lon, 90.0, 1.0 * NM);
        let planar = dist(f.to_local(lat, lon), f.to_local(lat2, lon2));
        let earth = geodesic_nm((lat, lon), (lat2, lon2));
        let e = planar / earth - 1.0;
        assert!(e.abs() < f.max_scale_error(101.0), "{e}");
        let equirect = 60f64.to_radians().cos() / lat.to_radians().cos() - 1.0;
        assert!(equirect > 0.05, "{equirect}");
    }

    #[test]
    fn the_antimeridian_does_not_split_a_ring() {
        let f = Frame::new(-16.5, 179.9).unwrap();
        // An island whose vertices jump from 179.99 to -180 and on to -179.99.
        let ring = [
            (-16.5, 179.98),
            (-16.49, 179.99),
            (-16.48, -180.0),
            (-16.49, -179.99),
            (-16.5, 180.0),
        ];
        let local: Vec<Vec2> = ring.iter().map(|&(la, lo)| f.to_local(la, lo)).collect();
        for w in local.windows(2) {
            let d = dist(w[0], w[1]);
            assert!(d < 1.0, "neighbouring vertices {d} Nm apart: {local:?}");
        }
        for (g, p) in ring.iter().zip(&local) {
            assert!(
                p.x > 0.0 && p.x < 10.0,
                "{g:?} -> {p:?}: east of the origin"
            );
            let s = geodesic_nm((f.origin_lat_deg, f.origin_lon_deg), *g);
            assert!((p.x.hypot(p.y) - s).abs() < 1e-9);
        }
        // 180 and -180 are the same meridian.
        let a = f.to_local(-16.5, 180.0);
        let b = f.to_local(-16.5, -180.0);
        assert!(dist(a, b) < 1e-9);
        let (_, lon) = f.to_geo(a);
        assert!(dlon(lon, 180.0).abs() < 1e-9 && (-180.0..180.0).contains(&lon));
    }

    #[test]
    fn the_bound_is_c_over_sin_c() {
        let f = Frame::new(45.0, 0.0).unwrap();
        assert_eq!(f.max_scale_error(0.0), 0.0);
        for r in [0.001, 1.0, 10.0, 200.0, 1000.0] {
            let c: f64 = r * NM / WGS84_SEMI_MINOR_M;
            // Below 1 Nm the closed form loses its digits to cancellation: use the series.
            let exact = if r < 1.0 {
                c * c / 6.0 + 7.0 * c.powi(4) / 360.0
            } else {
                c / c.sin() - 1.0
            };
            let e = f.max_scale_error(r);
            assert!(
                (e - exact).abs() <= 1e-9 * exact.max(1e-12),
                "{r}: {e} vs {exact}"
            );
        }
        assert!((f.max_scale_error(MAX_RADIUS_NM) - 0.01425).abs() < 1e-4);
        assert!(f.max_scale_error(1e9).is_infinite());
    }

    #[test]
    fn origins_out_of_range_are_refused_by_name() {
        let e = Frame::new(91.0, 0.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "frame.origin.lat = 91: a latitude must be within [-90, 90] degrees"
        );
        let e = Frame::new(0.0, -180.5).unwrap_err();
        assert_eq!(e.field, "frame.origin.lon");
        assert!(Frame::new(f64::NAN, 0.0).is_err());
        assert!(Frame::new(90.0, 180.0).is_ok());
    }

    #[test]
    fn planning_inflates_keep_away_lengths_only() {
        use crate::{Circle, Goal, PlannerConfig, Polygon, Ship};
        let s = Scenario {
            name: None,
            ship: Ship {
                position: Vec2::new(0.0, 0.0),
                course_deg: 0.0,
                speed_kn: 10.0,
                max_turn_rate_deg_per_min: None,
            },
            goal: Goal {
                position: Vec2::new(0.0, 12.0),
                radius_nm: 0.2,
            },
            obstacles: vec![
                Obstacle::Circle(Circle {
                    center: Vec2::new(30.0, 40.0),
                    radius_nm: 2.0,
                }),
                Obstacle::Polygon(Polygon::new(vec![
                    Vec2::new(1.0, 1.0),
                    Vec2::new(2.0, 1.0),
                    Vec2::new(2.0, 2.0),
                ])),
            ],
            vessels: vec![],
            colregs: Default::default(),
            planner: PlannerConfig::default(),
        };
        assert_eq!(keep_away_extent_nm(&s), 50.0 + 2.0 + 1.0);
        let f = Frame::new(60.0, 5.0).unwrap();
        let framed = f.for_planning(s.clone());
        let k = 1.0 + f.max_scale_error(53.0);
        assert_eq!(framed.scale_error, f.max_scale_error(53.0));
        assert_eq!(framed.planned.planner.safety_distance_nm, k);
        assert_eq!(framed.planned.planner.detection_range_nm, 1.5 * k);
        let Obstacle::Circle(c) = &framed.planned.obstacles[0] else {
            panic!()
        };
        assert_eq!(c.radius_nm, 2.0 * k);
        assert_eq!(framed.planned.obstacles[1], s.obstacles[1]);
        assert_eq!(framed.planned.goal, s.goal);
        assert_eq!(framed.earth, s);
        let mut empty = s;
        empty.obstacles.clear();
        assert_eq!(keep_away_extent_nm(&empty), 0.0);
        assert_eq!(f.for_planning(empty).scale_error, 0.0);
    }
}
