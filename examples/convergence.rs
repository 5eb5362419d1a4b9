//! Regenerates verification/convergence/table.tsv — global position error and ledger
//! error against dt on a smooth scene, with the fitted orders — and
//! verification/convergence/breaking.tsv: the ledger change of the canonical impact
//! against dt, split into the breaking defect (first order) and the rest (second order).
//!
//! `cargo run --release --example convergence`

#[path = "../tests/systems/mod.rs"]
mod systems;

use systems::convergence;

use std::fmt::Write;

fn main() {
    let (dt_max, levels, horizon) = (0.01, 5, 1.0);
    let rows = convergence::sweep(dt_max, levels, horizon);
    let dts: Vec<f64> = rows.iter().map(|r| r.dt).collect();
    let p: Vec<f64> = rows.iter().map(|r| r.position_error).collect();
    let e: Vec<f64> = rows.iter().map(|r| r.energy_error).collect();
    let mut out = String::new();
    writeln!(out, "# hvi-dem convergence: scene tests/systems/convergence.rs (plate 6x6x3 + block 3x3x3 at 2 sigma/tau, kappa 100, T 0.1, no breaking)").unwrap();
    writeln!(
        out,
        "# horizon {horizon} tau; reference dt = {:e} (smallest dt / 16)",
        dts[dts.len() - 1] / 16.0
    )
    .unwrap();
    writeln!(out, "# position_error = max_i |x_i(T) - x_i_ref(T)| (sigma); energy_error = max_t |E(t) - E(0)| / |E(0)|").unwrap();
    writeln!(out, "dt\tsteps\tposition_error\tenergy_error\tposition_order_vs_previous\tenergy_order_vs_previous").unwrap();
    for (k, r) in rows.iter().enumerate() {
        let (po, eo) = if k == 0 {
            ("-".to_string(), "-".to_string())
        } else {
            let q = rows[k - 1];
            (
                format!("{:.3}", (q.position_error / r.position_error).log2()),
                format!("{:.3}", (q.energy_error / r.energy_error).log2()),
            )
        };
        writeln!(
            out,
            "{:e}\t{}\t{:.6e}\t{:.6e}\t{po}\t{eo}",
            r.dt, r.steps, r.position_error, r.energy_error
        )
        .unwrap();
    }
    writeln!(
        out,
        "# fitted order (least squares, all rows): position {:.3}, energy {:.3}",
        convergence::order(&dts, &p),
        convergence::order(&dts, &e)
    )
    .unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("verification/convergence/table.tsv");
    std::fs::write(&path, &out).expect("write the table");
    print!("{out}");
    println!("written to {}", path.display());
    breaking(root);
}

/// The canonical impact with breaking: ledger change at 2 τ, the breaking defect, and the
/// residual, with their fitted orders.
fn breaking(root: &std::path::Path) {
    let scene_path = root.join("verification/work-precision/impact.toml");
    let scene = hvi_dem::scene::Scene::load(&scene_path).expect("the impact scene");
    let dts = [0.004, 0.002, 0.001, 0.0005];
    let rows = convergence::breaking_sweep(&scene, &dts, 2.0);
    let mut out = String::new();
    writeln!(out, "# hvi-dem ledger with breaking: verification/work-precision/impact.toml (2712 particles), horizon 2 tau").unwrap();
    writeln!(out, "# ledger_change = E(T) - E(0); defect = the engine's booked breaking defect (thermo column defect), sum over breaks of 1/2 kappa (r_n - r_eq) |r_n - r_(n-1)|; test_defect = the same sum computed by the test from the positions before each step; residual = ledger_change - defect, the change of total - defect (energies in epsilon)").unwrap();
    writeln!(
        out,
        "dt\tbreaks\tledger_change\trelative_change\tdefect\ttest_defect\tresidual\trelative_residual\texplained_by_defect"
    )
    .unwrap();
    for r in &rows {
        let residual = r.ledger_change - r.booked_defect;
        writeln!(
            out,
            "{:e}\t{}\t{:.6e}\t{:.6e}\t{:.6e}\t{:.6e}\t{:.6e}\t{:.6e}\t{:.4}",
            r.dt,
            r.breaks,
            r.ledger_change,
            r.ledger_change / r.e0,
            r.booked_defect,
            r.defect,
            residual,
            residual / r.e0,
            r.booked_defect / r.ledger_change
        )
        .unwrap();
    }
    let change: Vec<f64> = rows.iter().map(|r| r.ledger_change.abs()).collect();
    let residual: Vec<f64> = rows
        .iter()
        .map(|r| (r.ledger_change - r.booked_defect).abs())
        .collect();
    writeln!(
        out,
        "# fitted order (least squares, all rows): ledger change {:.3}, residual (total - defect) {:.3}",
        convergence::order(&dts, &change),
        convergence::order(&dts, &residual)
    )
    .unwrap();
    let path = root.join("verification/convergence/breaking.tsv");
    std::fs::write(&path, &out).expect("write the breaking table");
    let mut md = String::from(
        "| dt | breaks | relative ledger change | relative change of total − defect | defect / change |\n|---|---|---|---|---|\n",
    );
    for r in &rows {
        let residual = r.ledger_change - r.booked_defect;
        writeln!(
            md,
            "| {} | {} | {:.3e} | {:.3e} | {:.4} |",
            r.dt,
            r.breaks,
            r.ledger_change / r.e0,
            residual / r.e0,
            r.booked_defect / r.ledger_change
        )
        .unwrap();
    }
    writeln!(
        md,
        "\nFitted order (least squares): ledger change {:.3}, total − defect {:.3}.",
        convergence::order(&dts, &change),
        convergence::order(&dts, &residual)
    )
    .unwrap();
    replace_block(&root.join("docs/model.md"), "breaking-table", &md);
    print!("{out}");
    println!("written to {}", path.display());
}

/// Replace the text between `<!-- NAME: ... -->` and `<!-- /NAME -->` in `path` by `body`.
fn replace_block(path: &std::path::Path, name: &str, body: &str) {
    let text = std::fs::read_to_string(path).expect("read the document");
    let open = text
        .find(&format!("<!-- {name}:"))
        .expect("the document has the block");
    let start = open + text[open..].find("-->").expect("the block opens") + 3;
    let end = text[start..]
        .find(&format!("<!-- /{name} -->"))
        .expect("the block closes")
        + start;
    let updated = format!("{}\n{}{}", &text[..start], body, &text[end..]);
    std::fs::write(path, updated).expect("write the document");
    println!("updated the {name} block of {}", path.display());
}
