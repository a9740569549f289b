//! The potential field: attraction to the goal, Khatib repulsion from obstacles.
//!
//! # Formulas
//! - Attraction: U = ½·kp·d², force kp·d towards the goal (paper Eq. 2, 4).
//! - Repulsion: U = ½·ko·(1/ρ − 1/ρ0)² for ρ ≤ ρ0, else 0; force ko·(1/ρ − 1/ρ0)/ρ²,
//!   pointing from the obstacle's nearest point to the ship (Eq. 3, 5, read as in Khatib).
//!
//! ρ is measured from the safety boundary by default ([`RepulsionFrom::SafetyBoundary`]):
//! ρ = clearance − safety distance and ρ0 = detection range − safety distance, so the
//! repulsion grows without bound at the safety distance. With
//! [`RepulsionFrom::Obstacle`], ρ = clearance and ρ0 = detection range, as printed.
//!
//! # Units
//! Distances in Nm. Forces are in the units the coefficients give them; only their
//! direction steers the ship.

use crate::geometry::Vec2;
use crate::index::ObstacleIndex;
use crate::model::{PlannerConfig, RepulsionFrom, Scenario};
use crate::obstacle::Nearest;

/// The repulsion saturates at ρ = this fraction of ρ0: its value there stands in for the
/// infinite force at ρ = 0. A fraction, not a distance, so that the field has the same
/// shape at every scale (a scenario in metres or in micrometres of Nm); with the default
/// ρ0 = 0.5 Nm and ko = 1 the cap is about 8·10¹²·ko.
pub const SATURATION_RHO_RELATIVE: f64 = 1e-4;

/// The field's coefficients, derived once from a [`PlannerConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldParams {
    /// kp.
    pub kp: f64,
    /// ko.
    pub ko: f64,
    /// Clearance below which an obstacle repels: the detection range d, Nm.
    pub detection_range_nm: f64,
    /// Subtracted from clearance to give ρ: the safety distance or 0, Nm.
    pub offset_nm: f64,
    /// Weight of the circulating (tangential) part of the repulsion, see
    /// [`PlannerConfig::circulation`].
    pub circulation: f64,
}

impl FieldParams {
    /// The field of a planner configuration.
    pub fn new(cfg: &PlannerConfig) -> Self {
        FieldParams {
            kp: cfg.attraction,
            ko: cfg.repulsion,
            detection_range_nm: cfg.detection_range_nm,
            offset_nm: match cfg.repulsion_from {
                RepulsionFrom::SafetyBoundary => cfg.safety_distance_nm,
                RepulsionFrom::Obstacle => 0.0,
            },
            circulation: cfg.circulation,
        }
    }

    /// Attractive force at `p` towards `target`: kp·(target − p), magnitude kp·d.
    pub fn attraction(&self, p: Vec2, target: Vec2) -> Vec2 {
        (target - p) * self.kp
    }

    /// Magnitude of the repulsion at clearance `clearance_nm`; 0 beyond the detection range.
    pub fn repulsion_magnitude(&self, clearance_nm: f64) -> f64 {
        if clearance_nm >= self.detection_range_nm {
            return 0.0;
        }
        let rho0 = self.detection_range_nm - self.offset_nm;
        let rho = (clearance_nm - self.offset_nm).max(SATURATION_RHO_RELATIVE * rho0);
        self.ko * (1.0 / rho - 1.0 / rho0) / (rho * rho)
    }

    /// Repulsive force at `p` from an obstacle whose nearest point is `nearest`.
    pub fn repulsion(&self, p: Vec2, nearest: Nearest) -> Vec2 {
        let m = self.repulsion_magnitude(nearest.clearance_nm);
        if m == 0.0 {
            return Vec2::ZERO;
        }
        match (p - nearest.point).normalized() {
            Some(dir) => dir * m,
            None => Vec2::ZERO,
        }
    }

    /// Repulsion from one obstacle with its circulating part: the Khatib push `n·m` plus
    /// `w·m` along the obstacle's boundary, on the side that leads towards `towards` (the
    /// attraction's direction), where `w = circulation · cos(angle off dead ahead)` for an
    /// obstacle ahead and 0 for one abeam or astern. A dead-ahead obstacle is passed
    /// keeping it to starboard, as in the paper's situation 1.
    pub fn repulsion_circulating(&self, p: Vec2, nearest: Nearest, towards: Vec2) -> Vec2 {
        let m = self.repulsion_magnitude(nearest.clearance_nm);
        if m == 0.0 {
            return Vec2::ZERO;
        }
        let Some(n) = (p - nearest.point).normalized() else {
            return Vec2::ZERO;
        };
        if self.circulation == 0.0 {
            return n * m;
        }
        // Circulate only around what lies ahead: fading to 0 abeam keeps the force
        // continuous as the obstacle passes, where the side would otherwise flip.
        let Some(ahead) = towards.normalized() else {
            return n * m;
        };
        let w = self.circulation * (-n.dot(ahead)).max(0.0);
        if w == 0.0 {
            return n * m;
        }
        let t = n.perp();
        let along = t.dot(towards);
        let t = if along > 1e-9 * towards.norm() {
            t
        } else if along < -1e-9 * towards.norm() {
            -t
        } else if t.dot(towards.perp()) > 0.0 {
            // Dead ahead: turn to port, leaving the obstacle to starboard.
            t
        } else {
            -t
        };
        (n + t * w) * m
    }

    /// Attractive potential ½·kp·d².
    pub fn attractive_potential(&self, p: Vec2, target: Vec2) -> f64 {
        0.5 * self.kp * p.distance_2(target)
    }

    /// Repulsive potential ½·ko·(1/ρ − 1/ρ0)², 0 beyond the detection range, infinite at
    /// or inside the boundary ρ = 0.
    pub fn repulsive_potential(&self, clearance_nm: f64) -> f64 {
        if clearance_nm >= self.detection_range_nm {
            return 0.0;
        }
        let rho = clearance_nm - self.offset_nm;
        if rho <= 0.0 {
            return f64::INFINITY;
        }
        let k = 1.0 / rho - 1.0 / (self.detection_range_nm - self.offset_nm);
        0.5 * self.ko * k * k
    }
}

/// The field of a whole scenario, for sampling (figures, analysis). The planner uses the
/// same [`FieldParams`] formulas on the obstacles near the ship.
#[derive(Debug)]
pub struct Field<'a> {
    params: FieldParams,
    goal: Vec2,
    index: ObstacleIndex<'a>,
    scratch: std::cell::RefCell<Vec<crate::index::Primitive>>,
}

impl<'a> Field<'a> {
    /// The field of `scenario`, goal as the attractor.
    pub fn new(scenario: &'a Scenario) -> Self {
        Field {
            params: FieldParams::new(&scenario.planner),
            goal: scenario.goal.position,
            index: ObstacleIndex::new(&scenario.obstacles),
            scratch: Default::default(),
        }
    }

    /// The coefficients.
    pub fn params(&self) -> FieldParams {
        self.params
    }

    fn for_each_near(&self, p: Vec2, mut f: impl FnMut(Nearest)) -> bool {
        if self.index.containing(p).is_some() {
            return false;
        }
        let mut prims = self.scratch.borrow_mut();
        prims.clear();
        self.index
            .primitives_near(p, self.params.detection_range_nm, &mut prims);
        prims.sort_by_key(|q| q.obstacle);
        for group in prims.chunk_by(|a, b| a.obstacle == b.obstacle) {
            let n = group
                .iter()
                .map(|q| q.nearest(p))
                .min_by(|a, b| a.clearance_nm.total_cmp(&b.clearance_nm))
                .expect("chunks are not empty");
            f(n);
        }
        true
    }

    /// Total potential at `p` (infinite inside an obstacle or its safety boundary).
    pub fn potential(&self, p: Vec2) -> f64 {
        let mut u = self.params.attractive_potential(p, self.goal);
        let outside =
            self.for_each_near(p, |n| u += self.params.repulsive_potential(n.clearance_nm));
        if outside { u } else { f64::INFINITY }
    }

    /// Resultant force at `p` (zero inside an obstacle).
    pub fn force(&self, p: Vec2) -> Vec2 {
        let mut f = self.params.attraction(p, self.goal);
        let towards = f;
        let outside =
            self.for_each_near(p, |n| f += self.params.repulsion_circulating(p, n, towards));
        if outside { f } else { Vec2::ZERO }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> FieldParams {
        FieldParams::new(&PlannerConfig {
            repulsion_from: RepulsionFrom::Obstacle,
            ..Default::default()
        })
    }

    #[test]
    fn attraction_points_to_the_goal_with_magnitude_kp_d() {
        let f = FieldParams { kp: 2.0, ..paper() };
        let a = f.attraction(Vec2::new(1.0, 1.0), Vec2::new(4.0, 5.0));
        assert_eq!(a, Vec2::new(6.0, 8.0));
        assert_eq!(a.norm(), 2.0 * 5.0);
    }

    #[test]
    fn repulsion_follows_khatib_and_vanishes_beyond_detection_range() {
        let f = FieldParams { ko: 3.0, ..paper() };
        // rho = 1.0, rho0 = 1.5: 3 * (1 - 2/3) / 1 = 1.
        assert!((f.repulsion_magnitude(1.0) - 1.0).abs() < 1e-12);
        // rho = 0.5: 3 * (2 - 2/3) / 0.25 = 16.
        assert!((f.repulsion_magnitude(0.5) - 16.0).abs() < 1e-12);
        assert_eq!(f.repulsion_magnitude(1.5), 0.0);
        assert_eq!(f.repulsion_magnitude(7.0), 0.0);
        // Points from the obstacle to the ship.
        let n = Nearest {
            clearance_nm: 1.0,
            point: Vec2::new(0.0, 0.0),
        };
        let r = f.repulsion(Vec2::new(0.0, -1.0), n);
        assert!((r.x).abs() < 1e-12 && (r.y + 1.0).abs() < 1e-12, "{r:?}");
        assert_eq!(f.repulsive_potential(1.5), 0.0);
        assert!((f.repulsive_potential(1.0) - 0.5 * 3.0 / 9.0).abs() < 1e-12);
    }

    #[test]
    fn repulsion_is_the_negative_gradient_of_the_potential() {
        let f = paper();
        for c in [0.3, 0.7, 1.2, 1.45] {
            let h = 1e-6;
            let grad = (f.repulsive_potential(c + h) - f.repulsive_potential(c - h)) / (2.0 * h);
            assert!(
                (f.repulsion_magnitude(c) + grad).abs() < 1e-4 * f.repulsion_magnitude(c).max(1.0),
                "{c}"
            );
        }
    }

    #[test]
    fn circulation_turns_the_push_towards_the_goal_side() {
        let f = FieldParams {
            circulation: 1.0,
            ..paper()
        };
        let p = Vec2::new(0.0, 0.0);
        // Obstacle dead ahead-right: north-east of the ship, goal north.
        let n = Nearest {
            clearance_nm: 1.0,
            point: Vec2::new(1.0, 1.0),
        };
        let r = f.repulsion_circulating(p, n, Vec2::new(0.0, 1.0));
        let plain = f.repulsion(p, n);
        let w = 0.5f64.sqrt();
        assert!((r.norm() - plain.norm() * (1.0 + w * w).sqrt()).abs() < 1e-9);
        assert!(r.x < 0.0 && r.y > plain.y, "{r:?} vs {plain:?}");
        // Astern (south-east), it is the plain push.
        let astern = Nearest {
            clearance_nm: 1.0,
            point: Vec2::new(1.0, -1.0),
        };
        assert_eq!(
            f.repulsion_circulating(p, astern, Vec2::new(0.0, 1.0)),
            f.repulsion(p, astern)
        );
        // Dead ahead: the ship is sent to port (west).
        let ahead = Nearest {
            clearance_nm: 1.0,
            point: Vec2::new(0.0, 1.0),
        };
        let r = f.repulsion_circulating(p, ahead, Vec2::new(0.0, 1.0));
        assert!(r.x < 0.0, "{r:?}");
        // Without circulation it is the paper's push.
        let f0 = FieldParams {
            circulation: 0.0,
            ..paper()
        };
        assert_eq!(f0.repulsion_circulating(p, n, Vec2::new(0.0, 1.0)), plain);
    }

    #[test]
    fn safety_boundary_reference_shifts_rho() {
        let f = FieldParams::new(&PlannerConfig {
            repulsion: 1.0,
            ..PlannerConfig::default()
        });
        // clearance 1.25: rho = 0.25, rho0 = 0.5: 1 * (4 - 2) / 0.0625 = 32.
        assert!((f.repulsion_magnitude(1.25) - 32.0).abs() < 1e-9);
        // At and inside the safety distance it saturates at rho = 1e-4 * rho0, whatever
        // the scale: 1 * (2e4 - 2) / 2.5e-9.
        let cap = (1.0 / 5e-5 - 2.0) / 2.5e-9;
        assert!((f.repulsion_magnitude(1.0) / cap - 1.0).abs() < 1e-12);
        assert_eq!(f.repulsion_magnitude(1.0), f.repulsion_magnitude(0.5));
        let micro = FieldParams {
            detection_range_nm: 1.5e-6,
            offset_nm: 1e-6,
            ..f
        };
        // Scaled by 1e-6, every repulsion scales by exactly 1e18: the same field.
        let ratio = micro.repulsion_magnitude(1.0e-6) / f.repulsion_magnitude(1.0);
        assert!((ratio / 1e18 - 1.0).abs() < 1e-9, "{ratio}");
        assert_eq!(f.repulsive_potential(0.9), f64::INFINITY);
    }
}
