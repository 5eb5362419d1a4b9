//! `conformance check`: read a port's folder, judge every case at every level that
//! applies, and write the report (`conformance.tsv`, `conformance-l3.tsv`,
//! `conformance.png`) into the port's folder.
//!
//! Every port file is read and checked against its case (frames at every dump step from
//! 0, the case's atoms) before anything is computed or written; a bad file is an input
//! error naming it. Then, per case in parallel: the reference run and the bound runs at
//! the declared precision ([`super::levels`]); for ensemble cases hvi-dem's own ensemble
//! (cached in the suite as `CASE/reference-l3.json`) and the tests of [`super::stats`].

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::cases::REFERENCE_SEEDS;
use super::levels::{self, as_run, BoundSpec, Verdict};
use super::port::{run, Energies, Perturbation};
use super::{read_scene, read_suite, CaseFile, Precision, Variant};
use crate::analysis::{analyze, Snapshot};
use crate::compare::{compare, load_run};
use crate::error::Error;
use crate::io::atomic;
use crate::io::dump::Frame;
use crate::scene::Scene;

/// How the check judges, beyond the port's folder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckSpec {
    pub precision: Precision,
    pub bound: BoundSpec,
    /// Family-wise false-alarm rate of each ensemble case's L3 tests.
    pub alpha: f64,
}

/// One case's port files, read and checked.
struct PortRun {
    frames: Vec<Frame>,
    energies: Option<Vec<Energies>>,
    bonds: Option<Vec<[u64; 2]>>,
}

/// A level's verdict for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub case: String,
    pub level: &'static str,
    /// "pass", "FAIL" or "n/a".
    pub verdict: &'static str,
    /// The first failing step or test, "-" when none.
    pub first: String,
    /// The numbers behind the verdict.
    pub detail: String,
}

/// One L3 test.
#[derive(Debug, Clone, PartialEq)]
pub struct Test {
    pub case: String,
    pub observable: String,
    pub test: &'static str,
    pub p: f64,
    pub reject: bool,
}

/// Everything the check found.
#[derive(Debug, Clone, Default)]
pub struct Report {
    pub rows: Vec<Row>,
    pub tests: Vec<Test>,
    /// Per case, `(step, max(|Δx|/B_x, |Δv|/B_v))` over the judged steps.
    pub ratios: Vec<(String, Vec<(u64, f64)>)>,
    /// Per case, the table `CASE/trajectory.tsv`: step, the port's |Δx| and |Δv|, the
    /// bound runs' divergence and the bound.
    pub trajectories: Vec<(String, String)>,
}

impl Report {
    /// Levels that apply and fail.
    pub fn failures(&self) -> usize {
        self.rows.iter().filter(|r| r.verdict == "FAIL").count()
    }
}

/// Check the port in `port_dir` against the suite in `dir` and write the report files.
pub fn check(dir: &Path, port_dir: &Path, spec: &CheckSpec) -> Result<Report, Error> {
    let (_, cases) = read_suite(dir)?;
    let mut inputs = Vec::new();
    for c in &cases {
        let scenes = c
            .run_dirs(dir)
            .iter()
            .map(|d| read_scene(d))
            .collect::<Result<Vec<_>, _>>()?;
        let ports = c
            .run_dirs(port_dir)
            .iter()
            .zip(&scenes)
            .map(|(d, s)| read_port(d, c, s))
            .collect::<Result<Vec<_>, _>>()?;
        inputs.push((scenes, ports));
    }
    let judged = cases
        .par_iter()
        .zip(&inputs)
        .map(|(c, (scenes, ports))| judge_case(dir, c, scenes, ports, spec))
        .collect::<Result<Vec<_>, Error>>()?;
    let mut report = Report::default();
    for (rows, tests, ratios, table) in judged {
        report.trajectories.push((ratios.0.clone(), table));
        report.rows.extend(rows);
        report.tests.extend(tests);
        report.ratios.push(ratios);
    }
    write_report(port_dir, &report)?;
    Ok(report)
}

/// Read and check one run's port files in `d`.
fn read_port(d: &Path, c: &CaseFile, scene: &Scene) -> Result<PortRun, Error> {
    let dump = d.join("dump.lammpstrj");
    if !dump.is_file() {
        return Err(Error::Input(format!(
            "{}: missing; the port writes one dump per case (member), see docs/ports.md",
            dump.display()
        )));
    }
    let run = load_run(&dump)?;
    let want: Vec<u64> = (0..=c.steps / c.dump_every.max(1))
        .map(|k| k * c.dump_every)
        .collect();
    let got: Vec<u64> = run.frames.iter().map(|f| f.step).collect();
    if got != want {
        return Err(Error::Input(format!(
            "{}: frames at steps {}; the case dumps every {} steps from 0 to {} ({} frames)",
            dump.display(),
            summarise(&got),
            c.dump_every,
            c.steps,
            want.len()
        )));
    }
    let n = scene.build()?.len();
    if let Some(f) = run.frames.iter().find(|f| f.ids.len() != n) {
        return Err(Error::Input(format!(
            "{}: frame at step {} has {} atoms, the case has {n}; dump every atom",
            dump.display(),
            f.step,
            f.ids.len()
        )));
    }
    let energies = d.join("energies.tsv");
    let energies = match energies.is_file() {
        true => Some(read_energies(&energies, c)?),
        false => None,
    };
    let bonds = d.join("bonds.tsv");
    let bonds = match bonds.is_file() {
        true => Some(read_bonds(&bonds, n)?),
        false => None,
    };
    Ok(PortRun {
        frames: run.frames,
        energies,
        bonds,
    })
}

/// Steps as "0, 10, …, 990 (100 frames)".
fn summarise(s: &[u64]) -> String {
    match s {
        [] => "none".into(),
        [a] => format!("{a} only"),
        [a, b, .., z] => format!("{a}, {b}, …, {z} ({} frames)", s.len()),
        [a, b] => format!("{a}, {b}"),
    }
}

/// `energies.tsv`: the header `step kinetic contact bond breaks`, then one row per thermo
/// step of the case.
fn read_energies(p: &Path, c: &CaseFile) -> Result<Vec<Energies>, Error> {
    let shown = p.display();
    let f = std::fs::File::open(p).map_err(|e| Error::Input(format!("{shown}: {e}")))?;
    let mut rows = Vec::new();
    for (k, line) in BufReader::new(f).lines().enumerate() {
        let line = line.map_err(|e| Error::Input(format!("{shown}:{}: {e}", k + 1)))?;
        let w: Vec<&str> = line.split_whitespace().collect();
        if k == 0 {
            if w != ["step", "kinetic", "contact", "bond", "breaks"] {
                return Err(Error::Input(format!(
                    "{shown}:1: the header must be 'step kinetic contact bond breaks' (tab-separated)"
                )));
            }
            continue;
        }
        let bad = || {
            Error::Input(format!(
                "{shown}:{}: expected 5 numbers 'step kinetic contact bond breaks'",
                k + 1
            ))
        };
        if w.len() != 5 {
            return Err(bad());
        }
        let num = |s: &str| s.parse::<f64>().map_err(|_| bad());
        rows.push(Energies {
            step: w[0].parse().map_err(|_| bad())?,
            kinetic: num(w[1])?,
            contact: num(w[2])?,
            bond: num(w[3])?,
            breaks: num(w[4])? as usize,
        });
    }
    let schedule = crate::schedule::Schedule {
        steps: c.steps,
        thermo_every: c.thermo_every,
        dump_every: None,
        checkpoint_every: None,
    };
    let want: Vec<u64> = (0..=c.steps).filter(|&s| schedule.thermo_at(s)).collect();
    let got: Vec<u64> = rows.iter().map(|r| r.step).collect();
    if got != want {
        return Err(Error::Input(format!(
            "{shown}: rows at steps {}; the case has a thermo row at step 0, every {} steps and step {} ({} rows)",
            summarise(&got),
            c.thermo_every,
            c.steps,
            want.len()
        )));
    }
    Ok(rows)
}

/// `bonds.tsv`: `id_i id_j` per line, ids in 1..=n, `#` comments.
fn read_bonds(p: &Path, n: usize) -> Result<Vec<[u64; 2]>, Error> {
    let shown = p.display();
    let f = std::fs::File::open(p).map_err(|e| Error::Input(format!("{shown}: {e}")))?;
    let mut bonds = Vec::new();
    for (k, line) in BufReader::new(f).lines().enumerate() {
        let line = line.map_err(|e| Error::Input(format!("{shown}:{}: {e}", k + 1)))?;
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let ids: Vec<u64> = line
            .split_whitespace()
            .map(|t| t.parse::<u64>().unwrap_or(0))
            .collect();
        match ids[..] {
            [i, j] if (1..=n as u64).contains(&i) && (1..=n as u64).contains(&j) => {
                bonds.push([i, j])
            }
            _ => {
                return Err(Error::Input(format!(
                    "{shown}:{}: expected two atom ids in 1..{n}",
                    k + 1
                )))
            }
        }
    }
    Ok(bonds)
}

type Judged = (Vec<Row>, Vec<Test>, (String, Vec<(u64, f64)>), String);

/// Judge one case: its trajectory level at the declared precision on the single run (or
/// member 0), and L3 over the members.
fn judge_case(
    dir: &Path,
    c: &CaseFile,
    scenes: &[Scene],
    ports: &[PortRun],
    spec: &CheckSpec,
) -> Result<Judged, Error> {
    let mut rows = Vec::new();
    let level = spec.precision.level();
    let reference = as_run(
        "reference",
        run(&scenes[0], Variant::Honest, Perturbation::None)?.frames,
    );
    let bound = levels::measure(&scenes[0], &reference, spec.precision, &spec.bound)?;
    let port_run = as_run("port", ports[0].frames.clone());
    let err = compare(&port_run, &reference)?;
    let verdict = levels::judge(&err, &bound);
    let ratios: Vec<(u64, f64)> = levels::ratios(&err, &bound)
        .into_iter()
        .map(|(s, rx, rv)| (s, rx.max(rv)))
        .collect();
    for l in ["L1", "L2"] {
        if !c.applies(l) {
            continue;
        }
        rows.push(if l == level {
            trajectory_row(c, l, &verdict, &bound, spec)
        } else {
            Row {
                case: c.name.clone(),
                level: l,
                verdict: "n/a",
                first: "-".into(),
                detail: format!(
                    "declared precision {:?} is judged at {level}",
                    spec.precision
                ),
            }
        });
    }
    let mut tests = Vec::new();
    if c.applies("L3") && c.members > 1 {
        let reference = reference_ensemble(dir, c, &scenes[0])?;
        let port = ports
            .iter()
            .zip(scenes)
            .map(|(p, s)| {
                observables(
                    s,
                    c,
                    p.frames.last().expect("checked"),
                    p.energies.as_deref(),
                    p.bonds.as_deref(),
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        let (row, t) = l3(c, &port, &reference, spec.alpha, bound.horizon);
        rows.push(row);
        tests = t;
    }
    let mut table = String::from("step\tdx\tdv\trun_dx\trun_dv\tbound_dx\tbound_dv\n");
    for (k, p) in err.iter().enumerate() {
        table += &format!(
            "{}\t{:.3e}\t{:.3e}\t{:.3e}\t{:.3e}\t{:.3e}\t{:.3e}\n",
            p.step, p.dx, p.dv, bound.ex[k], bound.ev[k], bound.bx[k], bound.bv[k]
        );
    }
    Ok((rows, tests, (c.name.clone(), ratios), table))
}

fn trajectory_row(
    c: &CaseFile,
    level: &'static str,
    v: &Verdict,
    b: &levels::Bound,
    spec: &CheckSpec,
) -> Row {
    let horizon = b.horizon.map_or("beyond the run".into(), |h| {
        format!("step {h} (t = {:.4} τ)", h as f64 * c.dt)
    });
    Row {
        case: c.name.clone(),
        level,
        verdict: if v.pass { "pass" } else { "FAIL" },
        first: v.first_exit.map_or("-".into(), |(s, q)| format!("step {s} ({q})")),
        detail: format!(
            "horizon {horizon}; {} dump steps judged to step {}; worst |Δ|/bound {:.3e} at step {}; bound = max({} × {} perturbed runs at {:?}, (n+1)·u·X)",
            v.judged,
            v.judged_to,
            v.worst_ratio,
            v.worst_step,
            spec.bound.factor,
            spec.bound.runs,
            spec.precision
        ),
    }
}

/// What L3 compares of one member: named scalars and the sizes of its cloud fragments.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Observables {
    pub values: Vec<(String, f64)>,
    pub sizes: Vec<f64>,
}

/// The observables of one member: from its energies (when given) at the middle and the
/// end of the run, its ledger drift, and from its last frame and bonds (when given) the
/// debris cloud and fragments.
fn observables(
    scene: &Scene,
    c: &CaseFile,
    last: &Frame,
    energies: Option<&[Energies]>,
    bonds: Option<&[[u64; 2]]>,
) -> Result<Observables, Error> {
    let mut o = Observables::default();
    let mid = (c.steps / 2) / c.thermo_every * c.thermo_every;
    if let Some(e) = energies {
        for (at, tag) in [(mid, "mid"), (c.steps, "end")] {
            let r = e.iter().find(|r| r.step == at).expect("rows checked");
            o.values.push((format!("breaks@{tag}"), r.breaks as f64));
            o.values.push((format!("kinetic@{tag}"), r.kinetic));
            o.values.push((format!("contact@{tag}"), r.contact));
            o.values.push((format!("bond@{tag}"), r.bond));
        }
        let total = |r: &Energies| r.kinetic + r.contact + r.bond;
        let (first, end) = (&e[0], e.last().expect("rows checked"));
        o.values.push((
            "drift(K+U)".into(),
            (total(end) - total(first)) / total(first).abs().max(f64::MIN_POSITIVE),
        ));
    }
    if let Some(b) = bonds {
        let bonds = b
            .iter()
            .map(|&[i, j]| [(i - 1) as u32, (j - 1) as u32])
            .collect();
        let snap = Snapshot::of_frame(last, bonds);
        let a = analyze(scene, &snap, last.step as f64 * c.dt)?;
        if let Some(cl) = &a.cloud {
            o.values.push(("v_a/v0".into(), cl.v_a_over_v0));
            o.values.push(("v_cm/v0".into(), cl.v_cm_over_v0));
            o.values.push(("L_a/D".into(), cl.l_a_over_d));
            o.values.push(("L_r/D".into(), cl.l_r_over_d));
        }
        o.values
            .push(("fragments".into(), a.cloud_fragments.count as f64));
        o.values
            .push(("largest/projectile".into(), a.projectile.largest_fraction));
        let label = crate::analysis::fragments::components(snap.pos.len(), &snap.bonds);
        o.sizes = crate::analysis::fragments::sizes(&label, 0..snap.pos.len())
            .into_iter()
            .map(|s| s as f64)
            .collect();
    }
    Ok(o)
}

/// hvi-dem's own ensemble of case `c` (seeds offset by [`REFERENCE_SEEDS`]), from the
/// cache `DIR/CASE/reference-l3.json` when it was made by this version, for this member
/// count and from this very scene (member 0's, seed included): a suite edited or reseeded
/// after the cache was written gets a fresh ensemble.
fn reference_ensemble(dir: &Path, c: &CaseFile, scene: &Scene) -> Result<Vec<Observables>, Error> {
    #[derive(Serialize, Deserialize)]
    struct Cache {
        version: String,
        members: usize,
        scene: String,
        observables: Vec<Observables>,
    }
    let path: PathBuf = dir.join(&c.name).join("reference-l3.json");
    let version = env!("CARGO_PKG_VERSION").to_string();
    let made_from = scene.to_toml();
    if let Some(cache) = std::fs::read_to_string(&path)
        .ok()
        .and_then(|t| serde_json::from_str::<Cache>(&t).ok())
        .filter(|k| k.version == version && k.members == c.members && k.scene == made_from)
    {
        return Ok(cache.observables);
    }
    let observables = (0..c.members)
        .into_par_iter()
        .map(|k| {
            let s = Scene {
                seed: scene.seed + REFERENCE_SEEDS + k as u64,
                ..scene.clone()
            };
            let out = run(&s, Variant::Honest, Perturbation::None)?;
            observables(
                &s,
                c,
                out.frames.last().expect("a run dumps step 0"),
                Some(&out.energies),
                Some(&out.bonds),
            )
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let cache = Cache {
        version,
        members: c.members,
        scene: made_from,
        observables,
    };
    let text = serde_json::to_string(&cache).expect("observables serialise");
    atomic::write(&path, text.as_bytes())?;
    Ok(cache.observables)
}

/// L3 of case `c`: per scalar observable both members have, Welch's t and KS; KS on the
/// pooled fragment sizes; Holm at `alpha` over them all.
fn l3(
    c: &CaseFile,
    port: &[Observables],
    reference: &[Observables],
    alpha: f64,
    horizon: Option<u64>,
) -> (Row, Vec<Test>) {
    let mut tests = Vec::new();
    let mut skipped = Vec::new();
    for (name, _) in &reference[0].values {
        let pick = |set: &[Observables]| -> Option<Vec<f64>> {
            set.iter()
                .map(|o| o.values.iter().find(|(n, _)| n == name).map(|v| v.1))
                .collect::<Option<Vec<f64>>>()
                .map(|v| v.into_iter().filter(|x| x.is_finite()).collect())
        };
        match (pick(port), pick(reference)) {
            (Some(x), Some(y)) if x.len() > 1 && y.len() > 1 => {
                tests.push((name.clone(), "welch", super::stats::welch(&x, &y)));
                tests.push((
                    name.clone(),
                    "ks",
                    super::stats::kolmogorov_smirnov(&x, &y).0,
                ));
            }
            _ => skipped.push(name.clone()),
        }
    }
    let pooled = |set: &[Observables]| {
        set.iter()
            .flat_map(|o| o.sizes.iter().copied())
            .collect::<Vec<f64>>()
    };
    let (x, y) = (pooled(port), pooled(reference));
    if !x.is_empty() && !y.is_empty() {
        tests.push((
            "fragment sizes (pooled)".into(),
            "ks",
            super::stats::kolmogorov_smirnov(&x, &y).0,
        ));
    } else {
        skipped.push("fragment sizes".into());
    }
    let p: Vec<f64> = tests.iter().map(|t| t.2).collect();
    let reject = super::stats::holm(&p, alpha);
    let tests: Vec<Test> = tests
        .into_iter()
        .zip(&reject)
        .map(|((observable, test, p), &reject)| Test {
            case: c.name.clone(),
            observable,
            test,
            p,
            reject,
        })
        .collect();
    let first = tests
        .iter()
        .filter(|t| t.reject)
        .min_by(|a, b| a.p.total_cmp(&b.p))
        .map_or("-".into(), |t| {
            format!("{} {} p = {:.2e}", t.observable, t.test, t.p)
        });
    let min = tests.iter().min_by(|a, b| a.p.total_cmp(&b.p));
    let m = tests.len().max(1);
    let d = super::stats::detectable(c.members, alpha, m, 0.8);
    let row = Row {
        case: c.name.clone(),
        level: "L3",
        verdict: if tests.is_empty() {
            "n/a"
        } else if reject.iter().any(|&r| r) {
            "FAIL"
        } else {
            "pass"
        },
        first,
        detail: format!(
            "{} tests, {} members each, Holm at α = {alpha}; smallest p = {}; {} rejected; detects a shift of means of {d:.2} standard deviations with power 0.8 ({:.0} members per ensemble for 1 sd); observables at steps {} and {} (trajectory horizon {}){}",
            tests.len(),
            c.members,
            min.map_or("-".into(), |t| format!("{:.3e} ({} {})", t.p, t.observable, t.test)),
            reject.iter().filter(|&&r| r).count(),
            super::stats::members_needed(1.0, alpha, m, 0.8).ceil(),
            (c.steps / 2) / c.thermo_every * c.thermo_every,
            c.steps,
            horizon.map_or("beyond the run".into(), |h| format!("step {h}")),
            if skipped.is_empty() { String::new() } else { format!("; not tested (missing in the port's files): {}", skipped.join(", ")) }
        ),
    };
    (row, tests)
}

/// Write `conformance.tsv`, `conformance-l3.tsv` and `conformance.png` into `port_dir`.
fn write_report(port_dir: &Path, r: &Report) -> Result<(), Error> {
    let mut t = String::from("case\tlevel\tverdict\tfirst_failure\tdetail\n");
    for row in &r.rows {
        t += &format!(
            "{}\t{}\t{}\t{}\t{}\n",
            row.case, row.level, row.verdict, row.first, row.detail
        );
    }
    for (case, table) in &r.trajectories {
        let d = port_dir.join(case);
        std::fs::create_dir_all(&d).map_err(|e| Error::io(&d, e))?;
        atomic::write(&d.join("trajectory.tsv"), table.as_bytes())?;
    }
    atomic::write(&port_dir.join("conformance.tsv"), t.as_bytes())?;
    let mut t = String::from("case\tobservable\ttest\tp\trejected\n");
    for x in &r.tests {
        t += &format!(
            "{}\t{}\t{}\t{:.4e}\t{}\n",
            x.case, x.observable, x.test, x.p, x.reject
        );
    }
    atomic::write(&port_dir.join("conformance-l3.tsv"), t.as_bytes())?;
    let palette = [
        [200, 30, 30],
        [30, 60, 200],
        [30, 150, 60],
        [240, 150, 30],
        [140, 40, 160],
        [60, 180, 220],
        [120, 120, 120],
        [200, 80, 150],
        [100, 60, 20],
        [0, 0, 0],
    ];
    type Line<'a> = (Vec<(u64, f64)>, [u8; 3], &'a str);
    let series: Vec<Line> = r
        .ratios
        .iter()
        .enumerate()
        .map(|(k, (case, pts))| {
            let last = pts.last().map_or(1, |p| p.0).max(1) as f64;
            let scaled = pts
                .iter()
                .map(|&(s, v)| ((1000.0 * s as f64 / last).round() as u64, v))
                .collect();
            (scaled, palette[k % palette.len()], case.as_str())
        })
        .collect();
    let refs: Vec<crate::compare::Series> = series
        .iter()
        .map(|(s, c, label)| (s.as_slice(), *c, *label))
        .collect();
    crate::compare::plot_png(&port_dir.join("conformance.png"), &refs)?;
    Ok(())
}

/// The colours of the plot, in case order, for the caption.
pub fn plot_caption(r: &Report) -> String {
    let names = [
        "red", "blue", "green", "orange", "purple", "cyan", "grey", "pink", "brown", "black",
    ];
    r.ratios
        .iter()
        .enumerate()
        .map(|(k, (c, _))| format!("{} {c}", names[k % names.len()]))
        .collect::<Vec<_>>()
        .join(", ")
}
