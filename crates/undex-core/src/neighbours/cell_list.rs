//! Uniform cell list in D dimensions.
//!
//! Cells have edge κ·h_max/2, so every neighbour of a particle lies within two cells of
//! its own along each axis: a block of 5^D cells, (5/2)³ = 15.6 (κh_max)³ in 3D against
//! 27 (κh_max)³ for 3^D cells of edge κ·h_max, about 40 % fewer candidates to test.
//! Of that block a query visits only the cells within its reach (`for_each_in_block`),
//! in 3D 2.5 times the volume of the reach sphere instead of 3.7.
//! Particles are binned with a stable counting sort, so the visiting order
//! (cells in lexicographic order, then particle index) depends on the positions alone.
//! The cells along the first axis are consecutive, so each row of 5 cells of a block is
//! one contiguous run of the binned particles, whose positions and smoothing lengths
//! are copied in that order to be read without indirection. Exact for any h. A row's
//! reach uses the largest h of the cells within `span` of it along the first axis
//! (`row_h_max`), not the set's: where h grows at a free surface, the particles away
//! from it test as many candidates as in a set of uniform h. If the bounding box would
//! need more than 8 cells per particle the cell edge grows, which keeps memory bounded
//! for sparse sets.

use super::{within_pair_reach, NeighbourSearch};

/// Cells per kernel reach κ·h_max: the block extends this many cells to each side.
const CELLS_PER_REACH: f64 = 2.0;

#[derive(Clone, Debug)]
pub struct CellList<const D: usize> {
    half_support: f64,
    origin: [f64; D],
    cell_size: f64,
    /// How many cells to each side a block covers.
    span: isize,
    dims: [usize; D],
    /// cell_start[c]..cell_start[c+1] indexes `sorted` for cell c.
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
    /// Positions and smoothing lengths of the last update in the order of `sorted`.
    sorted_x: Vec<[f64; D]>,
    sorted_h: Vec<f64>,
    cell_of: Vec<u32>,
    fill: Vec<u32>,
    /// For each cell, the largest smoothing length in the cells within `span` of it
    /// along the first axis (0 where all are empty) \[m\].
    row_h_max: Vec<f64>,
    /// Scratch: one line of cells along the first axis.
    line: Vec<f64>,
    /// Absolute slack of the block's distance tests \[m\] (`for_each_in_block`).
    slack: f64,
}

impl<const D: usize> Default for CellList<D> {
    fn default() -> Self {
        CellList {
            half_support: 1.0,
            origin: [0.0; D],
            cell_size: 1.0,
            span: 1,
            dims: [1; D],
            cell_start: Vec::new(),
            sorted: Vec::new(),
            sorted_x: Vec::new(),
            sorted_h: Vec::new(),
            cell_of: Vec::new(),
            fill: Vec::new(),
            row_h_max: Vec::new(),
            line: Vec::new(),
            slack: 0.0,
        }
    }
}

impl<const D: usize> CellList<D> {
    #[inline(always)]
    fn coords(&self, p: &[f64; D]) -> [isize; D] {
        let mut c = [0isize; D];
        for k in 0..D {
            c[k] = floor_to_isize((p[k] - self.origin[k]) / self.cell_size);
        }
        c
    }

    #[inline(always)]
    fn linear(&self, c: &[isize; D]) -> Option<usize> {
        let mut idx = 0usize;
        for k in (0..D).rev() {
            if c[k] < 0 || c[k] as usize >= self.dims[k] {
                return None;
            }
            idx = idx * self.dims[k] + c[k] as usize;
        }
        Some(idx)
    }

    /// Visit (as positions in `sorted`) every particle in a cell of the block within
    /// `span` cells of p's cell along each axis that can hold a point closer to `p` than
    /// `radius(h)`, h the largest smoothing length near the row of cells (`row_h_max`),
    /// in increasing cell index. A row (a run of cells along the first axis) farther
    /// than that from p across the other axes is skipped, and each row is clipped along
    /// the first axis to the cells within reach: in 3D this leaves about half of the 5³
    /// cells. Only candidates that would fail the distance test are dropped, so what
    /// passes, and in which order, is unchanged.
    #[inline(always)]
    fn for_each_in_block<F: FnMut(usize)>(&self, p: &[f64; D], radius: impl Fn(f64) -> f64, mut f: F) {
        self.for_each_row_in_block(p, radius, |run| run.for_each(&mut f));
    }

    /// The same, as runs of consecutive positions in `sorted` (one per row of cells
    /// that can reach p), in increasing order: a caller can loop over a run's slices
    /// of `sorted`, `sorted_x` and `sorted_h` without an index check per candidate.
    #[inline(always)]
    fn for_each_row_in_block<F: FnMut(std::ops::Range<usize>)>(
        &self,
        p: &[f64; D],
        radius: impl Fn(f64) -> f64,
        mut f: F,
    ) {
        let centre = self.coords(p);
        let (span, width) = (self.span, 2 * self.span + 1);
        let rows = (width as usize).pow(D as u32 - 1);
        let e = self.cell_size;
        // The block's extent along the first axis, clipped to the grid.
        let lo = (centre[0] - span).max(0);
        let hi = (centre[0] + span).min(self.dims[0] as isize - 1);
        if lo > hi {
            return;
        }
        for b in 0..rows {
            let mut c = centre;
            let mut rem = b;
            // Offsets −span..=span per axis; the last axis varies slowest, so rows are
            // visited in increasing linear index.
            let mut d2 = 0.0;
            for k in 1..D {
                c[k] += (rem % width as usize) as isize - span;
                rem /= width as usize;
                // Distance from p to the row's cells along axis k.
                let (face_lo, face_hi) = (self.origin[k] + c[k] as f64 * e, self.origin[k] + (c[k] + 1) as f64 * e);
                let d = (face_lo - p[k]).max(p[k] - face_hi).max(0.0);
                d2 += d * d;
            }
            // The row's cell nearest p's along the first axis: its `row_h_max` bounds h
            // over every cell of the row within the block.
            c[0] = centre[0].clamp(lo, hi);
            let Some(near) = self.linear(&c) else {
                continue;
            };
            // Slack for round-off between a particle's binning and the cell bounds below,
            // so that a candidate on a cell face is never dropped.
            let reach = radius(self.row_h_max[near]) + self.slack;
            let r2 = reach * reach;
            if d2 >= r2 {
                continue;
            }
            // The cells along the first axis that reach within √(r² − d²) of p.
            let half_width = (r2 - d2).sqrt();
            let first_cell = floor_to_isize((p[0] - half_width - self.origin[0]) / e).max(lo);
            let last_cell = floor_to_isize((p[0] + half_width - self.origin[0]) / e).min(hi);
            if first_cell > last_cell {
                continue;
            }
            // Cells along the first axis are consecutive.
            let first = (near as isize + first_cell - c[0]) as usize;
            let last = first + (last_cell - first_cell) as usize;
            f(self.cell_start[first] as usize..self.cell_start[last + 1] as usize);
        }
    }

    /// `row_h_max` from the particles' cells: the largest h of each cell, then its
    /// maximum over the `span` cells to each side along the first axis.
    fn fill_row_h_max(&mut self, h: &[f64]) {
        let cells = self.cell_start.len() - 1;
        self.row_h_max.clear();
        self.row_h_max.resize(cells, 0.0);
        for (&c, &h) in self.cell_of.iter().zip(h) {
            let m = &mut self.row_h_max[c as usize];
            *m = m.max(h);
        }
        let (len, span) = (self.dims[0], self.span as usize);
        for line in self.row_h_max.chunks_mut(len) {
            self.line.clear();
            self.line.extend_from_slice(line);
            for (i, m) in line.iter_mut().enumerate() {
                *m = self.line[i.saturating_sub(span)..(i + span + 1).min(len)].iter().cloned().fold(0.0, f64::max);
            }
        }
    }
}

impl<const D: usize> NeighbourSearch<D> for CellList<D> {
    fn memory_bytes(&self) -> usize {
        (self.cell_start.capacity() + self.sorted.capacity() + self.cell_of.capacity() + self.fill.capacity())
            * size_of::<u32>()
            + self.sorted_x.capacity() * size_of::<[f64; D]>()
            + (self.sorted_h.capacity() + self.row_h_max.capacity() + self.line.capacity()) * size_of::<f64>()
    }

    fn update(&mut self, x: &[[f64; D]], h: &[f64], support_factor: f64) {
        let n = x.len();
        self.half_support = 0.5 * support_factor;
        let h_max = h.iter().cloned().fold(0.0, f64::max);
        let (mut lo, mut hi) = crate::vector::bounding_box(x);
        if n == 0 {
            lo = [0.0; D];
            hi = [0.0; D];
        }
        // Slightly over reach/2, so that round-off in the cell coordinates cannot put a
        // pair within reach three cells apart.
        let reach = (support_factor * h_max).max(f64::MIN_POSITIVE);
        let mut size = reach / CELLS_PER_REACH * (1.0 + 1e-12);
        loop {
            let mut total = 1usize;
            for k in 0..D {
                self.dims[k] = (((hi[k] - lo[k]) / size).floor() as usize + 1).max(1);
                total = total.saturating_mul(self.dims[k]);
            }
            if total <= 8 * n.max(1) {
                break;
            }
            size *= 2.0;
        }
        self.origin = lo;
        self.cell_size = size;
        // Round-off in a coordinate is a few ulps of the grid's extent; 1e-9 of it is
        // far above that and far below a cell.
        let extent = (0..D).map(|k| lo[k].abs() + self.dims[k] as f64 * size).fold(0.0, f64::max);
        self.slack = 1e-9 * extent;
        self.span = ((reach / size).ceil() as isize).max(1);
        let cells: usize = self.dims.iter().product();
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        self.cell_of.clear();
        for p in x {
            let c = self.linear(&self.coords(p)).expect("particle inside its own bounding box");
            self.cell_of.push(c as u32);
            self.cell_start[c + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        // Stable counting sort: particles of a cell stay in index order.
        self.fill.clear();
        self.fill.extend_from_slice(&self.cell_start[..cells]);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.fill[c as usize];
            self.sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
        self.sorted_x.clear();
        self.sorted_x.extend(self.sorted.iter().map(|&j| x[j as usize]));
        self.sorted_h.clear();
        self.sorted_h.extend(self.sorted.iter().map(|&j| h[j as usize]));
        self.fill_row_h_max(h);
    }

    fn for_each_neighbour<F: FnMut(usize)>(&self, x: &[[f64; D]], h: &[f64], i: usize, mut f: F) {
        let (hs, xi, hi) = (self.half_support, &x[i], h[i]);
        self.for_each_in_block(
            xi,
            |h_near| hs * (hi + h_near),
            |t| {
                let j = self.sorted[t] as usize;
                if within_pair_reach(xi, &self.sorted_x[t], hs * (hi + self.sorted_h[t])) && j != i {
                    f(j);
                }
            },
        );
    }

    /// Every candidate is written to the next slot, which advances only if it is a
    /// neighbour: no branch on the test (a quarter of the candidates pass, so it would
    /// be mispredicted often).
    fn collect_neighbours(&self, x: &[[f64; D]], h: &[f64], i: usize, before: Option<usize>, out: &mut [u32]) -> usize {
        let (hs, xi, hi) = (self.half_support, &x[i], h[i]);
        // Full lists: every j but i (j > i or j < i); half lists: j > i or j < `before`.
        let (after, below) = (i, before.unwrap_or(i));
        let mut k = 0;
        self.for_each_row_in_block(
            xi,
            |h_near| hs * (hi + h_near),
            |run| {
                let candidates = self.sorted[run.clone()].iter();
                for (&j, (xj, &hj)) in candidates.zip(self.sorted_x[run.clone()].iter().zip(&self.sorted_h[run])) {
                    let within = within_pair_reach(xi, xj, hs * (hi + hj));
                    let wanted = j as usize > after || (j as usize) < below;
                    if let Some(slot) = out.get_mut(k) {
                        *slot = j;
                    }
                    k += (within & wanted) as usize;
                }
            },
        );
        k
    }

    fn for_each_covering<F: FnMut(usize)>(&self, x: &[[f64; D]], h: &[f64], p: &[f64; D], mut f: F) {
        let two_hs = 2.0 * self.half_support;
        self.for_each_in_block(
            p,
            |h_near| two_hs * h_near,
            |t| {
                let j = self.sorted[t] as usize;
                if within_pair_reach(p, &x[j], two_hs * h[j]) {
                    f(j);
                }
            },
        );
    }
}

/// ⌊x⌋ as an integer, the same as `x.floor() as isize` for every x (NaN gives 0, the
/// saturation at the ends is the same): without SSE4.1's rounding instruction, which
/// the baseline x86-64 target lacks, `floor` is a library call, made several times
/// per neighbour query.
#[inline(always)]
fn floor_to_isize(x: f64) -> isize {
    let t = x as isize; // towards zero, saturating
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::floor_to_isize;

    /// Reference: `f64::floor` then the saturating cast, on values around every integer
    /// near zero, signed zeros, non-finite values and values beyond the integer range.
    #[test]
    fn floor_to_isize_is_floor_then_cast() {
        let mut xs = vec![0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, 9.3e18, -9.3e18];
        for k in -1000..=1000 {
            let x = k as f64 * 0.25;
            xs.extend([x, x.next_up(), x.next_down()]);
        }
        for x in xs {
            assert_eq!(floor_to_isize(x), x.floor() as isize, "x = {x:e}");
        }
    }
}
