//! The route as CSV.

use std::io::{self, Write};

use seafield::{Frame, TrajectoryPoint};

/// The CSV header line.
pub const ROUTE_CSV_HEADER: &str = "t_s,x_nm,y_nm,course_deg";

/// The CSV header line of a route in a geographic frame.
pub const ROUTE_CSV_GEO_HEADER: &str = "t_s,x_nm,y_nm,course_deg,lat_deg,lon_deg";

/// Writes the route as CSV: the header `t_s,x_nm,y_nm,course_deg`, then one row per point
/// with every number at full precision.
///
/// # Errors
/// Any error of the writer.
pub fn write_route_csv<W: Write>(writer: W, points: &[TrajectoryPoint]) -> io::Result<()> {
    let mut w = io::BufWriter::new(writer);
    writeln!(w, "{ROUTE_CSV_HEADER}")?;
    for p in points {
        writeln!(
            w,
            "{},{},{},{}",
            p.t_s, p.position.x, p.position.y, p.course_deg
        )?;
    }
    w.flush()
}

/// Writes the route of a scenario in `frame` as CSV: the header
/// `t_s,x_nm,y_nm,course_deg,lat_deg,lon_deg`, then one row per point, every number at full
/// precision (a latitude or longitude to about 1e-14 degrees).
///
/// # Errors
/// Any error of the writer.
///
/// # Units
/// Seconds, Nm, degrees true; latitude and longitude in degrees (WGS84).
pub fn write_route_csv_in_frame<W: Write>(
    writer: W,
    points: &[TrajectoryPoint],
    frame: &Frame,
) -> io::Result<()> {
    let mut w = io::BufWriter::new(writer);
    writeln!(w, "{ROUTE_CSV_GEO_HEADER}")?;
    for p in points {
        let (lat, lon) = frame.to_geo(p.position);
        writeln!(
            w,
            "{},{},{},{},{lat},{lon}",
            p.t_s, p.position.x, p.position.y, p.course_deg
        )?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use seafield::Vec2;

    #[test]
    fn one_row_per_point_after_the_header() {
        let points = [
            TrajectoryPoint {
                t_s: 0.0,
                position: Vec2::new(0.0, 0.0),
                course_deg: 0.0,
            },
            TrajectoryPoint {
                t_s: 30.0,
                position: Vec2::new(0.1, 1.0 / 12.0),
                course_deg: 359.5,
            },
        ];
        let mut out = Vec::new();
        write_route_csv(&mut out, &points).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(
            text,
            "t_s,x_nm,y_nm,course_deg\n0,0,0,0\n30,0.1,0.08333333333333333,359.5\n"
        );
    }

    #[test]
    fn in_a_frame_rows_carry_latitude_and_longitude() {
        let frame = Frame::new(60.0, 4.5).unwrap();
        let points = [
            TrajectoryPoint {
                t_s: 0.0,
                position: Vec2::new(0.0, 0.0),
                course_deg: 0.0,
            },
            TrajectoryPoint {
                t_s: 30.0,
                position: Vec2::new(0.0, 1.0),
                course_deg: 0.0,
            },
        ];
        let mut out = Vec::new();
        write_route_csv_in_frame(&mut out, &points, &frame).unwrap();
        let text = String::from_utf8(out).unwrap();
        let rows: Vec<&str> = text.lines().collect();
        assert_eq!(rows[0], ROUTE_CSV_GEO_HEADER);
        assert_eq!(rows[1], "0,0,0,0,60,4.5");
        let cells: Vec<f64> = rows[2].split(',').map(|c| c.parse().unwrap()).collect();
        let (lat, lon) = frame.to_geo(Vec2::new(0.0, 1.0));
        assert_eq!((cells[4], cells[5]), (lat, lon));
        // One Nm north at 60° N is about 1/60.1 of a degree.
        assert!((lat - 60.0 - 1.0 / 60.1).abs() < 1e-3, "{lat}");
        assert!((lon - 4.5).abs() < 1e-12, "{lon}");
    }
}
