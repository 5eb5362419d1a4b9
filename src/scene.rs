//! The scene file: TOML schema, validation, building the initial state, and the embedded
//! default scene.
//!
//! Units are reduced Lennard-Jones units throughout: lengths in σ, energies in ε, masses
//! in m, time in τ = σ·sqrt(m/ε), velocities in σ/τ, temperatures in ε/k_B. Shape sizes
//! count lattice spacings `r_eq = 2^(1/6) σ`.

use std::path::Path;

use nalgebra::Vector3;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::build::{seed_velocities, Shape, Sites};
use crate::engine::{Kernel, Setup};
use crate::error::Error;
use crate::io::lammps_data::read_data;
use crate::model::{BondPair, Breaking, Material};
use crate::neighbor::pairs_within;
use crate::system::System;
use crate::units::UnitsSpec;

/// The embedded default scene: a sphere striking a plate at t/D ≈ 0.41.
pub const DEFAULT_SCENE: &str = include_str!("../scenes/default.toml");

/// A whole scene as read from TOML. Sections a scene does not need are absent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name, used for the default output folder `out/NAME`.
    pub name: String,
    /// Seed of the Xoshiro256++ generator that draws thermal velocities. Default 0.
    #[serde(default)]
    pub seed: u64,
    /// Material parameters (defaults: ε = σ = m = 1, κ = 100).
    #[serde(default)]
    pub material: Material,
    /// Bond failure; absent means bonds never break (and no break check runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breaking: Option<Breaking>,
    /// Time stepping and output schedule.
    pub run: RunSpec,
    /// The bodies, in build order (particle ids 1..N follow it).
    #[serde(rename = "body", default)]
    pub bodies: Vec<Body>,
    /// Physical meaning of the reduced units (optional; see [`crate::units`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<UnitsSpec>,
}

/// `[run]`: time step, duration and output intervals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Time step (τ), > 0.
    pub dt: f64,
    /// Number of steps; give this or `end_time`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<u64>,
    /// Simulated time to reach (τ); `steps = round(end_time / dt)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_time: Option<f64>,
    /// Thermo row every this many steps (and at the first and last step). Default 100.
    #[serde(default = "default_thermo_every")]
    pub thermo_every: u64,
    /// Dump frame every this many steps (steps that are multiples of it, 0 included);
    /// 0 writes no dump. Default 0.
    #[serde(default)]
    pub dump_every: u64,
    /// Neighbour-list skin (σ), > 0. Default 0.3, as LAMMPS `neighbor 0.3 bin`.
    #[serde(default = "default_skin")]
    pub skin: f64,
    /// Checkpoint every this many steps (the run can be resumed from the latest); 0
    /// writes one only at step 0 and when the run is interrupted. Default 10000.
    #[serde(default = "default_checkpoint_every")]
    pub checkpoint_every: u64,
    /// The engine's kernel, `"stages"` (the specification, plain) or `"fast"`: the same
    /// bits, the fast one quicker. Default `"fast"`.
    #[serde(default, skip_serializing_if = "is_fast")]
    pub kernel: Kernel,
}

fn is_fast(kernel: &Kernel) -> bool {
    *kernel == Kernel::Fast
}

fn default_thermo_every() -> u64 {
    100
}

fn default_skin() -> f64 {
    0.3
}

fn default_checkpoint_every() -> u64 {
    10_000
}

/// `[[body]]`: one body of the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Name, for messages and the summary.
    pub name: String,
    /// Shape and size; see [`Shape`].
    pub shape: Shape,
    /// Position of the body's centre (σ).
    #[serde(default)]
    pub center: [f64; 3],
    /// Bulk velocity (σ/τ). Default 0.
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Bulk velocity in km/s instead of `velocity`; needs `[units]`. Converted to σ/τ
    /// when the scene is read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_km_s: Option<[f64; 3]>,
    /// Temperature of the Maxwell–Boltzmann thermal velocities (ε/k_B), ≥ 0. Default 0.
    #[serde(default)]
    pub temperature: f64,
}

impl Scene {
    /// Parse and validate a scene from TOML text; `origin` names it in errors. Files the
    /// scene names are resolved relative to the working directory.
    pub fn from_toml(text: &str, origin: &str) -> Result<Scene, Error> {
        Scene::from_toml_in(text, origin, Path::new("."))
    }

    /// As [`Scene::from_toml`], with the files the scene names resolved relative to `base`.
    pub fn from_toml_in(text: &str, origin: &str, base: &Path) -> Result<Scene, Error> {
        let mut scene: Scene = crate::io::input::parse_toml(text, origin)?;
        scene
            .resolve_files(base)
            .map_err(|e| Error::Input(format!("{origin}: {e}")))?;
        scene
            .apply_physical_speeds()
            .map_err(|e| Error::Input(format!("{origin}: {e}")))?;
        scene
            .validate()
            .map_err(|e| Error::Input(format!("{origin}: {e}")))?;
        Ok(scene)
    }

    /// Make the data file of every `lammps_data` body absolute, resolving a relative one
    /// against `base`, so the scene can be re-read from anywhere (its TOML, written into a
    /// run folder, is what a resumed run reads).
    fn resolve_files(&mut self, base: &Path) -> Result<(), Error> {
        for (k, body) in self.bodies.iter_mut().enumerate() {
            if let Shape::LammpsData { file } = &mut body.shape {
                *file = std::path::absolute(base.join(&*file)).map_err(|e| {
                    Error::field(
                        format!("body[{k}].shape.file"),
                        format!("{}: cannot make the path absolute: {e}", file.display()),
                    )
                })?;
            }
        }
        Ok(())
    }

    /// Replace each body's `velocity_km_s` by its `velocity` in σ/τ, using the velocity
    /// unit of `[units]` (which does not depend on the length scale).
    fn apply_physical_speeds(&mut self) -> Result<(), Error> {
        for (k, b) in self.bodies.iter_mut().enumerate() {
            let Some(v) = b.velocity_km_s.take() else {
                continue;
            };
            let at = format!("body[{k}].velocity_km_s");
            let spec = self.units.ok_or_else(|| {
                Error::field(&at, "needs a [units] section to convert km/s to σ/τ")
            })?;
            if b.velocity != [0.0; 3] {
                return Err(Error::field(
                    &at,
                    "give either velocity (σ/τ) or velocity_km_s, not both",
                ));
            }
            let u = spec.velocity_unit(&self.material)?;
            b.velocity = v.map(|c| c / u);
        }
        Ok(())
    }

    /// The reduced↔physical mapping, when the scene has `[units]`.
    pub fn units(&self) -> Result<Option<crate::units::Units>, Error> {
        let Some(spec) = self.units else {
            return Ok(None);
        };
        let d = match self.projectile() {
            Some(k) => Some(self.diameter(k)?),
            None => None,
        };
        spec.resolve(&self.material, d).map(Some)
    }

    /// The projectile: the body with the largest bulk speed, when any body moves.
    pub fn projectile(&self) -> Option<usize> {
        let speed = |k: usize| Vector3::from(self.bodies[k].velocity).norm();
        (0..self.bodies.len())
            .max_by(|&a, &b| speed(a).total_cmp(&speed(b)))
            .filter(|&k| speed(k) > 0.0)
    }

    /// Diameter D of body `k` (σ): `diameter·r_eq` for a sphere or cylinder; for other
    /// shapes the edge of the cube of equal site count, `N^(1/3)·r_eq`.
    pub fn diameter(&self, k: usize) -> Result<f64, Error> {
        let a = self.material.r_eq();
        Ok(match &self.bodies[k].shape {
            Shape::Sphere { diameter } | Shape::Cylinder { diameter, .. } => diameter * a,
            _ => self.particle_count(k)?.cbrt() * a,
        })
    }

    /// Particle count of body `k`: its shape's estimate, or the atoms of its data file
    /// (read now).
    pub fn particle_count(&self, k: usize) -> Result<f64, Error> {
        match self.bodies[k].shape.estimated_count() {
            Some(n) => Ok(n),
            None => Ok(self.sites(k)?.offsets.len() as f64),
        }
    }

    /// The sites of body `k`, relative to its centre: its lattice or points, or the
    /// particles of its data file (read now; an error names `body[k].shape.file`).
    pub fn sites(&self, k: usize) -> Result<Sites, Error> {
        let shape = &self.bodies[k].shape;
        match shape {
            Shape::LammpsData { file } => read_data(file, self.material.mass)
                .map_err(|e| Error::field(format!("body[{k}].shape.file"), e)),
            _ => Ok(shape
                .sites(self.material.r_eq())
                .expect("every shape but a data file has lattice sites")),
        }
    }

    /// Read, parse and validate a scene file.
    pub fn load(path: &Path) -> Result<Scene, Error> {
        let text = crate::io::input::read_text(path, "scene")?;
        Scene::from_toml_in(
            &text,
            &path.display().to_string(),
            path.parent().unwrap_or(Path::new(".")),
        )
    }

    /// The base scene a sweep or calibration file names: `base` resolved next to `file`,
    /// or the embedded default scene when it names none.
    pub fn base_of(file: &Path, base: Option<&Path>) -> Result<Scene, Error> {
        match base {
            Some(b) => Scene::load(&file.parent().unwrap_or(Path::new(".")).join(b)),
            None => Ok(Scene::default_scene()),
        }
    }

    /// The embedded default scene.
    pub fn default_scene() -> Scene {
        Scene::from_toml(DEFAULT_SCENE, "default scene")
            .expect("the embedded default scene is valid")
    }

    /// Number of steps the run takes.
    pub fn steps(&self) -> u64 {
        match (self.run.steps, self.run.end_time) {
            (Some(n), _) => n,
            (None, Some(t)) => (t / self.run.dt).round() as u64,
            (None, None) => 0,
        }
    }

    /// What the engine integrates with: material, breaking, dt, skin and kernel.
    pub fn setup(&self) -> Setup {
        Setup {
            material: self.material,
            breaking: self.breaking,
            dt: self.run.dt,
            skin: self.run.skin,
            kernel: self.run.kernel,
            renew_every: Setup::default_renewal(),
        }
    }

    /// Check every field; the error names the first bad one and what is allowed.
    pub fn validate(&self) -> Result<(), Error> {
        self.validate_name()?;
        self.validate_material()?;
        self.validate_breaking()?;
        self.validate_run()?;
        self.validate_bodies()?;
        self.units()?;
        Ok(())
    }

    /// The name names the output folder.
    fn validate_name(&self) -> Result<(), Error> {
        let n = self.name.trim();
        if n.is_empty() || n == "." || n == ".." || self.name.contains(['/', '\\', '\0']) {
            return Err(Error::field(
                "name",
                "must be a non-empty name without slashes (it names the output folder)",
            ));
        }
        Ok(())
    }

    fn validate_material(&self) -> Result<(), Error> {
        let m = &self.material;
        positive("material.epsilon", m.epsilon)?;
        positive("material.sigma", m.sigma)?;
        if !(1e-3..=1e3).contains(&m.sigma) {
            // Coordinates are bounded in absolute terms (`within_reach`); a σ far from 1
            // would make the neighbour grid too fine or too coarse for them.
            return Err(Error::field(
                "material.sigma",
                format!(
                    "= {}: out of range; keep σ within [1e-3, 1e3] (it is the length unit, normally 1)",
                    crate::io::float(m.sigma)
                ),
            ));
        }
        positive("material.mass", m.mass)?;
        finite("material.kappa", m.kappa)?;
        if m.kappa < 0.0 {
            return Err(Error::field(
                "material.kappa",
                format!("= {}: must be ≥ 0 (0 means no bonds)", m.kappa),
            ));
        }
        Ok(())
    }

    fn validate_breaking(&self) -> Result<(), Error> {
        let Some(b) = &self.breaking else {
            return Ok(());
        };
        let r_eq = self.material.r_eq();
        finite("breaking.r_cut", b.r_cut)?;
        if b.r_cut <= r_eq {
            return Err(Error::field(
                "breaking.r_cut",
                format!(
                    "= {}: must be > r_eq = 2^(1/6)·σ = {r_eq} (bonds are born at r_eq)",
                    b.r_cut
                ),
            ));
        }
        Ok(())
    }

    fn validate_run(&self) -> Result<(), Error> {
        let (r, r_eq) = (&self.run, self.material.r_eq());
        positive("run.dt", r.dt)?;
        positive("run.skin", r.skin)?;
        if r.skin > r_eq {
            // Pairs listed per particle grow as (r_eq + skin)³: a wider skin costs memory
            // and time and saves no rebuilds that matter.
            return Err(Error::field(
                "run.skin",
                format!(
                    "= {}: wider than r_eq = {r_eq} σ; use a skin of at most r_eq (0.3 is usual)",
                    crate::io::float(r.skin)
                ),
            ));
        }
        match (r.steps, r.end_time) {
            (Some(_), Some(_)) => {
                return Err(Error::field(
                    "run",
                    "give either steps or end_time, not both",
                ))
            }
            (None, None) => {
                return Err(Error::field(
                    "run",
                    "missing steps (or end_time): how long to run",
                ))
            }
            (None, Some(t)) => positive("run.end_time", t)?,
            (Some(_), None) => {}
        }
        if self.steps() == 0 {
            return Err(match r.end_time {
                Some(t) => Error::field(
                    "run.end_time",
                    format!(
                        "= {t}: less than half a step of dt = {}; nothing to run",
                        r.dt
                    ),
                ),
                None => Error::field("run.steps", "= 0: must be ≥ 1"),
            });
        }
        if r.thermo_every == 0 {
            return Err(Error::field(
                "run.thermo_every",
                "= 0: must be ≥ 1 (steps between thermo rows)",
            ));
        }
        if self.steps() > 1_000_000_000_000 {
            return Err(Error::field(
                "run.steps",
                format!("= {}: must be ≤ 1e12", self.steps()),
            ));
        }
        Ok(())
    }

    /// Each body's placement and shape (a data file is read here, so that its errors come
    /// before any output), then their total size.
    fn validate_bodies(&self) -> Result<(), Error> {
        if self.bodies.is_empty() {
            return Err(Error::field(
                "body",
                "the scene has no bodies; add at least one [[body]]",
            ));
        }
        let mut estimate = 0.0;
        for (k, b) in self.bodies.iter().enumerate() {
            let at = format!("body[{k}]");
            for (axis, v) in ["x", "y", "z"].iter().zip(b.center) {
                within_reach(&format!("{at}.center.{axis}"), v, "coordinates", "σ")?;
            }
            for (axis, v) in ["x", "y", "z"].iter().zip(b.velocity) {
                within_reach(&format!("{at}.velocity.{axis}"), v, "velocities", "σ/τ")?;
            }
            finite(&format!("{at}.temperature"), b.temperature)?;
            if b.temperature < 0.0 {
                return Err(Error::field(
                    format!("{at}.temperature"),
                    format!("= {}: must be ≥ 0", b.temperature),
                ));
            }
            validate_shape(&format!("{at}.shape"), &b.shape)?;
            estimate += self.particle_count(k)?;
        }
        fits_the_index(estimate)
    }

    /// Build the initial state: lattice sites, bonds within each body, velocities. Fails
    /// when bodies overlap or explicit particles coincide.
    pub fn build(&self) -> Result<System, Error> {
        // Lattice and point bodies only: a data file's particles are already in memory.
        let estimate = self
            .bodies
            .iter()
            .filter_map(|b| b.shape.estimated_count())
            .sum();
        fits_in_memory(estimate)?;
        let m = &self.material;
        let a = m.r_eq();
        let mut sys = System {
            mass: m.mass,
            ..Default::default()
        };
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.seed);
        for (k, body) in self.bodies.iter().enumerate() {
            let sites = self.sites(k)?;
            if sites.offsets.is_empty() {
                return Err(Error::field(
                    format!("body[{k}].shape"),
                    "holds no lattice site; make it larger",
                ));
            }
            let base = sys.pos.len() as u32;
            let centre = Vector3::from(body.center);
            let bulk = Vector3::from(body.velocity);
            let thermal = seed_velocities(&mut rng, sites.offsets.len(), m.mass, body.temperature);
            for (p, (o, t)) in sites.offsets.iter().zip(thermal).enumerate() {
                sys.pos.push(centre + Vector3::from(*o));
                let own = sites
                    .velocities
                    .as_ref()
                    .map_or(Vector3::zeros(), |v| Vector3::from(v[p]));
                sys.vel.push(bulk + own + t);
                sys.body.push(k as u32);
            }
            if m.kappa > 0.0 {
                sys.bonds.extend(sites.bonds.iter().map(|&[i, j]| BondPair {
                    i: base + i,
                    j: base + j,
                }));
            }
            sys.body_names.push(body.name.clone());
        }
        sys.force = vec![Vector3::zeros(); sys.len()];
        sys.assign_ids();
        sys.sort_bonds();
        check_overlaps(&sys, a)?;
        Ok(sys)
    }

    /// The scene as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scene always serialises")
    }
}

/// Refuse `estimate` particles when the engine cannot index them.
fn fits_the_index(estimate: f64) -> Result<(), Error> {
    if estimate > u32::MAX as f64 / 2.0 {
        return Err(Error::field(
            "body",
            format!("about {estimate:.3e} particles, more than the 2^31 the engine can index; make the bodies smaller"),
        ));
    }
    Ok(())
}

/// Refuse `estimate` particles when this machine cannot hold them: checked when a scene is
/// built, not when it is read, so that a scene too large for this machine still writes its
/// native LAMMPS deck.
fn fits_in_memory(estimate: f64) -> Result<(), Error> {
    let need = memory_estimate(estimate);
    let have = available_memory();
    if need > have {
        return Err(Error::field(
            "body",
            format!(
                "about {estimate:.3e} particles need about {:.1} GB, more than the {:.1} GB available; make the bodies smaller",
                need / 1e9,
                have / 1e9
            ),
        ));
    }
    Ok(())
}

fn finite(field: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!("= {}: must be a finite number", crate::io::float(v)),
        ))
    }
}

/// Coordinates (σ) and velocities (σ/τ) are kept within ±1e6 of zero: there f64 still
/// resolves 1e-10 σ, the neighbour grid stays small and kinetic energies cannot overflow.
fn within_reach(field: &str, v: f64, what: &str, unit: &str) -> Result<(), Error> {
    finite(field, v)?;
    let reach = 1e6;
    if v.abs() <= reach {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!(
                "= {}: out of range; keep {what} within ±{reach:e} {unit}",
                crate::io::float(v)
            ),
        ))
    }
}

fn positive(field: &str, v: f64) -> Result<(), Error> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!("= {}: must be > 0", crate::io::float(v)),
        ))
    }
}

fn at_least_one(field: &str, v: u32) -> Result<(), Error> {
    if v >= 1 {
        Ok(())
    } else {
        Err(Error::field(
            field,
            "= 0: must be ≥ 1 (a count of lattice sites)",
        ))
    }
}

fn validate_shape(at: &str, shape: &Shape) -> Result<(), Error> {
    match shape {
        Shape::Block { nx, ny, nz } => {
            at_least_one(&format!("{at}.nx"), *nx)?;
            at_least_one(&format!("{at}.ny"), *ny)?;
            at_least_one(&format!("{at}.nz"), *nz)
        }
        Shape::Slab { width, layers } => {
            at_least_one(&format!("{at}.width"), *width)?;
            at_least_one(&format!("{at}.layers"), *layers)
        }
        Shape::Disc { diameter, layers } => {
            positive(&format!("{at}.diameter"), *diameter)?;
            at_least_one(&format!("{at}.layers"), *layers)
        }
        Shape::Sphere { diameter } => positive(&format!("{at}.diameter"), *diameter),
        Shape::Cylinder { diameter, length } => {
            positive(&format!("{at}.diameter"), *diameter)?;
            at_least_one(&format!("{at}.length"), *length)
        }
        Shape::Points {
            positions,
            velocities,
            bonds,
        } => validate_points(at, positions, velocities.as_deref(), bonds),
        Shape::LammpsData { .. } => Ok(()),
    }
}

/// Explicit particles: positions and velocities within reach, one velocity per position,
/// each bond joining two different particles once.
fn validate_points(
    at: &str,
    positions: &[[f64; 3]],
    velocities: Option<&[[f64; 3]]>,
    bonds: &[[u32; 2]],
) -> Result<(), Error> {
    if positions.is_empty() {
        return Err(Error::field(
            format!("{at}.positions"),
            "is empty; give at least one [x, y, z]",
        ));
    }
    for (p, x) in positions.iter().enumerate() {
        for (axis, v) in ["x", "y", "z"].iter().zip(x) {
            within_reach(
                &format!("{at}.positions[{p}].{axis}"),
                *v,
                "coordinates",
                "σ",
            )?;
        }
    }
    if let Some(v) = velocities {
        if v.len() != positions.len() {
            return Err(Error::field(
                format!("{at}.velocities"),
                format!(
                    "has {} entries for {} positions; give one per position",
                    v.len(),
                    positions.len()
                ),
            ));
        }
        for (p, x) in v.iter().enumerate() {
            for (axis, c) in ["x", "y", "z"].iter().zip(x) {
                within_reach(
                    &format!("{at}.velocities[{p}].{axis}"),
                    *c,
                    "velocities",
                    "σ/τ",
                )?;
            }
        }
    }
    let mut seen = std::collections::HashSet::new();
    for (k, &[i, j]) in bonds.iter().enumerate() {
        let n = positions.len() as u32;
        if i >= n || j >= n || i == j {
            return Err(Error::field(
                format!("{at}.bonds[{k}]"),
                format!(
                    "= [{i}, {j}]: must join two different particles, indices 0..{}",
                    n - 1
                ),
            ));
        }
        if !seen.insert((i.min(j), i.max(j))) {
            return Err(Error::field(
                format!("{at}.bonds[{k}]"),
                format!("= [{i}, {j}]: repeats an earlier bond"),
            ));
        }
    }
    Ok(())
}

/// Refuse particles of different bodies closer than `r_eq` (they would start in contact,
/// compressed) and particles of one body closer than 0.1 σ (a force of order 10^13).
fn check_overlaps(sys: &System, r_eq: f64) -> Result<(), Error> {
    for [i, j] in pairs_within(&sys.pos, r_eq * (1.0 - 1e-9)) {
        let (i, j) = (i as usize, j as usize);
        let r = (sys.pos[i] - sys.pos[j]).norm();
        let (bi, bj) = (sys.body[i] as usize, sys.body[j] as usize);
        if bi != bj {
            return Err(Error::field(
                format!("body[{}].center", bi.max(bj)),
                format!(
                    "body '{}' overlaps body '{}': particles {} and {} are {r:.4}σ apart, closer than r_eq = {r_eq:.4}σ; move it further away",
                    sys.body_names[bi.max(bj)],
                    sys.body_names[bi.min(bj)],
                    i + 1,
                    j + 1
                ),
            ));
        }
        if r < 0.1 {
            return Err(Error::field(
                format!("body[{bi}].shape.positions"),
                format!(
                    "particles {} and {} are {r:.3e}σ apart (< 0.1σ); separate them",
                    i + 1,
                    j + 1
                ),
            ));
        }
    }
    Ok(())
}

/// Peak memory (bytes) of a run of `particles` particles: state, neighbour list, bonds
/// and scratch. Measured peak resident size is about 250 B per particle beyond a few MB
/// (`/usr/bin/time -f %M hvi-dem run` on 22k and 88k particles); this rounds up to 600 B.
pub fn memory_estimate(particles: f64) -> f64 {
    600.0 * particles + 8e6
}

/// Memory available for a run (bytes): `MemAvailable` from /proc/meminfo, or 8 GB where
/// that cannot be read.
fn available_memory() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(8e9, |kb| kb * 1024.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_parses_and_round_trips() {
        let s = Scene::default_scene();
        let again = Scene::from_toml(&s.to_toml(), "round trip").unwrap();
        assert_eq!(s, again);
    }

    #[test]
    fn bonds_never_cross_bodies() {
        let s = Scene::default_scene();
        let sys = s.build().unwrap();
        assert!(sys
            .bonds
            .iter()
            .all(|b| sys.body[b.i as usize] == sys.body[b.j as usize]));
        assert!(sys.bonds.windows(2).all(|w| w[0].i <= w[1].i));
    }

    #[test]
    fn a_data_file_body_is_read_at_build_and_survives_the_toml_round_trip() {
        let dir = std::env::temp_dir().join(format!("hvi-scene-data-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let data = "pair\n\n2 atoms\n1 atom types\n1 bonds\n1 bond types\n\n-5 5 xlo xhi\n-5 5 ylo yhi\n-5 5 zlo zhi\n\nMasses\n\n1 1\n\nAtoms # bond\n\n1 1 1 0 0 0\n2 1 1 1.2 0 0\n\nVelocities\n\n1 0 0 0\n2 0.5 0 0\n\nBonds\n\n1 1 2 1\n";
        std::fs::write(dir.join("pair.data"), data).unwrap();
        let text = "name = \"d\"\n[run]\ndt = 0.002\nsteps = 10\n[[body]]\nname = \"pair\"\nshape = { kind = \"lammps_data\", file = \"pair.data\" }\n";
        let s = Scene::from_toml_in(text, "s.toml", &dir).unwrap();
        let Shape::LammpsData { file } = &s.bodies[0].shape else {
            panic!("not a data body")
        };
        assert!(file.is_absolute(), "{}", file.display());
        // Read back from the working directory, as a resumed run reads it.
        let again = Scene::from_toml(&s.to_toml(), "again").unwrap();
        assert_eq!(again, s);
        let sys = again.build().unwrap();
        assert_eq!(sys.pos[1].x, 1.2);
        assert_eq!(sys.vel[1].x, 0.5);
        assert_eq!((sys.bonds[0].i, sys.bonds[0].j), (1, 0));
        // The file is read when building: a file damaged since is refused, naming the field.
        std::fs::write(dir.join("pair.data"), data.replace("1 1 2 1", "1 1 2 2")).unwrap();
        let e = again.build().unwrap_err().to_string();
        let want = format!(
            "body[0].shape.file: {}:28: bond joins atom 2 to itself",
            file.display()
        );
        assert_eq!(e, want);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
