//! Which steps of a run write what: thermo rows, dump frames and checkpoints.
//!
//! From the scene's `[run]`, with `N` = the run's step count:
//!
//! - **thermo row** at step 0, every multiple of `thermo_every`, and step `N` (as
//!   LAMMPS's `thermo`, which also prints the first and last step);
//! - **dump frame** at every multiple of `dump_every`, step 0 included; none when
//!   `dump_every = 0` (as LAMMPS's `dump ... every`, which writes step 0 too);
//! - **checkpoint** at step 0 (a fresh run's first) and every multiple of
//!   `checkpoint_every` before step `N` (step `N` finishes the run instead); with
//!   `checkpoint_every = 0` only at step 0 — and, whatever the schedule, when the run is
//!   interrupted or stopped at `--stop-after`.

use crate::scene::Scene;

/// The output schedule of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Schedule {
    /// Steps the run takes, `N`.
    pub steps: u64,
    /// Steps between thermo rows, ≥ 1.
    pub thermo_every: u64,
    /// Steps between dump frames; `None` writes no dump.
    pub dump_every: Option<u64>,
    /// Steps between checkpoints; `None` checkpoints only at step 0.
    pub checkpoint_every: Option<u64>,
}

impl Schedule {
    /// The schedule of `scene` (a validated scene: `thermo_every ≥ 1`, `steps ≥ 1`).
    pub fn of(scene: &Scene) -> Schedule {
        let r = &scene.run;
        Schedule {
            steps: scene.steps(),
            thermo_every: r.thermo_every,
            dump_every: Some(r.dump_every).filter(|&n| n > 0),
            checkpoint_every: Some(r.checkpoint_every).filter(|&n| n > 0),
        }
    }

    /// Whether `step` writes a thermo row.
    pub fn thermo_at(&self, step: u64) -> bool {
        step == 0 || step.is_multiple_of(self.thermo_every) || step == self.steps
    }

    /// Whether `step` writes a dump frame.
    pub fn dump_at(&self, step: u64) -> bool {
        self.dump_every.is_some_and(|n| step.is_multiple_of(n))
    }

    /// Whether `step` writes a thermo row or a dump frame: the steps whose state is
    /// checked for a blow-up before anything is written.
    pub fn writes_at(&self, step: u64) -> bool {
        self.thermo_at(step) || self.dump_at(step)
    }

    /// Whether the run writes a checkpoint after `step` on schedule (an interrupt or
    /// `--stop-after` writes one at any step).
    pub fn checkpoint_at(&self, step: u64) -> bool {
        step == 0
            || (step < self.steps
                && self
                    .checkpoint_every
                    .is_some_and(|n| step.is_multiple_of(n)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(s: &Schedule, f: fn(&Schedule, u64) -> bool) -> Vec<u64> {
        (0..=s.steps).filter(|&k| f(s, k)).collect()
    }

    fn schedule(steps: u64, thermo: u64, dump: Option<u64>, ck: Option<u64>) -> Schedule {
        Schedule {
            steps,
            thermo_every: thermo,
            dump_every: dump,
            checkpoint_every: ck,
        }
    }

    #[test]
    fn thermo_rows_at_the_first_every_nth_and_last_step() {
        assert_eq!(
            at(&schedule(7, 3, None, None), Schedule::thermo_at),
            [0, 3, 6, 7]
        );
        assert_eq!(
            at(&schedule(6, 3, None, None), Schedule::thermo_at),
            [0, 3, 6]
        );
        assert_eq!(
            at(&schedule(3, 1, None, None), Schedule::thermo_at),
            [0, 1, 2, 3]
        );
        assert_eq!(at(&schedule(2, 5, None, None), Schedule::thermo_at), [0, 2]);
    }

    #[test]
    fn dump_frames_at_multiples_from_step_0_and_none_when_off() {
        assert_eq!(
            at(&schedule(7, 3, Some(2), None), Schedule::dump_at),
            [0, 2, 4, 6]
        );
        assert!(at(&schedule(7, 3, None, None), Schedule::dump_at).is_empty());
        assert_eq!(
            at(&schedule(7, 3, Some(2), None), Schedule::writes_at),
            [0, 2, 3, 4, 6, 7]
        );
    }

    #[test]
    fn checkpoints_at_step_0_and_multiples_before_the_last_step() {
        assert_eq!(
            at(&schedule(7, 3, None, Some(3)), Schedule::checkpoint_at),
            [0, 3, 6]
        );
        assert_eq!(
            at(&schedule(6, 3, None, Some(3)), Schedule::checkpoint_at),
            [0, 3]
        );
        assert_eq!(
            at(&schedule(7, 3, None, None), Schedule::checkpoint_at),
            [0]
        );
    }

    #[test]
    fn of_reads_the_scene_and_turns_zero_intervals_off() {
        let text = |run: &str| {
            format!(
                "name = \"t\"\n[run]\ndt = 0.01\n{run}\n[[body]]\nname = \"p\"\nshape = {{ kind = \"points\", positions = [[0.0, 0.0, 0.0]] }}\n"
            )
        };
        let s = Scene::from_toml(
            &text("end_time = 0.5\nthermo_every = 7\ndump_every = 5\ncheckpoint_every = 20"),
            "t",
        )
        .unwrap();
        assert_eq!(Schedule::of(&s), schedule(50, 7, Some(5), Some(20)));
        let s = Scene::from_toml(&text("steps = 9\ncheckpoint_every = 0"), "t").unwrap();
        assert_eq!(Schedule::of(&s), schedule(9, 100, None, None));
    }
}
