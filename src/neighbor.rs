//! Neighbour finding: a cell list feeding a half Verlet list with a skin.
//!
//! Every pair within `r_eq + skin` is listed once (as `j > i` under `i`). The list stays
//! valid until some particle has moved more than `skin / 2` since the build, because then
//! no unlisted pair can have come within `r_eq`. A bond break never forces a rebuild:
//! bonded pairs are ordinary pairs for the contact term.

use nalgebra::Vector3;

/// Half neighbour list in compressed rows: the partners of `i` are
/// `list[start[i]..start[i + 1]]`.
#[derive(Debug, Clone, Default)]
pub struct NeighborList {
    /// Listing radius `r_eq + skin` (σ).
    radius: f64,
    /// Skin (σ).
    skin: f64,
    start: Vec<u32>,
    list: Vec<u32>,
    /// Positions at the last build, for the displacement test.
    at_build: Vec<Vector3<f64>>,
    /// Cell list scratch: particles sorted by cell, and each cell's first entry.
    cell_start: Vec<u32>,
    by_cell: Vec<u32>,
    cell_of: Vec<u32>,
    /// Number of builds so far.
    pub builds: u64,
}

impl NeighborList {
    /// An empty list for contact cutoff `cutoff` and `skin` (both σ).
    pub fn new(cutoff: f64, skin: f64) -> Self {
        NeighborList {
            radius: cutoff + skin,
            skin,
            ..Default::default()
        }
    }

    /// Partners `j > i` of particle `i` within the listing radius at the last build.
    #[inline]
    pub fn partners(&self, i: usize) -> &[u32] {
        &self.list[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// Positions at the last build. The list is a pure function of them (partners are
    /// sorted), so rebuilding from these restores it bit for bit, e.g. after a restart.
    pub fn positions_at_build(&self) -> &[Vector3<f64>] {
        &self.at_build
    }

    /// Total number of listed pairs.
    pub fn pair_count(&self) -> usize {
        self.list.len()
    }

    /// True when some particle moved more than `skin / 2` since the last build (or there
    /// was none).
    pub fn needs_rebuild(&self, pos: &[Vector3<f64>]) -> bool {
        if self.at_build.len() != pos.len() {
            return true;
        }
        let limit = 0.25 * self.skin * self.skin;
        pos.iter()
            .zip(&self.at_build)
            .any(|(x, x0)| (x - x0).norm_squared() > limit)
    }

    /// Rebuild from `pos` in O(N): bin particles into cubic cells at least `radius` wide
    /// (wider when the particles are spread thin, so that cells never outnumber 2N), then
    /// list pairs from each particle's own and 26 neighbouring cells.
    pub fn build(&mut self, pos: &[Vector3<f64>]) {
        let n = pos.len();
        self.builds += 1;
        self.at_build.clear();
        self.at_build.extend_from_slice(pos);
        self.start.clear();
        self.list.clear();
        if n == 0 {
            self.start.push(0);
            return;
        }
        let (lo, hi) = bounds(pos);
        let extent = hi - lo;
        let volume = (extent.x + self.radius) * (extent.y + self.radius) * (extent.z + self.radius);
        let size = self.radius.max((volume / (2.0 * n as f64)).cbrt());
        let dims = extent.map(|e| (e / size).floor() as usize + 1);
        let ncell = dims.x * dims.y * dims.z;
        let cell_index = |x: &Vector3<f64>| {
            let c = ((x - lo) / size).map(|v| v as usize);
            let c = Vector3::new(
                c.x.min(dims.x - 1),
                c.y.min(dims.y - 1),
                c.z.min(dims.z - 1),
            );
            ((c.z * dims.y + c.y) * dims.x + c.x) as u32
        };
        // Counting sort of particles by cell.
        self.cell_of.clear();
        self.cell_of.extend(pos.iter().map(cell_index));
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        let mut fill = self.cell_start.clone();
        self.by_cell.clear();
        self.by_cell.resize(n, 0);
        for (i, &c) in self.cell_of.iter().enumerate() {
            self.by_cell[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        let rsq_max = self.radius * self.radius;
        self.start.push(0);
        for i in 0..n {
            let c = self.cell_of[i] as usize;
            let (cx, cy, cz) = (c % dims.x, (c / dims.x) % dims.y, c / (dims.x * dims.y));
            for z in cz.saturating_sub(1)..(cz + 2).min(dims.z) {
                for y in cy.saturating_sub(1)..(cy + 2).min(dims.y) {
                    for x in cx.saturating_sub(1)..(cx + 2).min(dims.x) {
                        let cell = (z * dims.y + y) * dims.x + x;
                        let members = &self.by_cell
                            [self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize];
                        for &j in members {
                            if j as usize > i && (pos[i] - pos[j as usize]).norm_squared() < rsq_max
                            {
                                self.list.push(j);
                            }
                        }
                    }
                }
            }
            // Ascending partners: a deterministic order that does not depend on binning.
            let s = *self.start.last().unwrap() as usize;
            self.list[s..].sort_unstable();
            self.start.push(self.list.len() as u32);
        }
    }
}

/// Axis-aligned bounding box of `pos`.
pub fn bounds(pos: &[Vector3<f64>]) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for x in pos {
        lo = lo.inf(x);
        hi = hi.sup(x);
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    #[test]
    fn lists_exactly_the_pairs_within_radius() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let pos: Vec<Vector3<f64>> = (0..400)
            .map(|_| {
                Vector3::new(
                    rng.random::<f64>() * 8.0,
                    rng.random::<f64>() * 8.0,
                    rng.random::<f64>() * 30.0,
                )
            })
            .collect();
        let mut nl = NeighborList::new(1.12, 0.3);
        nl.build(&pos);
        let mut brute = 0;
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                let within = (pos[i] - pos[j]).norm_squared() < 1.42 * 1.42;
                assert_eq!(within, nl.partners(i).contains(&(j as u32)), "pair {i} {j}");
                brute += within as usize;
            }
        }
        assert_eq!(brute, nl.pair_count());
        assert!(!nl.needs_rebuild(&pos));
        let mut moved = pos.clone();
        moved[17].x += 0.151;
        assert!(nl.needs_rebuild(&moved));
    }
}
