//! The thermo table: one tab-separated row of the ledger every N steps.

use std::io::Write;

use super::float;
use crate::ledger::Ledger;

/// Column names of the thermo table, in order. Energies in ε, time in τ, momentum in
/// m σ/τ; `rel_error` is `|E − E₀| / S` of the ledger total, S = max(|E₀|, N·ε·2⁻²⁶)
/// ([`Ledger::scale`]: the relative error `|E − E₀| / |E₀|` except where E₀ is rounding,
/// as in a scene at rest), `defect` the breaking defect summed over the breaks so far, and
/// `rel_error_less_defect` the same error of `total − defect`, which closes to O(dt²) with
/// breaking on.
pub const COLUMNS: [&str; 15] = [
    "step",
    "time",
    "kinetic",
    "contact",
    "bond",
    "broken",
    "total",
    "rel_error",
    "defect",
    "rel_error_less_defect",
    "px",
    "py",
    "pz",
    "bonds",
    "breaks",
];

/// Write the header row.
pub fn write_header(w: &mut impl Write) -> std::io::Result<()> {
    writeln!(w, "{}", COLUMNS.join("\t"))
}

/// Write one row for `l`, with its error against `first` on the scale `scale`.
pub fn write_row(
    w: &mut impl Write,
    l: &Ledger,
    first: &Ledger,
    scale: f64,
) -> std::io::Result<()> {
    let cells = [
        l.step.to_string(),
        float(l.time),
        float(l.kinetic),
        float(l.contact),
        float(l.bond),
        float(l.broken),
        float(l.total),
        float(l.relative_error(first, scale)),
        float(l.defect),
        float(l.relative_error_less_defect(first, scale)),
        float(l.momentum[0]),
        float(l.momentum[1]),
        float(l.momentum[2]),
        l.bonds.to_string(),
        l.breaks.to_string(),
    ];
    writeln!(w, "{}", cells.join("\t"))
}
