//! Reduced ↔ physical units. The engine stays reduced; a scene's optional `[units]`
//! section says what one σ, m and τ are in a real material, so runs can be read (and
//! speeds given) in mm, g, µs and km/s.
//!
//! The mapping (derived in docs/study.md, "Physical units"):
//! - **Density.** Each particle stands for one cube of the simple cubic lattice,
//!   side `r_eq = 2^(1/6) σ`, so `m = ρ · r_eq³`.
//! - **Length.** Fixed by the projectile: `L = D_phys / D`, with D the projectile's
//!   diameter in σ (`diameter · r_eq`), or given directly as `sigma` (mm per σ).
//! - **Velocity (Mach matching).** Along a cube axis the lattice is a chain of springs of
//!   spacing r_eq; its long-wave longitudinal speed is `c = r_eq·sqrt(k/m)`. In
//!   compression only the contact acts, `k = φ_c''(r_eq) = 72ε/r_eq² ≈ 57.15 ε/σ²`, so
//!   `c_c = sqrt(72 ε/m) ≈ 8.485 σ/τ`; in tension only the bond acts, `k = κ`, so
//!   `c_t = r_eq·sqrt(κ/m)`. An impact is a compression, so the velocity unit is chosen so
//!   that `c_c` equals the material's longitudinal sound speed: `U = c_L / c_c`. Then the
//!   Mach number `v0/c_L` of the experiment is the model's `v0/c_c`. With
//!   `velocity_scale = "c0"` the matched speed is instead the bulk sound speed c0, the
//!   intercept of the shock Hugoniot `u_s = c0 + s·u_p`: `U = c0 / c_c`, so weak shocks
//!   in the lattice travel at the material's c0 (docs/study.md, "The Hugoniot").
//! - **Time** `τ = L/U`, **energy** `M·U²`, **stress** `M·U²/L³`.

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::model::Material;

/// `[units]`: the physical meaning of the reduced units (all optional but the length).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitsSpec {
    /// Named material giving density and sound speed: `"aluminium"` (default).
    #[serde(default)]
    pub material: NamedMaterial,
    /// Density ρ (g/cm³); default the material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Longitudinal sound speed c_L (km/s) matched by the lattice's compressive speed;
    /// default the material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sound_speed: Option<f64>,
    /// Physical projectile diameter (mm): sets the length unit. Give this or `sigma`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub projectile_diameter: Option<f64>,
    /// Length of σ (mm). Give this or `projectile_diameter`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// Which of the material's speeds the lattice's compressive speed c_c stands for:
    /// `"c_L"` (longitudinal sound speed, the default) or `"c0"` (bulk sound speed, the
    /// Hugoniot's intercept).
    #[serde(default, skip_serializing_if = "VelocityScale::is_default")]
    pub velocity_scale: VelocityScale,
    /// Bulk sound speed c0 (km/s) for `velocity_scale = "c0"`; default the material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bulk_sound_speed: Option<f64>,
}

/// The material speed matched by the lattice's compressive speed `sqrt(72 ε/m)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum VelocityScale {
    /// Longitudinal (elastic) sound speed c_L.
    #[default]
    #[serde(rename = "c_L")]
    LongitudinalSound,
    /// Bulk sound speed c0, the intercept of `u_s = c0 + s·u_p`.
    #[serde(rename = "c0")]
    BulkSound,
}

impl VelocityScale {
    fn is_default(&self) -> bool {
        *self == VelocityScale::default()
    }
}

/// Materials with tabulated density, longitudinal sound speed and bulk sound speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NamedMaterial {
    /// Aluminium: ρ = 2.70 g/cm³, c_L = 6.42 km/s (handbook values for pure Al,
    /// e.g. Kaye & Laby, "Tables of Physical and Chemical Constants", §2.4.1); bulk sound
    /// speed c0 = 5.35 km/s, the intercept of the shock Hugoniot u_s = c0 + 1.34·u_p of
    /// 6061 aluminium (ρ0 = 2.70 g/cm³) in LASL Shock Hugoniot Data (S. P. Marsh, ed.,
    /// 1980).
    #[default]
    Aluminium,
}

/// A material's tabulated constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constants {
    /// Density (g/cm³).
    pub density: f64,
    /// Longitudinal sound speed c_L (km/s).
    pub sound_speed: f64,
    /// Bulk sound speed c0 (km/s), the Hugoniot's intercept.
    pub bulk_sound_speed: f64,
    /// Hugoniot slope s of `u_s = c0 + s·u_p`.
    pub hugoniot_slope: f64,
}

impl NamedMaterial {
    /// The material's density and speeds.
    pub fn constants(self) -> Constants {
        match self {
            NamedMaterial::Aluminium => Constants {
                density: 2.70,
                sound_speed: 6.42,
                bulk_sound_speed: 5.35,
                hugoniot_slope: 1.34,
            },
        }
    }
}

/// One reduced unit of each quantity, in physical units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Units {
    /// Density ρ (g/cm³) and the matched speed (km/s) the mapping uses: c_L, or c0.
    pub density_g_cm3: f64,
    pub sound_speed_km_s: f64,
    pub velocity_scale: VelocityScale,
    /// One length unit (the scene's σ = 1) in mm.
    pub length_mm: f64,
    /// One mass unit in g.
    pub mass_g: f64,
    /// One time unit τ in µs.
    pub time_us: f64,
    /// One velocity unit (σ/τ) in km/s.
    pub velocity_km_s: f64,
    /// One energy unit in J.
    pub energy_j: f64,
    /// One stress unit (ε/σ³) in GPa.
    pub stress_gpa: f64,
    /// Compressive lattice sound speed `sqrt(72 ε/m)` (σ/τ).
    pub lattice_speed_compression: f64,
    /// Tensile lattice sound speed `r_eq·sqrt(κ/m)` (σ/τ).
    pub lattice_speed_tension: f64,
}

/// Compressive longitudinal speed of the lattice along a cube axis, `sqrt(72 ε/m)`
/// (σ/τ): `r_eq·sqrt(φ_c''(r_eq)/m)` with `φ_c''(r_eq) = 72 ε / r_eq²`.
pub fn lattice_speed_compression(m: &Material) -> f64 {
    (72.0 * m.epsilon / m.mass).sqrt()
}

/// Tensile longitudinal speed along a cube axis, `r_eq·sqrt(κ/m)` (σ/τ).
pub fn lattice_speed_tension(m: &Material) -> f64 {
    m.r_eq() * (m.kappa / m.mass).sqrt()
}

impl UnitsSpec {
    /// The matched material speed (km/s) and its field: c_L, or c0 with
    /// `velocity_scale = "c0"`.
    fn matched_speed(&self) -> Result<f64, Error> {
        let k = self.material.constants();
        let unused = match self.velocity_scale {
            VelocityScale::LongitudinalSound => self
                .bulk_sound_speed
                .map(|_| ("units.bulk_sound_speed", "c_L")),
            VelocityScale::BulkSound => self.sound_speed.map(|_| ("units.sound_speed", "c0")),
        };
        if let Some((field, scale)) = unused {
            return Err(Error::field(
                field,
                format!("is not used with velocity_scale = \"{scale}\"; drop it or change velocity_scale"),
            ));
        }
        let (field, c) = match self.velocity_scale {
            VelocityScale::LongitudinalSound => (
                "units.sound_speed",
                self.sound_speed.unwrap_or(k.sound_speed),
            ),
            VelocityScale::BulkSound => (
                "units.bulk_sound_speed",
                self.bulk_sound_speed.unwrap_or(k.bulk_sound_speed),
            ),
        };
        if !(c.is_finite() && c > 0.0) {
            return Err(Error::field(field, format!("= {c}: must be > 0")));
        }
        Ok(c)
    }

    /// One velocity unit (σ/τ) in km/s: `U = c / sqrt(72 ε/m)` with c the matched speed
    /// (Mach matching).
    pub fn velocity_unit(&self, material: &Material) -> Result<f64, Error> {
        Ok(self.matched_speed()? / lattice_speed_compression(material))
    }

    /// Resolve the mapping for `material`, with the projectile's diameter `d_reduced` (σ)
    /// when the scene has one.
    pub fn resolve(&self, material: &Material, d_reduced: Option<f64>) -> Result<Units, Error> {
        let rho = self.density.unwrap_or(self.material.constants().density);
        let c_l = self.matched_speed()?;
        for (field, v) in [("units.density", rho)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::field(field, format!("= {v}: must be > 0")));
            }
        }
        for (field, v) in [
            ("units.sigma", self.sigma),
            ("units.projectile_diameter", self.projectile_diameter),
        ] {
            if let Some(v) = v.filter(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(Error::field(field, format!("= {v}: must be > 0 (mm)")));
            }
        }
        let length_mm = match (self.sigma, self.projectile_diameter) {
            (Some(_), Some(_)) => {
                return Err(Error::field(
                    "units",
                    "give either sigma or projectile_diameter (mm), not both",
                ))
            }
            (Some(s), None) => s / material.sigma,
            (None, Some(d)) => {
                let d_red = d_reduced.ok_or_else(|| {
                    Error::field(
                        "units.projectile_diameter",
                        "the scene has no moving sphere or cylinder to measure; give units.sigma (mm) instead",
                    )
                })?;
                d / d_red
            }
            (None, None) => {
                return Err(Error::field(
                    "units",
                    "missing the length scale: give projectile_diameter (mm) or sigma (mm)",
                ))
            }
        };
        if !(length_mm.is_finite() && length_mm > 0.0) {
            return Err(Error::field(
                "units",
                format!("length scale {length_mm} mm per σ: sizes must be > 0"),
            ));
        }
        // m = ρ·r_eq³ for one particle; ρ in g/cm³ and r_eq in mm: g/cm³ = 1e-3 g/mm³.
        let r_eq_mm = material.r_eq() * length_mm;
        let particle_g = rho * 1e-3 * r_eq_mm.powi(3);
        let mass_g = particle_g / material.mass;
        let c_c = lattice_speed_compression(material);
        let velocity_km_s = c_l / c_c;
        // mm / (km/s) = 1e-3 m / 1e3 m/s = 1 µs.
        let time_us = length_mm / velocity_km_s;
        // g·(km/s)² = 1e-3 kg · 1e6 m²/s² = 1e3 J.
        let energy_j = mass_g * velocity_km_s.powi(2) * 1e3;
        // J/mm³ = 1e9 Pa = 1 GPa.
        let stress_gpa = energy_j / length_mm.powi(3);
        Ok(Units {
            density_g_cm3: rho,
            sound_speed_km_s: c_l,
            velocity_scale: self.velocity_scale,
            length_mm,
            mass_g,
            time_us,
            velocity_km_s,
            energy_j,
            stress_gpa,
            lattice_speed_compression: c_c,
            lattice_speed_tension: lattice_speed_tension(material),
        })
    }
}

impl Units {
    /// The mapping as printable lines.
    pub fn describe(&self) -> String {
        format!(
            "units (ρ = {} g/cm³, {} = {} km/s matched by c_c = sqrt(72ε/m) = {:.4} σ/τ; tension c_t = {:.4} σ/τ):\n  σ = {:.5} mm, m = {:.5e} g, τ = {:.5e} µs, σ/τ = {:.5} km/s, ε = {:.5e} J, ε/σ³ = {:.5} GPa",
            self.density_g_cm3,
            match self.velocity_scale {
                VelocityScale::LongitudinalSound => "c_L",
                VelocityScale::BulkSound => "c0",
            },
            self.sound_speed_km_s,
            self.lattice_speed_compression,
            self.lattice_speed_tension,
            self.length_mm,
            self.mass_g,
            self.time_us,
            self.velocity_km_s,
            self.energy_j,
            self.stress_gpa
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn al(d_mm: f64) -> UnitsSpec {
        UnitsSpec {
            material: NamedMaterial::Aluminium,
            density: None,
            sound_speed: None,
            projectile_diameter: Some(d_mm),
            sigma: None,
            velocity_scale: VelocityScale::default(),
            bulk_sound_speed: None,
        }
    }

    #[test]
    fn bulk_sound_scale_matches_c0() {
        let m = Material::default();
        let mut s = al(10.0);
        s.velocity_scale = VelocityScale::BulkSound;
        // U = 5.35 / sqrt(72) km/s per σ/τ; the length unit does not change.
        let u = s.resolve(&m, Some(19.0)).unwrap();
        assert!((u.velocity_km_s - 5.35 / 72f64.sqrt()).abs() < 1e-12);
        assert!((u.length_mm - al(10.0).resolve(&m, Some(19.0)).unwrap().length_mm).abs() < 1e-15);
        s.bulk_sound_speed = Some(5.33);
        assert!((s.velocity_unit(&m).unwrap() - 5.33 / 72f64.sqrt()).abs() < 1e-12);
        s.bulk_sound_speed = Some(-1.0);
        let e = s.velocity_unit(&m).unwrap_err();
        assert!(
            e.to_string().starts_with("units.bulk_sound_speed = -1"),
            "{e}"
        );
        let parsed: UnitsSpec =
            toml::from_str("projectile_diameter = 1.0\nvelocity_scale = \"c0\"").unwrap();
        assert_eq!(parsed.velocity_scale, VelocityScale::BulkSound);
        assert!(toml::from_str::<UnitsSpec>("sigma = 1.0\nvelocity_scale = \"c\"").is_err());
    }

    #[test]
    fn compressive_speed_is_r_eq_times_root_of_contact_curvature() {
        let m = Material::default();
        let r = m.r_eq();
        // φ_c'' by central difference of φ_c just inside the cut.
        let (c, h) = (m.contact(), 1e-5);
        let x = r - 2.0 * h;
        let k = (c.energy(x + h) - 2.0 * c.energy(x) + c.energy(x - h)) / (h * h);
        assert!((k - 57.146).abs() < 0.1, "φ_c''(r_eq) ≈ {k}");
        assert!((r * (k / m.mass).sqrt() - lattice_speed_compression(&m)).abs() < 0.02);
    }

    #[test]
    fn aluminium_mapping_by_hand() {
        let m = Material::default();
        // D = 17 spacings = 17·2^(1/6) σ = 19.0819 σ, physical 10 mm → σ = 0.524057 mm.
        let u = al(10.0).resolve(&m, Some(17.0 * m.r_eq())).unwrap();
        assert!((u.length_mm - 10.0 / (17.0 * 1.122462048309373)).abs() < 1e-12);
        // U = 6.42 / sqrt(72) = 0.756604 km/s: 6.5 km/s is 8.591 σ/τ.
        assert!((u.velocity_km_s - 0.756_604).abs() < 1e-6);
        assert!((6.5 / u.velocity_km_s - 8.5910).abs() < 1e-3);
        // Density round trip: m / r_eq³ in g/cm³ is ρ.
        let r_eq_cm = m.r_eq() * u.length_mm / 10.0;
        assert!((u.mass_g / r_eq_cm.powi(3) - 2.70).abs() < 1e-12);
        // τ = σ / U.
        assert!((u.time_us - u.length_mm / u.velocity_km_s).abs() < 1e-15);
    }

    #[test]
    fn needs_exactly_one_length_scale() {
        let m = Material::default();
        let mut s = al(10.0);
        s.sigma = Some(0.5);
        assert!(s.resolve(&m, Some(19.0)).is_err());
        s.projectile_diameter = None;
        assert!((s.resolve(&m, None).unwrap().length_mm - 0.5).abs() < 1e-15);
        s.sigma = None;
        let e = s.resolve(&m, None).unwrap_err();
        assert!(e.to_string().contains("projectile_diameter"), "{e}");
        let e = al(-1.0).resolve(&m, Some(19.0)).unwrap_err();
        assert!(
            e.to_string().starts_with("units.projectile_diameter"),
            "{e}"
        );
    }
}
