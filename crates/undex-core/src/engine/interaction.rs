//! The interaction set: the particles a pair loop reads, i.e. the real particles plus
//! their ghosts (mirror images through symmetry planes; later, halo particles of other
//! MPI ranks). Rebuilt at every evaluation into buffers that are reused.
//!
//! Layout: `[ghosts before][real particles][ghosts after]`. In 1D, ghosts left of every
//! real particle come first and the set is sorted along x, which `SortedSweep` needs.

use crate::boundary::Boundary;
use crate::particles::FullStep;

#[derive(Clone, Debug, Default)]
pub struct InteractionSet<const D: usize> {
    pub x: Vec<[f64; D]>,
    pub v: Vec<[f64; D]>,
    pub rho: Vec<f64>,
    /// p/ρ² [m⁵/(kg·s²)], precomputed for the momentum and energy equations.
    pub p_over_rho2: Vec<f64>,
    pub p: Vec<f64>,
    pub c: Vec<f64>,
    pub h: Vec<f64>,
    pub m: Vec<f64>,
    pub u: Vec<f64>,
    /// Index of the first real particle.
    pub first_real: usize,
    /// Real particle each entry copies (itself for real particles).
    pub source: Vec<u32>,
    /// (source particle, boundary index, mirrored position[0]) of each ghost; scratch.
    ghosts: Vec<(u32, u16, f64)>,
}

impl<const D: usize> InteractionSet<D> {
    fn push(&mut self, source: usize, x: [f64; D], v: [f64; D], s: &FullStep<D>, m: f64) {
        self.source.push(source as u32);
        self.x.push(x);
        self.v.push(v);
        self.rho.push(s.density);
        self.p_over_rho2.push(s.pressure / (s.density * s.density));
        self.p.push(s.pressure);
        self.c.push(s.sound_speed);
        self.h.push(s.smoothing_length);
        self.m.push(m);
        self.u.push(s.specific_energy);
    }

    fn clear(&mut self) {
        self.x.clear();
        self.v.clear();
        self.rho.clear();
        self.p_over_rho2.clear();
        self.p.clear();
        self.c.clear();
        self.h.clear();
        self.m.clear();
        self.u.clear();
        self.source.clear();
        self.ghosts.clear();
    }

    /// Rebuild from the real particles' positions, full-step fields and masses.
    /// `half_support` is κ/2: a ghost is made for every particle that can reach a real
    /// particle through the plane (d_b − R_b < max_a (R_a − d_a), R = κh/2).
    pub fn rebuild(
        &mut self,
        positions: &[[f64; D]],
        fields: &[FullStep<D>],
        masses: &[f64],
        boundaries: &[Boundary<D>],
        half_support: f64,
    ) {
        self.clear();
        let n = positions.len();
        for (bi, boundary) in boundaries.iter().enumerate() {
            let Boundary::Symmetry(plane) = boundary;
            let mut reach = f64::NEG_INFINITY;
            for i in 0..n {
                let r = half_support * fields[i].smoothing_length;
                reach = reach.max(r - plane.signed_distance(&positions[i]));
            }
            for i in 0..n {
                let d = plane.signed_distance(&positions[i]);
                let r = half_support * fields[i].smoothing_length;
                if d - r < reach {
                    let xg = plane.mirror_position(&positions[i]);
                    self.ghosts.push((i as u32, bi as u16, xg[0]));
                }
            }
        }
        // Deterministic order of ghosts along x (ties by source and boundary).
        self.ghosts.sort_unstable_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)).then(a.1.cmp(&b.1)));
        let x_min_real = positions.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let split = self.ghosts.partition_point(|g| g.2 < x_min_real);
        let ghosts = std::mem::take(&mut self.ghosts);
        for &(i, bi, _) in &ghosts[..split] {
            self.push_ghost(i as usize, bi as usize, positions, fields, masses, boundaries);
        }
        self.first_real = self.x.len();
        for i in 0..n {
            self.push(i, positions[i], fields[i].velocity, &fields[i], masses[i]);
        }
        for &(i, bi, _) in &ghosts[split..] {
            self.push_ghost(i as usize, bi as usize, positions, fields, masses, boundaries);
        }
        self.ghosts = ghosts;
    }

    fn push_ghost(
        &mut self,
        i: usize,
        bi: usize,
        positions: &[[f64; D]],
        fields: &[FullStep<D>],
        masses: &[f64],
        boundaries: &[Boundary<D>],
    ) {
        let Boundary::Symmetry(plane) = &boundaries[bi];
        let x = plane.mirror_position(&positions[i]);
        let v = plane.mirror_velocity(&fields[i].velocity);
        self.push(i, x, v, &fields[i], masses[i]);
    }

    /// Copy density, pressure, sound speed and energy from the real particles again
    /// (after summation density and the EOS).
    pub fn refresh_fields(&mut self, fields: &[FullStep<D>]) {
        for k in 0..self.x.len() {
            let s = &fields[self.source[k] as usize];
            self.rho[k] = s.density;
            self.p[k] = s.pressure;
            self.p_over_rho2[k] = s.pressure / (s.density * s.density);
            self.c[k] = s.sound_speed;
            self.u[k] = s.specific_energy;
        }
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    pub fn ghost_count(&self, n_real: usize) -> usize {
        self.x.len() - n_real
    }
}
