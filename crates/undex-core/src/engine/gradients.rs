//! Particle gradients of pressure and velocity for the reconstruction of the pairwise
//! Riemann solver (`viscosity::riemann`), 1D only.
//!
//! The renormalised SPH gradient (exact for a linear field, whatever the spacing):
//!
//!   (∂q/∂x)_i = Σ_j V_j (q_j − q_i) ∂W_ij/∂x_i / Σ_j V_j (x_j − x_i) ∂W_ij/∂x_i,
//!
//! with V_j = m_j/ρ_j the geometry's pair volume (in spherical geometry the shell's
//! thickness, so that these are ∂/∂r). Ghosts, mirror images through a symmetry point
//! or plane, take their source's gradient mirrored: ∂p/∂x changes sign, ∂v/∂x (v
//! mirrored too) keeps it. Each pair is visited once, in a fixed order (a serial loop:
//! the same bits for any number of threads).
//!
//! Only the slopes the Riemann solver may read are computed. It reads both slopes of a
//! pair the rates loop evaluates, and that loop skips the pairs of entries at rest
//! without pressure (`rates`, unless conduction is on): the pairwise loop a pair of two
//! such entries, the gather loop a particle whose list holds only such entries. So the
//! slopes of a particle that is active or has an active neighbour, and of its
//! neighbours, may be read (a ghost's are its source's); the pairs of two entries whose
//! slopes are not read are skipped, every other pair is summed as before, in the same
//! order: the slopes that are read have the same bits. The others are set to zero. In
//! the far-field sphere the water ahead of the shock is at rest, and this pass, which
//! visited every pair, had been about a third of the run.

use super::InteractionSet;
use crate::geometry::Geometry;
use crate::neighbours::NeighbourLists;

/// Fill `set.slope_p` and `set.slope_v` (∂p/∂x [Pa/m], ∂v/∂x [1/s]) for every entry of
/// the set whose slopes the rates loop reads, real particles and ghosts, from the lists
/// of the `n` real particles, and zero for the others. `all_pairs`: the rates loop
/// evaluates every pair (artificial conduction is on), so every slope is read.
pub(super) fn compute<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    set: &mut InteractionSet<D>,
    n: usize,
    all_pairs: bool,
) {
    debug_assert!(D == 1, "the reconstruction's gradients are 1D");
    let len = set.len();
    let off = set.first_real;
    let read = slopes_read(lists, set, n, all_pairs);
    // Numerators of p and v, and the denominator, per real particle.
    let mut sums = std::mem::take(&mut set.slope_scratch);
    sums.clear();
    sums.resize(n, [0.0; 3]);
    for a in off..off + n {
        for &b in lists.of(a) {
            let b = b as usize;
            let b_real = b >= off && b < off + n;
            if (b_real && b < a) || !(read[a] || read[b]) {
                continue; // visited from b, or neither slope is read
            }
            let h_ab = 0.5 * (set.h[a] + set.h[b]);
            let Some(g) = geometry.pair_gradients(&set.x[a], &set.x[b], h_ab) else {
                continue;
            };
            let (da, db) = (&set.data[a], &set.data[b]);
            let dx = set.x[b][0] - set.x[a][0];
            let (wa, wb) = (db.volume * g.grad_i[0], da.volume * g.grad_j[0]);
            let s = &mut sums[a - off];
            s[0] += wa * (db.p - da.p);
            s[1] += wa * (db.v[0] - da.v[0]);
            s[2] += wa * dx;
            if b_real {
                let s = &mut sums[b - off];
                s[0] += wb * (da.p - db.p);
                s[1] += wb * (da.v[0] - db.v[0]);
                s[2] -= wb * dx;
            }
        }
    }
    set.slope_p.clear();
    set.slope_v.clear();
    set.slope_p.resize(len, 0.0);
    set.slope_v.resize(len, 0.0);
    for (i, s) in sums.iter().enumerate() {
        if read[off + i] && s[2] != 0.0 && s[2].is_finite() {
            set.slope_p[off + i] = s[0] / s[2];
            set.slope_v[off + i] = s[1] / s[2];
        }
    }
    for k in (0..off).chain(off + n..len) {
        let src = off + set.source[k] as usize;
        set.slope_p[k] = -set.slope_p[src];
        set.slope_v[k] = set.slope_v[src];
    }
    set.slope_scratch = sums;
    set.slope_read = read;
}

/// Per entry of the set: whether the rates loop may read its slopes: it is, or it is in
/// the list of, a particle that is active (moves or has pressure) or has an active
/// neighbour in its list; or every pair is evaluated (`all_pairs`). A ghost's slopes
/// are its source's, so a source's are read when its ghost's are.
fn slopes_read<const D: usize>(
    lists: &NeighbourLists,
    set: &mut InteractionSet<D>,
    n: usize,
    all_pairs: bool,
) -> Vec<bool> {
    let (len, off) = (set.len(), set.first_real);
    let mut read = std::mem::take(&mut set.slope_read);
    read.clear();
    read.resize(len, all_pairs);
    if all_pairs {
        return read;
    }
    // A particle that is active or has an active neighbour has all its pairs evaluated
    // by the gather loop, and the pairwise loop evaluates a subset of those: its slopes
    // and its neighbours' are read.
    for a in off..off + n {
        let list = lists.of(a);
        if set.active[a] || list.iter().any(|&b| set.active[b as usize]) {
            read[a] = true;
            for &b in list {
                read[b as usize] = true;
            }
        }
    }
    for k in (0..off).chain(off + n..len) {
        if read[k] {
            read[off + set.source[k] as usize] = true;
        }
    }
    read
}

#[cfg(test)]
mod tests {
    // Exercised through `engine::rates` and the verification tests; the linear-field
    // exactness is checked here on a jittered lattice.
    use crate::boundary::{Boundary, SymmetryPlane};
    use crate::engine::{SchemeConfig, Simulation};
    use crate::eos::{Eos, IdealGas};
    use crate::geometry::Planar;
    use crate::kernel::CubicSpline;
    use crate::material::Material;
    use crate::neighbours::SortedSweep;
    use crate::particles::{InitialParticle, ParticleState};
    use crate::viscosity::RiemannSolver;

    /// An ideal gas (γ = 1.4) on a line with a mirror at x = 0, evaluated once.
    fn mirrored_gas_line(
        particles: &[InitialParticle<1>],
        scheme: SchemeConfig,
    ) -> Simulation<1, Planar<1, CubicSpline>, SortedSweep> {
        let gas = Material { name: "gas".into(), eos: Eos::IdealGas(IdealGas::new(1.4).unwrap()), explosive: None };
        let mirror = vec![Boundary::Symmetry(SymmetryPlane::new([0.0], [1.0]))];
        let state = ParticleState::new(particles);
        let mut sim = Simulation::new(
            Planar::new(CubicSpline),
            SortedSweep::default(),
            scheme,
            vec![gas],
            None,
            mirror,
            None,
            state,
            true,
        );
        sim.evaluate().unwrap();
        sim
    }

    /// Reference: the same pass over every pair (`all_pairs`). Measure: the slopes of
    /// every entry the rates loop may read, and then the rates themselves, bit for bit,
    /// on a line with a mirror at x = 0 (ghosts), moving gas near the mirror and a long
    /// stretch at rest without pressure (whose pairs the pass skips); in the pairwise
    /// loop's range (300 particles) and the gather loop's (`PARALLEL_THRESHOLD` + 100).
    /// Tolerance: none.
    #[test]
    fn slopes_skipped_at_rest_change_no_rate() {
        use crate::engine::{pairwise, rates, PARALLEL_THRESHOLD};
        use crate::particles::Rates;
        for n in [300, PARALLEL_THRESHOLD + 100] {
            let dx = 1.0 / n as f64;
            let particles: Vec<_> = (0..n)
                .map(|i| {
                    let x = (i as f64 + 0.5 + 0.2 * ((i * 7919 % 13) as f64 / 13.0 - 0.5)) * dx;
                    let moving = i < n / 3;
                    InitialParticle {
                        position: [x],
                        velocity: [if moving { 0.3 * (7.0 * x).sin() } else { 0.0 }],
                        density: 1.0 + 0.1 * (5.0 * x).cos(),
                        specific_energy: if moving { 1.0 + x } else { 0.0 },
                        mass: dx,
                        material: 0,
                    }
                })
                .collect();
            let scheme = SchemeConfig { riemann: Some(RiemannSolver::default()), ..Default::default() };
            let mut sim = mirrored_gas_line(&particles, scheme);
            let rates_now = |sim: &Simulation<1, Planar<1, CubicSpline>, SortedSweep>| {
                let mut out = vec![Rates::default(); n];
                let mut blocks = rates::PairBlocks::default();
                rates::compute(&sim.geometry, &sim.lists, &sim.scheme, &sim.set, &mut blocks, &mut out);
                out.iter()
                    .map(|r| [r.density, r.acceleration[0], r.specific_energy, r.time_step].map(f64::to_bits))
                    .collect::<Vec<_>>()
            };
            super::compute(&sim.geometry, &sim.lists, &mut sim.set, n, true);
            let (all_p, all_v) = (sim.set.slope_p.clone(), sim.set.slope_v.clone());
            let all_rates = rates_now(&sim);
            super::compute(&sim.geometry, &sim.lists, &mut sim.set, n, false);
            let read = sim.set.slope_read.clone();
            let skipped = read.iter().filter(|&&r| !r).count();
            assert!(skipped > n / 2, "n = {n}: only {skipped} entries skipped");
            assert!(read[..sim.set.first_real].iter().all(|&r| r), "n = {n}: the ghosts near the moving gas are read");
            for (k, &r) in read.iter().enumerate() {
                if r {
                    assert_eq!(sim.set.slope_p[k].to_bits(), all_p[k].to_bits(), "n = {n}: dp/dx of entry {k}");
                    assert_eq!(sim.set.slope_v[k].to_bits(), all_v[k].to_bits(), "n = {n}: dv/dx of entry {k}");
                }
            }
            assert_eq!(rates_now(&sim), all_rates, "n = {n}, pairwise loop: {}", pairwise(n));
        }
    }

    /// Reference: a linear velocity field v = 2 − 3x on a jittered lattice, and (ideal
    /// gas at uniform density) p ∝ u linear in x. Measure: the slopes of the interior
    /// particles (two supports from either end). Tolerance 1e-9 relative (the
    /// renormalised gradient is exact for linear fields).
    #[test]
    fn linear_fields_have_exact_gradients() {
        let n = 200;
        let dx = 1.0 / n as f64;
        let particles: Vec<_> = (0..n)
            .map(|i| {
                let x = (i as f64 + 0.5 + 0.2 * ((i * 7919 % 13) as f64 / 13.0 - 0.5)) * dx;
                InitialParticle {
                    position: [x],
                    velocity: [2.0 - 3.0 * x],
                    density: 1.0,
                    specific_energy: 1.0 + x,
                    mass: dx,
                    material: 0,
                }
            })
            .collect();
        let scheme = SchemeConfig {
            riemann: Some(RiemannSolver::default()),
            smoothing_length: crate::engine::SmoothingLengthLaw::Constant,
            initial_smoothing_length: Some(1.5 * dx),
            ..Default::default()
        };
        let sim = mirrored_gas_line(&particles, scheme);
        let set = &sim.set;
        let off = set.first_real;
        for i in 10..n - 10 {
            let dv = set.slope_v[off + i];
            assert!((dv + 3.0).abs() < 1e-9 * 3.0, "particle {i}: dv/dx = {dv}");
            // p = (γ − 1) ρ u = 0.4 (1 + x): dp/dx = 0.4 (ρ = 1 exactly only at t = 0).
            let dp = set.slope_p[off + i];
            assert!((dp - 0.4).abs() < 1e-9, "particle {i}: dp/dx = {dp}");
        }
    }
}
