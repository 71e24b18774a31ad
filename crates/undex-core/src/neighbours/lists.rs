//! Neighbour lists: the neighbours of each real particle, found once per evaluation
//! and then read by every pair loop of the step (summation density, rates) as plain
//! slices, so the pair physics is a simple loop the compiler can optimise.
//!
//! Storage: the particles are cut into chunks of `CHUNK` consecutive ones, each with
//! its own buffer holding their lists one after another. The chunks are filled in
//! parallel without sharing, and the buffers are reused without allocation once they
//! have grown. A list takes the room it needs: a fixed stride per particle (the
//! largest count, with headroom) took 1.7 times the room of the lists themselves on the
//! 3D benchmark lattice, where the particles at its free surface have the most
//! neighbours.

use super::NeighbourSearch;
use rayon::prelude::*;

/// Particles per chunk (a power of two, so finding a particle's chunk is a shift).
const CHUNK: usize = 1024;

#[derive(Clone, Debug, Default)]
pub struct NeighbourLists {
    /// Room a particle's search is given before it is known how many neighbours it
    /// has: the largest count of the last build, with headroom.
    room: usize,
    /// Mean count of the last build, rounded up: the size a chunk's buffer starts at.
    mean: usize,
    /// Number of neighbours of each particle.
    counts: Vec<u32>,
    /// Where each particle's neighbours start in its chunk's buffer.
    starts: Vec<u32>,
    /// The neighbour indices of each chunk of particles, list after list.
    chunks: Vec<Vec<u32>>,
    /// Index of the first particle the lists are for, within the searched set.
    offset: usize,
    /// The largest real entry (below `offset + n`) in the lists of particles 0..=i, a
    /// running maximum (`first_reaching`). 1D only: the pairwise loop that needs it
    /// runs only in 1D.
    reach: Vec<u32>,
    /// How many times the lists have been built.
    builds: u64,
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
        self.builds += 1;
        self.counts.clear();
        self.counts.resize(n, 0);
        self.starts.clear();
        self.starts.resize(n, 0);
        let chunks = n.div_ceil(CHUNK);
        if self.chunks.len() < chunks {
            self.chunks.resize_with(chunks, Vec::new);
        }
        let (room, mean) = (self.room, self.mean);
        let before = half.then_some(offset);
        let tasks = (crate::engine::chunk(n) / CHUNK).max(1);
        let largest = self
            .counts
            .par_chunks_mut(CHUNK)
            .zip(self.starts.par_chunks_mut(CHUNK))
            .zip(self.chunks.par_iter_mut())
            .enumerate()
            .with_min_len(tasks)
            .map(|(c, ((counts, starts), buffer))| {
                // Slots past a list's end are never read, so the buffer is not cleared,
                // and it grows only when the lists need more than it holds.
                let grow = |buffer: &mut Vec<u32>, to: usize| {
                    if buffer.len() < to {
                        buffer.reserve_exact((to - buffer.len()).max(buffer.len() / 8));
                        buffer.resize(buffer.capacity(), 0);
                    }
                };
                grow(buffer, counts.len() * (mean + mean / 8) + room);
                let (mut used, mut largest) = (0, 0);
                for (k, (count, start)) in counts.iter_mut().zip(starts.iter_mut()).enumerate() {
                    let i = offset + c * CHUNK + k;
                    grow(buffer, used + room);
                    let mut m = search.collect_neighbours(x, h, i, before, &mut buffer[used..used + room]);
                    if m > room {
                        // More than the room: again, with room for all.
                        grow(buffer, used + m);
                        m = search.collect_neighbours(x, h, i, before, &mut buffer[used..used + m]);
                    }
                    (*start, *count) = (used as u32, m as u32);
                    used += m;
                    largest = largest.max(m);
                }
                largest
            })
            .max()
            .unwrap_or(0);
        // Headroom so that slowly growing neighbour counts rarely need a second search.
        self.room = largest + largest / 2 + 4;
        self.mean = (self.total() as usize).div_ceil(n.max(1));
        if D == 1 {
            // Each particle's largest real entry, then the running maximum.
            let mut reach = std::mem::take(&mut self.reach);
            reach.clear();
            reach.resize(n, 0);
            let end = offset + n;
            reach.par_iter_mut().enumerate().with_min_len(crate::engine::chunk(n)).for_each(|(i, r)| {
                let real = self.of(offset + i).iter().map(|&j| j as usize).filter(|&j| j < end);
                *r = real.fold(offset + i, usize::max) as u32;
            });
            let mut running = 0u32;
            for r in &mut reach {
                running = running.max(*r);
                *r = running;
            }
            self.reach = reach;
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
        let s = self.starts[i] as usize;
        &self.chunks[i / CHUNK][s..s + self.counts[i] as usize]
    }

    /// Number of neighbours of set entry `a` (which must be in the built range).
    #[inline(always)]
    pub fn count(&self, a: usize) -> usize {
        self.counts[a - self.offset] as usize
    }

    /// How many times these lists have been built: what was derived from one build
    /// (such as the pair loop's blocks) is known stale when it changes.
    pub fn build_number(&self) -> u64 {
        self.builds
    }

    /// Bytes held by the buffers.
    pub fn memory_bytes(&self) -> usize {
        let lists: usize = self.chunks.iter().map(|c| c.capacity()).sum();
        (self.counts.capacity() + self.starts.capacity() + self.reach.capacity() + lists) * size_of::<u32>()
            + self.chunks.capacity() * size_of::<Vec<u32>>()
    }

    /// Total number of stored neighbours.
    pub fn total(&self) -> u64 {
        self.counts.iter().map(|&c| c as u64).sum()
    }
}
