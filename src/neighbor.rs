//! Neighbour finding: a cell list feeding a half Verlet list with a skin.
//!
//! Every pair within `r_eq + skin` is listed once, under one of its two particles. The list
//! stays valid until some particle has moved more than `skin / 2` since the build, because
//! then no unlisted pair can have come within `r_eq`. A bond break never forces a rebuild:
//! bonded pairs are ordinary pairs for the contact term.

use nalgebra::Vector3;

/// Half neighbour list in compressed rows, one row per particle in cell order: row `s`
/// belongs to particle `by_cell[s]` and holds `list[start[s]..start[s + 1]]`.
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
    /// Particles in cell order, each particle's place in it, and each cell's first place.
    by_cell: Vec<u32>,
    slot_of: Vec<u32>,
    cell_start: Vec<u32>,
    /// Scratch: each particle's cell, and positions in cell order for contiguous scans.
    cell_of: Vec<u32>,
    binned: Vec<Vector3<f64>>,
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

    /// Partners of particle `i` within the listing radius at the last build (each pair
    /// appears under one of its two particles).
    pub fn partners(&self, i: usize) -> &[u32] {
        self.row(self.slot_of[i] as usize)
    }

    /// Every particle with its partners, in cell order (the order the force loop walks).
    pub fn rows(&self) -> impl Iterator<Item = (usize, &[u32])> + '_ {
        self.by_cell
            .iter()
            .enumerate()
            .map(|(s, &i)| (i as usize, self.row(s)))
    }

    #[inline]
    fn row(&self, s: usize) -> &[u32] {
        &self.list[self.start[s] as usize..self.start[s + 1] as usize]
    }

    /// Positions at the last build. The list is a pure function of them, so rebuilding
    /// from these restores it bit for bit, e.g. after a restart.
    pub fn positions_at_build(&self) -> &[Vector3<f64>] {
        &self.at_build
    }

    /// Total number of listed pairs.
    pub fn pair_count(&self) -> usize {
        self.list.len()
    }

    /// True when some particle of `pos` has moved more than `skin / 2` since the last
    /// build (or there was none): the neighbour decision. Every particle is tested, with
    /// no early exit, so the loop runs branch-free.
    pub fn needs_rebuild(&self, pos: &[Vector3<f64>]) -> bool {
        let limit = 0.25 * self.skin * self.skin;
        if pos.len() != self.at_build.len() {
            return true;
        }
        let mut moved = false;
        for (x, x0) in pos.iter().zip(&self.at_build) {
            let (dx, dy, dz) = (x.x - x0.x, x.y - x0.y, x.z - x0.z);
            moved |= dx * dx + dy * dy + dz * dz > limit;
        }
        moved
    }

    /// Rebuild from `pos` in O(N). Particles are binned into cubic cells at least
    /// `radius` wide (wider when they are spread thin, so that cells never outnumber 2N)
    /// by a counting sort, and their positions copied in cell order so that each cell is
    /// scanned from contiguous memory. Cell by cell, each particle is paired with the
    /// particles after it in its own cell and those in the 13 forward neighbour cells, so
    /// each pair is found once. The result is a pure function of `pos`.
    pub fn build(&mut self, pos: &[Vector3<f64>]) {
        self.builds += 1;
        self.at_build.clear();
        self.at_build.extend_from_slice(pos);
        self.start.clear();
        self.list.clear();
        self.start.push(0);
        self.by_cell.clear();
        self.slot_of.clear();
        if pos.is_empty() {
            return;
        }
        let grid = Grid::of(pos, self.radius);
        self.bin(pos, &grid);
        self.pair_cells(&grid);
    }

    /// Counting sort of the particles by cell: `by_cell`, `slot_of`, `cell_start` and the
    /// positions in cell order, `binned`.
    fn bin(&mut self, pos: &[Vector3<f64>], grid: &Grid) {
        let (n, ncell) = (pos.len(), grid.cells());
        self.cell_of.clear();
        self.cell_of.extend(pos.iter().map(|x| grid.cell_of(x)));
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.by_cell.resize(n, 0);
        self.slot_of.resize(n, 0);
        self.binned.clear();
        self.binned.resize(n, Vector3::zeros());
        for (i, &c) in self.cell_of.iter().enumerate() {
            // `cell_start[c]` serves as the fill pointer of cell c, then is restored below.
            let slot = self.cell_start[c as usize] as usize;
            self.cell_start[c as usize] += 1;
            self.by_cell[slot] = i as u32;
            self.slot_of[i] = slot as u32;
            self.binned[slot] = pos[i];
        }
        for c in (1..=ncell).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// The rows, cell by cell in cell order: each particle with the later particles of
    /// its own cell, then those of the 13 forward cells in [`forward_cells`] order.
    fn pair_cells(&mut self, grid: &Grid) {
        let rsq_max = self.radius * self.radius;
        let offsets = forward_cells();
        let mut ranges = Vec::with_capacity(offsets.len());
        for c in 0..grid.cells() {
            let (first, end) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
            if first == end {
                continue;
            }
            ranges.clear();
            let mut span = 0;
            for cell in offsets.iter().filter_map(|&o| grid.offset(c, o)) {
                let (a, b) = (
                    self.cell_start[cell] as usize,
                    self.cell_start[cell + 1] as usize,
                );
                if a < b {
                    ranges.push(a..b);
                    span += b - a;
                }
            }
            for s in first..end {
                let xi = self.binned[s];
                // Branch-free: every candidate is written, and kept only if within range
                // (about one in seven is, so a branch would mispredict often).
                let mut len = self.list.len();
                self.list.resize(len + span + (end - s - 1), 0);
                for r in std::iter::once(s + 1..end).chain(ranges.iter().cloned()) {
                    for (x, &j) in self.binned[r.clone()].iter().zip(&self.by_cell[r]) {
                        self.list[len] = j;
                        len += usize::from((xi - x).norm_squared() < rsq_max);
                    }
                }
                self.list.truncate(len);
                self.start.push(len as u32);
            }
        }
    }
}

/// The cell grid of one build: origin, cell size and cells per axis.
struct Grid {
    lo: Vector3<f64>,
    size: f64,
    dims: Vector3<usize>,
}

impl Grid {
    /// Cubic cells at least `radius` wide over the bounding box of `pos`, wider when the
    /// particles are spread thin so that cells never outnumber 2N. At most 2N + 1 cells
    /// along an axis: positions that have run off to huge or non-finite values (a blow-up,
    /// reported by the run) land in the edge cells instead of overflowing the count.
    fn of(pos: &[Vector3<f64>], radius: f64) -> Grid {
        let n = pos.len() as f64;
        let (lo, hi) = bounds(pos);
        let extent = hi - lo;
        let volume = (extent.x + radius) * (extent.y + radius) * (extent.z + radius);
        let size = radius.max((volume / (2.0 * n)).cbrt());
        let dims = extent.map(|e| (e / size).floor().clamp(0.0, 2.0 * n) as usize + 1);
        Grid { lo, size, dims }
    }

    fn cells(&self) -> usize {
        self.dims.x * self.dims.y * self.dims.z
    }

    /// Index of the cell holding `x`, `(z · ny + y) · nx + x`.
    fn cell_of(&self, x: &Vector3<f64>) -> u32 {
        let c = ((x - self.lo) / self.size).map(|v| v as usize);
        let d = &self.dims;
        let c = Vector3::new(c.x.min(d.x - 1), c.y.min(d.y - 1), c.z.min(d.z - 1));
        ((c.z * d.y + c.y) * d.x + c.x) as u32
    }

    /// The cell at offset `(dz, dy, dx)` from cell `c`, if inside the grid.
    fn offset(&self, c: usize, (dz, dy, dx): (isize, isize, isize)) -> Option<usize> {
        let d = &self.dims;
        let (x, y, z) = (
            (c % d.x) as isize + dx,
            ((c / d.x) % d.y) as isize + dy,
            (c / (d.x * d.y)) as isize + dz,
        );
        let inside = x >= 0 && y >= 0 && x < d.x as isize && y < d.y as isize && z < d.z as isize;
        inside.then(|| (z as usize * d.y + y as usize) * d.x + x as usize)
    }
}

/// The 13 neighbour-cell offsets `(dz, dy, dx)` lexicographically after `(0, 0, 0)`, in
/// that order: with the own cell, each pair of cells is visited once.
fn forward_cells() -> [(isize, isize, isize); 13] {
    let mut out = [(0, 0, 0); 13];
    let mut k = 0;
    for dz in 0..=1 {
        for dy in -1..=1 {
            for dx in -1..=1 {
                if (dz, dy, dx) > (0, 0, 0) {
                    out[k] = (dz, dy, dx);
                    k += 1;
                }
            }
        }
    }
    out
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
                let listed = nl.partners(i).contains(&(j as u32)) as usize
                    + nl.partners(j).contains(&(i as u32)) as usize;
                assert_eq!(within as usize, listed, "pair {i} {j}");
                brute += within as usize;
            }
        }
        assert_eq!(brute, nl.pair_count());
        assert!(!nl.needs_rebuild(&pos));
        let mut moved = pos.clone();
        moved[17].x += 0.149;
        assert!(!nl.needs_rebuild(&moved));
        moved[17].x += 0.002;
        assert!(nl.needs_rebuild(&moved));
        assert!(nl.needs_rebuild(&pos[1..]));
    }
}
