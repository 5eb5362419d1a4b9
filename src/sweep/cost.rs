//! What a grid of runs will cost before it starts: `particles × steps` summed over the
//! runs still to do, and the wall time that takes at a speed measured on this machine
//! (a few steps of one of the runs, on one thread).

use std::time::Instant;

use crate::engine::Engine;
use crate::error::Error;
use crate::scene::Scene;

/// Atom-steps above which a grid needs an explicit `--large`: 10¹⁰ is about 11 minutes
/// on one thread at 1.5·10⁷ atom-steps/s.
pub const LARGE_ATOM_STEPS: f64 = 1e10;

/// Estimated particles of `scene` (the shapes' estimates; a data file's atoms).
pub fn particles(scene: &Scene) -> Result<f64, Error> {
    (0..scene.bodies.len())
        .map(|k| scene.particle_count(k))
        .sum()
}

/// `particles × steps` of one run of `scene`.
pub fn atom_steps(scene: &Scene) -> Result<f64, Error> {
    Ok(particles(scene)? * scene.steps() as f64)
}

/// Atom-steps per second of `scene` on one thread, from its first `steps` steps (its
/// build not counted).
pub fn measure_speed(scene: &Scene, steps: u64) -> Result<f64, Error> {
    let sys = scene.build()?;
    let n = sys.len() as f64;
    let (mut engine, _) = Engine::new(sys, &scene.setup());
    let t0 = Instant::now();
    engine.advance(steps, false);
    Ok(n * steps as f64 / t0.elapsed().as_secs_f64().max(1e-9))
}

/// Refuse `atom_steps` above [`LARGE_ATOM_STEPS`] unless `large`.
pub fn check_budget(what: &str, atom_steps: f64, large: bool) -> Result<(), Error> {
    if atom_steps > LARGE_ATOM_STEPS && !large {
        return Err(Error::Input(format!(
            "{what}: {atom_steps:.2e} atom-steps to run, above the bound {LARGE_ATOM_STEPS:.0e}; pass --large to run it, or shrink the grid"
        )));
    }
    Ok(())
}

/// One line: runs, atom-steps and the estimated wall time at `speed` on `threads`.
pub fn describe(runs: usize, todo: usize, atom_steps: f64, speed: f64, threads: usize) -> String {
    let lanes = threads.min(todo).max(1);
    format!(
        "{runs} runs ({} done, {todo} to run): {atom_steps:.3e} atom-steps; measured {speed:.3e} atom-steps/s on one thread → about {:.0} s on {lanes} thread(s)",
        runs - todo,
        atom_steps / (speed * lanes as f64)
    )
}
