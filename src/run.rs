//! A whole run: scene → build → steps → thermo, dumps and summary in an output folder.
//!
//! Output is written into `DIR.partial` and renamed to `DIR` only when the run finished,
//! so a folder named `DIR` always holds a complete run. Every whole file (scene,
//! summary, checkpoint) is written to a temporary name and renamed into place; the thermo
//! table and dump are appended, and each checkpoint records their length at its step.
//!
//! A run that stops early keeps `DIR.partial`: when interrupted (SIGINT/SIGTERM, or at
//! `--stop-after`) it writes a checkpoint and a summary with `"complete": false`; when a
//! write fails (disk full, read-only folder) it keeps its last good checkpoint.
//! [`resume`] continues from the newest readable checkpoint, cutting thermo and dump
//! back to it. A blow-up removes the partial folder: the run is not worth continuing.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Vector3;
use serde::Serialize;

use crate::checkpoint::{self, Checkpoint};
use crate::engine::{Engine, Resume, StageTimes};
use crate::error::Error;
use crate::forces::Potential;
use crate::io::atomic::{self, Stream};
use crate::io::{dump, thermo};
use crate::ledger::Ledger;
use crate::scene::Scene;
use crate::schedule::Schedule;
use crate::stability::{scene_stability, DtVerdict, Stability};
use crate::system::System;

/// How a run is carried out, beyond the scene.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Replace an existing output folder.
    pub overwrite: bool,
    /// Run even when dt is above the hard stability bound.
    pub force_dt: bool,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
    /// When set (by a SIGINT/SIGTERM handler), the run stops after the current step with
    /// a checkpoint and an incomplete summary, and returns an error saying so.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Stop after this step with a checkpoint and an incomplete summary, to split a long
    /// job into legs; `resume` continues it.
    pub stop_after: Option<u64>,
}

/// What a run reports, also written as `summary.json` (`complete` false when it stopped
/// early).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub scene: String,
    pub complete: bool,
    pub particles: usize,
    pub bonds_initial: usize,
    pub bonds_final: usize,
    pub bonds_broken: usize,
    pub steps: u64,
    /// Steps taken: `steps` when complete.
    pub steps_done: u64,
    pub dt: f64,
    pub initial: Ledger,
    pub last: Ledger,
    /// Largest `|E − E₀| / S` over the thermo rows, `S = ledger_scale`.
    pub max_relative_ledger_error: f64,
    /// The energy the ledger error is measured against, [`Ledger::scale`]:
    /// `max(|E₀|, N·ε·2⁻²⁶)`, |E₀| unless E₀ is rounding (a scene at rest) (ε).
    pub ledger_scale: f64,
    pub stability: Stability,
    pub neighbor_builds: u64,
    /// Seconds per stage of the step, and writing output (of the last leg, when the run
    /// was resumed; `wall_seconds` counts every leg). The stage list carries no timers:
    /// `null` with `kernel = "stages"`.
    pub stage_seconds: Option<StageTimes>,
    pub output_seconds: f64,
    /// Seconds in the step loop of the last leg: the steps and the output written between
    /// them, not the setup before or the analysis after (what LAMMPS reports as "Loop
    /// time").
    pub loop_seconds: f64,
    pub wall_seconds: f64,
    pub atom_steps_per_second: f64,
    /// The reduced↔physical mapping, when the scene has `[units]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub units: Option<crate::units::Units>,
    /// Fragments and debris cloud at the last step, for impact scenes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub analysis: Option<crate::analysis::Analysis>,
}

/// What a summary reports of the engine, taken before it gives up its state.
struct Counts {
    particles: usize,
    bonds: usize,
    broken: usize,
    steps: u64,
    builds: u64,
    times: Option<StageTimes>,
}

impl Counts {
    fn of(engine: &Engine) -> Counts {
        let s = engine.state();
        Counts {
            particles: s.len(),
            bonds: s.bonds.len(),
            broken: s.broken.len(),
            steps: engine.steps_taken(),
            builds: engine.neighbors().builds,
            times: engine.times(),
        }
    }
}

/// Run `scene` to its end, writing into `out`. Every input problem is reported before
/// anything is written.
pub fn run(scene: &Scene, out: &Path, opts: &RunOptions) -> Result<Summary, Error> {
    stops_later(opts.stop_after, 0)?;
    let sys = scene.build()?;
    let stab = scene_stability(&scene.material, &sys);
    let dt = scene.run.dt;
    match stab.verdict(dt) {
        DtVerdict::Unstable if !opts.force_dt => {
            return Err(Error::field(
                "run.dt",
                format!(
                    "= {dt}: above the stability bound {:.3e} for relative speed {:.3} (ω_max = {:.1}, the {} mode); use dt ≤ {:.3e}, or --force-dt",
                    stab.dt_hard,
                    stab.v_rel,
                    stab.omega_max(),
                    stab.limit(),
                    stab.dt_accurate
                ),
            ));
        }
        DtVerdict::Unstable => eprintln!(
            "warning: run.dt = {dt} is above the stability bound {:.3e} (forced); expect a blow-up",
            stab.dt_hard
        ),
        DtVerdict::Inaccurate => {
            let dtw = dt * stab.omega_max();
            eprintln!(
                "warning: run.dt = {dt} is above the accuracy bound {:.3e}; expect ledger errors of order (dt·ω_max)²/4 = {:.1e} of the internal energy (a blow-up above {})",
                stab.dt_accurate,
                0.25 * dtw * dtw,
                (stab.ledger_tolerance(dt) * 1e3).round() / 1e3
            );
        }
        DtVerdict::Accurate => {}
    }
    let staging = prepare_output(out, opts.overwrite)?;
    let started = Instant::now();
    let job = Job {
        scene,
        schedule: Schedule::of(scene),
        stab,
        staging: staging.clone(),
        out: out.to_path_buf(),
        opts,
    };
    let (engine, potential) = Engine::new(sys, &scene.setup());
    let first = Ledger::of(&engine, potential);
    let scale = first.scale(engine.state().len(), scene.material.epsilon);
    let mut files = Files {
        thermo: Stream::create(&staging.join("thermo.tsv"))?,
        dump: match job.schedule.dump_every {
            None => None,
            Some(_) => Some(Stream::create(&staging.join("dump.lammpstrj"))?),
        },
    };
    atomic::write(&staging.join("scene.toml"), scene.to_toml().as_bytes())?;
    files.thermo.put(|w| {
        thermo::write_header(w)?;
        thermo::write_row(w, &first, &first, scale)
    })?;
    if let Some(d) = files.dump.as_mut().filter(|_| job.schedule.dump_at(0)) {
        d.put(|w| dump::write_frame(w, 0, engine.state()))?;
    }
    let progress = Progress {
        bonds_initial: engine.state().bonds.len(),
        first,
        scale,
        last: first,
        max_err: 0.0,
        wall_before: 0.0,
        checkpoint: None,
        output_seconds: 0.0,
        loop_seconds: 0.0,
    };
    job.drive(engine, progress, files, started)
}

/// Continue the interrupted run in `dir` (the run folder `DIR` or its `DIR.partial`)
/// from its newest readable checkpoint, to the end of its scene, bit for bit as if it had
/// never stopped. A newer checkpoint that is damaged is set aside as `*.refused`.
pub fn resume(dir: &Path, opts: &RunOptions) -> Result<Summary, Error> {
    let started = Instant::now();
    let (staging, out) = locate(dir)?;
    let (path, mut ck) = checkpoint::latest(&staging)?;
    stops_later(opts.stop_after, ck.step)?;
    tidy(&staging, &path)?;
    let shown = path.display().to_string();
    let scene = Scene::from_toml(&ck.scene, &shown)?;
    let (engine, stab) = restore(&scene, &mut ck, &shown)?;
    let schedule = Schedule::of(&scene);
    let files = Files {
        thermo: Stream::resume(&staging.join("thermo.tsv"), ck.thermo_len)?,
        dump: match schedule.dump_every {
            None => None,
            Some(_) => Some(Stream::resume(
                &staging.join("dump.lammpstrj"),
                ck.dump_len,
            )?),
        },
    };
    let progress = Progress {
        bonds_initial: ck.bonds_initial as usize,
        first: ck.first,
        scale: ck.first.scale(engine.state().len(), scene.material.epsilon),
        last: ck.last,
        max_err: ck.max_err,
        wall_before: ck.wall_seconds,
        checkpoint: Some(ck.step),
        output_seconds: 0.0,
        loop_seconds: 0.0,
    };
    let job = Job {
        scene: &scene,
        schedule,
        stab,
        staging,
        out,
        opts,
    };
    job.drive(engine, progress, files, started)
}

/// Refuse a `--stop-after` at or before `now`, the step the run starts from: no step
/// after it would ever match, and the run would go on to the end unasked.
fn stops_later(stop_after: Option<u64>, now: u64) -> Result<(), Error> {
    match stop_after {
        Some(n) if n <= now => Err(Error::Input(format!(
            "--stop-after {n}: the run starts from step {now}; give a later step"
        ))),
        _ => Ok(()),
    }
}

/// Before resuming from checkpoint `path` of `staging`: remove the temporaries a killed
/// run left half-written, and set every newer (unreadable) checkpoint aside as
/// `*.refused`.
fn tidy(staging: &Path, path: &Path) -> Result<(), Error> {
    for d in [staging.to_path_buf(), checkpoint::folder(staging)] {
        for e in fs::read_dir(&d).into_iter().flatten().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.ends_with(".tmp") && e.path().is_file() {
                let _ = fs::remove_file(e.path());
            }
        }
    }
    for newer in checkpoint::list(staging)
        .into_iter()
        .filter(|p| p.as_path() > path)
    {
        let mut refused = newer.clone().into_os_string();
        refused.push(".refused");
        fs::rename(&newer, &refused).map_err(|e| Error::io(&newer, e))?;
    }
    Ok(())
}

/// The engine of `scene` continued from `ck` (named `shown` in errors), and its stability
/// numbers. Refused when the checkpoint does not fit the scene, or when the forces
/// recomputed at its positions differ in any bit from the saved ones (the run could not
/// continue bit-identically).
fn restore(scene: &Scene, ck: &mut Checkpoint, shown: &str) -> Result<(Engine, Stability), Error> {
    let mut sys = scene.build()?;
    let stab = scene_stability(&scene.material, &sys);
    if sys.len() != ck.pos.len() || ck.step > scene.steps() {
        return Err(Error::Input(format!(
            "{shown}: holds {} particles at step {}, but its scene builds {} particles and runs {} steps; the checkpoint does not belong to this scene",
            ck.pos.len(),
            ck.step,
            sys.len(),
            scene.steps()
        )));
    }
    // The state moves out of the checkpoint: no second copy of it.
    sys.pos = std::mem::take(&mut ck.pos).into_owned();
    sys.vel = std::mem::take(&mut ck.vel).into_owned();
    sys.bonds = std::mem::take(&mut ck.bonds).into_owned();
    sys.broken = std::mem::take(&mut ck.broken).into_owned();
    let (engine, _) = Engine::resume(
        sys,
        &scene.setup(),
        Resume {
            step: ck.step,
            at_build: &ck.at_build,
            builds: ck.builds,
        },
    );
    let same = |a: &Vector3<f64>, b: &Vector3<f64>| {
        a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    };
    let s = engine.state();
    if let Some(id) = (0..s.len())
        .map(|k| (s.id[k], &s.force[k]))
        .find(|&(id, f)| !same(f, &ck.force[id as usize - 1]))
        .map(|(id, _)| id)
    {
        return Err(Error::Run(format!(
            "{shown}: the force on particle {id} recomputed at step {} differs from the saved one; this build cannot continue the run bit-identically",
            ck.step
        )));
    }
    Ok((engine, stab))
}

/// The staging folder and final folder of the run that `dir` names: `DIR.partial` and
/// `DIR`, given either.
fn locate(dir: &Path) -> Result<(PathBuf, PathBuf), Error> {
    let out = run_folder(dir);
    let staging = staging_path(&out);
    if !staging.is_dir() {
        return Err(Error::Input(if out.is_dir() {
            format!(
                "{}: the run there is finished (there is no {}); nothing to resume",
                out.display(),
                staging.display()
            )
        } else {
            format!(
                "{}: no such run folder (neither it nor {} exists)",
                dir.display(),
                staging.display()
            )
        }));
    }
    if out.exists() {
        return Err(Error::Input(format!(
            "{}: exists beside the unfinished {}; move it away to resume into that name",
            out.display(),
            staging.display()
        )));
    }
    Ok((staging, out))
}

/// The folder a run named by `dir` (`DIR` or `DIR.partial`) has when finished: `DIR`.
pub fn run_folder(dir: &Path) -> PathBuf {
    let name = dir.file_name().and_then(|n| n.to_str()).unwrap_or("");
    match name.strip_suffix(".partial") {
        Some(base) if !base.is_empty() => dir.with_file_name(base),
        _ => dir.to_path_buf(),
    }
}

/// One run being carried out: what it runs and where it writes.
struct Job<'a> {
    scene: &'a Scene,
    /// Which steps write thermo rows, dump frames and checkpoints.
    schedule: Schedule,
    stab: Stability,
    /// `DIR.partial`, where everything is written until the run is complete.
    staging: PathBuf,
    /// `DIR`, the name the finished run takes.
    out: PathBuf,
    opts: &'a RunOptions,
}

/// The running tallies a checkpoint must carry.
struct Progress {
    bonds_initial: usize,
    first: Ledger,
    /// The energy the ledger error is measured against: `first.scale(N, ε)`.
    scale: f64,
    last: Ledger,
    max_err: f64,
    /// Wall seconds of earlier legs of the run.
    wall_before: f64,
    /// Step of the newest checkpoint written or resumed from.
    checkpoint: Option<u64>,
    /// Seconds spent writing output in this leg.
    output_seconds: f64,
    /// Seconds spent in the step loop in this leg.
    loop_seconds: f64,
}

/// The streamed outputs.
struct Files {
    thermo: Stream,
    dump: Option<Stream>,
}

impl Job<'_> {
    /// Step `engine` to the end of the scene, writing thermo rows, dump frames and
    /// checkpoints on the schedule; stop early, with a checkpoint and an incomplete
    /// summary, when interrupted or at `opts.stop_after`.
    fn drive(
        &self,
        mut engine: Engine,
        mut p: Progress,
        mut files: Files,
        started: Instant,
    ) -> Result<Summary, Error> {
        let steps = self.schedule.steps;
        if p.checkpoint.is_none() && self.schedule.checkpoint_at(engine.steps_taken()) {
            self.checkpoint(&engine, &mut p, &mut files, started)
                .map_err(|e| self.kept(e, &p, engine.steps_taken()))?;
        }
        let bar = progress_bar(steps, self.opts.progress);
        bar.set_position(engine.steps_taken());
        // Steps between polls for an interrupt (and progress updates).
        let poll = 16;
        let loop_clock = Instant::now();
        while engine.steps_taken() < steps {
            // The engine advances to the next step that writes, checkpoints, may stop or
            // polls for an interrupt; the state is read only there. Every step that writes
            // output is checked first, so no output holds a non-finite value or a state
            // past a ledger jump (NaN propagates, so a blow-up between outputs is caught at
            // the next one).
            let step = self.next_stop(engine.steps_taken(), poll);
            let check = self.schedule.writes_at(step);
            let done = engine.advance(step - engine.steps_taken(), check);
            let output_clock = Instant::now();
            if let Some(potential) = done.potential {
                let sound = self.sound(&engine, potential, &p.first, p.scale, step)?;
                self.write_step(&engine, &mut p, &mut files, &bar, step, sound)?;
            }
            if step.is_multiple_of(poll) {
                bar.set_position(step);
            }
            p.output_seconds += output_clock.elapsed().as_secs_f64();
            p.loop_seconds = loop_clock.elapsed().as_secs_f64();
            if step == steps {
                break;
            }
            if let Some(summary) =
                self.checkpoint_or_stop(&engine, &mut p, &mut files, &bar, started)?
            {
                return Ok(summary);
            }
        }
        bar.finish_and_clear();
        self.finish(engine, &p, &mut files, started)
    }

    /// The first step after `now` at which the run reads its state: it writes output, it
    /// checkpoints, it may stop (`--stop-after`, the end), or it is a multiple of `poll`,
    /// where an interrupt is noticed and the progress shown.
    fn next_stop(&self, now: u64, poll: u64) -> u64 {
        let stops_at = |k: u64| {
            k.is_multiple_of(poll)
                || k == self.schedule.steps
                || self.schedule.writes_at(k)
                || self.schedule.checkpoint_at(k)
                || self.opts.stop_after == Some(k)
        };
        (now + 1..)
            .find(|&k| stops_at(k))
            .expect("a multiple of poll always comes")
    }

    /// The blow-up check of a step that writes output: a non-finite position, velocity
    /// or force, or a ledger error `|E − E₀| / S` (S = `scale`, [`Ledger::scale`]: |E₀|
    /// unless E₀ is rounding) above [`Stability::ledger_tolerance`] — ten times Verlet's
    /// bounded error at this dt, within 0.05..100, and 0.05 above the hard bound — ends
    /// the run (and removes its staging folder). Returns the ledger now and its error.
    fn sound(
        &self,
        engine: &Engine,
        potential: Potential,
        first: &Ledger,
        scale: f64,
        step: u64,
    ) -> Result<(Ledger, f64), Error> {
        let (stab, dt) = (&self.stab, self.scene.run.dt);
        let tolerance = stab.ledger_tolerance(dt);
        if let Some((id, what)) = engine.first_non_finite() {
            return Err(self.failed(blow_up(step, id, &format!("non-finite {what}"), stab, dt)));
        }
        let now = Ledger::of(engine, potential);
        let err = now.relative_error(first, scale);
        if !err.is_finite() || err > tolerance {
            let s = engine.state();
            let id =
                s.id.iter()
                    .zip(&s.force)
                    .max_by(|a, b| {
                        (a.1.norm_squared().total_cmp(&b.1.norm_squared())).then(b.0.cmp(a.0))
                    })
                    .map_or(0, |(&id, _)| id);
            return Err(self.failed(blow_up(
                step,
                id,
                &format!(
                    "ledger error {err:.3e} above {} (largest force on this particle)",
                    (tolerance * 1e3).round() / 1e3
                ),
                stab,
                dt,
            )));
        }
        Ok((now, err))
    }

    /// The output of a checked `step`: its thermo row (and the tallies and progress
    /// message that go with it), then its dump frame, each when the schedule has one.
    fn write_step(
        &self,
        engine: &Engine,
        p: &mut Progress,
        files: &mut Files,
        bar: &ProgressBar,
        step: u64,
        (now, err): (Ledger, f64),
    ) -> Result<(), Error> {
        if self.schedule.thermo_at(step) {
            p.last = now;
            p.max_err = p.max_err.max(err);
            let (first, scale) = (p.first, p.scale);
            files
                .thermo
                .put(|w| thermo::write_row(w, &now, &first, scale))
                .map_err(|e| self.kept(e, p, step))?;
            bar.set_message(format!(
                "ledger ΔE/E {err:.2e}  bonds broken {}",
                now.breaks
            ));
        }
        if let Some(d) = files.dump.as_mut().filter(|_| self.schedule.dump_at(step)) {
            d.put(|w| dump::write_frame(w, step, engine.state()))
                .map_err(|e| self.kept(e, p, step))?;
        }
        Ok(())
    }

    /// After a step before the last: a checkpoint when the schedule has one, or when the
    /// run is interrupted or reaches `opts.stop_after`; those two also stop it, with an
    /// incomplete summary. Returns that summary at `--stop-after`, an error saying how to
    /// continue when interrupted, and `None` to go on.
    fn checkpoint_or_stop(
        &self,
        engine: &Engine,
        p: &mut Progress,
        files: &mut Files,
        bar: &ProgressBar,
        started: Instant,
    ) -> Result<Option<Summary>, Error> {
        let step = engine.steps_taken();
        let signalled = self
            .opts
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed));
        let stop = signalled || self.opts.stop_after == Some(step);
        if stop || self.schedule.checkpoint_at(step) {
            self.checkpoint(engine, p, files, started)
                .map_err(|e| self.kept(e, p, step))?;
        }
        if !stop {
            return Ok(None);
        }
        bar.finish_and_clear();
        let summary = self
            .summary(&Counts::of(engine), p, started, None)
            .map_err(|e| self.kept(e, p, step))?;
        self.write_summary(&summary)
            .map_err(|e| self.kept(e, p, step))?;
        if signalled {
            return Err(Error::Run(format!(
                "interrupted at step {step} of {}: checkpoint written in {}; continue with `hvi-dem resume {}`",
                self.schedule.steps,
                self.staging.display(),
                self.out.display()
            )));
        }
        Ok(Some(summary))
    }

    /// The end of a complete run: sync the streams, write the final state, analysis and
    /// summary, drop the checkpoints and rename `DIR.partial` to `DIR`.
    fn finish(
        &self,
        engine: Engine,
        p: &Progress,
        files: &mut Files,
        started: Instant,
    ) -> Result<Summary, Error> {
        let step = engine.steps_taken();
        let kept = |e: Error| self.kept(e, p, step);
        files.thermo.sync().map_err(kept)?;
        if let Some(d) = files.dump.as_mut() {
            d.sync().map_err(kept)?;
        }
        // The engine gives up its state, in id order, before the analysis allocates.
        let counts = Counts::of(&engine);
        let sys = engine.into_sys();
        let analysis = self.analyze(&sys, step).map_err(kept)?;
        let summary = self.summary(&counts, p, started, analysis).map_err(kept)?;
        self.write_summary(&summary).map_err(kept)?;
        let ckdir = checkpoint::folder(&self.staging);
        fs::remove_dir_all(&ckdir).map_err(|e| kept(Error::io(&ckdir, e)))?;
        finish_output(&self.staging, &self.out)?;
        Ok(summary)
    }

    /// Sync the streams and save a checkpoint of the state now.
    fn checkpoint(
        &self,
        engine: &Engine,
        p: &mut Progress,
        files: &mut Files,
        started: Instant,
    ) -> Result<(), Error> {
        let thermo_len = files.thermo.sync()?;
        let dump_len = match files.dump.as_mut() {
            Some(d) => d.sync()?,
            None => 0,
        };
        let s = engine.state();
        let ck = Checkpoint {
            scene: self.scene.to_toml(),
            id: (&s.id[..]).into(),
            step: engine.steps_taken(),
            bonds_initial: p.bonds_initial as u64,
            builds: engine.neighbors().builds,
            max_err: p.max_err,
            wall_seconds: p.wall_before + started.elapsed().as_secs_f64(),
            thermo_len,
            dump_len,
            first: p.first,
            last: p.last,
            pos: (&s.pos[..]).into(),
            vel: (&s.vel[..]).into(),
            force: (&s.force[..]).into(),
            at_build: engine.neighbors().positions_at_build().into(),
            bonds: (&s.bonds[..]).into(),
            broken: (&s.broken[..]).into(),
        };
        checkpoint::save(&self.staging, &ck, 2)?;
        p.checkpoint = Some(engine.steps_taken());
        Ok(())
    }

    /// The final state's files and, for impact scenes, the fragment and debris analysis.
    fn analyze(&self, sys: &System, step: u64) -> Result<Option<crate::analysis::Analysis>, Error> {
        let dir = &self.staging;
        crate::analysis::write_final(dir, sys, step)?;
        match crate::analysis::Impact::of(self.scene) {
            Ok(_) => {
                let snap = crate::analysis::snapshot_of(sys, step);
                let a =
                    crate::analysis::analyze(self.scene, &snap, step as f64 * self.scene.run.dt)?;
                a.write(dir, &snap)?;
                Ok(Some(a))
            }
            Err(_) => Ok(None),
        }
    }

    /// The summary now: complete when the run has reached its last step.
    fn summary(
        &self,
        c: &Counts,
        p: &Progress,
        started: Instant,
        analysis: Option<crate::analysis::Analysis>,
    ) -> Result<Summary, Error> {
        let wall = p.wall_before + started.elapsed().as_secs_f64();
        Ok(Summary {
            scene: self.scene.name.clone(),
            complete: c.steps == self.scene.steps(),
            particles: c.particles,
            bonds_initial: p.bonds_initial,
            bonds_final: c.bonds,
            bonds_broken: c.broken,
            steps: self.scene.steps(),
            steps_done: c.steps,
            dt: self.scene.run.dt,
            initial: p.first,
            last: p.last,
            max_relative_ledger_error: p.max_err,
            ledger_scale: p.scale,
            stability: self.stab,
            neighbor_builds: c.builds,
            stage_seconds: c.times,
            output_seconds: p.output_seconds,
            loop_seconds: p.loop_seconds,
            wall_seconds: wall,
            atom_steps_per_second: c.particles as f64 * c.steps as f64 / wall.max(1e-9),
            units: self.scene.units()?,
            analysis,
        })
    }

    fn write_summary(&self, summary: &Summary) -> Result<(), Error> {
        let json = serde_json::to_string_pretty(summary).expect("summary serialises");
        atomic::write(&self.staging.join("summary.json"), (json + "\n").as_bytes())
    }

    /// A write failure at `step`: the run stops, its folder stays `DIR.partial` with the
    /// last good checkpoint.
    fn kept(&self, e: Error, p: &Progress, step: u64) -> Error {
        let (staging, out) = (self.staging.display(), self.out.display());
        Error::Run(match p.checkpoint {
            Some(k) => format!(
                "{e} — the run stopped at step {step}; its last checkpoint (step {k}) is kept in {staging}: fix the cause, then `hvi-dem resume {out}`"
            ),
            None => format!(
                "{e} — the run stopped at step {step} before its first checkpoint: fix the cause, then run again with --force"
            ),
        })
    }

    /// A blow-up: nothing worth resuming, so the staging folder goes.
    fn failed(&self, e: Error) -> Error {
        let _ = fs::remove_dir_all(&self.staging);
        e
    }
}

/// Check the output folder can be written and create its staging folder `DIR.partial`.
fn prepare_output(out: &Path, overwrite: bool) -> Result<PathBuf, Error> {
    let named = out
        .file_name()
        .is_some_and(|n| n != "." && n != ".." && !n.is_empty());
    if !named {
        return Err(Error::Input(format!(
            "--out {}: name a folder of its own (not '.', '..' or '/')",
            out.display()
        )));
    }
    // --force replaces only what a run wrote: a folder holding scene.toml, or nothing.
    for dir in [out.to_path_buf(), staging_path(out)] {
        if overwrite && dir.exists() && !is_run_folder(&dir) {
            return Err(Error::Input(format!(
                "--out {}: {} is not a run folder (it has files but no scene.toml); --force will not replace it",
                out.display(),
                dir.display()
            )));
        }
    }
    if out.exists() && !overwrite {
        return Err(Error::Input(format!(
            "--out {}: already exists; pass --force to replace it or choose another folder",
            out.display()
        )));
    }
    let staging = staging_path(out);
    if staging.exists() && !overwrite {
        return Err(Error::Input(format!(
            "--out {}: {} holds an unfinished run; continue it with `hvi-dem resume {}`, or pass --force to start over",
            out.display(),
            staging.display(),
            out.display()
        )));
    }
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

/// A folder `run` wrote (it holds `scene.toml`), or an empty one.
fn is_run_folder(dir: &Path) -> bool {
    dir.join("scene.toml").is_file() || fs::read_dir(dir).is_ok_and(|mut d| d.next().is_none())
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

fn blow_up(step: u64, id: u32, cause: &str, stab: &Stability, dt: f64) -> Error {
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
