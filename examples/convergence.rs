//! Regenerates verification/convergence/table.tsv: global position error and ledger
//! error against dt on a smooth scene, with the fitted orders.
//!
//! `cargo run --release --example convergence`

#[path = "../tests/systems/convergence.rs"]
mod convergence;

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
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/convergence/table.tsv");
    std::fs::write(&path, &out).expect("write the table");
    print!("{out}");
    println!("written to {}", path.display());
}
