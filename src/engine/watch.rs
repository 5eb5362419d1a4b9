//! The break watch: the few bonds the next break check has to measure.
//!
//! Stage 2 of the step ([`crate::engine`]) asks which bonds are longer than `r_cut`
//! after the drift. Measuring every bond costs a pass over the bond list and the positions
//! each step. The bond stage measures every bond anyway, one stage earlier, so it lists
//! the bonds that could reach `r_cut` by the next check, and that check measures only
//! those. The list changes which bonds are measured, never which are found: the check's
//! result is the full check's, bond for bond and in the same order.
//!
//! **Why it is exact.** At the bond stage of step n each bond has length `r_n`. The next
//! check sees `r_{n+1} ≤ r_n + |Δx_i| + |Δx_j| ≤ r_n + 2m`, with `m` the largest drift
//! `|dt v|` of step n + 1 (triangle inequality). A bond listed as possibly long is one with
//! `r_n > r_cut − margin`. Every other bond has `r_{n+1} ≤ r_cut − margin + 2m`, within
//! `r_cut` whenever `2m` is below the margin, which the check tests before it trusts the
//! list; when it is not (a first step, a sudden acceleration) the check measures every
//! bond. The margin is four times the largest drift of step n, so the list serves as long
//! as no drift doubles from one step to the next, and it is widened by a slack of 10⁻⁹ σ
//! against rounding in the lengths (relative 10⁻¹⁶) and in the drift (10⁻¹⁴ σ at
//! positions of 100 σ).

use crate::neighbor::rounding_slack as slack;

/// The bonds that may be over-stretched at the next break check, listed by the last bond
/// stage.
#[derive(Debug, Clone, Default)]
pub struct BreakWatch {
    /// Indices into the bond list of the bonds longer than `r_cut − margin` at the last
    /// bond stage, ascending.
    bonds: Vec<u32>,
    /// The margin of that listing (σ); `None` before the first listing (the
    /// fast kernel starts one at every bond stage of a scene whose bonds can break).
    margin: Option<f64>,
}

impl BreakWatch {
    /// Start a listing at a bond stage that follows a step whose largest drift was
    /// `drift` (σ): returns the squared length above which a bond must be listed, and the
    /// list to push its index onto, in bond order. When the margin reaches `r_cut` every
    /// bond is listed (the threshold is −1).
    pub fn start(&mut self, r_cut: f64, drift: f64) -> (f64, &mut Vec<u32>) {
        let margin = 4.0 * drift + slack();
        self.bonds.clear();
        self.margin = Some(margin);
        let floor = r_cut - margin;
        let above = if floor > 0.0 { floor * floor } else { -1.0 };
        (above, &mut self.bonds)
    }

    /// The listed bonds, when they cover a check after a step whose largest drift is
    /// `drift` (σ): every bond not listed is then at most `r_cut` long.
    pub fn covering(&self, drift: f64) -> Option<&[u32]> {
        let margin = self.margin?;
        (2.0 * drift + slack() < margin).then_some(&self.bonds[..])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_listing_covers_drifts_below_half_its_margin_only() {
        let mut w = BreakWatch::default();
        assert!(w.covering(0.0).is_none(), "no listing yet");
        let (sq, list) = w.start(1.5, 0.01);
        assert!((sq - (1.5f64 - 0.04 - slack()).powi(2)).abs() < 1e-12);
        list.push(3);
        assert_eq!(w.covering(0.0199), Some(&[3u32][..]));
        assert!(w.covering(0.02).is_none(), "2m reaches the margin");
        assert_eq!(
            w.start(1.5, 1.0).0,
            -1.0,
            "a margin past r_cut lists every bond"
        );
    }
}
