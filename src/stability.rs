//! Time-step bounds from the stiffest motion a scene can excite.
//!
//! Velocity Verlet on a harmonic mode of angular frequency ω is stable for `dt·ω < 2` and
//! its energy error grows as `(dt·ω)²`. Two frequencies matter (docs/model.md, "Stability";
//! docs/course/08-time-step.md):
//! - bonds: the simple cubic lattice's highest mode is `ω_bond = 2·sqrt(κ/m)`;
//! - contact: at the closest approach `r_min` of the fastest head-on pair,
//!   `φ_c(r_min) = ½ μ v_rel²` with `μ = m/2`, the contact stiffness is `φ_c''(r_min)`,
//!   and the same lattice factor gives `ω_contact = 2·sqrt(φ_c''(r_min)/m)`.
//!   At hypervelocity this, not κ, limits dt.

use serde::Serialize;

use crate::model::{bond_rsq, Material};
use crate::neighbor::pairs_within;
use crate::system::System;

/// The dt bounds of a scene (τ), and the numbers behind them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stability {
    /// Relative speed assumed (σ/τ): for a scene, [`effective_relative_speed`].
    pub v_rel: f64,
    /// Closest approach of a head-on pair at `v_rel` (σ).
    pub r_min: f64,
    /// `2·sqrt(κ/m)` (1/τ).
    pub omega_bond: f64,
    /// `2·sqrt(φ_c''(r_min)/m)` (1/τ).
    pub omega_contact: f64,
    /// Hard bound `2 / ω_max`: above it the integration is unstable.
    pub dt_hard: f64,
    /// Accuracy bound `0.3 / ω_max`: below it Verlet's energy error on the stiffest mode,
    /// `(dt·ω)²/4` of that mode's energy, stays under 2.3 %; on whole scenes the relative
    /// ledger error is far smaller (verification/README.md).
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

/// The relative speed that sets the stiffest contact of `sys`: the fastest relative
/// speed among its velocities, raised by the largest potential energy a pair holds at the
/// start — a pair that starts compressed (or with a stretched bond) reaches a closer
/// approach than its speed alone allows. Energy balance for the head-on pair,
/// `½ μ v² = ½ μ v_rel² + φ_c,max + φ_b,max` with `μ = m/2`, gives
/// `v = sqrt(v_rel² + 4 (φ_c,max + φ_b,max) / m)`.
pub fn effective_relative_speed(material: &Material, sys: &System) -> f64 {
    let v_rel = fastest_relative_speed(&sys.vel);
    let contact = material.contact();
    let mut contact_max: f64 = 0.0;
    for [i, j] in pairs_within(&sys.pos, contact.cutoff()) {
        let r = (sys.pos[i as usize] - sys.pos[j as usize]).norm();
        contact_max = contact_max.max(contact.energy(r));
    }
    let bond = material.bond();
    let bond_max = sys
        .bonds
        .iter()
        .map(|&b| bond.energy(bond_rsq(&sys.pos, b).1.sqrt()))
        .fold(0.0, f64::max);
    (v_rel * v_rel + 4.0 * (contact_max + bond_max) / material.mass).sqrt()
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

    #[test]
    fn a_compressed_start_counts_as_speed() {
        // Two particles at rest 0.9σ apart hold φ_c(0.9); they reach the closest approach
        // of a head-on pair whose ½μv² equals it (μ = ½): v² = 4 φ_c(0.9).
        let material = Material::default();
        let sys = System {
            pos: vec![Vector3::zeros(), Vector3::new(0.9, 0.0, 0.0)],
            vel: vec![Vector3::zeros(); 2],
            mass: 1.0,
            ..Default::default()
        };
        let v = effective_relative_speed(&material, &sys);
        let phi = material.contact().energy(0.9);
        assert!(phi > 1.0);
        assert!((v * v - 4.0 * phi).abs() < 1e-12 * phi);
        let st = stability(&material, v);
        assert!((st.r_min - 0.9).abs() < 1e-9);
    }
}
