//! Neighbour lists: the neighbours of each real particle, found once per evaluation
//! and then read by every pair loop of the step (summation density, rates) as plain
//! slices, so the pair physics is a simple loop the compiler can optimise.
//!
//! Storage is a fixed stride per particle (the largest neighbour count), which lets the
//! lists be filled in parallel without sharing and reused without allocation.

use super::NeighbourSearch;
use rayon::prelude::*;

#[derive(Clone, Debug, Default)]
pub struct NeighbourLists {
    /// Slots per particle.
    stride: usize,
    /// Number of neighbours of each particle.
    counts: Vec<u32>,
    /// Neighbour indices, `stride` slots per particle.
    slots: Vec<u32>,
    /// Index of the first particle the lists are for, within the searched set.
    offset: usize,
    /// The largest real entry (below `offset + n`) in the lists of particles 0..=i, a
    /// running maximum (`first_reaching`). 1D only: the pairwise loop that needs it
    /// runs only in 1D, and in 3D the extra pass over the lists cost a few per cent of
    /// the build.
    reach: Vec<u32>,
}

impl NeighbourLists {
    /// Find the neighbours of set entries `offset .. offset + n` with `search` (already
    /// updated for `x`, `h`). Neighbours are stored in the order the search visits them.
    /// With `half`, only those a loop over each pair once needs: j > i, and the entries
    /// before `offset` (ghosts).
    pub fn build<const D: usize, S: NeighbourSearch<D>>(
        &mut self,
        search: &S,
        x: &[[f64; D]],
        h: &[f64],
        offset: usize,
        n: usize,
        half: bool,
    ) {
        self.offset = offset;
        self.counts.clear();
        self.counts.resize(n, 0);
        loop {
            let stride = self.stride;
            // Slots past a particle's count are never read, so they are not cleared
            // (zeroing them every step cost as much as a fifth of the search).
            self.slots.resize(n * stride, 0);
            // Fill up to `stride`; count all, so an overflow is detected and retried.
            let overflow = if stride == 0 {
                self.counts.par_iter_mut().enumerate().with_min_len(crate::engine::chunk(n)).for_each(|(i, c)| {
                    *c = search.collect_neighbours(x, h, offset + i, half.then_some(offset), &mut []) as u32;
                });
                true
            } else {
                let end = offset + n;
                let track_reach = D == 1;
                self.reach.resize(if track_reach { n } else { 0 }, 0);
                let fill = |i: usize, c: &mut u32, slots: &mut [u32]| {
                    let k = search.collect_neighbours(x, h, offset + i, half.then_some(offset), slots);
                    *c = k as u32;
                    k
                };
                let counts = self.counts.par_iter_mut().zip(self.slots.par_chunks_mut(stride));
                if track_reach {
                    counts
                        .zip(self.reach.par_iter_mut())
                        .enumerate()
                        .with_min_len(crate::engine::chunk(n))
                        .map(|(i, ((c, slots), reach))| {
                            let k = fill(i, c, slots);
                            let real = slots[..k.min(stride)].iter().map(|&j| j as usize).filter(|&j| j < end);
                            *reach = real.fold(offset + i, usize::max) as u32;
                            k > stride
                        })
                        .reduce(|| false, |a, b| a || b)
                } else {
                    counts
                        .enumerate()
                        .with_min_len(crate::engine::chunk(n))
                        .map(|(i, (c, slots))| fill(i, c, slots) > stride)
                        .reduce(|| false, |a, b| a || b)
                }
            };
            if !overflow {
                break;
            }
            let max = self.counts.iter().copied().max().unwrap_or(0) as usize;
            // Headroom so that slowly growing neighbour counts do not re-allocate often.
            self.stride = (max + max / 2 + 4).max(self.stride + 1);
        }
        // Each particle's largest real entry, filled above, into the running maximum.
        let mut running = 0u32;
        for r in &mut self.reach {
            running = running.max(*r);
            *r = running;
        }
    }

    /// The first particle (as a set entry) whose list holds a real entry at or after set
    /// entry `b`, i.e. where the pairs with a partner from `b` on begin; `b` itself when
    /// no earlier particle has one.
    /// 1D lists only.
    pub fn first_reaching(&self, b: usize) -> usize {
        let i = b - self.offset;
        self.offset + self.reach[..i].partition_point(|&m| (m as usize) < b)
    }

    /// Neighbours of set entry `a` (which must be in the built range).
    #[inline(always)]
    pub fn of(&self, a: usize) -> &[u32] {
        let i = a - self.offset;
        let s = i * self.stride;
        &self.slots[s..s + self.counts[i] as usize]
    }

    /// Bytes held by the buffers.
    pub fn memory_bytes(&self) -> usize {
        (self.counts.capacity() + self.slots.capacity() + self.reach.capacity()) * size_of::<u32>()
    }

    /// Total number of stored neighbours.
    pub fn total(&self) -> u64 {
        self.counts.iter().map(|&c| c as u64).sum()
    }
}
