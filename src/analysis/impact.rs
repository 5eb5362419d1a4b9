//! The impact a scene describes: which body is the projectile, which plate it strikes
//! first, and the sizes the study normalises by.
//!
//! - projectile: the body with the largest bulk speed; its direction of flight is the
//!   impact axis `n̂ = v0/|v0|` (scenes fly along −z);
//! - target plate: the body at rest that lies ahead of the projectile along the axis and
//!   closest to it (the bumper, for a Whipple shield);
//! - D: projectile diameter `diameter·r_eq` (σ) for a sphere or cylinder; for other
//!   shapes the edge of the cube of equal site count, `N^(1/3)·r_eq`
//!   ([`Scene::projectile`], [`Scene::diameter`]);
//! - t: plate thickness `layers·r_eq` (σ) for a disc or slab, `nz·r_eq` for a block, so
//!   `t/D = layers/diameter`.

use nalgebra::Vector3;
use serde::Serialize;

use crate::build::Shape;
use crate::error::Error;
use crate::scene::Scene;

/// The impact of a scene, in reduced units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Impact {
    /// Body index of the projectile.
    pub projectile: usize,
    /// Body index of the first plate it strikes.
    pub plate: usize,
    /// Impact speed |v0| (σ/τ).
    pub v0: f64,
    /// Unit vector of the projectile's flight.
    pub axis: [f64; 3],
    /// Projectile diameter D (σ).
    pub diameter: f64,
    /// Plate thickness t (σ).
    pub thickness: f64,
    /// Plate normal pointing away from the projectile, `sign(n̂_z)·ẑ` (plates lie in the
    /// x–y plane).
    pub normal: [f64; 3],
    /// Position of the plate's rear face along the normal, `max_i (x_i·normal)` over the
    /// plate's initial lattice sites (σ).
    pub rear: f64,
    /// The axis passes through this point (the projectile's initial centre).
    pub origin: [f64; 3],
    /// The lattice spacing `r_eq` (σ): the diameter a particle is drawn with.
    pub spacing: f64,
}

impl Impact {
    /// The impact of `scene`; an input error when it has no moving body or no plate ahead.
    pub fn of(scene: &Scene) -> Result<Impact, Error> {
        let speed = |k: usize| Vector3::from(scene.bodies[k].velocity).norm();
        let projectile = scene.projectile().ok_or_else(|| {
            Error::field(
                "body",
                "no body moves: give the projectile a velocity to analyse an impact",
            )
        })?;
        let p = &scene.bodies[projectile];
        let v0 = speed(projectile);
        let n = Vector3::from(p.velocity) / v0;
        let origin = Vector3::from(p.center);
        let plate = (0..scene.bodies.len())
            .filter(|&k| k != projectile && speed(k) == 0.0)
            .map(|k| (k, (Vector3::from(scene.bodies[k].center) - origin).dot(&n)))
            .filter(|&(_, ahead)| ahead > 0.0)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(k, _)| k)
            .ok_or_else(|| {
                Error::field(
                    "body",
                    "no body at rest lies ahead of the projectile: add the target plate",
                )
            })?;
        let a = scene.material.r_eq();
        let diameter = scene.diameter(projectile)?;
        let target = &scene.bodies[plate];
        let thickness = match &target.shape {
            Shape::Disc { layers, .. } | Shape::Slab { layers, .. } => *layers as f64 * a,
            Shape::Block { nz, .. } => *nz as f64 * a,
            Shape::Sphere { diameter } | Shape::Cylinder { diameter, .. } => diameter * a,
            Shape::Points { .. } | Shape::LammpsData { .. } => a,
        };
        if n.z.abs() < 1e-9 {
            return Err(Error::field(
                format!("body[{projectile}].velocity"),
                "the projectile flies parallel to the plate (plates lie in the x–y plane); give it a z component",
            ));
        }
        let normal = Vector3::new(0.0, 0.0, n.z.signum());
        let centre = Vector3::from(target.center);
        let rear = scene
            .sites(plate)?
            .offsets
            .iter()
            .map(|o| (centre + Vector3::from(*o)).dot(&normal))
            .fold(f64::NEG_INFINITY, f64::max);
        Ok(Impact {
            projectile,
            plate,
            v0,
            axis: n.into(),
            normal: normal.into(),
            diameter,
            thickness,
            rear,
            origin: origin.into(),
            spacing: scene.material.r_eq(),
        })
    }

    /// Plate thickness over projectile diameter.
    pub fn t_over_d(&self) -> f64 {
        self.thickness / self.diameter
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_is_a_sphere_on_a_plate_at_t_over_d_7_17() {
        let s = Scene::default_scene();
        let i = Impact::of(&s).unwrap();
        assert_eq!(s.bodies[i.projectile].name, "projectile");
        assert_eq!(s.bodies[i.plate].name, "plate");
        assert!((i.t_over_d() - 7.0 / 17.0).abs() < 1e-12);
        assert!((i.axis[2] + 1.0).abs() < 1e-12);
        // Layers at z = -3a..3a: the rear face (along -z) is at z = -3a, i.e. +3a on the axis.
        assert!((i.rear - 3.0 * s.material.r_eq()).abs() < 1e-9);
    }
}
