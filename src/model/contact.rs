//! The contact term: a purely repulsive Lennard-Jones potential, cut and shifted at `r_eq`.

/// Repulsive contact between every pair of particles, bonded or not.
///
/// ```text
/// φ_c(r) = 4ε[(σ/r)^12 − (σ/r)^6] + ε        for r < r_eq = 2^(1/6) σ, else 0
/// F(r)   = −dφ_c/dr = (24ε/r)[2(σ/r)^12 − (σ/r)^6]   (positive: repulsive)
/// ```
///
/// Watson & Steinhauser, Materials 10(4):379 (2017), write eq. (3) as `ε[(σ/r)^12 − (σ/r)^6]` "shifted upwards by ε". Only the
/// conventional 4ε form shifted by ε is zero and continuous at `r_eq` (its minimum), so
/// that is the reading implemented here. It is exactly LAMMPS's `lj/cut` with cutoff
/// `r_eq` and `pair_modify shift yes`, and the constants below are LAMMPS's `lj1..lj4`.
///
/// ```
/// use hvi_dem::model::Contact;
/// let c = Contact::new(1.0, 1.0);
/// // At r = σ: φ = 4(1 − 1) + 1 = 1, F = 24(2 − 1) = 24.
/// assert!((c.energy(1.0) - 1.0).abs() < 1e-14);
/// assert!((c.force(1.0) - 24.0).abs() < 1e-13);
/// assert_eq!(c.energy(c.cutoff()), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// 48 ε σ^12 (LAMMPS `lj1`).
    lj1: f64,
    /// 24 ε σ^6 (`lj2`).
    lj2: f64,
    /// 4 ε σ^12 (`lj3`).
    lj3: f64,
    /// 4 ε σ^6 (`lj4`).
    lj4: f64,
    /// Energy of the unshifted 4ε form at the cutoff (−ε), subtracted as LAMMPS does.
    offset: f64,
    /// Cutoff `r_eq = 2^(1/6) σ`.
    cut: f64,
    cutsq: f64,
}

/// The minimum of the 4ε Lennard-Jones form for diameter `sigma`, `r_eq = 2^(1/6) σ`: the
/// contact cutoff, the lattice spacing and the bond rest length.
pub fn r_eq(sigma: f64) -> f64 {
    2f64.powf(1.0 / 6.0) * sigma
}

impl Contact {
    /// Contact of strength `epsilon` (ε) and diameter `sigma` (σ), cut at 2^(1/6) σ.
    pub fn new(epsilon: f64, sigma: f64) -> Self {
        let cut = r_eq(sigma);
        // LAMMPS's `PairLJCut::init_one` (src/pair_lj_cut.cpp), expression for expression:
        // `pow` (libm, as `powf` is) rather than repeated products, which round
        // differently for σ ≠ 1, and products taken left to right.
        let (lj1, lj2, lj3, lj4) = (
            48.0 * epsilon * sigma.powf(12.0),
            24.0 * epsilon * sigma.powf(6.0),
            4.0 * epsilon * sigma.powf(12.0),
            4.0 * epsilon * sigma.powf(6.0),
        );
        // The deck passes `cut` to `pair_style lj/cut` as text that reads back to this
        // very double, so LAMMPS's `ratio = sigma / cut` is this one.
        let ratio = sigma / cut;
        let offset = 4.0 * epsilon * (ratio.powf(12.0) - ratio.powf(6.0));
        Contact {
            lj1,
            lj2,
            lj3,
            lj4,
            offset,
            cut,
            cutsq: cut * cut,
        }
    }

    /// The cutoff `r_eq` (σ).
    pub fn cutoff(&self) -> f64 {
        self.cut
    }

    /// Square of the cutoff (σ²).
    pub fn cutoff_sq(&self) -> f64 {
        self.cutsq
    }

    /// `F(r)/r` from the squared distance, for `rsq < cutoff²` — the form the pair loop
    /// uses: `r⁻⁶ (lj1 r⁻⁶ − lj2) r⁻²`, exactly LAMMPS's `lj/cut` operation order.
    #[inline]
    pub fn force_over_r(&self, rsq: f64) -> f64 {
        let r2inv = 1.0 / rsq;
        let r6inv = r2inv * r2inv * r2inv;
        let forcelj = r6inv * (self.lj1 * r6inv - self.lj2);
        forcelj * r2inv
    }

    /// `φ_c` from the squared distance, for `rsq < cutoff²`: `r⁻⁶ (lj3 r⁻⁶ − lj4) − offset`.
    #[inline]
    pub fn energy_sq(&self, rsq: f64) -> f64 {
        let r2inv = 1.0 / rsq;
        let r6inv = r2inv * r2inv * r2inv;
        r6inv * (self.lj3 * r6inv - self.lj4) - self.offset
    }

    /// `φ_c(r)` (ε); zero at and beyond the cutoff.
    pub fn energy(&self, r: f64) -> f64 {
        if r * r < self.cutsq {
            self.energy_sq(r * r)
        } else {
            0.0
        }
    }

    /// `F(r) = −dφ_c/dr` (ε/σ), positive for repulsion; zero at and beyond the cutoff.
    pub fn force(&self, r: f64) -> f64 {
        if r * r < self.cutsq {
            self.force_over_r(r * r) * r
        } else {
            0.0
        }
    }

    /// `φ_c''(r)` (ε/σ²), the curvature that sets the stiffest contact frequency:
    /// `(4ε/r²)[156 (σ/r)^12 − 42 (σ/r)^6]`.
    pub fn curvature(&self, r: f64) -> f64 {
        if r * r >= self.cutsq {
            return 0.0;
        }
        let r2inv = 1.0 / (r * r);
        let r6inv = r2inv * r2inv * r2inv;
        r6inv * r2inv * (156.0 * self.lj3 * r6inv - 42.0 * self.lj4)
    }

    /// Closest approach of a head-on pair of reduced mass `mu` at relative speed `v`:
    /// the root of `φ_c(r) = ½ μ v²` in (0, r_eq), by bisection (φ_c is monotone there).
    pub fn closest_approach(&self, mu: f64, v: f64) -> f64 {
        let target = 0.5 * mu * v * v;
        let (mut lo, mut hi) = (1e-3 * self.cut, self.cut);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.energy(mid) > target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn force_is_minus_energy_derivative() {
        let c = Contact::new(1.3, 0.9);
        for k in 1..60 {
            let r = 0.7 * 0.9 + k as f64 * 0.005;
            if r >= c.cutoff() - 1e-3 {
                break;
            }
            let h = 1e-6;
            let fd = -(c.energy(r + h) - c.energy(r - h)) / (2.0 * h);
            assert_relative_eq!(c.force(r), fd, max_relative = 1e-7, epsilon = 1e-7);
        }
    }

    #[test]
    fn curvature_is_minus_force_derivative() {
        let c = Contact::new(1.0, 1.0);
        for r in [0.8, 0.9, 1.0, 1.1] {
            let h = 1e-6;
            let fd = -(c.force(r + h) - c.force(r - h)) / (2.0 * h);
            assert_relative_eq!(c.curvature(r), fd, max_relative = 1e-6);
        }
    }

    #[test]
    fn continuous_and_zero_at_cutoff() {
        let c = Contact::new(1.0, 1.0);
        let rc = c.cutoff();
        assert_relative_eq!(rc, 1.122462048309373, epsilon = 1e-15);
        assert!(c.energy(rc * (1.0 - 1e-9)).abs() < 1e-12);
        assert!(c.force(rc * (1.0 - 1e-9)).abs() < 1e-6);
        assert_eq!(c.energy(rc), 0.0);
        assert_eq!(c.force(rc * 1.5), 0.0);
    }

    #[test]
    fn hand_computed_values() {
        // r = 0.95: s = 1/0.95, s^6 = 1.3596..., s^12 = 1.8486...
        let c = Contact::new(2.0, 1.0);
        let s6 = (1.0f64 / 0.95).powi(6);
        let s12 = s6 * s6;
        assert_relative_eq!(c.energy(0.95), 8.0 * (s12 - s6) + 2.0, max_relative = 1e-14);
        assert_relative_eq!(
            c.force(0.95),
            48.0 / 0.95 * (2.0 * s12 - s6),
            max_relative = 1e-14
        );
    }

    #[test]
    fn closest_approach_solves_energy_balance() {
        let c = Contact::new(1.0, 1.0);
        let r = c.closest_approach(0.5, 20.0);
        assert_relative_eq!(c.energy(r), 0.25 * 400.0, max_relative = 1e-12);
    }
}
