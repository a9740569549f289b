//! One seam for everything the own ship must keep clear of: static obstacles (a circle, a
//! polygon edge) and moving vessels are both checked over a step in space *and time*.
//!
//! A step is own ship moving straight and at constant speed from `a` at `t0_s` to `b` at
//! `t1_s`. A static hazard ignores the times; a vessel moves linearly too, so the least
//! distance over the step has a closed form ([`crate::traffic::cpa::closest_on_step`]):
//! a route whose every step keeps the safety distance keeps it at every moment.
//!
//! # Units
//! Nm, seconds.

use crate::geometry::Vec2;
use crate::index::Primitive;
use crate::traffic::cpa::{Mover, closest_on_step};

/// Something own ship must keep clear of, checked over one step.
pub trait Hazard {
    /// The least clearance (distance to the hazard's boundary, Nm; 0 when touching or
    /// inside) of own ship going straight from `a` at `t0_s` to `b` at `t1_s`.
    fn step_clearance_nm(&self, a: Vec2, b: Vec2, t0_s: f64, t1_s: f64) -> f64;

    /// The clearance of own ship at `p` at time `t_s`, Nm.
    fn clearance_at_nm(&self, p: Vec2, t_s: f64) -> f64 {
        self.step_clearance_nm(p, p, t_s, t_s)
    }
}

impl Hazard for Primitive {
    fn step_clearance_nm(&self, a: Vec2, b: Vec2, _t0_s: f64, _t1_s: f64) -> f64 {
        self.segment_clearance_nm(a, b)
    }
    fn clearance_at_nm(&self, p: Vec2, _t_s: f64) -> f64 {
        self.nearest(p).clearance_nm
    }
}

/// A vessel under way on a straight line at constant speed, with its own extent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MovingVessel {
    /// Index into the scenario's vessels.
    pub vessel: usize,
    /// Its motion (position at t = 0).
    pub mover: Mover,
    /// Radius of its hull or domain, Nm: clearance is measured from this circle.
    pub radius_nm: f64,
}

impl MovingVessel {
    /// The moving hazard of the scenario's vessel number `vessel`.
    pub fn new(vessel: usize, v: &crate::model::Vessel) -> MovingVessel {
        MovingVessel {
            vessel,
            mover: Mover::from_vessel(v),
            radius_nm: v.radius_nm,
        }
    }
}

impl Hazard for MovingVessel {
    fn step_clearance_nm(&self, a: Vec2, b: Vec2, t0_s: f64, t1_s: f64) -> f64 {
        (closest_on_step(a, b, t0_s, t1_s, &self.mover).distance_nm - self.radius_nm).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::index::Shape;

    #[test]
    fn a_static_hazard_ignores_time_and_a_vessel_does_not() {
        let c = Primitive::new(
            0,
            Shape::Circle {
                center: Vec2::new(0.0, 5.0),
                radius_nm: 1.0,
            },
        );
        let a = Vec2::new(-3.0, 0.0);
        let b = Vec2::new(3.0, 0.0);
        assert!((c.step_clearance_nm(a, b, 0.0, 1.0) - 4.0).abs() < 1e-12);
        assert!((c.step_clearance_nm(a, b, 100.0, 900.0) - 4.0).abs() < 1e-12);
        // A vessel sailing south at 10 kn from (0, 1): at t = 360 s it is at the origin,
        // where own ship (6 Nm in 720 s, east) also is.
        let v = MovingVessel {
            vessel: 0,
            mover: Mover::from_course(Vec2::new(0.0, 1.0), 180.0, 10.0),
            radius_nm: 0.1,
        };
        assert!(v.step_clearance_nm(a, b, 0.0, 720.0) < 1e-9);
        // An hour later the vessel is far south of the same segment.
        assert!(v.step_clearance_nm(a, b, 3600.0, 4320.0) > 7.0);
        assert!((v.clearance_at_nm(Vec2::new(0.0, 1.0), 0.0)).abs() < 1e-12);
    }
}
