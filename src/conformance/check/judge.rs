//! The verdicts: pure functions from what was read of the port and run of hvi-dem to
//! the report's rows and tests, with no I/O. L1/L2 hold the port's divergence to the
//! bound ([`levels::judge`]); L3 tests the port's ensemble of observables against
//! hvi-dem's (Welch's t and KS per scalar, KS on the pooled fragment sizes, Holm over
//! them all: [`super::super::stats`]).

use super::super::levels::{self, Bound, Verdict};
use super::super::port::Energies;
use super::super::stats;
use super::super::CaseFile;
use super::{CheckSpec, Observables, Row, Test};
use crate::analysis::{analyze, fragments, Snapshot};
use crate::compare::Point;
use crate::error::Error;
use crate::io::dump::Frame;
use crate::scene::Scene;

/// The trajectory rows of case `c`: the declared precision's level judged on the port's
/// divergence `err` against `bound`, the other trajectory level "n/a" (each only where
/// the case has it); and per judged step the larger of the two ratios, for the plot.
pub(super) fn trajectory(
    c: &CaseFile,
    err: &[Point],
    bound: &Bound,
    spec: &CheckSpec,
) -> (Vec<Row>, Vec<(u64, f64)>) {
    let level = spec.precision.level();
    let verdict = levels::judge(err, bound);
    let ratios = levels::ratios(err, bound)
        .into_iter()
        .map(|(s, rx, rv)| (s, rx.max(rv)))
        .collect();
    let rows = ["L1", "L2"]
        .into_iter()
        .filter(|l| c.applies(l))
        .map(|l| match l == level {
            true => trajectory_row(c, l, &verdict, bound, spec),
            false => Row {
                case: c.name.clone(),
                level: l,
                verdict: "n/a",
                first: "-".into(),
                detail: format!(
                    "declared precision {:?} is judged at {level}",
                    spec.precision
                ),
            },
        })
        .collect();
    (rows, ratios)
}

/// The row of the trajectory level `level` of case `c` from its verdict `v`.
fn trajectory_row(
    c: &CaseFile,
    level: &'static str,
    v: &Verdict,
    b: &Bound,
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

/// Whether case `c` is judged at L3: it says so and has members to compare.
pub(super) fn has_l3(c: &CaseFile) -> bool {
    c.applies("L3") && c.members > 1
}

/// The thermo step nearest below the middle of case `c`, where the "@mid" observables
/// are taken.
fn mid_step(c: &CaseFile) -> u64 {
    (c.steps / 2) / c.thermo_every * c.thermo_every
}

/// The observables of one member: from its energies (when given) at the middle and the
/// end of the run, its ledger drift, and from its last frame and bonds (when given) the
/// debris cloud and fragments.
pub(super) fn observables(
    scene: &Scene,
    c: &CaseFile,
    last: &Frame,
    energies: Option<&[Energies]>,
    bonds: Option<&[[u64; 2]]>,
) -> Result<Observables, Error> {
    let mut o = Observables::default();
    if let Some(e) = energies {
        for (at, tag) in [(mid_step(c), "mid"), (c.steps, "end")] {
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
        let label = fragments::components(snap.pos.len(), &snap.bonds);
        o.sizes = fragments::sizes(&label, 0..snap.pos.len())
            .into_iter()
            .map(|s| s as f64)
            .collect();
    }
    Ok(o)
}

/// A test before Holm's correction: the observable, the test's name and its p-value.
type Untested = (String, &'static str, f64);

/// L3 of case `c`: the tests of [`family`], Holm at `alpha` over them all, and the row.
pub(super) fn l3(
    c: &CaseFile,
    port: &[Observables],
    reference: &[Observables],
    alpha: f64,
    horizon: Option<u64>,
) -> (Row, Vec<Test>) {
    let (family, skipped) = family(port, reference);
    let p: Vec<f64> = family.iter().map(|t| t.2).collect();
    let reject = stats::holm(&p, alpha);
    let tests: Vec<Test> = family
        .into_iter()
        .zip(reject)
        .map(|((observable, test, p), reject)| Test {
            case: c.name.clone(),
            observable,
            test,
            p,
            reject,
        })
        .collect();
    let row = l3_row(c, &tests, &skipped, alpha, horizon);
    (row, tests)
}

/// The finite values of observable `name` over the members of `set`; None when a member
/// lacks it.
fn values(set: &[Observables], name: &str) -> Option<Vec<f64>> {
    set.iter()
        .map(|o| o.values.iter().find(|(n, _)| n == name).map(|v| v.1))
        .collect::<Option<Vec<f64>>>()
        .map(|v| v.into_iter().filter(|x| x.is_finite()).collect())
}

/// The L3 tests of the port's ensemble against hvi-dem's: per scalar observable of
/// hvi-dem's both ensembles have (two finite values each at least), Welch's t and KS; KS
/// on the pooled fragment sizes. Also the observables left untested.
fn family(port: &[Observables], reference: &[Observables]) -> (Vec<Untested>, Vec<String>) {
    let mut tests = Vec::new();
    let mut skipped = Vec::new();
    for (name, _) in &reference[0].values {
        match (values(port, name), values(reference, name)) {
            (Some(x), Some(y)) if x.len() > 1 && y.len() > 1 => {
                tests.push((name.clone(), "welch", stats::welch(&x, &y)));
                tests.push((name.clone(), "ks", stats::kolmogorov_smirnov(&x, &y).0));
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
            stats::kolmogorov_smirnov(&x, &y).0,
        ));
    } else {
        skipped.push("fragment sizes".into());
    }
    (tests, skipped)
}

/// The test of smallest p-value (the first of equals).
fn smallest<'a>(tests: impl Iterator<Item = &'a Test>) -> Option<&'a Test> {
    tests.min_by(|a, b| a.p.total_cmp(&b.p))
}

/// The L3 row of case `c` from its tests after Holm, and what was left untested.
fn l3_row(
    c: &CaseFile,
    tests: &[Test],
    skipped: &[String],
    alpha: f64,
    horizon: Option<u64>,
) -> Row {
    let rejected = tests.iter().filter(|t| t.reject).count();
    let first = smallest(tests.iter().filter(|t| t.reject)).map_or("-".into(), |t| {
        format!("{} {} p = {:.2e}", t.observable, t.test, t.p)
    });
    let min = smallest(tests.iter());
    let m = tests.len().max(1);
    let d = stats::detectable(c.members, alpha, m, 0.8);
    Row {
        case: c.name.clone(),
        level: "L3",
        verdict: if tests.is_empty() {
            "n/a"
        } else if rejected > 0 {
            "FAIL"
        } else {
            "pass"
        },
        first,
        detail: format!(
            "{} tests, {} members each, Holm at α = {alpha}; smallest p = {}; {rejected} rejected; detects a shift of means of {d:.2} standard deviations with power 0.8 ({:.0} members per ensemble for 1 sd); observables at steps {} and {} (trajectory horizon {}){}",
            tests.len(),
            c.members,
            min.map_or("-".into(), |t| format!("{:.3e} ({} {})", t.p, t.observable, t.test)),
            stats::members_needed(1.0, alpha, m, 0.8).ceil(),
            mid_step(c),
            c.steps,
            horizon.map_or("beyond the run".into(), |h| format!("step {h}")),
            if skipped.is_empty() { String::new() } else { format!("; not tested (missing in the port's files): {}", skipped.join(", ")) }
        ),
    }
}
