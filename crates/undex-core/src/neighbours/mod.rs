//! Neighbour search with variable smoothing length.
//!
//! Two particles i, j interact when |x_i − x_j| < κ h_ij with h_ij = (h_i + h_j)/2 and κ
//! the kernel's support factor (2 for the cubic spline), i.e. when
//! |x_i − x_j| < R_i + R_j with reach R = κ h / 2. A point p (a gauge) sees particle j
//! when |p − x_j| < κ h_j = 2 R_j.
//!
//! Implementations:
//! * `SortedSweep` (1D): exact for any distribution of h, O(neighbours) per query, on
//!   particles sorted by position; used by every 1D run.
//! * `CellList` (any D): uniform cells of size κ·h/2 (median h); exact for any h, efficient when
//!   h varies little; used in 2D and 3D.
//! * `BruteForce`: O(N) per query, kept as the test oracle.
//!
//! All visit neighbours in an order fixed by the positions alone, so sums over
//! neighbours are reproducible bit for bit whatever the number of threads.

mod brute_force;
mod cell_list;
mod lists;
mod morton;
mod skin;
mod sorted_sweep;

pub use brute_force::BruteForce;
pub use cell_list::CellList;
pub use lists::NeighbourLists;
pub use morton::morton_order;
pub use skin::Skin;
pub use sorted_sweep::SortedSweep;

/// A neighbour search structure over one set of positions and smoothing lengths.
pub trait NeighbourSearch<const D: usize>: Send + Sync {
    /// Rebuild for positions `x` \[m\] and smoothing lengths `h` \[m\]; `support_factor` is κ.
    /// Reuses its buffers: no allocation once they are large enough.
    fn update(&mut self, x: &[[f64; D]], h: &[f64], support_factor: f64);

    /// Call `f(j)` for every j ≠ i within reach of particle i; `x` and `h` are those of
    /// the last `update`.
    fn for_each_neighbour<F: FnMut(usize)>(&self, x: &[[f64; D]], h: &[f64], i: usize, f: F);

    /// The same, restricted to j > i or j < `before` (the half of each pair that a
    /// loop visiting every pair once needs, plus the entries before index `before`,
    /// ghosts, that are never visited themselves). In the same order as
    /// `for_each_neighbour`.
    fn for_each_later_neighbour<F: FnMut(usize)>(&self, x: &[[f64; D]], h: &[f64], i: usize, before: usize, mut f: F) {
        self.for_each_neighbour(x, h, i, |j| {
            if j > i || j < before {
                f(j)
            }
        });
    }

    /// Write the neighbours of i into `out` in visiting order, as many as it has room
    /// for, and return how many there are: all of them, or with `before` given those of
    /// `for_each_later_neighbour`. A search may override it with a loop that does not
    /// branch on each candidate.
    fn collect_neighbours(&self, x: &[[f64; D]], h: &[f64], i: usize, before: Option<usize>, out: &mut [u32]) -> usize {
        let mut k = 0;
        let put = |j: usize| {
            if k < out.len() {
                out[k] = j as u32;
            }
            k += 1;
        };
        match before {
            Some(b) => self.for_each_later_neighbour(x, h, i, b, put),
            None => self.for_each_neighbour(x, h, i, put),
        }
        k
    }

    /// Call `f(j)` for every particle j whose kernel support covers the point `p`.
    fn for_each_covering<F: FnMut(usize)>(&self, x: &[[f64; D]], h: &[f64], p: &[f64; D], f: F);

    /// Bytes held by the structure's buffers.
    fn memory_bytes(&self) -> usize {
        0
    }
}

#[inline(always)]
pub(crate) fn within_pair_reach<const D: usize>(xi: &[f64; D], xj: &[f64; D], reach: f64) -> bool {
    let mut r2 = 0.0;
    for k in 0..D {
        let d = xi[k] - xj[k];
        r2 += d * d;
    }
    r2 < reach * reach
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers (SplitMix64) so the test inputs are fixed.
    struct SplitMix(u64);
    impl SplitMix {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn collect<const D: usize, S: NeighbourSearch<D>>(s: &S, x: &[[f64; D]], h: &[f64]) -> Vec<Vec<usize>> {
        (0..x.len())
            .map(|i| {
                let mut v = Vec::new();
                s.for_each_neighbour(x, h, i, |j| v.push(j));
                v.sort_unstable();
                v
            })
            .collect()
    }

    fn cloud<const D: usize>(n: usize, seed: u64, h_spread: f64) -> (Vec<[f64; D]>, Vec<f64>) {
        let mut rng = SplitMix(seed);
        let mut x = Vec::with_capacity(n);
        let mut h = Vec::with_capacity(n);
        let spacing = (1.0 / n as f64).powf(1.0 / D as f64);
        for _ in 0..n {
            let mut p = [0.0; D];
            for c in p.iter_mut() {
                *c = rng.next();
            }
            x.push(p);
            // h varies by a factor `h_spread` across particles
            h.push(1.5 * spacing * (1.0 + (h_spread - 1.0) * rng.next()));
        }
        (x, h)
    }

    fn check_equal_to_brute_force<const D: usize, S: NeighbourSearch<D>>(s: S, n: usize, h_spread: f64) {
        let (x, h) = cloud::<D>(n, 7 + D as u64, h_spread);
        check_cloud_against_brute_force(s, x, h);
    }

    fn check_cloud_against_brute_force<const D: usize, S: NeighbourSearch<D>>(
        mut s: S,
        mut x: Vec<[f64; D]>,
        h: Vec<f64>,
    ) {
        let n = x.len();
        if D == 1 {
            // The 1D sweep works on sorted positions (the engine keeps them sorted).
            x.sort_by(|a, b| a[0].partial_cmp(&b[0]).unwrap());
        }
        let mut oracle = BruteForce::default();
        oracle.update(&x, &h, 2.0);
        s.update(&x, &h, 2.0);
        let expected = collect(&oracle, &x, &h);
        assert_eq!(collect(&s, &x, &h), expected);
        // The lists the pair loops read hold the same sets; the half lists (entries
        // before `before` taken as ghosts) the later neighbours and those ghosts.
        // The lists hold them in the search's visiting order (the order of every sum).
        let mut lists = NeighbourLists::default();
        lists.build(&s, &x, &h, 0, x.len(), false);
        for (i, want) in expected.iter().enumerate() {
            let mut visited = Vec::new();
            s.for_each_neighbour(&x, &h, i, |j| visited.push(j));
            let mut v: Vec<usize> = lists.of(i).iter().map(|&j| j as usize).collect();
            assert_eq!(v, visited);
            v.sort_unstable();
            assert_eq!(&v, want);
        }
        let before = n / 10;
        lists.build(&s, &x, &h, before, x.len() - before, true);
        for (i, want) in expected.iter().enumerate().skip(before) {
            let mut v: Vec<usize> = lists.of(i).iter().map(|&j| j as usize).collect();
            v.sort_unstable();
            let half: Vec<usize> = want.iter().copied().filter(|&j| j > i || j < before).collect();
            assert_eq!(v, half);
        }
        let total: usize = expected.iter().map(|v| v.len()).sum();
        assert!(total > 2 * n, "the test cloud must have neighbours ({total})");
        // Point queries (gauges).
        let mut rng = SplitMix(99);
        for _ in 0..50 {
            let mut p = [0.0; D];
            for c in p.iter_mut() {
                *c = rng.next();
            }
            let mut a = Vec::new();
            let mut b = Vec::new();
            oracle.for_each_covering(&x, &h, &p, |j| a.push(j));
            s.for_each_covering(&x, &h, &p, |j| b.push(j));
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, b);
        }
    }

    /// Oracle: brute force. Measure: identical neighbour sets. Tolerance: none (exact).
    #[test]
    fn sorted_sweep_equals_brute_force_1d_variable_h() {
        check_equal_to_brute_force::<1, _>(SortedSweep::default(), 2000, 1.0);
        check_equal_to_brute_force::<1, _>(SortedSweep::default(), 2000, 20.0);
    }

    #[test]
    fn cell_list_equals_brute_force_1d_2d_3d_variable_h() {
        check_equal_to_brute_force::<1, _>(CellList::<1>::default(), 2000, 4.0);
        check_equal_to_brute_force::<2, _>(CellList::<2>::default(), 2000, 4.0);
        check_equal_to_brute_force::<3, _>(CellList::<3>::default(), 3000, 4.0);
        check_equal_to_brute_force::<3, _>(CellList::<3>::default(), 3000, 1.0);
    }

    /// A few particles with a much larger h than the rest (a free surface's corners,
    /// or a sparse far region): the cells follow the median h, the blocks the largest
    /// (1 in 50 at 3×, a span of 6 capped at `MAX_SPAN`; 1 in 200 at 20×, cells grown).
    /// Oracle: brute force. Measure: identical neighbour sets, lists in visiting order,
    /// point queries. Tolerance: none (exact).
    #[test]
    fn cell_list_equals_brute_force_with_a_few_large_smoothing_lengths() {
        for (every, factor) in [(50, 3.0), (200, 20.0)] {
            let (x, mut h) = cloud::<3>(3000, 11, 1.2);
            for hi in h.iter_mut().step_by(every) {
                *hi *= factor;
            }
            check_cloud_against_brute_force(CellList::<3>::default(), x, h);
            let (x, mut h) = cloud::<2>(2000, 12, 1.2);
            for hi in h.iter_mut().step_by(every) {
                *hi *= factor;
            }
            check_cloud_against_brute_force(CellList::<2>::default(), x, h);
        }
    }

    /// Lists kept with a Verlet skin. Oracle: brute force at the new positions.
    /// The lists are built (cell list) for h grown by 1 + f at the old positions; then
    /// every particle moves and its h grows by random amounts that together use up to
    /// 99 % of its skin (|δ| + R ≤ R'). `Skin::holds` must accept that, and the kept
    /// lists, filtered by the distance test the pair loops make, must hold exactly the
    /// brute-force sets; point queries on the kept search too. One particle moved just
    /// past its skin must be refused. Tolerance: none (sets).
    fn check_kept_lists_within_the_skin<const D: usize>(n: usize, seed: u64) {
        let (fraction, half_support) = (0.2, 1.0);
        let (x0, h0) = cloud::<D>(n, seed, 3.0);
        let mut skin = Skin::<D>::new(fraction);
        let grown = skin.record(&x0, &h0, 0).to_vec();
        let mut search = CellList::<D>::default();
        search.update(&x0, &grown, 2.0 * half_support);
        let mut lists = NeighbourLists::default();
        lists.build(&search, &x0, &grown, 0, n, false);
        let mut rng = SplitMix(seed + 1);
        let (mut x, mut h) = (x0.clone(), h0.clone());
        for i in 0..n {
            let room = 0.99 * half_support * (grown[i] - h0[i]);
            let share = rng.next();
            h[i] = h0[i] + share * room / half_support;
            let mut dir = [0.0; D];
            for c in dir.iter_mut() {
                *c = rng.next() - 0.5;
            }
            let norm = dir.iter().map(|c| c * c).sum::<f64>().sqrt();
            for k in 0..D {
                x[i][k] += (1.0 - share) * room * dir[k] / norm;
            }
        }
        assert!(skin.holds(&x, |i| h[i], 0, half_support), "{D}D: moves within the skin");
        let mut oracle = BruteForce::default();
        oracle.update(&x, &h, 2.0 * half_support);
        let expected = collect(&oracle, &x, &h);
        let (mut kept_total, mut found_total) = (0, 0);
        for (i, want) in expected.iter().enumerate() {
            let reach = |j: usize| half_support * (h[i] + h[j]);
            let mut found: Vec<usize> = lists
                .of(i)
                .iter()
                .map(|&j| j as usize)
                .filter(|&j| within_pair_reach(&x[i], &x[j], reach(j)))
                .collect();
            found.sort_unstable();
            assert_eq!(&found, want, "{D}D: particle {i}");
            kept_total += lists.of(i).len();
            found_total += found.len();
        }
        assert!(found_total > 2 * n && kept_total > found_total, "{D}D: the skin adds candidates");
        let mut rng = SplitMix(seed + 2);
        for _ in 0..100 {
            let mut p = [0.0; D];
            for c in p.iter_mut() {
                *c = rng.next();
            }
            let (mut a, mut b) = (Vec::new(), Vec::new());
            oracle.for_each_covering(&x, &h, &p, |j| a.push(j));
            search.for_each_covering(&x, &h, &p, |j| b.push(j));
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, b, "{D}D: point {p:?}");
        }
        // Past the skin by 1 %: refused.
        let i = n / 2;
        let mut moved = x0.clone();
        moved[i][0] += 1.01 * half_support * (grown[i] - h0[i]);
        assert!(!skin.holds(&moved, |i| h0[i], 0, half_support), "{D}D: a move past the skin");
    }

    #[test]
    fn kept_lists_within_the_skin_find_every_pair_2d_3d() {
        check_kept_lists_within_the_skin::<2>(3000, 5);
        check_kept_lists_within_the_skin::<3>(4000, 6);
    }

    /// The sweep's sets against brute force on its first update (plain scans) and on a
    /// second one, for which the long scans of the first have built the trees.
    fn assert_sweep_equals_brute_force_with_and_without_trees(x: &[[f64; 1]], h: &[f64]) {
        let mut oracle = BruteForce::default();
        oracle.update(x, h, 2.0);
        let expected = collect(&oracle, x, h);
        let mut s = SortedSweep::default();
        s.update(x, h, 2.0);
        assert!(!s.has_trees());
        assert_eq!(collect(&s, x, h), expected, "plain scans");
        s.update(x, h, 2.0);
        assert!(s.has_trees(), "the scans ran long: the trees are built");
        assert_eq!(collect(&s, x, h), expected, "with the trees");
    }

    /// A 1D set whose smoothing lengths jump by 1000× (graded water next to a fine
    /// charge): the sweep must still find the far-reaching coarse particles.
    #[test]
    fn sorted_sweep_handles_extreme_h_contrast() {
        let mut x = Vec::new();
        let mut h = Vec::new();
        for i in 0..200 {
            x.push([i as f64 * 1e-3]);
            h.push(1.5e-3);
        }
        for i in 0..20 {
            x.push([0.2 + i as f64 * 1.0]);
            h.push(1.5);
        }
        assert_sweep_equals_brute_force_with_and_without_trees(&x, &h);
    }

    /// A dense set with a few particles of huge reach at both ends (a free surface
    /// expanding into vacuum): the sweep must find exactly the brute-force sets.
    #[test]
    fn sorted_sweep_handles_a_few_huge_reaches() {
        let mut x = Vec::new();
        let mut h = Vec::new();
        for i in 0..5 {
            x.push([-10.0 + i as f64 * 0.5]);
            h.push(6.0 + i as f64);
        }
        for i in 0..500 {
            x.push([i as f64 * 1e-3]);
            h.push(1.5e-3 * (1.0 + 0.3 * ((i * 7 % 11) as f64 / 11.0)));
        }
        for i in 0..5 {
            x.push([3.0 + i as f64 * 0.7]);
            h.push(2.0 + 0.5 * i as f64);
        }
        assert_sweep_equals_brute_force_with_and_without_trees(&x, &h);
    }
}
