//! Uniform cell list in D dimensions.
//!
//! Cells have edge κ·h/2 for the median h of the set, so a particle of that h finds
//! every neighbour within two cells of its own along each axis: a block of 5^D cells,
//! (5/2)³ = 15.6 (κh)³ in 3D against 27 (κh)³ for 3^D cells of edge κ·h, about 40 %
//! fewer candidates to test. The block extends `span` cells to each side, as many as
//! the largest h needs (at most `MAX_SPAN`: beyond, the cells grow), and a query visits
//! only its cells within its reach (`for_each_in_block`), in 3D 2.5 times the volume
//! of the reach sphere instead of 3.7. A row's reach uses the largest h of the cells
//! within `span` of it along the first axis (`row_h_max`), not the set's: where h grows
//! at a free surface or a corner, the particles away from it test as many candidates
//! as in a set of uniform h.
//! Particles are binned with a stable counting sort, so the visiting order
//! (cells in lexicographic order, then particle index) depends on the positions alone.
//! The cells along the first axis are consecutive, so each row of cells of a block is
//! one contiguous run of the binned particles, whose positions and smoothing lengths
//! are copied in that order to be read without indirection. Exact for any h. If the
//! bounding box would need more than 8 cells per particle the cell edge grows, which
//! keeps memory bounded for sparse sets.

use super::{within_pair_reach, NeighbourSearch};

/// Cells per typical kernel reach κ·h (h the median): a particle of that h searches
/// this many cells to each side.
const CELLS_PER_REACH: f64 = 2.0;

/// The most cells a search may extend to each side: where h varies much, the cells grow
/// to κ·h_max / `MAX_SPAN`, which bounds the rows a query visits ((2·4 + 1)² in 3D).
const MAX_SPAN: isize = 4;
const MAX_WIDTH: usize = 2 * MAX_SPAN as usize + 1;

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
    /// Scratch: the smoothing lengths, for their median.
    scratch: Vec<f64>,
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
            scratch: Vec::new(),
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
        let span = self.span;
        let width = (2 * span + 1) as usize;
        debug_assert!(span <= MAX_SPAN);
        let e = self.cell_size;
        // The block's extent along the first axis, clipped to the grid.
        let lo = (centre[0] - span).max(0);
        let hi = (centre[0] + span).min(self.dims[0] as isize - 1);
        if lo > hi {
            return;
        }
        // Per axis k ≥ 1 and offset o (cells −span + o from p's): the squared distance
        // from p to that layer of cells, infinite where the layer is off the grid; and
        // the stride of axis k in the cells' linear index.
        let mut layer_d2 = [[0.0; MAX_WIDTH]; D];
        let mut stride = [1usize; D];
        for k in 1..D {
            stride[k] = stride[k - 1] * self.dims[k - 1];
            for (o, d2) in layer_d2[k][..width].iter_mut().enumerate() {
                let c = centre[k] + o as isize - span;
                *d2 = if c < 0 || c as usize >= self.dims[k] {
                    f64::INFINITY
                } else {
                    let (face_lo, face_hi) = (self.origin[k] + c as f64 * e, self.origin[k] + (c + 1) as f64 * e);
                    let d = (face_lo - p[k]).max(p[k] - face_hi).max(0.0);
                    d * d
                };
            }
        }
        // The row's cell nearest p's along the first axis: its `row_h_max` bounds h over
        // every cell of the row within the block.
        let near_0 = centre[0].clamp(lo, hi);
        // Offsets of the row along axes 1.. (an odometer, axis 1 fastest), so that rows
        // are visited in increasing linear index.
        let mut offset = [0usize; D];
        loop {
            let mut d2 = 0.0;
            let mut near = near_0 as usize;
            for k in 1..D {
                d2 += layer_d2[k][offset[k]];
                near += (centre[k] + offset[k] as isize - span).max(0) as usize * stride[k];
            }
            // (An infinite d2 marks a row off the grid: skipped by the test below.)
            if d2 < f64::INFINITY {
                if let Some(run) = self.row_run(p, near, near_0, lo, hi, d2, &radius) {
                    f(run);
                }
            }
            let mut k = 1;
            while k < D {
                offset[k] += 1;
                if offset[k] < width {
                    break;
                }
                offset[k] = 0;
                k += 1;
            }
            if k == D {
                return;
            }
        }
    }

    /// The run of `sorted` of the row whose cell nearest p along the first axis is
    /// `near` (first-axis coordinate `near_0`, the block spanning cells `lo..=hi` along
    /// it), at squared distance `d2` from p across the other axes: its cells within
    /// reach of p, `None` if there are none.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn row_run(
        &self,
        p: &[f64; D],
        near: usize,
        near_0: isize,
        lo: isize,
        hi: isize,
        d2: f64,
        radius: &impl Fn(f64) -> f64,
    ) -> Option<std::ops::Range<usize>> {
        let e = self.cell_size;
        // Slack for round-off between a particle's binning and the cell bounds below, so
        // that a candidate on a cell face is never dropped.
        let reach = radius(self.row_h_max[near]) + self.slack;
        let r2 = reach * reach;
        if d2 >= r2 {
            return None;
        }
        // The cells along the first axis that reach within √(r² − d²) of p.
        let half_width = (r2 - d2).sqrt();
        let first_cell = floor_to_isize((p[0] - half_width - self.origin[0]) / e).max(lo);
        let last_cell = floor_to_isize((p[0] + half_width - self.origin[0]) / e).min(hi);
        if first_cell > last_cell {
            return None;
        }
        // Cells along the first axis are consecutive.
        let first = (near as isize + first_cell - near_0) as usize;
        let last = first + (last_cell - first_cell) as usize;
        Some(self.cell_start[first] as usize..self.cell_start[last + 1] as usize)
    }

    /// `collect_neighbours` of the particle at `xi` with smoothing length `hi`, keeping
    /// the candidates j for which `wanted(j)`.
    #[inline(always)]
    fn collect_wanted(&self, xi: &[f64; D], hi: f64, wanted: impl Fn(u32) -> bool, out: &mut [u32]) -> usize {
        let hs = self.half_support;
        let mut k = 0;
        self.for_each_row_in_block(
            xi,
            |h_near| hs * (hi + h_near),
            |run| {
                let candidates = (&self.sorted[run.clone()], &self.sorted_x[run.clone()], &self.sorted_h[run]);
                k = collect_run(candidates, xi, hi, hs, &wanted, out, k);
            },
        );
        k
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
            + (self.sorted_h.capacity() + self.row_h_max.capacity() + self.line.capacity() + self.scratch.capacity())
                * size_of::<f64>()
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
        // Cells for the typical reach (the median h's), the span for the largest: a few
        // particles with a large h (at a free surface, a corner) then lengthen the
        // search of those near them only, not of every particle.
        let reach = (support_factor * h_max).max(f64::MIN_POSITIVE);
        self.scratch.clear();
        self.scratch.extend_from_slice(h);
        let h_median = if n == 0 { h_max } else { *self.scratch.select_nth_unstable_by(n / 2, f64::total_cmp).1 };
        let typical = (support_factor * h_median).max(f64::MIN_POSITIVE);
        // Slightly over the exact ratios, so that round-off in the cell coordinates
        // cannot put a pair within reach a cell farther apart than the span.
        let mut size = (typical / CELLS_PER_REACH).max(reach / MAX_SPAN as f64) * (1.0 + 1e-12);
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
        // span·size ≥ reach·(1 + 1e-13) whatever the ratio, a margin for round-off; where
        // size came from reach (uniform h, or the cap), reach/size = span/(1 + 1e-12)
        // and the margin does not round it up to span + 1.
        self.span = (((reach / size) * (1.0 + 1e-13)).ceil() as isize).max(1);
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

    /// Run by run of cells, the kept candidates of each found by a bit mask
    /// (`collect_run`).
    fn collect_neighbours(&self, x: &[[f64; D]], h: &[f64], i: usize, before: Option<usize>, out: &mut [u32]) -> usize {
        let (xi, hi, me) = (&x[i], h[i], i as u32);
        // Full lists: every j but i; half lists: j > i or j < `before`.
        match before {
            None => self.collect_wanted(xi, hi, |j| j != me, out),
            Some(b) => self.collect_wanted(xi, hi, |j| j > me || j < b as u32, out),
        }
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

/// The candidates of one run of cells within reach of the particle at `xi` (smoothing
/// length `hi`) and `wanted`, i.e. those `collect_neighbours` keeps, written to
/// `out` from slot `k` on (as many as it has room for); returns the next free slot.
/// Candidates are tested in groups of up to 64 into a bit mask, and only the kept ones
/// are written: a loop that wrote every candidate and advanced on the test was twice as
/// slow on the 3D benchmark lattice (a store per candidate, to a moving slot), and a
/// branch on the test is mispredicted often (a quarter of the candidates pass).
#[inline(always)]
fn collect_run<const D: usize>(
    candidates: (&[u32], &[[f64; D]], &[f64]),
    xi: &[f64; D],
    hi: f64,
    half_support: f64,
    wanted: &impl Fn(u32) -> bool,
    out: &mut [u32],
    mut k: usize,
) -> usize {
    let (ids, xs, hs) = candidates;
    for ((ids, xs), hs) in ids.chunks(64).zip(xs.chunks(64)).zip(hs.chunks(64)) {
        let mut kept = 0u64;
        for (t, (&j, (xj, &hj))) in ids.iter().zip(xs.iter().zip(hs)).enumerate() {
            let within = within_pair_reach(xi, xj, half_support * (hi + hj));
            kept |= ((within & wanted(j)) as u64) << t;
        }
        while kept != 0 {
            let t = kept.trailing_zeros() as usize;
            kept &= kept - 1;
            if let Some(slot) = out.get_mut(k) {
                *slot = ids[t];
            }
            k += 1;
        }
    }
    k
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
