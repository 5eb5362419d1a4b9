//! Velocity Verlet is second order: on a smooth scene (no breaking) the global position
//! error and the ledger error both fall as dt², fitted order 2 ± 0.1. The full table is
//! verification/convergence/table.tsv (`cargo run --release --example convergence`).

mod systems;

use systems::convergence::{order, sweep};

#[test]
fn position_and_energy_errors_are_second_order() {
    let rows = sweep(0.01, 3, 1.0);
    let dt: Vec<f64> = rows.iter().map(|r| r.dt).collect();
    let p: Vec<f64> = rows.iter().map(|r| r.position_error).collect();
    let e: Vec<f64> = rows.iter().map(|r| r.energy_error).collect();
    let (po, eo) = (order(&dt, &p), order(&dt, &e));
    eprintln!("{rows:#?}\nfitted order: position {po:.3}, energy {eo:.3}");
    assert!(
        (po - 2.0).abs() < 0.1,
        "position error order {po:.3}: {rows:?}"
    );
    assert!(
        (eo - 2.0).abs() < 0.1,
        "energy error order {eo:.3}: {rows:?}"
    );
}
