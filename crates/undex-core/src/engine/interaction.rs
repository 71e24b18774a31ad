//! The interaction set: the particles a pair loop reads, i.e. the real particles plus
//! their ghosts (mirror images through symmetry planes; later, halo particles of other
//! MPI ranks). Rebuilt at every evaluation into buffers that are reused.
//!
//! Layout: `[ghosts before][real particles][ghosts after]`. In 1D, ghosts left of every
//! real particle come first and the set is sorted along x, which `SortedSweep` needs.
//! Positions and smoothing lengths are separate arrays (the neighbour search reads only
//! those); everything else a pair needs sits in one `PairData` per particle, so a
//! neighbour costs one cache line.

use crate::boundary::Boundary;
use crate::particles::FullStep;
use rayon::prelude::*;

/// What a pair loop reads of a neighbour besides its position and smoothing length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairData<const D: usize> {
    /// Velocity [m/s].
    pub v: [f64; D],
    /// Density [kg/m³].
    pub rho: f64,
    /// 1/ρ [m³/kg] and p/ρ² [m⁵/(kg·s²)], precomputed once per particle so that the pair
    /// loop multiplies instead of dividing.
    pub inv_rho: f64,
    pub p_over_rho2: f64,
    /// Pressure [Pa].
    pub p: f64,
    /// Sound speed [m/s].
    pub c: f64,
    /// Mass [kg] (the geometry's pair mass) and the volume m/ρ [m³].
    pub m: f64,
    pub volume: f64,
    /// Specific internal energy [J/kg].
    pub u: f64,
    /// 1/x[0] [1/m] (1/r in spherical runs, for `Geometry::area_ratio`).
    pub inv_x: f64,
}

impl<const D: usize> PairData<D> {
    #[inline(always)]
    fn new(x: &[f64; D], v: [f64; D], s: &FullStep<D>, m: f64) -> Self {
        let inv_rho = 1.0 / s.density;
        PairData {
            inv_x: 1.0 / x[0],
            v,
            rho: s.density,
            inv_rho,
            p_over_rho2: s.pressure * inv_rho * inv_rho,
            p: s.pressure,
            c: s.sound_speed,
            m,
            volume: m * inv_rho,
            u: s.specific_energy,
        }
    }
}

/// `a` mirrored through each plane of bit mask `planes` in turn (`mirror`: position or
/// velocity).
fn mirrored<const D: usize>(
    boundaries: &[Boundary<D>],
    planes: u16,
    mut a: [f64; D],
    mirror: impl Fn(&crate::boundary::SymmetryPlane<D>, [f64; D]) -> [f64; D],
) -> [f64; D] {
    for (bi, boundary) in boundaries.iter().enumerate() {
        if planes & (1 << bi) != 0 {
            let Boundary::Symmetry(plane) = boundary;
            a = mirror(plane, a);
        }
    }
    a
}

#[inline(always)]
fn is_active<const D: usize>(v: &[f64; D], p: f64) -> bool {
    p != 0.0 || v.iter().any(|&c| c != 0.0)
}

/// The ghosts of `InteractionSet::rebuild` (see there) into `ghosts`, in their order in
/// the set: (source particle, bit mask of planes, mirrored x[0]). Returns how many come
/// before the real particles. `reach_per_h` is the reach per smoothing length.
fn select_ghosts<const D: usize>(
    positions: &[[f64; D]],
    fields: &[FullStep<D>],
    boundaries: &[Boundary<D>],
    reach_per_h: f64,
    reach_scratch: &mut Vec<(f64, u16)>,
    ghosts: &mut Vec<(u32, u16, f64)>,
) -> usize {
    ghosts.clear();
    assert!(boundaries.len() <= MAX_BOUNDARIES, "at most {MAX_BOUNDARIES} symmetry planes");
    let sorted_line = D == 1 && positions.is_sorted_by(|a, b| a[0] <= b[0]);
    if sorted_line {
        push_ghosts_of_sorted_line(positions, fields, boundaries, reach_per_h, ghosts);
    } else {
        push_ghosts_of_any_set(positions, fields, boundaries, reach_per_h, reach_scratch, ghosts);
    }
    // Deterministic order of ghosts along x (ties by source and boundary).
    ghosts.sort_unstable_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)).then(a.1.cmp(&b.1)));
    let x_min_real = if sorted_line {
        positions.first().map_or(f64::INFINITY, |p| p[0])
    } else {
        positions.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min)
    };
    ghosts.partition_point(|g| g.2 < x_min_real)
}

/// The ghosts of `select_ghosts` for any set, unordered: one pass over all particles
/// per plane for its reach, one for the particles near it.
fn push_ghosts_of_any_set<const D: usize>(
    positions: &[[f64; D]],
    fields: &[FullStep<D>],
    boundaries: &[Boundary<D>],
    reach_per_h: f64,
    reach_scratch: &mut Vec<(f64, u16)>,
    ghosts: &mut Vec<(u32, u16, f64)>,
) {
    let n = positions.len();
    reach_scratch.clear();
    for boundary in boundaries.iter() {
        let Boundary::Symmetry(plane) = boundary;
        let mut reach = f64::NEG_INFINITY;
        for i in 0..n {
            reach = reach.max(reach_per_h * fields[i].smoothing_length - plane.signed_distance(&positions[i]));
        }
        let mut orthogonal = 0u16;
        for (bj, other) in boundaries.iter().enumerate() {
            let Boundary::Symmetry(q) = other;
            if crate::vector::dot(&plane.normal, &q.normal) == 0.0 {
                orthogonal |= 1 << bj;
            }
        }
        reach_scratch.push((reach, orthogonal));
    }
    for i in 0..n {
        let mut near = 0u16;
        for (bi, boundary) in boundaries.iter().enumerate() {
            let Boundary::Symmetry(plane) = boundary;
            if plane.signed_distance(&positions[i]) - reach_per_h * fields[i].smoothing_length < reach_scratch[bi].0 {
                near |= 1 << bi;
            }
        }
        // every non-empty subset of the planes it is near whose planes are mutually
        // orthogonal (one plane: the plain mirror image)
        let mut subset = near;
        while subset != 0 {
            let orthogonal = (0..boundaries.len())
                .filter(|bi| subset & (1 << bi) != 0)
                .all(|bi| subset & !(1u16 << bi) & !reach_scratch[bi].1 == 0);
            if orthogonal {
                let x = mirrored(boundaries, subset, positions[i], |p, x| p.mirror_position(&x));
                ghosts.push((i as u32, subset, x[0]));
            }
            subset = (subset - 1) & near;
        }
    }
}

/// The same ghosts for a 1D set sorted along x: the distance to each plane is
/// monotone along the set, and no particle reaches further than R_max = `reach_per_h`
/// max h, so each scan starts at the plane and stops at the first particle too far from
/// it to matter, instead of two passes over all particles per plane; what stays O(n)
/// is the largest h and `select_ghosts`' test that the line is sorted, one comparison
/// per particle each. Two planes of a line are parallel, so every ghost is the image
/// through one plane.
fn push_ghosts_of_sorted_line<const D: usize>(
    positions: &[[f64; D]],
    fields: &[FullStep<D>],
    boundaries: &[Boundary<D>],
    reach_per_h: f64,
    ghosts: &mut Vec<(u32, u16, f64)>,
) {
    let n = positions.len();
    let r_max = reach_per_h * fields.iter().map(|f| f.smoothing_length).fold(f64::NEG_INFINITY, f64::max);
    for (bi, boundary) in boundaries.iter().enumerate() {
        let Boundary::Symmetry(plane) = boundary;
        // Indices by growing distance from the plane.
        let ascending = plane.normal[0] > 0.0;
        let order = move |k: usize| if ascending { k } else { n - 1 - k };
        let distance = |i: usize| plane.signed_distance(&positions[i]);
        let own_reach = |i: usize| reach_per_h * fields[i].smoothing_length;
        let mut reach = f64::NEG_INFINITY;
        for i in (0..n).map(order) {
            let d = distance(i);
            if r_max - d <= reach {
                break; // R_i − d_i ≤ R_max − d_i for this particle and every later one
            }
            reach = reach.max(own_reach(i) - d);
        }
        for i in (0..n).map(order) {
            let d = distance(i);
            if d - r_max >= reach {
                break; // d_i − R_i ≥ d_i − R_max: this one and every later one too far
            }
            if d - own_reach(i) < reach {
                let x = plane.mirror_position(&positions[i]);
                ghosts.push((i as u32, 1 << bi, x[0]));
            }
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct InteractionSet<const D: usize> {
    /// Positions \[m\].
    pub x: Vec<[f64; D]>,
    /// Smoothing lengths \[m\].
    pub h: Vec<f64>,
    /// Everything else of each entry.
    pub data: Vec<PairData<D>>,
    /// Real particle each entry copies (itself for real particles).
    pub source: Vec<u32>,
    /// Whether the entry moves or has pressure (v ≠ 0 or p ≠ 0). A particle whose
    /// neighbours and itself are all at rest without pressure has exactly zero rates.
    pub active: Vec<bool>,
    /// Index of the first real particle.
    pub first_real: usize,
    /// ∂p/∂x [Pa/m] and ∂v/∂x [1/s] of each entry (1D), for the reconstruction of the
    /// pairwise Riemann solver; empty unless it is on (`engine::gradients`).
    pub slope_p: Vec<f64>,
    pub slope_v: Vec<f64>,
    /// Per real particle: whether the Riemann solver applies to its pairs
    /// (`SchemeConfig::riemann_materials`); empty: to every pair.
    pub riemann_on: Vec<bool>,
    /// Per real particle: the gradient sums; scratch.
    pub(super) slope_scratch: Vec<[f64; 3]>,
    /// Per entry: whether its slopes are read (`engine::gradients`); scratch.
    pub(super) slope_read: Vec<bool>,
    /// (source particle, set of boundaries as a bit mask, mirrored position[0]) of each
    /// ghost; scratch.
    ghosts: Vec<(u32, u16, f64)>,
    /// The ghosts a rebuild would make now (`ghosts_unchanged`); scratch.
    fresh_ghosts: Vec<(u32, u16, f64)>,
    /// Per boundary: how far beyond it a real particle reaches, and the boundaries
    /// orthogonal to it (bit mask); scratch.
    reach: Vec<(f64, u16)>,
}

/// Most symmetry planes a run may have (ghost images are bit masks of planes).
pub const MAX_BOUNDARIES: usize = 16;

impl<const D: usize> InteractionSet<D> {
    #[inline(always)]
    fn push(&mut self, source: usize, x: [f64; D], v: [f64; D], s: &FullStep<D>, m: f64) {
        self.x.push(x);
        self.h.push(s.smoothing_length);
        self.data.push(PairData::new(&x, v, s, m));
        self.source.push(source as u32);
        self.active.push(is_active(&v, s.pressure));
    }

    /// Rebuild from the real particles' positions, full-step fields and masses.
    /// `half_support` is κ/2: a ghost is made for every particle that can reach a real
    /// particle through the plane (d_b − R_b < max_a (R_a − d_a), R = κh/2). Near the
    /// corner of two or three mutually orthogonal planes (quadrant and octant runs) a
    /// particle also gets the images through each combination of them, the mirror images
    /// of its mirror images, as the full problem has particles there; reflections
    /// through orthogonal planes commute, so the order of mirroring does not matter.
    /// Parallel planes are not combined (that would be a periodic box). The smoothing
    /// lengths are grown by `growth` (1 without a skin; `neighbours::Skin`), so that the
    /// ghosts made here still cover the reach of the kept neighbour lists.
    pub fn rebuild(
        &mut self,
        positions: &[[f64; D]],
        fields: &[FullStep<D>],
        masses: &[f64],
        boundaries: &[Boundary<D>],
        half_support: f64,
        growth: f64,
    ) {
        self.x.clear();
        self.h.clear();
        self.data.clear();
        self.source.clear();
        self.active.clear();
        let n = positions.len();
        let split =
            select_ghosts(positions, fields, boundaries, half_support * growth, &mut self.reach, &mut self.ghosts);
        let ghosts = std::mem::take(&mut self.ghosts);
        for &(i, bi, _) in &ghosts[..split] {
            self.push_ghost(i as usize, bi as usize, positions, fields, masses, boundaries);
        }
        self.first_real = self.x.len();
        self.x.extend_from_slice(positions);
        self.h.extend(fields.iter().map(|f| f.smoothing_length));
        // In parallel: two divisions per particle (1/ρ, 1/x).
        self.data.par_extend(
            fields
                .par_iter()
                .zip(masses)
                .zip(positions)
                .with_min_len(crate::engine::chunk(n))
                .map(|((f, &m), x)| PairData::new(x, f.velocity, f, m)),
        );
        self.source.extend(0..n as u32);
        self.active.extend(fields.iter().map(|f| is_active(&f.velocity, f.pressure)));
        for &(i, bi, _) in &ghosts[split..] {
            self.push_ghost(i as usize, bi as usize, positions, fields, masses, boundaries);
        }
        self.ghosts = ghosts;
    }

    /// Whether a `rebuild` with these arguments would make the same ghosts, in the same
    /// order and on the same sides of the real particles, as the last one (growth 1).
    /// Then a `refresh` gives exactly the set a rebuild would.
    pub fn ghosts_unchanged(
        &mut self,
        positions: &[[f64; D]],
        fields: &[FullStep<D>],
        boundaries: &[Boundary<D>],
        half_support: f64,
    ) -> bool {
        let split = select_ghosts(positions, fields, boundaries, half_support, &mut self.reach, &mut self.fresh_ghosts);
        let same = |a: &(u32, u16, f64), b: &(u32, u16, f64)| a.0 == b.0 && a.1 == b.1;
        split == self.first_real
            && self.fresh_ghosts.len() == self.ghosts.len()
            && self.fresh_ghosts.iter().zip(&self.ghosts).all(|(a, b)| same(a, b))
    }

    /// The same entries as the last `rebuild` (same ghosts, same order), with the
    /// particles' new positions, smoothing lengths and fields: what the set becomes
    /// while the neighbour lists are kept (`neighbours::Skin`). A ghost stays the image
    /// of its particle through the same planes (bit mask) as when it was made.
    pub fn refresh(
        &mut self,
        positions: &[[f64; D]],
        fields: &[FullStep<D>],
        masses: &[f64],
        boundaries: &[Boundary<D>],
    ) {
        let (n, first) = (positions.len(), self.first_real);
        for (k, &(i, planes, _)) in self.ghosts.iter().enumerate() {
            let e = if k < first { k } else { k + n };
            let i = i as usize;
            let x = mirrored(boundaries, planes, positions[i], |p, x| p.mirror_position(&x));
            let v = mirrored(boundaries, planes, fields[i].velocity, |p, v| p.mirror_velocity(&v));
            self.x[e] = x;
            self.h[e] = fields[i].smoothing_length;
            self.data[e] = PairData::new(&x, v, &fields[i], masses[i]);
            self.active[e] = is_active(&v, fields[i].pressure);
        }
        let range = first..first + n;
        self.x[range.clone()]
            .par_iter_mut()
            .zip(self.h[range.clone()].par_iter_mut())
            .zip(self.data[range.clone()].par_iter_mut())
            .zip(self.active[range].par_iter_mut())
            .enumerate()
            .with_min_len(crate::engine::chunk(n))
            .for_each(|(i, (((x, h), d), active))| {
                let f = &fields[i];
                *h = f.smoothing_length;
                // The entry is a pure function of these: kept when their bits are those
                // it was made from (a particle at rest), which saves its two divisions.
                let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
                let unchanged = (0..D).all(|k| same(x[k], positions[i][k]) && same(d.v[k], f.velocity[k]))
                    && same(d.rho, f.density)
                    && same(d.p, f.pressure)
                    && same(d.c, f.sound_speed)
                    && same(d.u, f.specific_energy)
                    && same(d.m, masses[i]);
                if !unchanged {
                    *x = positions[i];
                    *d = PairData::new(x, f.velocity, f, masses[i]);
                    *active = is_active(&f.velocity, f.pressure);
                }
            });
    }

    /// Push the image of particle `i` through the planes of bit mask `planes`.
    fn push_ghost(
        &mut self,
        i: usize,
        planes: usize,
        positions: &[[f64; D]],
        fields: &[FullStep<D>],
        masses: &[f64],
        boundaries: &[Boundary<D>],
    ) {
        let planes = planes as u16;
        let x = mirrored(boundaries, planes, positions[i], |p, x| p.mirror_position(&x));
        let v = mirrored(boundaries, planes, fields[i].velocity, |p, v| p.mirror_velocity(&v));
        self.push(i, x, v, &fields[i], masses[i]);
    }

    /// Copy density, pressure, sound speed and energy from the real particles again
    /// (after summation density and the EOS).
    pub fn refresh_fields(&mut self, fields: &[FullStep<D>]) {
        for (k, d) in self.data.iter_mut().enumerate() {
            let s = &fields[self.source[k] as usize];
            *d = PairData::new(&self.x[k], d.v, s, d.m);
            self.active[k] = is_active(&d.v, d.p);
        }
    }

    /// Whether the pair (a, b) of entries uses the Riemann solver (when it is on): when
    /// either particle's material is one of the solver's.
    #[inline(always)]
    pub fn riemann_applies(&self, a: usize, b: usize) -> bool {
        self.riemann_on.is_empty()
            || self.riemann_on[self.source[a] as usize]
            || self.riemann_on[self.source[b] as usize]
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Bytes held by the buffers.
    pub fn memory_bytes(&self) -> usize {
        self.x.capacity() * size_of::<[f64; D]>()
            + self.h.capacity() * size_of::<f64>()
            + self.data.capacity() * size_of::<PairData<D>>()
            + self.source.capacity() * size_of::<u32>()
            + self.active.capacity() * size_of::<bool>()
            + (self.ghosts.capacity() + self.fresh_ghosts.capacity()) * size_of::<(u32, u16, f64)>()
            + self.reach.capacity() * size_of::<(f64, u16)>()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    pub fn ghost_count(&self, n_real: usize) -> usize {
        self.x.len() - n_real
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::SymmetryPlane;

    /// Reference: the scan over every particle (`push_ghosts_of_any_set`), which the
    /// scan of a sorted line stopped early must reproduce. Measure: the ghosts (source,
    /// planes, mirrored x), on lines of graded spacing and varied smoothing
    /// lengths, with a plane at the left end, at the right end or both, and planes
    /// some way inside or outside the particles. Tolerance: identical.
    #[test]
    fn the_early_stopped_scan_of_a_line_finds_the_ghosts_of_the_full_scan() {
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut with_ghosts = 0;
        for case in 0..300 {
            let n = 1 + case % 40;
            let mut x = 0.3 * next();
            let mut positions = Vec::new();
            let mut fields = Vec::new();
            for _ in 0..n {
                let dx = 0.01 * (0.2 + next());
                x += dx;
                positions.push([x]);
                let smoothing_length = dx * (0.5 + 3.0 * next());
                fields.push(FullStep { smoothing_length, density: 1.0, ..FullStep::default() });
            }
            let (left, right) = (positions[0][0] - 0.02 * next(), positions[n - 1][0] + 0.02 * next());
            let planes = match case % 3 {
                0 => vec![Boundary::Symmetry(SymmetryPlane::new([left], [1.0]))],
                1 => vec![Boundary::Symmetry(SymmetryPlane::new([right], [-1.0]))],
                _ => vec![
                    Boundary::Symmetry(SymmetryPlane::new([left], [1.0])),
                    Boundary::Symmetry(SymmetryPlane::new([right], [-1.0])),
                ],
            };
            let (mut reach, mut full, mut fast) = (Vec::new(), Vec::new(), Vec::new());
            push_ghosts_of_any_set(&positions, &fields, &planes, 1.0, &mut reach, &mut full);
            push_ghosts_of_sorted_line(&positions, &fields, &planes, 1.0, &mut fast);
            with_ghosts += usize::from(!full.is_empty());
            // Both unordered: compare as sets (select_ghosts sorts them).
            full.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.cmp(&b.1)));
            fast.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.cmp(&b.1)));
            assert_eq!(fast, full, "case {case}");
        }
        assert!(with_ghosts > 200, "only {with_ghosts} of 300 lines have ghosts: the test sees too few");
    }
}
