//! The bond term: a one-sided harmonic spring between lattice neighbours.

/// Cohesion between bonded (initially nearest-neighbour) particles.
///
/// ```text
/// φ_b(r) = ½ κ (r − r_eq)²     for r > r_eq, else 0
/// F(r)   = −dφ_b/dr = −κ (r − r_eq)   (negative: attractive)
/// ```
///
/// One-sided: in compression only the contact term acts. LAMMPS expresses it as
/// `bond_style lepton` with `0.5*K*step(r)*r^2`, where lepton's `r` is `r − r0`.
///
/// ```
/// use hvi_dem::model::Bond;
/// let b = Bond::new(100.0, 1.0);
/// assert!((b.energy(1.1) - 0.5).abs() < 1e-12);   // ½·100·0.1²
/// assert!((b.force(1.1) + 10.0).abs() < 1e-12);   // −100·0.1
/// assert_eq!(b.energy(0.9), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bond {
    /// Spring constant κ (ε/σ²).
    kappa: f64,
    /// Rest length `r_eq` (σ).
    r0: f64,
}

impl Bond {
    /// Bond of stiffness `kappa` (κ) and rest length `r0` (`r_eq`).
    pub fn new(kappa: f64, r0: f64) -> Self {
        Bond { kappa, r0 }
    }

    /// Rest length (σ).
    pub fn rest_length(&self) -> f64 {
        self.r0
    }

    /// Stiffness κ (ε/σ²).
    pub fn kappa(&self) -> f64 {
        self.kappa
    }

    /// `F(r)/r` from the squared length: `−κ max(r − r_eq, 0) / r` (an exact zero, of
    /// either sign, when compressed).
    #[inline]
    pub fn force_over_r(&self, rsq: f64) -> f64 {
        let r = rsq.sqrt();
        -self.kappa * (r - self.r0).max(0.0) / r
    }

    /// `φ_b(r)` (ε).
    pub fn energy(&self, r: f64) -> f64 {
        if r > self.r0 {
            let dr = r - self.r0;
            0.5 * self.kappa * dr * dr
        } else {
            0.0
        }
    }

    /// `F(r) = −dφ_b/dr` (ε/σ): negative (attractive) when stretched, zero otherwise.
    pub fn force(&self, r: f64) -> f64 {
        if r > self.r0 {
            -self.kappa * (r - self.r0)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn force_is_minus_energy_derivative() {
        let b = Bond::new(37.0, 1.122462048309373);
        for k in 1..40 {
            let r = 1.13 + k as f64 * 0.01;
            let h = 1e-6;
            let fd = -(b.energy(r + h) - b.energy(r - h)) / (2.0 * h);
            assert_relative_eq!(b.force(r), fd, max_relative = 1e-7);
            assert_relative_eq!(b.force_over_r(r * r) * r, b.force(r), max_relative = 1e-13);
        }
    }

    #[test]
    fn one_sided_and_continuous_at_rest_length() {
        let b = Bond::new(1e4, 1.122462048309373);
        let r0 = b.rest_length();
        assert_eq!(b.energy(r0), 0.0);
        assert_eq!(b.force(r0), 0.0);
        assert_eq!(b.energy(0.8), 0.0);
        assert_eq!(b.force(0.8), 0.0);
        assert!(b.energy(r0 + 1e-9) < 1e-13);
        assert_eq!(b.force_over_r(r0 * r0), 0.0);
        assert_eq!(b.force_over_r(0.9), 0.0);
        assert!(b.force_over_r((r0 + 1e-6) * (r0 + 1e-6)) < 0.0);
    }

    #[test]
    fn hand_computed_values() {
        let b = Bond::new(250.0, 1.0);
        assert_relative_eq!(b.energy(1.2), 5.0, max_relative = 1e-12);
        assert_relative_eq!(b.force(1.2), -50.0, max_relative = 1e-12);
    }
}
