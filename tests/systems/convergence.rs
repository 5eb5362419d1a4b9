//! Convergence of the integrator on a smooth scene (no breaking): global position error
//! at a fixed horizon against a dt/16 reference, and the largest ledger error, over a
//! sweep of dt; least-squares order of each.

use hvi_dem::engine::{Engine, Setup};
use hvi_dem::ledger::Ledger;
use hvi_dem::scene::Scene;
use nalgebra::Vector3;

/// A warm 6×6×3 plate (κ = 100, T = 0.1) struck by a 3×3×3 block at 2 σ/τ; no breaking,
/// so every force is continuous and the motion smooth but for the r_eq kink.
pub const SCENE: &str = r#"
name = "convergence"
seed = 11
material = { kappa = 100.0 }
run = { dt = 0.01, steps = 100 }
[[body]]
name = "plate"
shape = { kind = "block", nx = 6, ny = 6, nz = 3 }
temperature = 0.1
[[body]]
name = "block"
shape = { kind = "block", nx = 3, ny = 3, nz = 3 }
center = [0.3, 0.2, 3.7]
velocity = [0.0, 0.0, -2.0]
temperature = 0.1
"#;

/// One row of the table.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    pub dt: f64,
    pub steps: u64,
    /// `max_i |x_i(T) − x_i^ref(T)|` (σ).
    pub position_error: f64,
    /// `max_t |E(t) − E(0)| / |E(0)|`.
    pub energy_error: f64,
}

/// Positions at `horizon` (τ) and the largest relative ledger error on the way.
fn integrate(scene: &Scene, dt: f64, horizon: f64) -> (Vec<Vector3<f64>>, f64, u64) {
    let sys = scene.build().expect("valid convergence scene");
    let steps = (horizon / dt).round() as u64;
    let setup = Setup {
        breaking: None,
        dt,
        ..scene.setup()
    };
    let (mut e, potential) = Engine::new(sys, &setup);
    let first = Ledger::of(&e, potential);
    let scale = first.scale(e.state().len(), scene.material.epsilon);
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        let potential = e.step(true).potential.unwrap();
        worst = worst.max(Ledger::of(&e, potential).relative_error(&first, scale));
    }
    (e.into_sys().pos, worst, steps)
}

/// The sweep `dt_max / 2^k`, k = 0..levels, against a reference at the smallest dt / 16.
pub fn sweep(dt_max: f64, levels: u32, horizon: f64) -> Vec<Row> {
    let scene = Scene::from_toml(SCENE, "convergence scene").expect("valid convergence scene");
    let smallest = dt_max / 2f64.powi(levels as i32 - 1);
    let (reference, _, _) = integrate(&scene, smallest / 16.0, horizon);
    (0..levels)
        .map(|k| {
            let dt = dt_max / 2f64.powi(k as i32);
            let (pos, energy_error, steps) = integrate(&scene, dt, horizon);
            let position_error = pos
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).norm())
                .fold(0.0, f64::max);
            Row {
                dt,
                steps,
                position_error,
                energy_error,
            }
        })
        .collect()
}

/// Least-squares slope of `log y` against `log x`.
pub fn order(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// One row of the breaking table.
#[derive(Debug, Clone, Copy)]
pub struct BreakRow {
    pub dt: f64,
    /// Ledger change at the horizon, `E(T) − E(0)` (ε).
    pub ledger_change: f64,
    /// The breaking defect summed over every break (ε), see `super::break_defect`.
    pub defect: f64,
    /// The defect the engine booked (ε), `Ledger::defect` at the horizon.
    pub booked_defect: f64,
    pub breaks: usize,
    /// `|E(0)|` (ε).
    pub e0: f64,
}

/// The ledger change of a breaking scene to `horizon` (τ) at each dt, and the part of it
/// the breaking defect predicts.
pub fn breaking_sweep(scene: &Scene, dts: &[f64], horizon: f64) -> Vec<BreakRow> {
    dts.iter()
        .map(|&dt| {
            let sys = scene.build().expect("valid breaking scene");
            let (mut e, potential) = Engine::new(
                sys,
                &Setup {
                    dt,
                    ..scene.setup()
                },
            );
            let first = Ledger::of(&e, potential);
            let mut defect = 0.0;
            let steps = (horizon / dt).round() as u64;
            let mut last = first;
            for _ in 1..=steps {
                let before = e.state().in_id_order(&e.state().pos);
                let k = e.state().broken.len();
                let potential = e.step(true).potential.unwrap();
                last = Ledger::of(&e, potential);
                defect += super::break_defect(&e, &before, k);
            }
            BreakRow {
                dt,
                ledger_change: last.total - first.total,
                defect,
                booked_defect: last.defect,
                breaks: e.state().broken.len(),
                e0: first.total.abs(),
            }
        })
        .collect()
}
