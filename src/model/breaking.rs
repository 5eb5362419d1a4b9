//! Bond failure: which over-stretched bonds break at a check.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Bond failure, the scene's `[breaking]` section: bonds longer than `r_cut` break under
/// `rule`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Breaking {
    /// Failure length r_cut (σ), > r_eq.
    pub r_cut: f64,
    /// `"lammps"` (default; LAMMPS fix bond/break) or `"all"`.
    #[serde(default)]
    pub rule: BreakRule,
}

/// How over-stretched bonds are removed at a break check. A bond is over-stretched when
/// its squared length is strictly greater than `r_cut²` (at exactly `r_cut` it holds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum BreakRule {
    /// Every over-stretched bond breaks at that check (the wording of Watson & Steinhauser, Materials 10(4):379, 2017).
    All,
    /// LAMMPS `fix bond/break`: each particle nominates its longest over-stretched bond
    /// (on a tie, the one met first in LAMMPS's order: by owner id, each owner's bonds in
    /// their order); a bond breaks only when both ends
    /// nominated it, so at most one bond per particle breaks per check. The default,
    /// because it is the rule every result can be cross-checked against LAMMPS with.
    #[default]
    Lammps,
}

/// A bond, stored once, as LAMMPS stores it with `newton_bond on`: `i` is the particle
/// named first on its `Bonds` line (the owner), `j` its partner. 0-based: in a
/// [`crate::system::System`] the slots of its ends, in files their particle numbers
/// (id − 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct BondPair {
    pub i: u32,
    pub j: u32,
}

/// Per-particle scratch for the `lammps` rule, kept between checks so a check allocates
/// nothing.
#[derive(Debug, Default, Clone)]
pub struct Nominations {
    /// Index of the bond each particle nominated, `u32::MAX` for none.
    partner_bond: Vec<u32>,
    /// Squared length of that bond.
    distsq: Vec<f64>,
    touched: Vec<u32>,
}

impl BreakRule {
    /// Indices (into `bonds`) of the bonds that break now, in the candidates' order, given
    /// the candidate bonds: `(bond index, squared length)` of every bond with
    /// `rsq > r_cut²`, in the order LAMMPS walks them (by owner id, each owner's bonds in
    /// their order; the engine sorts them so). `n` is the particle count.
    pub fn select(
        self,
        bonds: &[BondPair],
        candidates: &[(u32, f64)],
        n: usize,
        scratch: &mut Nominations,
        out: &mut Vec<u32>,
    ) {
        out.clear();
        match self {
            BreakRule::All => out.extend(candidates.iter().map(|&(b, _)| b)),
            BreakRule::Lammps => {
                if scratch.partner_bond.len() != n {
                    scratch.partner_bond = vec![u32::MAX; n];
                    scratch.distsq = vec![0.0; n];
                }
                // fix_bond_break.cpp: `if (rsq > distsq[i1]) { partner[i1] = ...}` for
                // both ends, walking the bond list in order (strict >: ties keep the
                // earlier bond).
                for &(b, rsq) in candidates {
                    let bond = bonds[b as usize];
                    for end in [bond.i, bond.j] {
                        let e = end as usize;
                        if rsq > scratch.distsq[e] {
                            if scratch.partner_bond[e] == u32::MAX {
                                scratch.touched.push(end);
                            }
                            scratch.partner_bond[e] = b;
                            scratch.distsq[e] = rsq;
                        }
                    }
                }
                for &(b, _) in candidates {
                    let bond = bonds[b as usize];
                    if scratch.partner_bond[bond.i as usize] == b
                        && scratch.partner_bond[bond.j as usize] == b
                    {
                        out.push(b);
                    }
                }
                for &t in &scratch.touched {
                    scratch.partner_bond[t as usize] = u32::MAX;
                    scratch.distsq[t as usize] = 0.0;
                }
                scratch.touched.clear();
            }
        }
    }
}

/// Squared length `|x_i − x_j|²` of a bond, summed `dx² + dy² + dz²` in that order as
/// LAMMPS does, with `d = x[i] − x[j]`.
#[inline]
pub fn bond_rsq(pos: &[Vector3<f64>], b: BondPair) -> (Vector3<f64>, f64) {
    let d = pos[b.i as usize] - pos[b.j as usize];
    (d, d.x * d.x + d.y * d.y + d.z * d.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(rule: BreakRule, bonds: &[BondPair], cands: &[(u32, f64)], n: usize) -> Vec<u32> {
        let mut s = Nominations::default();
        let mut out = Vec::new();
        rule.select(bonds, cands, n, &mut s, &mut out);
        // scratch is reset: a second call gives the same answer
        let mut again = Vec::new();
        rule.select(bonds, cands, n, &mut s, &mut again);
        assert_eq!(out, again);
        out
    }

    #[test]
    fn chain_of_three_breaks_one_bond_per_check() {
        // 0-1-2, both over-stretched; bond 1 (1-2) is longer: atom 1 nominates it.
        let bonds = [BondPair { i: 0, j: 1 }, BondPair { i: 1, j: 2 }];
        assert_eq!(
            run(BreakRule::Lammps, &bonds, &[(0, 4.0), (1, 4.5)], 3),
            vec![1]
        );
        assert_eq!(
            run(BreakRule::All, &bonds, &[(0, 4.0), (1, 4.5)], 3),
            vec![0, 1]
        );
    }

    #[test]
    fn ties_go_to_the_earlier_bond() {
        let bonds = [BondPair { i: 0, j: 1 }, BondPair { i: 1, j: 2 }];
        assert_eq!(
            run(BreakRule::Lammps, &bonds, &[(0, 4.0), (1, 4.0)], 3),
            vec![0]
        );
    }

    #[test]
    fn both_ends_must_agree() {
        // 0-1 short candidate, 1-2 longer, 2-3 longest: atom 1 picks 1-2, atom 2 picks
        // 2-3: only 2-3 breaks (0 picks 0-1 but 1 does not).
        let bonds = [
            BondPair { i: 0, j: 1 },
            BondPair { i: 1, j: 2 },
            BondPair { i: 2, j: 3 },
        ];
        assert_eq!(
            run(
                BreakRule::Lammps,
                &bonds,
                &[(0, 4.0), (1, 4.5), (2, 5.0)],
                4
            ),
            vec![2]
        );
    }
}
