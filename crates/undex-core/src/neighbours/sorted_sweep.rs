//! Exact 1D neighbour search on position-sorted particles, for any distribution of h.
//!
//! With reach R_j = κ h_j / 2, particle j < i (x_j ≤ x_i) is a neighbour of i iff
//! x_j + R_j > x_i − R_i. Scanning j = i−1, i−2, … we can stop as soon as the running
//! maximum M_j = max_{k ≤ j} (x_k + R_k) is ≤ x_i − R_i, since no particle further left
//! can reach. Symmetrically on the right with the running minimum of x_k − R_k. The
//! running extrema are built once per update, so a query costs O(neighbours) however
//! much h varies (a fine charge next to coarse graded water).

use super::{within_pair_reach, NeighbourSearch};

/// Relative slack on the early-stop tests, so that rounding never stops a scan before a
/// pair that the exact distance test (shared with the brute-force oracle) accepts.
const SLACK: f64 = 1e-12;

#[derive(Clone, Debug, Default)]
pub struct SortedSweep {
    half_support: f64,
    /// max_{k ≤ j} (x_k + R_k)
    prefix_max_pair: Vec<f64>,
    /// min_{k ≥ j} (x_k − R_k)
    suffix_min_pair: Vec<f64>,
    /// max_{k ≤ j} (x_k + 2R_k)
    prefix_max_point: Vec<f64>,
    /// min_{k ≥ j} (x_k − 2R_k)
    suffix_min_point: Vec<f64>,
}

impl NeighbourSearch<1> for SortedSweep {
    fn update(&mut self, x: &[[f64; 1]], h: &[f64], support_factor: f64) {
        debug_assert!(x.windows(2).all(|w| w[0][0] <= w[1][0]), "SortedSweep needs sorted positions");
        let n = x.len();
        self.half_support = 0.5 * support_factor;
        let hs = self.half_support;
        for v in [&mut self.prefix_max_pair, &mut self.suffix_min_pair, &mut self.prefix_max_point, &mut self.suffix_min_point] {
            v.clear();
            v.resize(n, 0.0);
        }
        let (mut m1, mut m2) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for j in 0..n {
            let r = hs * h[j];
            m1 = m1.max(x[j][0] + r);
            m2 = m2.max(x[j][0] + 2.0 * r);
            self.prefix_max_pair[j] = m1;
            self.prefix_max_point[j] = m2;
        }
        let (mut m1, mut m2) = (f64::INFINITY, f64::INFINITY);
        for j in (0..n).rev() {
            let r = hs * h[j];
            m1 = m1.min(x[j][0] - r);
            m2 = m2.min(x[j][0] - 2.0 * r);
            self.suffix_min_pair[j] = m1;
            self.suffix_min_point[j] = m2;
        }
    }

    #[inline]
    fn for_each_neighbour<F: FnMut(usize)>(&self, x: &[[f64; 1]], h: &[f64], i: usize, mut f: F) {
        let hs = self.half_support;
        let xi = x[i][0];
        let ri = hs * h[i];
        let slack = SLACK * (xi.abs() + ri);
        let left_edge = xi - ri - slack;
        let mut j = i;
        while j > 0 {
            j -= 1;
            if self.prefix_max_pair[j] <= left_edge {
                break;
            }
            if within_pair_reach(&x[i], &x[j], hs * (h[i] + h[j])) {
                f(j);
            }
        }
        let right_edge = xi + ri + slack;
        for j in i + 1..x.len() {
            if self.suffix_min_pair[j] >= right_edge {
                break;
            }
            if within_pair_reach(&x[i], &x[j], hs * (h[i] + h[j])) {
                f(j);
            }
        }
    }

    fn for_each_covering<F: FnMut(usize)>(&self, x: &[[f64; 1]], h: &[f64], p: &[f64; 1], mut f: F) {
        let point = *p;
        let p = p[0];
        let two_hs = 2.0 * self.half_support;
        let slack = SLACK * p.abs();
        // first index with x >= p
        let start = x.partition_point(|q| q[0] < p);
        let mut j = start;
        while j > 0 {
            j -= 1;
            if self.prefix_max_point[j] <= p - slack {
                break;
            }
            if within_pair_reach(&point, &x[j], two_hs * h[j]) {
                f(j);
            }
        }
        for j in start..x.len() {
            if self.suffix_min_point[j] >= p + slack {
                break;
            }
            if within_pair_reach(&point, &x[j], two_hs * h[j]) {
                f(j);
            }
        }
    }
}
