//! Property tests over random small systems: the energy ledger, linear momentum and time
//! reversibility of the integrator.
//!
//! A system is one or two pieces — lattice blocks of 1 to 6 sites a side, or two
//! particles 0.9–1.45σ apart, bonded or not — the second closing on the first at up to
//! 50 σ/τ, with κ in [1, 1e4], r_cut in (r_eq, 2σ], temperature in [0, 1] and either break
//! rule. dt is a random fraction (0.1–1) of the accuracy bound `0.3/ω_max` of
//! `hvi_dem::stability`, with ω_max from the effective relative speed.
//!
//! The bounds, and the code that measures a run against them, are in
//! tests/systems/ledger.rs. Case counts (`CASES_*` below) keep this file to a few seconds.

mod systems;

use hvi_dem::model::BreakRule;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use systems::ledger::{measure, reversal_error};
use systems::{Case, Piece};

fn piece() -> impl Strategy<Value = Piece> {
    prop_oneof![
        (1u32..=6, 1u32..=6, 1u32..=6).prop_map(|(a, b, c)| Piece::Block([a, b, c])),
        (0.9f64..1.45, any::<bool>()).prop_map(|(r, bonded)| Piece::Pair { r, bonded }),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    (
        prop::collection::vec(piece(), 1..=2),
        0.0f64..0.5,
        (-2.0f64..2.0, -2.0f64..2.0),
        0.0f64..=50.0,
        0.0f64..=4.0,
        prop_oneof![Just(0.0), 0.0f64..=1.0],
        0.001f64..=1.0,
        prop_oneof![Just(BreakRule::Lammps), Just(BreakRule::All)],
        0.1f64..1.0,
        any::<u64>(),
    )
        .prop_map(
            |(
                pieces,
                gap,
                offset,
                v_rel,
                log_kappa,
                temperature,
                r_cut_frac,
                rule,
                dt_frac,
                seed,
            )| Case {
                pieces,
                gap,
                offset: [offset.0, offset.1],
                v_rel,
                kappa: 10f64.powf(log_kappa),
                temperature,
                r_cut_frac,
                rule,
                dt_frac,
                seed,
            },
        )
}

/// Shrunk failing cases, re-run first on every run (kept in the repository).
const REGRESSIONS: &str = "proptest-regressions/energy_proptest.txt";
/// Cases per property.
const CASES_ENERGY: u32 = 4096;
const CASES_REVERSE: u32 = 512;
proptest! {
    #![proptest_config(ProptestConfig { cases: CASES_ENERGY, failure_persistence: Some(Box::new(FileFailurePersistence::Direct(REGRESSIONS))), ..ProptestConfig::default() })]

    #[test]
    fn ledger_within_bound_and_momentum_conserved(case in case()) {
        let m = measure(&case, None);
        prop_assert!(m.worst_excess <= 0.0, "ledger exceeds its bound by {:.3e}: {}", m.worst_excess, m.report);
        prop_assert!(m.worst_momentum_excess <= 0.0, "momentum exceeds round-off by {:.3e}: {}", m.worst_momentum_excess, m.report);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES_REVERSE, failure_persistence: Some(Box::new(FileFailurePersistence::Direct(REGRESSIONS))), ..ProptestConfig::default() })]

    #[test]
    fn reversed_run_returns_to_start(case in case(), n in 1u64..=400) {
        let (dx, bound) = reversal_error(&case, n);
        prop_assert!(dx <= bound, "after {n} steps each way |Δx| = {dx:.3e} > {bound:.3e}");
    }
}
