//! The route as CSV.

use std::io::{self, Write};

use seafield::TrajectoryPoint;

/// The CSV header line.
pub const ROUTE_CSV_HEADER: &str = "t_s,x_nm,y_nm,course_deg";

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
}
