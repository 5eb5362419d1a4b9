//! A whole run: scene → build → steps → thermo, dumps and summary in an output folder.
//!
//! Output is written into `DIR.partial` and renamed to `DIR` only when the run finished,
//! so a folder named `DIR` always holds a complete run. On failure the partial folder is
//! removed and the error says why.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use crate::error::Error;
use crate::integrate::{Engine, StageTimes};
use crate::io::{dump, thermo};
use crate::ledger::Ledger;
use crate::scene::Scene;
use crate::stability::{effective_relative_speed, stability, Stability};

/// How a run is carried out, beyond the scene.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Replace an existing output folder.
    pub overwrite: bool,
    /// Run even when dt is above the hard stability bound.
    pub force_dt: bool,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
}

/// What a finished run reports, also written as `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub scene: String,
    pub complete: bool,
    pub particles: usize,
    pub bonds_initial: usize,
    pub bonds_final: usize,
    pub bonds_broken: usize,
    pub steps: u64,
    pub dt: f64,
    pub initial: Ledger,
    pub last: Ledger,
    /// Largest `|E − E₀| / |E₀|` over the thermo rows.
    pub max_relative_ledger_error: f64,
    pub stability: Stability,
    pub neighbor_builds: u64,
    /// Seconds per stage of the step, and writing output.
    pub stage_seconds: StageTimes,
    pub output_seconds: f64,
    pub wall_seconds: f64,
    pub atom_steps_per_second: f64,
    /// The reduced↔physical mapping, when the scene has `[units]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub units: Option<crate::units::Units>,
    /// Fragments and debris cloud at the last step, for impact scenes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub analysis: Option<crate::analysis::Analysis>,
}

/// Run `scene` to its end, writing into `out`. Every input problem is reported before
/// anything is written.
pub fn run(scene: &Scene, out: &Path, opts: &RunOptions) -> Result<Summary, Error> {
    let sys = scene.build()?;
    let stab = stability(
        &scene.material,
        effective_relative_speed(&scene.material, &sys),
    );
    let dt = scene.run.dt;
    if dt > stab.dt_hard && !opts.force_dt {
        return Err(Error::field(
            "run.dt",
            format!(
                "= {dt}: above the stability bound {:.3e} for relative speed {:.3} (ω_max = {:.1}); use dt ≤ {:.3e}, or --force-dt",
                stab.dt_hard,
                stab.v_rel,
                stab.omega_bond.max(stab.omega_contact),
                stab.dt_accurate
            ),
        ));
    }
    if dt > stab.dt_hard {
        eprintln!(
            "warning: run.dt = {dt} is above the stability bound {:.3e} (forced); expect a blow-up",
            stab.dt_hard
        );
    } else if dt > stab.dt_accurate {
        let dtw = dt * stab.omega_bond.max(stab.omega_contact);
        eprintln!(
            "warning: run.dt = {dt} is above the accuracy bound {:.3e}; expect ledger errors up to (dt·ω_max)²/4 = {:.1e} of the internal energy",
            stab.dt_accurate,
            0.25 * dtw * dtw
        );
    }
    let staging = prepare_output(out, opts.overwrite)?;
    let result = integrate(scene, sys, stab, &staging, opts);
    match result {
        Ok(summary) => {
            finish_output(&staging, out)?;
            Ok(summary)
        }
        Err(e) => {
            let _ = fs::remove_dir_all(&staging);
            Err(e)
        }
    }
}

/// Check the output folder can be written and create its staging folder `DIR.partial`.
fn prepare_output(out: &Path, overwrite: bool) -> Result<PathBuf, Error> {
    if out.exists() && !overwrite {
        return Err(Error::Input(format!(
            "--out {}: already exists; pass --force to replace it or choose another folder",
            out.display()
        )));
    }
    let staging = staging_path(out);
    if staging.exists() {
        fs::remove_dir_all(&staging).map_err(|e| {
            Error::Input(format!(
                "--out {}: cannot clear {}: {e}",
                out.display(),
                staging.display()
            ))
        })?;
    }
    fs::create_dir_all(&staging).map_err(|e| {
        Error::Input(format!(
            "--out {}: cannot create it: {e}; choose a writable folder",
            out.display()
        ))
    })?;
    Ok(staging)
}

fn staging_path(out: &Path) -> PathBuf {
    let mut name = out
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_else(|| "out".into());
    name.push(".partial");
    out.with_file_name(name)
}

/// Move the finished staging folder into place, replacing any old run.
fn finish_output(staging: &Path, out: &Path) -> Result<(), Error> {
    if out.exists() {
        fs::remove_dir_all(out).map_err(|e| Error::io(out, e))?;
    }
    fs::rename(staging, out).map_err(|e| Error::io(out, e))
}

fn create(dir: &Path, name: &str) -> Result<BufWriter<File>, Error> {
    let p = dir.join(name);
    File::create(&p)
        .map(|f| BufWriter::with_capacity(1 << 20, f))
        .map_err(|e| Error::io(&p, e))
}

fn integrate(
    scene: &Scene,
    sys: crate::system::System,
    stab: Stability,
    dir: &Path,
    opts: &RunOptions,
) -> Result<Summary, Error> {
    let r = &scene.run;
    let steps = scene.steps();
    let started = Instant::now();
    let mut engine = Engine::new(sys, &scene.material, scene.breaking(), r.dt, r.skin);
    let bonds_initial = engine.sys.bonds.len();
    fs::write(dir.join("scene.toml"), scene.to_toml())
        .map_err(|e| Error::io(&dir.join("scene.toml"), e))?;
    let mut thermo_out = create(dir, "thermo.tsv")?;
    let mut dump_out = if r.dump_every > 0 {
        Some(create(dir, "dump.lammpstrj")?)
    } else {
        None
    };
    let io_err = |name: &str| {
        let p = dir.join(name);
        move |e: std::io::Error| Error::io(&p, e)
    };
    let first = Ledger::of(&engine);
    thermo::write_header(&mut thermo_out).map_err(io_err("thermo.tsv"))?;
    thermo::write_row(&mut thermo_out, &first, &first).map_err(io_err("thermo.tsv"))?;
    if let Some(d) = dump_out.as_mut() {
        dump::write_frame(d, 0, &engine.sys).map_err(io_err("dump.lammpstrj"))?;
    }
    let bar = progress_bar(steps, opts.progress);
    let mut last = first;
    let mut max_err: f64 = 0.0;
    let tolerance = 0.05;
    let mut output_seconds = 0.0;
    for step in 1..=steps {
        let tally = step % r.thermo_every == 0 || step == steps;
        let dump_now = r.dump_every > 0 && step % r.dump_every == 0;
        // Every step that writes output is checked first, so no output holds a non-finite
        // value or a state past a ledger jump (NaN propagates, so a blow-up between
        // outputs is caught at the next one).
        let check = tally || dump_now;
        engine.step(check);
        let output_clock = Instant::now();
        if check {
            if let Some((i, what)) = engine.first_non_finite() {
                return Err(blow_up(
                    step,
                    i + 1,
                    &format!("non-finite {what}"),
                    &stab,
                    r.dt,
                ));
            }
            let now = Ledger::of(&engine);
            let err = now.relative_error(&first);
            if !err.is_finite() || err > tolerance {
                let i = engine
                    .sys
                    .force
                    .iter()
                    .enumerate()
                    .max_by(|a, b| a.1.norm_squared().total_cmp(&b.1.norm_squared()))
                    .map_or(0, |(i, _)| i);
                return Err(blow_up(
                    step,
                    i + 1,
                    &format!(
                        "ledger error {err:.3e} above {tolerance} (largest force on this particle)"
                    ),
                    &stab,
                    r.dt,
                ));
            }
            if tally {
                last = now;
                max_err = max_err.max(err);
                thermo::write_row(&mut thermo_out, &last, &first).map_err(io_err("thermo.tsv"))?;
                bar.set_message(format!(
                    "ledger ΔE/E {err:.2e}  bonds broken {}",
                    last.breaks
                ));
            }
        }
        if let Some(d) = dump_out.as_mut().filter(|_| dump_now) {
            dump::write_frame(d, step, &engine.sys).map_err(io_err("dump.lammpstrj"))?;
        }
        if step % 64 == 0 {
            bar.set_position(step);
        }
        output_seconds += output_clock.elapsed().as_secs_f64();
    }
    bar.finish_and_clear();
    thermo_out.flush().map_err(io_err("thermo.tsv"))?;
    if let Some(mut d) = dump_out {
        d.flush().map_err(io_err("dump.lammpstrj"))?;
    }
    let wall = started.elapsed().as_secs_f64();
    crate::analysis::write_final(dir, &engine.sys, steps)?;
    let analysis = match crate::analysis::Impact::of(scene) {
        Ok(_) => {
            let snap = crate::analysis::snapshot_of(&engine.sys, steps);
            let a = crate::analysis::analyze(scene, &snap, steps as f64 * r.dt)?;
            a.write(dir, &snap)?;
            Some(a)
        }
        Err(_) => None,
    };
    let summary = Summary {
        scene: scene.name.clone(),
        complete: true,
        particles: engine.sys.len(),
        bonds_initial,
        bonds_final: engine.sys.bonds.len(),
        bonds_broken: engine.sys.broken.len(),
        steps,
        dt: r.dt,
        initial: first,
        last,
        max_relative_ledger_error: max_err,
        stability: stab,
        neighbor_builds: engine.nl.builds,
        stage_seconds: engine.times,
        output_seconds,
        wall_seconds: wall,
        atom_steps_per_second: engine.sys.len() as f64 * steps as f64 / wall.max(1e-9),
        units: scene.units()?,
        analysis,
    };
    let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
    fs::write(dir.join("summary.json"), json + "\n")
        .map_err(|e| Error::io(&dir.join("summary.json"), e))?;
    Ok(summary)
}

fn blow_up(step: u64, id: usize, cause: &str, stab: &Stability, dt: f64) -> Error {
    Error::Run(format!(
        "blow-up at step {step}, particle {id}: {cause}; dt = {dt} — suggested dt ≤ {:.3e}",
        stab.dt_accurate.min(dt / 4.0)
    ))
}

fn progress_bar(steps: u64, show: bool) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(steps);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} steps  {per_sec}  ETA {eta}  {msg}")
            .expect("valid progress template"),
    );
    bar
}
