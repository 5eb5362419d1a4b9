//! Calibration: fit ε, κ and r_cut so a reference impact reproduces target observables.
//!
//! A calibration file (TOML):
//! ```toml
//! name = "al-6.5"
//! base = "../scenes/default.toml"    # optional, relative to this file; default scene
//! threads = 2
//! max_runs = 16                      # hard budget of impact runs
//! [reference]                        # the reference impact (sweep point fields)
//! t_over_d = 0.41
//! v0_km_s = 6.5
//! [target]                           # any of the observables below
//! v_a_over_v0 = 0.95
//! ratio = 1.3
//! [bounds]                           # the parameters to fit, each [low, high]
//! kappa = [25.0, 400.0]
//! r_cut = [1.15, 1.8]
//! ```
//! Observables: `v_a_over_v0`, `v_cm_over_v0`, `ratio` (L_a/L_r), `l_a_over_d`,
//! `l_r_over_d`, `projectile_largest_fraction`, `projectile_degree`.
//!
//! The misfit is `Σ ((obs − target)/target)²`. The search works in the unit cube of the
//! bounds (logarithmic for ε and κ, linear for r_cut): first the cube's centre and the
//! 2·d points halfway to each face, then compass steps around the best point, halving
//! the step whenever no neighbour improves, until `max_runs` runs are spent. Points of one
//! stage run in parallel; each point's run folder is kept, so a rerun resumes.
//!
//! With speeds given in km/s the velocity unit follows ε (Mach matching), and scaling ε
//! and κ together by λ leaves every trajectory unchanged: only κ/ε, r_cut and the Mach
//! number matter. Fitting ε and κ together is then degenerate; fit one of them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Deserialize;

use crate::analysis::Analysis;
use crate::error::Error;
use crate::scene::Scene;
use crate::sweep::{point_scene, run_point, Outcome, Point};

/// A calibration file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationSpec {
    pub name: String,
    #[serde(default)]
    pub base: Option<PathBuf>,
    #[serde(default)]
    pub threads: Option<usize>,
    pub max_runs: usize,
    #[serde(default)]
    pub reference: Reference,
    pub target: BTreeMap<String, f64>,
    pub bounds: BTreeMap<String, [f64; 2]>,
}

/// The reference impact.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    pub t_over_d: Option<f64>,
    pub v0: Option<f64>,
    pub v0_km_s: Option<f64>,
    pub diameter: Option<f64>,
}

/// The observables a target may name.
pub const OBSERVABLES: [&str; 7] = [
    "v_a_over_v0",
    "v_cm_over_v0",
    "ratio",
    "l_a_over_d",
    "l_r_over_d",
    "projectile_largest_fraction",
    "projectile_degree",
];

/// Value of observable `name` in `a` (NaN without a cloud).
pub fn observable(a: &Analysis, name: &str) -> f64 {
    let c = a.cloud;
    let g = |f: fn(&crate::analysis::Cloud) -> f64| c.as_ref().map_or(f64::NAN, f);
    match name {
        "v_a_over_v0" => g(|c| c.v_a_over_v0),
        "v_cm_over_v0" => g(|c| c.v_cm_over_v0),
        "ratio" => g(|c| c.ratio),
        "l_a_over_d" => g(|c| c.l_a_over_d),
        "l_r_over_d" => g(|c| c.l_r_over_d),
        "projectile_largest_fraction" => a.projectile.largest_fraction,
        "projectile_degree" => a.projectile.degree,
        _ => f64::NAN,
    }
}

/// One evaluated parameter set.
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub params: BTreeMap<String, f64>,
    pub observed: BTreeMap<String, f64>,
    pub misfit: f64,
    pub wall_seconds: f64,
}

impl CalibrationSpec {
    /// Read and check a calibration file.
    pub fn load(path: &Path) -> Result<(CalibrationSpec, Scene), Error> {
        let shown = path.display();
        let text = crate::io::input::read_text(path, "calibration")?;
        let spec: CalibrationSpec = crate::io::input::parse_toml(&text, &shown.to_string())?;
        let bad = |m: String| Err(Error::Input(format!("{shown}: {m}")));
        if spec.max_runs == 0 {
            return bad("max_runs = 0: allow at least one run".into());
        }
        if spec.target.is_empty() {
            return bad("[target] is empty: name at least one observable".into());
        }
        for (k, v) in &spec.target {
            if !OBSERVABLES.contains(&k.as_str()) {
                return bad(format!(
                    "target.{k}: unknown observable; use one of {}",
                    OBSERVABLES.join(", ")
                ));
            }
            if !(v.is_finite() && *v != 0.0) {
                return bad(format!("target.{k} = {v}: must be finite and non-zero"));
            }
        }
        if spec.bounds.is_empty() {
            return bad("[bounds] is empty: give epsilon, kappa or r_cut = [low, high]".into());
        }
        for (k, [lo, hi]) in &spec.bounds {
            if !["epsilon", "kappa", "r_cut"].contains(&k.as_str()) {
                return bad(format!(
                    "bounds.{k}: only epsilon, kappa and r_cut are fitted"
                ));
            }
            if !(lo.is_finite() && hi.is_finite() && *lo > 0.0 && lo < hi) {
                return bad(format!("bounds.{k} = [{lo}, {hi}]: need 0 < low < high"));
            }
        }
        let base = Scene::base_of(path, spec.base.as_deref())?;
        Ok((spec, base))
    }

    fn names(&self) -> Vec<String> {
        self.bounds.keys().cloned().collect()
    }

    /// Parameters at unit-cube coordinates `x`.
    fn params(&self, x: &[f64]) -> BTreeMap<String, f64> {
        self.names()
            .iter()
            .zip(x)
            .map(|(k, &u)| {
                let [lo, hi] = self.bounds[k];
                let v = if k == "r_cut" {
                    lo + u * (hi - lo)
                } else {
                    (lo.ln() + u * (hi.ln() - lo.ln())).exp()
                };
                (k.clone(), v)
            })
            .collect()
    }

    fn point(&self, p: &BTreeMap<String, f64>) -> Point {
        Point {
            t_over_d: self.reference.t_over_d,
            v0: self.reference.v0,
            v0_km_s: self.reference.v0_km_s,
            diameter: self.reference.diameter,
            epsilon: p.get("epsilon").copied(),
            kappa: p.get("kappa").copied(),
            r_cut: p.get("r_cut").copied(),
        }
    }

    fn misfit(&self, a: &Analysis) -> (BTreeMap<String, f64>, f64) {
        let mut obs = BTreeMap::new();
        let mut m = 0.0;
        for (k, t) in &self.target {
            let o = observable(a, k);
            m += if o.is_finite() {
                ((o - t) / t).powi(2)
            } else {
                1e6
            };
            obs.insert(k.clone(), o);
        }
        (obs, m)
    }
}

/// Run the calibration into `out`; evaluations in run order.
pub fn calibrate(
    spec: &CalibrationSpec,
    base: &Scene,
    out: &Path,
) -> Result<Vec<Evaluation>, Error> {
    let dir = out.join("points");
    std::fs::create_dir_all(&dir)
        .map_err(|e| Error::Input(format!("{}: cannot create it: {e}", dir.display())))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(spec.threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Run(format!("thread pool: {e}")))?;
    let d = spec.bounds.len();
    let mut evals: Vec<(Vec<f64>, Evaluation)> = Vec::new();
    let run_stage = |xs: Vec<Vec<f64>>, evals: &mut Vec<(Vec<f64>, Evaluation)>| {
        let budget = spec.max_runs.saturating_sub(evals.len());
        let xs: Vec<Vec<f64>> = xs
            .into_iter()
            .filter(|x| !evals.iter().any(|(y, _)| close(x, y)))
            .take(budget)
            .collect();
        let done: Vec<Result<(Vec<f64>, Evaluation), Error>> = pool.install(|| {
            xs.par_iter()
                .map(|x| {
                    let params = spec.params(x);
                    let name = params
                        .iter()
                        .map(|(k, v)| format!("{k}{v:.6}"))
                        .collect::<Vec<_>>()
                        .join("_");
                    let s = point_scene(base, &spec.point(&params), &name)?;
                    let o: Outcome = run_point(&spec.point(&params), &s, &dir.join(&name))?;
                    let (observed, misfit) = spec.misfit(&o.analysis);
                    Ok((
                        x.clone(),
                        Evaluation {
                            params,
                            observed,
                            misfit,
                            wall_seconds: o.wall_seconds,
                        },
                    ))
                })
                .collect()
        });
        for r in done {
            evals.push(r?);
        }
        Ok::<(), Error>(())
    };
    // Stage 1: centre and halfway to each face.
    let centre = vec![0.5; d];
    let mut stage = vec![centre.clone()];
    stage.extend(compass(&centre, 0.25));
    run_stage(stage, &mut evals)?;
    let mut step = 0.125;
    while evals.len() < spec.max_runs && step > 1e-3 {
        let best = best_of(&evals).0.clone();
        let before = evals.len();
        let best_misfit = best_of(&evals).1.misfit;
        run_stage(compass(&best, step), &mut evals)?;
        if evals.len() == before || best_of(&evals).1.misfit >= best_misfit {
            step *= 0.5;
        }
    }
    let list: Vec<Evaluation> = evals.into_iter().map(|(_, e)| e).collect();
    write_table(&out.join("calibration.csv"), spec, &list)?;
    Ok(list)
}

fn best_of(e: &[(Vec<f64>, Evaluation)]) -> &(Vec<f64>, Evaluation) {
    e.iter()
        .min_by(|a, b| a.1.misfit.total_cmp(&b.1.misfit))
        .expect("at least one evaluation")
}

/// The 2·d neighbours of `x` at distance `h` along each axis, kept inside the unit cube.
fn compass(x: &[f64], h: f64) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for k in 0..x.len() {
        for s in [-1.0, 1.0] {
            let mut y = x.to_vec();
            y[k] = (y[k] + s * h).clamp(0.0, 1.0);
            out.push(y);
        }
    }
    out
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
}

/// The best evaluation.
pub fn best(e: &[Evaluation]) -> &Evaluation {
    e.iter()
        .min_by(|a, b| a.misfit.total_cmp(&b.misfit))
        .expect("at least one evaluation")
}

fn write_table(path: &Path, spec: &CalibrationSpec, e: &[Evaluation]) -> Result<(), Error> {
    let names = spec.names();
    let targets: Vec<&String> = spec.target.keys().collect();
    let mut t = names.join(",");
    for k in &targets {
        t += &format!(",{k},{k}_target");
    }
    t += ",misfit,wall_seconds\n";
    for ev in e {
        let mut row: Vec<String> = names.iter().map(|k| format!("{}", ev.params[k])).collect();
        for k in &targets {
            row.push(format!("{}", ev.observed[*k]));
            row.push(format!("{}", spec.target[*k]));
        }
        row.push(format!("{}", ev.misfit));
        row.push(format!("{:.3}", ev.wall_seconds));
        t += &row.join(",");
        t.push('\n');
    }
    crate::io::atomic::write(path, t.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_cube_maps_log_for_stiffness_linear_for_r_cut() {
        let spec: CalibrationSpec = toml::from_str(
            "name='c'\nmax_runs=3\n[target]\nratio=1.0\n[bounds]\nkappa=[25.0,400.0]\nr_cut=[1.2,1.6]\n",
        )
        .unwrap();
        let p = spec.params(&[0.5, 0.5]);
        assert!((p["kappa"] - 100.0).abs() < 1e-9);
        assert!((p["r_cut"] - 1.4).abs() < 1e-12);
        assert_eq!(compass(&[0.5, 0.9], 0.25).len(), 4);
        assert_eq!(compass(&[0.5, 0.9], 0.25)[3], vec![0.5, 1.0]);
    }
}
