//! Parameter sweeps: many impact runs that differ from one base scene in plate thickness,
//! impact speed, material parameters or resolution, run in parallel and tabulated.
//!
//! A sweep file (TOML):
//! ```toml
//! name = "fig5"
//! base = "../scenes/default.toml"   # optional (relative to this file); default scene
//! threads = 2                       # optional; default: all cores
//! [grid]                            # every list optional; points = their product
//! t_over_d = [0.06, 0.12, 0.24]     # plate layers = round(t/D · diameter)
//! v0_km_s = [6.7]                   # needs [units] in the base scene; or v0 (σ/τ)
//! epsilon = [1.0]
//! kappa = [100.0]
//! r_cut = [1.5]
//! diameter = [17.0]                 # projectile diameter (lattice spacings)
//! ```
//! Changing `diameter` scales the plate's diameter with it; the run's length scales with
//! the time the projectile takes to cross its own diameter, `D/v0`, so every point is
//! analysed at the same stage of the impact. The projectile keeps the base scene's gap to
//! the plate. Point `k` runs into `OUT/points/pKKKK`; a point whose folder exists with the
//! same scene is read back, not rerun, so an interrupted sweep resumes where it stopped.
//! The table `OUT/table.csv` has one row per point.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Deserialize;

use crate::analysis::{analyze, read_run, Analysis, Impact};
use crate::build::Shape;
use crate::error::Error;
use crate::run::{run, RunOptions};
use crate::scene::Scene;

/// A sweep file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub name: String,
    /// Base scene, relative to the sweep file; the embedded default when absent.
    #[serde(default)]
    pub base: Option<PathBuf>,
    /// Worker threads; default all cores.
    #[serde(default)]
    pub threads: Option<usize>,
    #[serde(default)]
    pub grid: Grid,
}

/// The swept values; an absent list keeps the base scene's value.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    #[serde(default)]
    pub t_over_d: Vec<f64>,
    /// Impact speed (σ/τ).
    #[serde(default)]
    pub v0: Vec<f64>,
    /// Impact speed (km/s), through the base scene's `[units]`.
    #[serde(default)]
    pub v0_km_s: Vec<f64>,
    #[serde(default)]
    pub epsilon: Vec<f64>,
    #[serde(default)]
    pub kappa: Vec<f64>,
    #[serde(default)]
    pub r_cut: Vec<f64>,
    /// Projectile diameter (lattice spacings).
    #[serde(default)]
    pub diameter: Vec<f64>,
}

/// One point of a sweep: the values it sets (None = base scene's).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Point {
    pub t_over_d: Option<f64>,
    pub v0: Option<f64>,
    pub v0_km_s: Option<f64>,
    pub epsilon: Option<f64>,
    pub kappa: Option<f64>,
    pub r_cut: Option<f64>,
    pub diameter: Option<f64>,
}

/// A finished point: its scene, analysis and wall time (s).
#[derive(Debug, Clone)]
pub struct Outcome {
    pub point: Point,
    pub scene: Scene,
    pub analysis: Analysis,
    pub particles: usize,
    pub wall_seconds: f64,
    /// True when read back from an earlier run of the sweep.
    pub resumed: bool,
}

impl SweepSpec {
    /// Read a sweep file.
    pub fn load(path: &Path) -> Result<(SweepSpec, Scene), Error> {
        let shown = path.display();
        let text = crate::io::input::read_text(path, "sweep")?;
        let spec: SweepSpec = crate::io::input::parse_toml(&text, &shown.to_string())?;
        if spec.name.trim().is_empty() || spec.name.contains(['/', '\\']) {
            return Err(Error::Input(format!(
                "{shown}: name must be a non-empty name without slashes"
            )));
        }
        if spec.threads == Some(0) {
            return Err(Error::Input(format!("{shown}: threads = 0: must be ≥ 1")));
        }
        if !spec.grid.v0.is_empty() && !spec.grid.v0_km_s.is_empty() {
            return Err(Error::Input(format!(
                "{shown}: grid: give v0 (σ/τ) or v0_km_s, not both"
            )));
        }
        let base = Scene::base_of(path, spec.base.as_deref())?;
        Impact::of(&base).map_err(|e| Error::Input(format!("{shown}: base scene: {e}")))?;
        Ok((spec, base))
    }

    /// Every point: the product of the grid's lists.
    pub fn points(&self) -> Vec<Point> {
        let g = &self.grid;
        let axis = |v: &Vec<f64>| -> Vec<Option<f64>> {
            if v.is_empty() {
                vec![None]
            } else {
                v.iter().copied().map(Some).collect()
            }
        };
        let mut out = Vec::new();
        for d in axis(&g.diameter) {
            for t in axis(&g.t_over_d) {
                for v in axis(&g.v0) {
                    for vk in axis(&g.v0_km_s) {
                        for e in axis(&g.epsilon) {
                            for k in axis(&g.kappa) {
                                for r in axis(&g.r_cut) {
                                    out.push(Point {
                                        t_over_d: t,
                                        v0: v,
                                        v0_km_s: vk,
                                        epsilon: e,
                                        kappa: k,
                                        r_cut: r,
                                        diameter: d,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
        out
    }
}

/// The base scene with `p` applied. Errors name the swept field.
pub fn point_scene(base: &Scene, p: &Point, name: &str) -> Result<Scene, Error> {
    let imp = Impact::of(base)?;
    let mut s = base.clone();
    s.name = name.to_string();
    if let Some(e) = p.epsilon {
        s.material.epsilon = e;
    }
    if let Some(k) = p.kappa {
        s.material.kappa = k;
    }
    if let Some(r) = p.r_cut {
        let b = s.breaking.as_mut().ok_or_else(|| {
            Error::field("grid.r_cut", "the base scene has no [breaking] section")
        })?;
        b.r_cut = r;
    }
    let axis = nalgebra::Vector3::from(imp.axis);
    let base_d = match base.bodies[imp.projectile].shape {
        Shape::Sphere { diameter } | Shape::Cylinder { diameter, .. } => diameter,
        _ => {
            return Err(Error::field(
                "base",
                "the projectile must be a sphere or cylinder",
            ))
        }
    };
    let d = p.diameter.unwrap_or(base_d);
    let grow = d / base_d;
    let layers = |l: u32| -> u32 {
        match p.t_over_d {
            Some(t) => ((t * d).round() as u32).max(1),
            None => ((l as f64 * grow).round() as u32).max(1),
        }
    };
    let plate = &mut s.bodies[imp.plate];
    plate.shape = match plate.shape.clone() {
        Shape::Disc {
            diameter,
            layers: l,
        } => Shape::Disc {
            diameter: diameter * grow,
            layers: layers(l),
        },
        Shape::Slab { width, layers: l } => Shape::Slab {
            width: ((width as f64) * grow).round() as u32,
            layers: layers(l),
        },
        other if p.t_over_d.is_none() && p.diameter.is_none() => other,
        _ => {
            return Err(Error::field(
                "grid",
                "t_over_d and diameter need a disc or slab plate in the base scene",
            ))
        }
    };
    let proj = &mut s.bodies[imp.projectile];
    proj.shape = match proj.shape.clone() {
        Shape::Sphere { .. } => Shape::Sphere { diameter: d },
        Shape::Cylinder { length, .. } => Shape::Cylinder {
            diameter: d,
            length: ((length as f64) * grow).round() as u32,
        },
        _ => unreachable!("checked above"),
    };
    // Keep the base gap between the projectile's leading sites and the plate's front face.
    let front_of = |sc: &Scene, k: usize, lead: bool| -> Result<f64, Error> {
        let c = nalgebra::Vector3::from(sc.bodies[k].center);
        let vals = sc
            .sites(k)?
            .offsets
            .iter()
            .map(|o| (c + nalgebra::Vector3::from(*o)).dot(&axis))
            .collect::<Vec<_>>();
        Ok(if lead {
            vals.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        } else {
            vals.iter().copied().fold(f64::INFINITY, f64::min)
        })
    };
    let gap = front_of(base, imp.plate, false)? - front_of(base, imp.projectile, true)?;
    let shift = front_of(&s, imp.plate, false)? - front_of(&s, imp.projectile, true)? - gap;
    let c = nalgebra::Vector3::from(s.bodies[imp.projectile].center) + shift * axis;
    s.bodies[imp.projectile].center = c.into();
    let v0 = match (p.v0, p.v0_km_s) {
        (Some(v), _) => v,
        (None, Some(vk)) => {
            let u = s.units.ok_or_else(|| {
                Error::field("grid.v0_km_s", "the base scene has no [units] section")
            })?;
            vk / u.velocity_unit(&s.material)?
        }
        (None, None) => imp.v0,
    };
    s.bodies[imp.projectile].velocity = (v0 * axis).into();
    // Same stage of the impact: run length ∝ D / v0.
    let stretch = grow * imp.v0 / v0;
    let steps = (base.steps() as f64 * stretch).round() as u64;
    s.run.steps = Some(steps.max(1));
    s.run.end_time = None;
    // Points keep their final state for analysis; trajectory dumps would only fill disk.
    s.run.dump_every = 0;
    s.validate()?;
    Ok(s)
}

/// Run (or resume) every point of `spec` into `out`, in parallel.
pub fn sweep(spec: &SweepSpec, base: &Scene, out: &Path) -> Result<Vec<Outcome>, Error> {
    let points = spec.points();
    let scenes: Vec<Scene> = points
        .iter()
        .enumerate()
        .map(|(k, p)| point_scene(base, p, &format!("p{k:04}")))
        .collect::<Result<_, _>>()?;
    let dir = out.join("points");
    std::fs::create_dir_all(&dir)
        .map_err(|e| Error::Input(format!("{}: cannot create it: {e}", dir.display())))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(spec.threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Run(format!("thread pool: {e}")))?;
    let results: Vec<Result<Outcome, Error>> = pool.install(|| {
        points
            .par_iter()
            .zip(scenes.par_iter())
            .map(|(p, s)| run_point(p, s, &dir.join(&s.name)))
            .collect()
    });
    let outcomes: Vec<Outcome> = results.into_iter().collect::<Result<_, _>>()?;
    write_table(&out.join("table.csv"), &outcomes)?;
    Ok(outcomes)
}

/// Run one point into `dir`, or read it back when `dir` holds a finished run of the same
/// scene.
pub fn run_point(p: &Point, scene: &Scene, dir: &Path) -> Result<Outcome, Error> {
    if dir.is_dir() {
        if let Ok((old, snap)) = read_run(dir) {
            if old == *scene {
                let analysis = analyze(&old, &snap, snap.step as f64 * old.run.dt)?;
                let wall = std::fs::read_to_string(dir.join("summary.json"))
                    .ok()
                    .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                    .and_then(|v| v["wall_seconds"].as_f64())
                    .unwrap_or(f64::NAN);
                return Ok(Outcome {
                    point: *p,
                    scene: old,
                    analysis,
                    particles: snap.pos.len(),
                    wall_seconds: wall,
                    resumed: true,
                });
            }
        }
    }
    let opts = RunOptions {
        overwrite: true,
        ..Default::default()
    };
    let s = run(scene, dir, &opts)?;
    let analysis = s
        .analysis
        .ok_or_else(|| Error::Run(format!("{}: no impact analysis", dir.display())))?;
    eprintln!(
        "{}: t/D = {:.3}, v0 = {:.3} σ/τ, {} particles: v_a/v0 = {} ({:.1} s)",
        scene.name,
        analysis.t_over_d,
        analysis.impact.v0,
        s.particles,
        analysis
            .cloud
            .map_or("no cloud".into(), |c| format!("{:.4}", c.v_a_over_v0)),
        s.wall_seconds
    );
    Ok(Outcome {
        point: *p,
        scene: scene.clone(),
        analysis,
        particles: s.particles,
        wall_seconds: s.wall_seconds,
        resumed: false,
    })
}

/// The CSV header of a sweep table.
pub const TABLE_HEADER: &str = "point,t_over_d,diameter,v0,v0_km_s,epsilon,kappa,r_cut,particles,steps,v_a_over_v0,v_cm_over_v0,plug_over_v0,l_a_over_d,l_r_over_d,ratio,cloud_particles,projectile_fragments,projectile_largest_fraction,projectile_degree,cloud_fragments,cloud_slope,wall_seconds";

/// One table row.
pub fn row(o: &Outcome) -> String {
    let a = &o.analysis;
    let v0_km_s = o
        .scene
        .units()
        .ok()
        .flatten()
        .map_or(f64::NAN, |u| a.impact.v0 * u.velocity_km_s);
    let c = a.cloud;
    let f = |x: Option<f64>| x.map_or(String::from("nan"), |v| format!("{v}"));
    [
        o.scene.name.clone(),
        format!("{}", a.t_over_d),
        format!("{}", a.impact.diameter / o.scene.material.r_eq()),
        format!("{}", a.impact.v0),
        format!("{v0_km_s}"),
        format!("{}", o.scene.material.epsilon),
        format!("{}", o.scene.material.kappa),
        f(o.scene.breaking.map(|b| b.r_cut)),
        format!("{}", o.particles),
        format!("{}", o.scene.steps()),
        f(c.map(|c| c.v_a_over_v0)),
        f(c.map(|c| c.v_cm_over_v0)),
        format!("{}", a.plug_speed / a.impact.v0),
        f(c.map(|c| c.l_a_over_d)),
        f(c.map(|c| c.l_r_over_d)),
        f(c.map(|c| c.ratio)),
        format!("{}", c.map_or(0, |c| c.particles)),
        format!("{}", a.projectile.count),
        format!("{}", a.projectile.largest_fraction),
        format!("{}", a.projectile.degree),
        format!("{}", a.cloud_fragments.count),
        f(a.cloud_fragments.slope),
        format!("{:.3}", o.wall_seconds),
    ]
    .join(",")
}

fn write_table(path: &Path, outcomes: &[Outcome]) -> Result<(), Error> {
    let mut t = String::from(TABLE_HEADER);
    t.push('\n');
    for o in outcomes {
        t += &row(o);
        t.push('\n');
    }
    let tmp = path.with_extension("csv.partial");
    std::fs::write(&tmp, t).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_are_the_product_of_the_lists() {
        let spec: SweepSpec = toml::from_str(
            "name = 'x'\n[grid]\nt_over_d = [0.1, 0.2, 0.3]\nkappa = [50.0, 100.0]\n",
        )
        .unwrap();
        let p = spec.points();
        assert_eq!(p.len(), 6);
        assert_eq!(p[1].kappa, Some(100.0));
        assert_eq!(p[5].t_over_d, Some(0.3));
        assert_eq!(p[0].epsilon, None);
    }

    #[test]
    fn point_scene_sets_thickness_speed_and_keeps_the_gap() {
        let base = Scene::default_scene();
        let p = Point {
            t_over_d: Some(0.12),
            v0_km_s: Some(6.7),
            diameter: Some(11.0),
            ..Default::default()
        };
        let s = point_scene(&base, &p, "p").unwrap();
        let i = Impact::of(&s).unwrap();
        // round(0.12 · 11) = 1 layer: t/D = 1/11.
        assert!((i.t_over_d() - 1.0 / 11.0).abs() < 1e-12);
        // 6.7 km/s at U = 6.42/sqrt(72) km/s per σ/τ.
        assert!((i.v0 - 6.7 / (6.42 / 72f64.sqrt())).abs() < 1e-9);
        let b = Impact::of(&base).unwrap();
        let a = base.material.r_eq();
        let gap = |s: &Scene, i: &Impact| {
            let pz = s.bodies[i.projectile].center[2] - 0.5 * (i.diameter - a);
            let plate_top = s.bodies[i.plate].center[2] + 0.5 * (i.thickness - a);
            pz - plate_top
        };
        assert!((gap(&s, &i) - gap(&base, &b)).abs() < 1e-9);
        // D/v0 scaling of the run length.
        let want = base.steps() as f64 * (11.0 / 17.0) * (b.v0 / i.v0);
        assert_eq!(s.steps(), want.round() as u64);
    }
}
