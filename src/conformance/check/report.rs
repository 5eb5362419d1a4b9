//! Writing the report into the port's folder: `conformance.tsv` (one row per case and
//! level), `conformance-l3.tsv` (every L3 test with its p-value), `CASE/trajectory.tsv`
//! (per dump step the port's divergence, the bound runs' and the bound) and
//! `conformance.png` (per case, |Δ|/bound over the judged part of the run).

use std::path::Path;

use super::Report;
use crate::compare::{plot_png, Point, Series};
use crate::conformance::levels::Bound;
use crate::error::Error;
use crate::io::atomic;

/// The table `CASE/trajectory.tsv` of one case: per dump step the port's divergence
/// `err`, the bound runs' divergence and the bound.
pub(super) fn trajectory_table(err: &[Point], bound: &Bound) -> String {
    let mut table = String::from("step\tdx\tdv\trun_dx\trun_dv\tbound_dx\tbound_dv\n");
    for (k, p) in err.iter().enumerate() {
        table += &format!(
            "{}\t{:.3e}\t{:.3e}\t{:.3e}\t{:.3e}\t{:.3e}\t{:.3e}\n",
            p.step, p.dx, p.dv, bound.ex[k], bound.ev[k], bound.bx[k], bound.bv[k]
        );
    }
    table
}

/// Write every case's `trajectory.tsv`, then `conformance.tsv`, `conformance-l3.tsv`
/// and `conformance.png` into `port_dir`.
pub(super) fn write(port_dir: &Path, r: &Report) -> Result<(), Error> {
    for (case, table) in &r.trajectories {
        let d = port_dir.join(case);
        std::fs::create_dir_all(&d).map_err(|e| Error::io(&d, e))?;
        atomic::write(&d.join("trajectory.tsv"), table.as_bytes())?;
    }
    atomic::write(&port_dir.join("conformance.tsv"), rows(r).as_bytes())?;
    atomic::write(&port_dir.join("conformance-l3.tsv"), tests(r).as_bytes())?;
    plot(&port_dir.join("conformance.png"), r)
}

/// `conformance.tsv`: one row per case and level.
fn rows(r: &Report) -> String {
    let mut t = String::from("case\tlevel\tverdict\tfirst_failure\tdetail\n");
    for row in &r.rows {
        t += &format!(
            "{}\t{}\t{}\t{}\t{}\n",
            row.case, row.level, row.verdict, row.first, row.detail
        );
    }
    t
}

/// `conformance-l3.tsv`: every L3 test with its p-value.
fn tests(r: &Report) -> String {
    let mut t = String::from("case\tobservable\ttest\tp\trejected\n");
    for x in &r.tests {
        t += &format!(
            "{}\t{}\t{}\t{:.4e}\t{}\n",
            x.case, x.observable, x.test, x.p, x.reject
        );
    }
    t
}

/// The plot's colours, in case order, with their names for the caption.
fn palette() -> [([u8; 3], &'static str); 10] {
    [
        ([200, 30, 30], "red"),
        ([30, 60, 200], "blue"),
        ([30, 150, 60], "green"),
        ([240, 150, 30], "orange"),
        ([140, 40, 160], "purple"),
        ([60, 180, 220], "cyan"),
        ([120, 120, 120], "grey"),
        ([200, 80, 150], "pink"),
        ([100, 60, 20], "brown"),
        ([0, 0, 0], "black"),
    ]
}

/// `conformance.png` at `path`: per case, |Δ|/bound against the judged part of its run
/// scaled to 0..1000, one colour of [`palette`] per case.
fn plot(path: &Path, r: &Report) -> Result<(), Error> {
    let colours = palette();
    let scaled: Vec<Vec<(u64, f64)>> = r
        .ratios
        .iter()
        .map(|(_, pts)| {
            let last = pts.last().map_or(1, |p| p.0).max(1) as f64;
            pts.iter()
                .map(|&(s, v)| ((1000.0 * s as f64 / last).round() as u64, v))
                .collect()
        })
        .collect();
    let series: Vec<Series> = scaled
        .iter()
        .zip(&r.ratios)
        .enumerate()
        .map(|(k, (pts, (case, _)))| (pts.as_slice(), colours[k % colours.len()].0, case.as_str()))
        .collect();
    plot_png(path, &series)?;
    Ok(())
}

/// The colours of the plot, in case order, for the caption.
pub fn plot_caption(r: &Report) -> String {
    let colours = palette();
    r.ratios
        .iter()
        .enumerate()
        .map(|(k, (c, _))| format!("{} {c}", colours[k % colours.len()].1))
        .collect::<Vec<_>>()
        .join(", ")
}
