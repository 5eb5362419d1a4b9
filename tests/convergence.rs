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

/// With breaking the ledger error is first order: each break loses the second half kick
/// of its bond force (the breaking defect). The engine books that defect (the ledger's
/// `defect`); it equals the test's own sum (`systems::break_defect`), explains the change,
/// and `total − defect` is second order: fitted order 2 ± 0.15 on the canonical impact
/// (verification/work-precision/impact.toml, 2 τ; the table is
/// verification/convergence/breaking.tsv, `cargo run --release --example convergence`).
#[test]
fn breaking_ledger_error_is_first_order_and_total_less_defect_second_order() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene =
        hvi_dem::scene::Scene::load(&root.join("verification/work-precision/impact.toml")).unwrap();
    let dts = [0.004, 0.002, 0.001, 0.0005];
    let rows = systems::convergence::breaking_sweep(&scene, &dts, 2.0);
    let change: Vec<f64> = rows.iter().map(|r| r.ledger_change).collect();
    let residual: Vec<f64> = rows
        .iter()
        .map(|r| (r.ledger_change - r.booked_defect).abs())
        .collect();
    let (co, ro) = (order(&dts, &change), order(&dts, &residual));
    eprintln!("{rows:#?}\nfitted order: ledger change {co:.3}, total − defect {ro:.3}");
    assert!(
        rows.iter().all(|r| r.breaks > 500 && r.ledger_change > 0.0),
        "{rows:?}"
    );
    assert!(
        rows.iter()
            .all(|r| (r.booked_defect - r.defect).abs() <= 1e-9 * r.defect),
        "booked and independent defects differ: {rows:?}"
    );
    assert!(
        rows.iter()
            .all(|r| (r.booked_defect / r.ledger_change - 1.0).abs() < 0.05),
        "{rows:?}"
    );
    assert!(
        (co - 1.0).abs() < 0.15,
        "ledger change order {co:.3}: {rows:?}"
    );
    assert!(
        (ro - 2.0).abs() < 0.15,
        "total − defect order {ro:.3}: {rows:?}"
    );
}
