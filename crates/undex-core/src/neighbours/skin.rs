//! Verlet skin: neighbour lists built for grown reaches, kept while they stay exact.
//!
//! Two particles interact when their reach spheres overlap, |x_i − x_j| < R_i + R_j
//! (R = κh/2, `neighbours`). The lists are built for the grown smoothing lengths
//! h' = (1 + f)·h, i.e. reaches R' = (1 + f)·R, at the positions x^b of that moment.
//! While every particle's current sphere lies inside its build sphere,
//!
//!   |x_i − x_i^b| + R_i ≤ R'_i            (moved less than its skin f·R, h grown included),
//!
//! two overlapping current spheres imply overlapping build spheres, so every pair that
//! interacts now is in the lists: they are exact, only longer, and the pair loops
//! reject the extra candidates by the distance test they make anyway. A mirror ghost
//! moves with its source, so the same test covers the ghosts, and a ghost set chosen
//! with the grown reaches stays complete. Point queries on the search built at x^b stay
//! exact too: a covering particle is within κh' of the point's build-time cell.
//! (1D: the engine chooses the ghosts for the current reaches and keeps the lists
//! only while that choice is unchanged; the sorted sweep's early stops, built for the
//! grown reaches at x^b, stay conservative for pairs and points alike.)

use rayon::prelude::*;

/// Build-time positions and grown smoothing lengths of the lists in use.
#[derive(Clone, Debug, Default)]
pub struct Skin<const D: usize> {
    /// f: the skin as a fraction of each particle's reach.
    fraction: f64,
    /// Positions of the real particles at the build \[m\].
    built_at: Vec<[f64; D]>,
    /// Smoothing lengths of the real particles at the build, not grown \[m\]: with
    /// `built_at`, the anchor from which the same lists can be built again (`anchor`).
    built_h: Vec<f64>,
    /// Grown smoothing lengths h' = (1 + f)·h of every entry of the searched set \[m\].
    grown: Vec<f64>,
    /// Whether lists have been built.
    valid: bool,
}

/// Margin for round-off in the containment test, relative to the reach.
const ROUND_OFF: f64 = 1e-9;

impl<const D: usize> Skin<D> {
    pub fn new(fraction: f64) -> Self {
        Skin { fraction, built_at: Vec::new(), built_h: Vec::new(), grown: Vec::new(), valid: false }
    }

    /// The factor 1 + f by which the lists' smoothing lengths are grown.
    pub fn growth(&self) -> f64 {
        1.0 + self.fraction
    }

    /// Record a build: the real particles' positions and the grown smoothing lengths
    /// of all entries of the set (`h`: their current values; entry `first_real + i`
    /// is particle i). Returns the grown ones, for which the search and the lists are
    /// to be built.
    pub fn record(&mut self, positions: &[[f64; D]], h: &[f64], first_real: usize) -> &[f64] {
        self.built_at.clear();
        self.built_at.extend_from_slice(positions);
        self.built_h.clear();
        self.built_h.extend_from_slice(&h[first_real..first_real + positions.len()]);
        let growth = self.growth();
        self.grown.clear();
        self.grown.extend(h.iter().map(|&h| growth * h));
        self.valid = true;
        &self.grown
    }

    /// Whether the lists built last are still exact for the real particles at
    /// `positions` with smoothing lengths h (entry `first_real + i` of the set holds
    /// particle i); `half_support` is κ/2. False before the first build and when the
    /// particle count changed.
    pub fn holds(
        &self,
        positions: &[[f64; D]],
        h: impl Fn(usize) -> f64 + Sync,
        first_real: usize,
        half_support: f64,
    ) -> bool {
        if !self.valid || positions.len() != self.built_at.len() {
            return false;
        }
        let n = positions.len();
        let grown = &self.grown[first_real..first_real + n];
        positions.par_iter().zip(&self.built_at).zip(grown).enumerate().with_min_len(crate::engine::chunk(n)).all(
            |(i, ((x, x0), &h_grown))| {
                let mut d2 = 0.0;
                for k in 0..D {
                    let d = x[k] - x0[k];
                    d2 += d * d;
                }
                let (reach, built) = (half_support * h(i), half_support * h_grown);
                d2.sqrt() + reach <= built * (1.0 - ROUND_OFF)
            },
        )
    }

    /// What the lists in use were built from: the real particles' positions and
    /// (not grown) smoothing lengths at the build, in the particles' order of then.
    /// The lists, the ghosts and the search depend on these alone, so building from
    /// them again (at the same particle order) gives the same lists. `None` before
    /// the first build.
    pub fn anchor(&self) -> Option<(&[[f64; D]], &[f64])> {
        self.valid.then_some((&self.built_at[..], &self.built_h[..]))
    }

    /// Forget the lists (the particles were reordered or replaced).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Bytes held by the buffers.
    pub fn memory_bytes(&self) -> usize {
        self.built_at.capacity() * size_of::<[f64; D]>()
            + (self.built_h.capacity() + self.grown.capacity()) * size_of::<f64>()
    }
}
