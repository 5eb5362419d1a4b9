//! Time-step bounds from the stiffest motion a scene can excite.
//!
//! Velocity Verlet on a harmonic mode of angular frequency ω is stable for `dt·ω < 2` and
//! its energy error grows as `(dt·ω)²`. Two frequencies matter (../DESIGN.md §2):
//! - bonds: the simple cubic lattice's highest mode is `ω_bond = 2·sqrt(κ/m)`;
//! - contact: at the closest approach `r_min` of the fastest head-on pair,
//!   `φ_c(r_min) = ½ μ v_rel²` with `μ = m/2`, the contact stiffness is `φ_c''(r_min)`,
//!   and the same lattice factor gives `ω_contact = 2·sqrt(φ_c''(r_min)/m)`.
//!   At hypervelocity this, not κ, limits dt.

use serde::Serialize;

use crate::model::Material;

/// The dt bounds of a scene (τ), and the numbers behind them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stability {
    /// Fastest relative speed assumed (σ/τ).
    pub v_rel: f64,
    /// Closest approach of a head-on pair at `v_rel` (σ).
    pub r_min: f64,
    /// `2·sqrt(κ/m)` (1/τ).
    pub omega_bond: f64,
    /// `2·sqrt(φ_c''(r_min)/m)` (1/τ).
    pub omega_contact: f64,
    /// Hard bound `2 / ω_max`: above it the integration is unstable.
    pub dt_hard: f64,
    /// Accuracy bound `0.3 / ω_max`: below it the ledger holds to about 1e-3.
    pub dt_accurate: f64,
}

/// Bounds for `material` when the fastest pair meets head-on at relative speed `v_rel`.
pub fn stability(material: &Material, v_rel: f64) -> Stability {
    let contact = material.contact();
    let m = material.mass;
    let r_min = if v_rel > 0.0 {
        contact.closest_approach(0.5 * m, v_rel)
    } else {
        material.r_eq()
    };
    // At rest the contact stiffness is its curvature just inside r_eq.
    let curvature = contact.curvature(r_min.min(material.r_eq() * (1.0 - 1e-12)));
    let omega_bond = 2.0 * (material.kappa / m).sqrt();
    let omega_contact = 2.0 * (curvature / m).sqrt();
    let omega = omega_bond.max(omega_contact);
    Stability {
        v_rel,
        r_min,
        omega_bond,
        omega_contact,
        dt_hard: 2.0 / omega,
        dt_accurate: 0.3 / omega,
    }
}

/// The fastest relative speed among `vel` (σ/τ), estimated in O(N): take the particle
/// farthest from the mean velocity, then the largest speed relative to it. Exact for two
/// bodies (or two particles) in uniform motion; within a factor of two always.
pub fn fastest_relative_speed(vel: &[nalgebra::Vector3<f64>]) -> f64 {
    if vel.is_empty() {
        return 0.0;
    }
    let mean = vel.iter().sum::<nalgebra::Vector3<f64>>() / vel.len() as f64;
    let far = vel
        .iter()
        .max_by(|a, b| {
            (*a - mean)
                .norm_squared()
                .total_cmp(&(*b - mean).norm_squared())
        })
        .copied()
        .unwrap_or(mean);
    vel.iter().map(|v| (v - far).norm()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn hypervelocity_contact_limits_dt() {
        let m = Material {
            kappa: 100.0,
            ..Default::default()
        };
        let slow = stability(&m, 0.0);
        let fast = stability(&m, 20.0);
        assert!(fast.omega_contact > fast.omega_bond);
        assert!(fast.dt_hard < slow.dt_hard);
        // φ_c(r_min) = ½·½·20² = 100
        assert!((m.contact().energy(fast.r_min) - 100.0).abs() < 1e-9);
        let stiff = stability(
            &Material {
                kappa: 1e4,
                ..Default::default()
            },
            0.0,
        );
        assert!((stiff.dt_hard - 2.0 / 200.0).abs() < 1e-12);
    }

    #[test]
    fn relative_speed_of_two_bodies() {
        let mut v = vec![Vector3::zeros(); 100];
        v.extend(vec![Vector3::new(0.0, 0.0, -7.0); 10]);
        assert!((fastest_relative_speed(&v) - 7.0).abs() < 1e-12);
        let pair = [Vector3::new(3.0, 0.0, 0.0), Vector3::new(-3.0, 0.0, 0.0)];
        assert!((fastest_relative_speed(&pair) - 6.0).abs() < 1e-12);
    }
}
