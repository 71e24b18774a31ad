//! All-pairs search: O(N) per query. The oracle the fast searches are tested against.

use super::{within_pair_reach, NeighbourSearch};

#[derive(Clone, Debug, Default)]
pub struct BruteForce {
    half_support: f64,
}

impl<const D: usize> NeighbourSearch<D> for BruteForce {
    fn update(&mut self, _x: &[[f64; D]], _h: &[f64], support_factor: f64) {
        self.half_support = 0.5 * support_factor;
    }

    fn for_each_neighbour<F: FnMut(usize)>(&self, x: &[[f64; D]], h: &[f64], i: usize, mut f: F) {
        for j in 0..x.len() {
            if j != i && within_pair_reach(&x[i], &x[j], self.half_support * (h[i] + h[j])) {
                f(j);
            }
        }
    }

    fn for_each_covering<F: FnMut(usize)>(&self, x: &[[f64; D]], h: &[f64], p: &[f64; D], mut f: F) {
        for j in 0..x.len() {
            if within_pair_reach(p, &x[j], 2.0 * self.half_support * h[j]) {
                f(j);
            }
        }
    }
}
