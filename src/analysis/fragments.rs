//! Fragments: connected components of the intact bond graph.
//!
//! The model is mono-disperse, so a fragment's mass is its particle count times m. Its
//! size is the diameter of the sphere of equal volume, each particle standing for one
//! lattice cube r_eq³: `L = (6 n r_eq³ / π)^(1/3)`.
//!
//! The cumulative distribution `N(≥L)` is compared with the NASA Standard Breakup Model
//! for collisions, `N(L_c) = 0.1 M^0.75 L_c^−1.71` (Johnson, Krisko, Liou & Anz-Meador,
//! "NASA's new breakup model of EVOLVE 4.0", Adv. Space Res. 28(9), 1377–1384, 2001):
//! the slope of `log N` against `log L`, fitted over fragments of at least
//! [`MIN_FIT_PARTICLES`] particles, stands beside −1.71.

use serde::Serialize;

/// The NASA Standard Breakup Model's collision exponent of `N(≥L_c)`.
pub const NASA_SBM_SLOPE: f64 = -1.71;

/// Fragments smaller than this are below the model's resolution and left out of the
/// slope fit (single particles and pairs are the lattice, not fracture).
pub const MIN_FIT_PARTICLES: usize = 3;

/// Component label of every particle (0..count), from union–find over `bonds` (0-based
/// particle pairs). Labels follow the lowest particle index of each fragment.
pub fn components(n: usize, bonds: &[[u32; 2]]) -> Vec<u32> {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn root(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            let up = parent[parent[i as usize] as usize];
            parent[i as usize] = up;
            i = up;
        }
        i
    }
    for &[a, b] in bonds {
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            parent[hi as usize] = lo;
        }
    }
    let mut label = vec![u32::MAX; n];
    let mut next = 0;
    let mut out = vec![0; n];
    for (i, o) in out.iter_mut().enumerate() {
        let r = root(&mut parent, i as u32) as usize;
        if label[r] == u32::MAX {
            label[r] = next;
            next += 1;
        }
        *o = label[r];
    }
    out
}

/// One bin of the mass histogram: fragments of `min..=max` particles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bin {
    pub min: usize,
    pub max: usize,
    pub fragments: usize,
    /// Mass in these fragments over the mass of the whole set.
    pub mass_fraction: f64,
}

/// Fragment statistics of one set of particles (a body, or the whole scene).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FragmentStats {
    /// Particles in the set.
    pub particles: usize,
    /// Number of fragments (single particles count).
    pub count: usize,
    /// Largest fragment mass over the set's mass.
    pub largest_fraction: f64,
    /// Degree of fragmentation `1 − m_largest / m_set`: 0 intact, → 1 pulverised.
    pub degree: f64,
    /// Mass histogram in octaves: 1, 2–3, 4–7, 8–15, … particles.
    pub histogram: Vec<Bin>,
    /// Cumulative size distribution: (L in σ, N(≥L)), L descending.
    pub cumulative: Vec<(f64, usize)>,
    /// Least-squares slope of log N(≥L) against log L over fragments of at least
    /// `MIN_FIT_PARTICLES` particles; None with fewer than 3 distinct sizes.
    pub slope: Option<f64>,
}

/// Particle counts of the fragments among the particles `members` (indices), given the
/// component labels.
pub fn sizes(label: &[u32], members: impl Iterator<Item = usize>) -> Vec<usize> {
    let mut count = std::collections::HashMap::new();
    for i in members {
        *count.entry(label[i]).or_insert(0usize) += 1;
    }
    let mut s: Vec<usize> = count.into_values().collect();
    s.sort_unstable_by(|a, b| b.cmp(a));
    s
}

/// Equivalent-sphere diameter of `n` lattice cubes of side `r_eq` (σ).
pub fn size_of(n: usize, r_eq: f64) -> f64 {
    (6.0 * n as f64 * r_eq.powi(3) / std::f64::consts::PI).cbrt()
}

/// Statistics of fragments with particle counts `sizes` (any order).
pub fn stats(sizes: &[usize], r_eq: f64) -> FragmentStats {
    let mut s = sizes.to_vec();
    s.sort_unstable_by(|a, b| b.cmp(a));
    let total: usize = s.iter().sum();
    let largest = s.first().copied().unwrap_or(0);
    let frac = |m: usize| {
        if total == 0 {
            0.0
        } else {
            m as f64 / total as f64
        }
    };
    let mut histogram = Vec::new();
    let mut lo = 1;
    while lo <= largest {
        let hi = 2 * lo - 1;
        let in_bin: Vec<usize> = s.iter().copied().filter(|&n| n >= lo && n <= hi).collect();
        histogram.push(Bin {
            min: lo,
            max: hi,
            fragments: in_bin.len(),
            mass_fraction: frac(in_bin.iter().sum()),
        });
        lo *= 2;
    }
    // N(≥L) at each distinct size, largest first.
    let mut cumulative: Vec<(f64, usize)> = Vec::new();
    for (k, &n) in s.iter().enumerate() {
        if s.get(k + 1) != Some(&n) {
            cumulative.push((size_of(n, r_eq), k + 1));
        }
    }
    let fit: Vec<(f64, f64)> = s
        .iter()
        .enumerate()
        .filter(|&(k, &n)| n >= MIN_FIT_PARTICLES && s.get(k + 1) != Some(&n))
        .map(|(k, &n)| (size_of(n, r_eq).ln(), ((k + 1) as f64).ln()))
        .collect();
    FragmentStats {
        particles: total,
        count: s.len(),
        largest_fraction: frac(largest),
        degree: if total == 0 { 0.0 } else { 1.0 - frac(largest) },
        histogram,
        cumulative,
        slope: slope(&fit),
    }
}

/// Least-squares slope of y on x; None with fewer than 3 points or no spread in x.
fn slope(p: &[(f64, f64)]) -> Option<f64> {
    if p.len() < 3 {
        return None;
    }
    let n = p.len() as f64;
    let (mx, my) = (
        p.iter().map(|q| q.0).sum::<f64>() / n,
        p.iter().map(|q| q.1).sum::<f64>() / n,
    );
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_of_two_chains_and_a_loner() {
        // 0-1-2, 3, 4-5 (bond given high index first).
        let label = components(6, &[[0, 1], [1, 2], [5, 4]]);
        assert_eq!(label, vec![0, 0, 0, 1, 2, 2]);
        assert_eq!(sizes(&label, 0..6), vec![3, 2, 1]);
    }

    #[test]
    fn intact_body_has_degree_zero_and_dust_degree_near_one() {
        let s = stats(&[1000], 1.0);
        assert_eq!((s.count, s.largest_fraction, s.degree), (1, 1.0, 0.0));
        let dust = stats(&[1; 1000], 1.0);
        assert_eq!(dust.count, 1000);
        assert!((dust.degree - 0.999).abs() < 1e-12);
        assert_eq!(dust.histogram.len(), 1);
        assert_eq!(dust.histogram[0].fragments, 1000);
    }

    #[test]
    fn histogram_octaves_hold_all_mass() {
        let s = stats(&[9, 5, 4, 3, 1, 1], 1.0);
        let bins: Vec<(usize, usize, usize)> = s
            .histogram
            .iter()
            .map(|b| (b.min, b.max, b.fragments))
            .collect();
        assert_eq!(bins, vec![(1, 1, 2), (2, 3, 1), (4, 7, 2), (8, 15, 1)]);
        let m: f64 = s.histogram.iter().map(|b| b.mass_fraction).sum();
        assert!((m - 1.0).abs() < 1e-12);
        assert!((s.histogram[2].mass_fraction - 9.0 / 23.0).abs() < 1e-12);
    }

    #[test]
    fn slope_of_a_constructed_power_law_is_recovered() {
        // Fragments with N(≥L) = C L^-b exactly: the k-th largest (k = 1..) has size
        // L_k = L_1 k^(-1/b), i.e. n_k ∝ L_k³ = n_1 k^(-3/b). With b = 1.71 and rounding
        // to whole particles, the fit returns about -1.71.
        let b = 1.71;
        let sizes: Vec<usize> = (1..=400)
            .map(|k| (2.0e5 * (k as f64).powf(-3.0 / b)).round() as usize)
            .filter(|&n| n >= 1)
            .collect();
        let s = stats(&sizes, 1.0);
        let fit = s.slope.unwrap();
        assert!((fit + b).abs() < 0.05, "slope {fit}");
    }

    #[test]
    fn equivalent_size_of_one_cube_has_its_volume() {
        let l = size_of(1, 2.0);
        assert!((std::f64::consts::PI / 6.0 * l.powi(3) - 8.0).abs() < 1e-12);
    }
}
