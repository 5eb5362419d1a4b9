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
/// of its bond force (the breaking defect, `systems::break_defect`). The defect explains
/// most of the change, and what remains is second order.
#[test]
fn breaking_ledger_error_is_first_order_and_the_defect_explains_it() {
    let scene = hvi_dem::scene::Scene::from_toml(
        r#"
name = "small-impact"
seed = 3
breaking = { r_cut = 1.5, rule = "lammps" }
run = { dt = 0.002, steps = 1 }
[[body]]
name = "plate"
shape = { kind = "block", nx = 10, ny = 10, nz = 3 }
temperature = 0.0001
[[body]]
name = "block"
shape = { kind = "block", nx = 4, ny = 4, nz = 4 }
center = [0.0, 0.0, 4.0]
velocity = [0.0, 0.0, -8.6]
temperature = 0.0001
"#,
        "small impact",
    )
    .unwrap();
    let dts = [0.002, 0.001, 0.0005];
    let rows = systems::convergence::breaking_sweep(&scene, &dts, 1.0);
    let change: Vec<f64> = rows.iter().map(|r| r.ledger_change).collect();
    let residual: Vec<f64> = rows
        .iter()
        .map(|r| (r.ledger_change - r.defect).abs())
        .collect();
    let (co, ro) = (order(&dts, &change), order(&dts, &residual));
    eprintln!("{rows:#?}\nfitted order: ledger change {co:.3}, residual {ro:.3}");
    assert!(
        rows.iter().all(|r| r.breaks > 20 && r.ledger_change > 0.0),
        "{rows:?}"
    );
    assert!(
        rows.iter()
            .all(|r| (r.defect / r.ledger_change - 1.0).abs() < 0.2),
        "{rows:?}"
    );
    assert!(
        (co - 1.0).abs() < 0.15,
        "ledger change order {co:.3}: {rows:?}"
    );
    assert!(ro > 1.6, "residual order {ro:.3}: {rows:?}");
}
