//! Maxwell–Boltzmann velocity seeding with a portable RNG.

use nalgebra::Vector3;
use rand::Rng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// Thermal velocities for `n` particles of mass `mass` at temperature `t` (ε/k_B): each
/// component normal with standard deviation `sqrt(k_B T / m)`, drawn by Box–Muller from
/// `rng` (Xoshiro256++, the same bytes on every platform), then the body's drift (mean
/// thermal velocity) removed. Nothing is drawn when `t == 0`.
pub fn seed_velocities(
    rng: &mut Xoshiro256PlusPlus,
    n: usize,
    mass: f64,
    t: f64,
) -> Vec<Vector3<f64>> {
    if t == 0.0 || n == 0 {
        return vec![Vector3::zeros(); n];
    }
    let sd = (t / mass).sqrt();
    let mut normal = BoxMuller::default();
    let mut v: Vec<Vector3<f64>> = (0..n)
        .map(|_| Vector3::new(normal.draw(rng), normal.draw(rng), normal.draw(rng)) * sd)
        .collect();
    let drift = v.iter().sum::<Vector3<f64>>() / n as f64;
    for vi in &mut v {
        *vi -= drift;
    }
    v
}

/// Standard normal deviates, two per pair of uniforms:
/// `z₀ = sqrt(−2 ln u₁) cos(2π u₂)`, `z₁ = sqrt(−2 ln u₁) sin(2π u₂)`, `u₁ ∈ (0, 1]`.
#[derive(Default)]
struct BoxMuller {
    spare: Option<f64>,
}

impl BoxMuller {
    fn draw(&mut self, rng: &mut Xoshiro256PlusPlus) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = 1.0 - rng.random::<f64>();
        let u2 = rng.random::<f64>();
        let radius = (-2.0 * u1.ln()).sqrt();
        let angle = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(radius * angle.sin());
        radius * angle.cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn zero_drift_and_right_temperature() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let v = seed_velocities(&mut rng, 20000, 2.0, 0.5);
        let drift: Vector3<f64> = v.iter().sum();
        assert!(drift.norm() < 1e-10);
        // ⟨m v_x²⟩ = kT
        let t = v.iter().map(|u| 2.0 * u.norm_squared() / 3.0).sum::<f64>() / v.len() as f64;
        assert!((t - 0.5).abs() < 0.02, "temperature {t}");
    }

    #[test]
    fn same_seed_same_bits() {
        let a = seed_velocities(&mut Xoshiro256PlusPlus::seed_from_u64(42), 10, 1.0, 1.0);
        let b = seed_velocities(&mut Xoshiro256PlusPlus::seed_from_u64(42), 10, 1.0, 1.0);
        assert_eq!(a, b);
    }
}
