//! Units and the one place where nautical courses meet mathematical angles.
//!
//! # Units
//! Distances are nautical miles (Nm), speeds knots (kn), times seconds (s), angles degrees.
//! The local plane has x east and y north. Courses are degrees true, clockwise from north,
//! in `[0, 360)`.

use crate::geometry::Vec2;

/// Seconds in one hour: a knot is one nautical mile per hour.
pub const SECONDS_PER_HOUR: f64 = 3600.0;

/// Distance in Nm covered at `speed_kn` knots during `time_s` seconds.
///
/// # Examples
/// ```
/// assert_eq!(seafield::units::distance_nm(12.0, 300.0), 1.0);
/// ```
pub fn distance_nm(speed_kn: f64, time_s: f64) -> f64 {
    speed_kn * time_s / SECONDS_PER_HOUR
}

/// The unit vector (x east, y north) of a course in degrees true.
///
/// This and [`unit_to_course_deg`] are the only conversions between courses and vectors:
/// x = sin(course), y = cos(course).
///
/// # Examples
/// ```
/// let east = seafield::units::course_to_unit(90.0);
/// assert!((east.x - 1.0).abs() < 1e-12 && east.y.abs() < 1e-12);
/// ```
pub fn course_to_unit(course_deg: f64) -> Vec2 {
    let (s, c) = course_deg.to_radians().sin_cos();
    Vec2::new(s, c)
}

/// The course in degrees true, `[0, 360)`, of a direction vector (x east, y north).
///
/// A zero vector has no direction; it gives 0 (north). Callers that care test for it first.
///
/// # Examples
/// ```
/// use seafield::{geometry::Vec2, units::unit_to_course_deg};
/// assert_eq!(unit_to_course_deg(Vec2::new(0.0, -1.0)), 180.0);
/// assert_eq!(unit_to_course_deg(Vec2::new(-1.0, 0.0)), 270.0);
/// ```
pub fn unit_to_course_deg(v: Vec2) -> f64 {
    normalize_course_deg(v.x.atan2(v.y).to_degrees())
}

/// Brings any angle in degrees into `[0, 360)`.
pub fn normalize_course_deg(deg: f64) -> f64 {
    let r = deg.rem_euclid(360.0);
    // rem_euclid can return 360.0 for tiny negative inputs through rounding.
    if r >= 360.0 { 0.0 } else { r }
}

/// Signed turn in degrees from course `from_deg` to course `to_deg`, in `(-180, 180]`;
/// positive is a turn to starboard (clockwise).
///
/// # Examples
/// ```
/// assert_eq!(seafield::units::turn_deg(350.0, 10.0), 20.0);
/// assert_eq!(seafield::units::turn_deg(10.0, 350.0), -20.0);
/// ```
pub fn turn_deg(from_deg: f64, to_deg: f64) -> f64 {
    let d = (to_deg - from_deg).rem_euclid(360.0);
    if d > 180.0 { d - 360.0 } else { d }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cardinal_courses_map_to_east_north_axes() {
        let cases = [
            (0.0, 0.0, 1.0),
            (90.0, 1.0, 0.0),
            (180.0, 0.0, -1.0),
            (270.0, -1.0, 0.0),
        ];
        for (c, x, y) in cases {
            let u = course_to_unit(c);
            assert!(
                (u.x - x).abs() < 1e-12 && (u.y - y).abs() < 1e-12,
                "course {c}: {u:?}"
            );
        }
    }

    #[test]
    fn course_conversion_round_trips() {
        for i in 0..720 {
            let c = i as f64 * 0.5;
            let back = unit_to_course_deg(course_to_unit(c));
            assert!(turn_deg(c, back).abs() < 1e-9, "{c} -> {back}");
        }
    }

    #[test]
    fn north_east_is_045() {
        assert!((unit_to_course_deg(Vec2::new(1.0, 1.0)) - 45.0).abs() < 1e-12);
        assert!((unit_to_course_deg(Vec2::new(-1.0, 1.0)) - 315.0).abs() < 1e-12);
    }

    #[test]
    fn normalize_and_turn() {
        assert_eq!(normalize_course_deg(-90.0), 270.0);
        assert_eq!(normalize_course_deg(720.0), 0.0);
        assert_eq!(turn_deg(0.0, 180.0), 180.0);
        assert_eq!(turn_deg(90.0, 45.0), -45.0);
    }

    #[test]
    fn knots_times_seconds_give_nautical_miles() {
        assert!((distance_nm(10.0, 30.0) - 1.0 / 12.0).abs() < 1e-15);
    }
}
