//! The pair loop: SPH rates of the seed paper (Liu et al. 2003, "Equation of motion"),
//! written with both kernel gradients g_i = ∂W_ij/∂x_i and g_j = ∂W_ij/∂x_j so the same
//! code serves planar (g_j = −g_i) and spherical geometry:
//!
//!   Dρ_i/Dt = Σ_j m_j (v_i·g_i + v_j·g_j)                 [planar: Σ m_j v_ij·∇_i W_ij]
//!   Dv_i/Dt = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) g_i
//!   Du_i/Dt = ½ Σ_j m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) (v_i·g_i + v_j·g_j)
//!             [+ artificial conduction, optional]
//!
//! with m_j the geometry's pair mass (m/(4πr²) in spherical geometry), plus, in
//! spherical geometry, the source term −2ρv/r and the pair's share of the hoop work in
//! the energy equation, so that heat = work of the forces (`geometry::spherical` (S6)).
//!
//! The time-step rule of the seed, Δt = min_i ξ h_i / [h_i(∇·v_i + c_i + 1.2(α c_i +
//! β|∇·v_i|))], is dimensionally inconsistent as printed (h_i multiplies a speed); it is
//! read as Monaghan's (1989, 1992) form that it abbreviates:
//!
//!   Δt_i = ξ h_i / (h_i |∇·v_i| + c_i + 1.2 (α c_i + β max_j |μ_ij|)),
//!
//! with ∇·v_i = −(Dρ_i/Dt)/ρ_i, the absolute value so that compression never lengthens
//! the step, and the maximum over approaching neighbours (for which Π_ij ≠ 0).
//! With the Riemann solver (`viscosity::riemann`) the viscosity is not in the equations
//! and its β|μ_ij| gives way to the solver's own quadratic term: s w_ij, w_ij the half
//! approach speed of the pair (the particles'), so that α c_i + s w_ij is the wave speed
//! Z/ρ = c + s w of the impedance the solver uses, and a dissipation that grows with s
//! (Π_ij ≈ 2 (c + s w) w/ρ) shortens the step with s. With β|μ| (β = 10 on the 137 kg
//! sphere, whatever s) s = 60 was past the leapfrog's stability limit there: +3.7e-2
//! energy in the first 50 µs at Courant number 0.5, 1.2e-2 at 0.45, 5.6e-5 at 0.4
//! (now 9.5e-6 at 0.5; docs/validation.md §5.1). The viscosity's rule is unchanged to
//! the bit: β max|μ| = max β|μ| (rounding is monotone).
//!
//! The loops give the same sums (to round-off: only the order of the additions
//! differs). In 1D, below `PARALLEL_THRESHOLD` particles each pair is visited once and
//! its shared part (kernel gradients, viscosity) serves both particles: half the pair
//! work (and half the neighbour lists); it runs in contiguous blocks of particles on
//! the threads (`compute_pairwise`). Above it, each particle gathers over all its
//! neighbours, so that parallel threads never write the same particle. In 2D/3D the
//! particles are in Morton order, so fixed blocks of `BLOCK` consecutive particles are
//! compact regions: each block visits its inner pairs once and its pairs across the
//! block's surface from its own side (`compute_in_blocks`).

use super::InteractionSet;
use crate::engine::{chunk, pairwise, Formulation, SchemeConfig};
use crate::geometry::{Geometry, PairGradients};
use crate::neighbours::NeighbourLists;
use crate::particles::Rates;
use crate::vector::{dot, norm2, sub};
use crate::viscosity::{RiemannSolver, Side};
use rayon::prelude::*;

/// What the pair loop reports besides the rates themselves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct RateTotals {
    /// Pair evaluations.
    pub pairs: u64,
    /// Smallest CFL time step [s].
    pub min_time_step: f64,
    /// First particle whose rates are not finite.
    pub first_non_finite: Option<usize>,
}

impl RateTotals {
    fn merge(a: RateTotals, b: RateTotals) -> RateTotals {
        RateTotals {
            pairs: a.pairs + b.pairs,
            min_time_step: a.min_time_step.min(b.min_time_step),
            first_non_finite: match (a.first_non_finite, b.first_non_finite) {
                (Some(x), Some(y)) => Some(x.min(y)),
                (x, y) => x.or(y),
            },
        }
    }
}

/// What a pair contributes to the rates of one of its particles.
#[derive(Clone, Copy)]
struct Contribution<const D: usize> {
    drho: f64,
    dv: [f64; D],
    du: f64,
}

/// The part of a pair that both of its particles share.
#[derive(Clone, Copy)]
struct SharedPair<const D: usize> {
    /// Gradients as seen from the first particle of the pair.
    g: PairGradients<D>,
    /// Π_ij [m⁵/(kg·s²)] of the artificial viscosity or the Riemann solver.
    pi: f64,
    /// The pair's dissipation speed in the time-step rule [m/s]: β|μ_ij| of the
    /// viscosity, s w_ij of the Riemann solver (`finish`).
    step_speed: f64,
    /// 2/(ρ_i + ρ_j) [m³/kg].
    inv_rho_mean: f64,
    /// Riemann solver only: (u* − ū) e [m/s], the pair's velocity excess along the pair
    /// line (the same vector seen from either particle); zero otherwise.
    w_star: [f64; D],
}

/// The same gradients seen from the other particle: ∂W/∂x_j and ∂W/∂x_i swap places.
#[inline(always)]
fn swapped<const D: usize>(g: &PairGradients<D>) -> PairGradients<D> {
    let mut x_ji = g.x_ij;
    for c in x_ji.iter_mut() {
        *c = -*c;
    }
    PairGradients { grad_i: g.grad_j, grad_j: g.grad_i, x_ij: x_ji, ..*g }
}

/// Kernel gradients and viscosity of the pair (a, b); `None` outside the support.
#[inline(always)]
fn shared<const D: usize, G: Geometry<D>>(
    geometry: &G,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    a: usize,
    b: usize,
) -> Option<SharedPair<D>> {
    let h_ab = 0.5 * (set.h[a] + set.h[b]);
    let g = geometry.pair_gradients(&set.x[a], &set.x[b], h_ab)?;
    let (da, db) = (&set.data[a], &set.data[b]);
    let vab = sub(&da.v, &db.v);
    let v_dot_x = dot(&vab, &g.x_ij);
    // The Riemann solver, where it applies, takes the viscosity's place: the viscous
    // term is then neither used nor evaluated.
    let solver = scheme.riemann.as_ref().filter(|_| set.riemann_applies(a, b));
    // 2/(ρ_i + ρ_j) only for the terms that use it: the viscosity of an approaching
    // pair (v_ij·x_ij < 0, or NaN as the viscosity itself tests) and conduction.
    let approaching = v_dot_x < 0.0 || v_dot_x.is_nan();
    let inv_rho_mean =
        if (solver.is_none() && approaching) || scheme.conduction.is_some() { 2.0 / (da.rho + db.rho) } else { 0.0 };
    let (pi, w_star, step_speed) = match solver {
        Some(solver) => riemann_term(solver, set, a, b, &g),
        None => {
            let v = scheme.viscosity.term_with_inverse_density(v_dot_x, g.r2, h_ab, 0.5 * (da.c + db.c), inv_rho_mean);
            (v.pi, [0.0; D], scheme.viscosity.beta * v.mu_abs)
        }
    };
    Some(SharedPair { g, pi, step_speed, inv_rho_mean, w_star })
}

/// Π_ij = 2 (p* − p̄)/(ρ_i ρ_j) of the pairwise Riemann solver (`viscosity::riemann`),
/// its (u* − ū) e, and its dissipation speed s w for the time-step rule (w = ½ (u_L −
/// u_R)⁺ of the particles, at least that of the reconstructed states): the left state is
/// b (j), the right state a (i), on the line e = x_ab/|x_ab|.
#[inline(always)]
fn riemann_term<const D: usize>(
    solver: &RiemannSolver,
    set: &InteractionSet<D>,
    a: usize,
    b: usize,
    g: &PairGradients<D>,
) -> (f64, [f64; D], f64) {
    let (da, db) = (&set.data[a], &set.data[b]);
    if g.r == 0.0 {
        return (0.0, [0.0; D], 0.0);
    }
    let inv_r = 1.0 / g.r;
    let mut e = g.x_ij;
    for c in e.iter_mut() {
        *c *= inv_r;
    }
    // Gradients along e (1D: ∂p/∂s = e ∂p/∂x, ∂u/∂s = ∂v/∂x; none in 2D/3D).
    let (mut l, mut r) = (
        Side { p: db.p, u: dot(&db.v, &e), rho: db.rho, c: db.c, dp_ds: 0.0, du_ds: 0.0 },
        Side { p: da.p, u: dot(&da.v, &e), rho: da.rho, c: da.c, dp_ds: 0.0, du_ds: 0.0 },
    );
    if D == 1 && !set.slope_p.is_empty() {
        l.dp_ds = e[0] * set.slope_p[b];
        r.dp_ds = e[0] * set.slope_p[a];
        l.du_ds = set.slope_v[b];
        r.du_ds = set.slope_v[a];
    }
    let (dp, du) = solver.star(&l, &r, g.r);
    let mut w = e;
    for c in w.iter_mut() {
        *c *= du;
    }
    let step_speed = solver.shock_slope * 0.5 * (l.u - r.u).max(0.0);
    (2.0 * dp * da.inv_rho * db.inv_rho, w, step_speed)
}

/// The contribution of neighbour b to particle a, with the pair's gradients in `s` as
/// seen from a.
#[inline(always)]
fn side<const D: usize, G: Geometry<D>>(
    geometry: &G,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    a: usize,
    b: usize,
    s: &SharedPair<D>,
) -> Contribution<D> {
    let (g, pi, inv_rho_mean) = (&s.g, s.pi, s.inv_rho_mean);
    let (da, db) = (&set.data[a], &set.data[b]);
    let va_gi = dot(&da.v, &g.grad_i);
    let vg = va_gi + dot(&db.v, &g.grad_j);
    // The continuity equation with the Riemann solver's u* (Parshikov & Medin 2002):
    // v_ij·∇W → 2 (v_i − v*)·∇_i W, i.e. less 2 (u* − ū) e·∇_i W (zero without it).
    let vg_rho = if scheme.riemann.is_some() { vg - 2.0 * dot(&s.w_star, &g.grad_i) } else { vg };
    // Spherical geometry: the pair's forces differ by a hoop force; its work, with the
    // factor hoop_k = 1 − A_j/A_i, is shared between the two (geometry::spherical (S6)).
    // Planar: hoop_k = 0.
    let hoop_k = if G::HAS_SOURCE_TERMS { 1.0 - geometry.area_ratio(da.inv_x, &set.x[b]) } else { 0.0 };
    let mut c = Contribution { drho: 0.0, dv: [0.0; D], du: 0.0 };
    match scheme.formulation {
        Formulation::Standard => {
            let f = db.m * (da.p_over_rho2 + db.p_over_rho2 + pi);
            c.drho = db.m * vg_rho;
            for k in 0..D {
                c.dv[k] = -f * g.grad_i[k];
            }
            c.du = 0.5 * f * (vg + hoop_k * va_gi);
        }
        Formulation::DensityWeighted => {
            let inv_rho_ab = da.inv_rho * db.inv_rho;
            let f = db.m * ((da.p + db.p) * inv_rho_ab + pi);
            c.drho = da.rho * db.volume * vg_rho;
            for k in 0..D {
                c.dv[k] = -f * g.grad_i[k];
            }
            c.du = (da.p * da.inv_rho * db.volume + 0.5 * db.m * pi) * vg;
            if G::HAS_SOURCE_TERMS {
                // The pressure sum with i's velocity, the pressure difference with j's.
                let vb_gi = dot(&db.v, &g.grad_i);
                c.du += 0.5 * hoop_k * (f * va_gi + db.m * (da.p - db.p) * inv_rho_ab * vb_gi);
            }
        }
    }
    if let Some(cond) = &scheme.conduction {
        // Spherical: the mean of the two pair masses m/A, so that the heat i gains is
        // the heat j loses (planar: 1 − hoop_k/2 = 1).
        let m_b = db.m * (1.0 - 0.5 * hoop_k);
        c.du += m_b * cond.coefficient_with_inverse_density(da.u, db.u, da.p, db.p, inv_rho_mean) * g.dw_dr;
    }
    c
}

/// Rates with empty sums; while summing, `time_step` holds the largest dissipation
/// speed of the particle's pairs (`finish` turns it into the CFL step).
#[inline(always)]
fn empty<const D: usize>() -> Rates<D> {
    Rates { density: 0.0, acceleration: [0.0; D], specific_energy: 0.0, time_step: 0.0 }
}

/// Add a pair's contribution and its dissipation speed to a particle's sums.
#[inline(always)]
fn add<const D: usize>(r: &mut Rates<D>, c: &Contribution<D>, step_speed: f64) {
    r.density += c.drho;
    for k in 0..D {
        r.acceleration[k] += c.dv[k];
    }
    r.specific_energy += c.du;
    r.time_step = r.time_step.max(step_speed);
}

/// Complete the rates of real particle i (set entry a) from its pair sums, with the
/// largest dissipation speed of its pairs passed in `time_step`: the geometry's density
/// source, the CFL time step, the finiteness check.
#[inline(always)]
fn finish<const D: usize, G: Geometry<D>>(
    geometry: &G,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    i: usize,
    a: usize,
    out: &mut Rates<D>,
) -> RateTotals {
    let (h_a, da) = (set.h[a], &set.data[a]);
    let speed_max = out.time_step;
    // At rest the source is ±0 and so is the divergence: skipped, as adding ±0 to a
    // sum that started at +0 changes no bit (such a sum is never −0).
    if G::HAS_SOURCE_TERMS && da.v.iter().any(|&v| v != 0.0) {
        out.density += geometry.density_source(&set.x[a], &da.v, da.rho);
    }
    let visc = scheme.viscosity;
    // h |∇·v| with ∇·v = −(Dρ/Dt)/ρ (ρ and h positive and finite: +0 when Dρ/Dt = 0).
    let compression = if out.density == 0.0 { 0.0 } else { h_a * (-out.density / da.rho).abs() };
    let denom = compression + da.c + 1.2 * (visc.alpha * da.c + speed_max);
    out.time_step = if denom > 0.0 { scheme.cfl * h_a / denom } else { f64::INFINITY };
    let finite =
        out.density.is_finite() && out.specific_energy.is_finite() && crate::vector::is_finite(&out.acceleration);
    RateTotals { pairs: 0, min_time_step: out.time_step, first_non_finite: (!finite).then_some(i) }
}

/// Fill `rates` for the real particles of `set`.
pub(super) fn compute<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    blocks: &mut PairBlocks,
    rates: &mut [Rates<D>],
) -> RateTotals {
    if D > 1 {
        compute_in_blocks(geometry, lists, scheme, set, rates)
    } else if pairwise(rates.len()) {
        compute_pairwise(geometry, lists, scheme, set, blocks, rates)
    } else {
        compute_gather(geometry, lists, scheme, set, rates)
    }
}

/// Each pair once, both of its particles updated. Reads full or half lists
/// (`NeighbourLists::build`), skipping the pairs it has already seen.
///
/// In 1D the particles are split into contiguous blocks, one task each, every task
/// writing only its own block. A particle's sums run in the order of the one-block loop
/// whatever the blocks: first the pairs with partners before its block (recomputed by
/// its own task, in the order of those partners), then those within it. So the bits are
/// the same for any number of blocks and threads; only the few pairs across a block
/// edge are evaluated twice. (In 2D/3D the order of the particles is not spatial, so a
/// block would share most of its pairs with earlier ones: one block.)
fn compute_pairwise<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    blocks: &mut PairBlocks,
    rates: &mut [Rates<D>],
) -> RateTotals {
    let n = rates.len();
    let count = if D == 1 { n.div_ceil(chunk(n).max(1)) } else { 1 };
    let starts = blocks.starts(lists, scheme, set, n, count);
    compute_pairwise_in_blocks(geometry, lists, scheme, set, rates, starts)
}

/// The blocks of the 1D pairwise loop: contiguous runs of the real particles, one task
/// each, that carry about the same pair work. A particle's work is its list's length
/// where its pairs are computed (it moves or has pressure, or conduction is on) and 1
/// where they are skipped. Blocks of equal counts left one thread idle while the other
/// worked: in a spherical charge in water the water ahead of the shock is at rest, and
/// its pairs cost nothing. The blocks are chosen again when the lists are rebuilt (a
/// pass over the particles that cost as much as a sixth of the pair loop when taken at
/// every step); between builds the work moves by a few particles at most. Any blocks
/// give the same bits (`pairwise_block`), so this sets the speed alone.
#[derive(Clone, Debug, Default)]
pub(super) struct PairBlocks {
    /// First particle of each block (the first 0).
    starts: Vec<usize>,
    /// The lists' build, particle count and block count the blocks were chosen for.
    chosen_for: Option<(u64, usize, usize)>,
}

impl PairBlocks {
    fn starts<const D: usize>(
        &mut self,
        lists: &NeighbourLists,
        scheme: &SchemeConfig,
        set: &InteractionSet<D>,
        n: usize,
        count: usize,
    ) -> &[usize] {
        let key = Some((lists.build_number(), n, count));
        if self.chosen_for != key {
            balanced_starts(lists, scheme, set, n, count, &mut self.starts);
            self.chosen_for = key;
        }
        &self.starts
    }
}

/// The first particles of `count` blocks of the real particles `0..n` with about equal
/// work (`PairBlocks`), into `starts`.
fn balanced_starts<const D: usize>(
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    n: usize,
    count: usize,
    starts: &mut Vec<usize>,
) {
    starts.clear();
    starts.push(0);
    if count <= 1 {
        return;
    }
    let off = set.first_real;
    let conduction = scheme.conduction.is_some();
    let work = |i: usize| if conduction || set.active[off + i] { lists.count(off + i) + 1 } else { 1 };
    let total: usize = (0..n).map(work).sum();
    let mut done = 0;
    for i in 0..n {
        // Block k begins at the first particle whose preceding work reaches k/count of
        // the total.
        if done * count >= starts.len() * total && starts.len() < count && i > *starts.last().unwrap() {
            starts.push(i);
        }
        done += work(i);
    }
}

/// The pairwise loop over blocks of the real particles that begin at `starts`
/// (increasing, the first 0), one task each.
fn compute_pairwise_in_blocks<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    rates: &mut [Rates<D>],
    starts: &[usize],
) -> RateTotals {
    let n = rates.len();
    in_blocks(geometry, lists, scheme, set, n, rates, starts, 0)
}

/// The blocks of `starts` over `out`, the rates of particles `first ..`: split in two
/// halves of blocks run side by side (`rayon::join`) down to single blocks.
#[allow(clippy::too_many_arguments)]
fn in_blocks<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    n: usize,
    out: &mut [Rates<D>],
    starts: &[usize],
    first: usize,
) -> RateTotals {
    if starts.len() <= 1 {
        return pairwise_block(geometry, lists, scheme, set, n, first, out);
    }
    let (left, right) = starts.split_at(starts.len() / 2);
    let (out_left, out_right) = out.split_at_mut(right[0] - first);
    let (a, b) = rayon::join(
        || in_blocks(geometry, lists, scheme, set, n, out_left, left, first),
        || in_blocks(geometry, lists, scheme, set, n, out_right, right, right[0]),
    );
    RateTotals::merge(a, b)
}

/// The pairwise loop over the real particles `start .. start + out.len()` of `n`,
/// writing their rates into `out`.
fn pairwise_block<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    n: usize,
    start: usize,
    out: &mut [Rates<D>],
) -> RateTotals {
    let off = set.first_real;
    let (first, end) = (off + start, off + start + out.len());
    out.fill(empty());
    let mut pairs = 0u64;
    // Both at rest without pressure (and no conduction): every term is exactly 0.
    let skip = |a: usize, b: usize| !set.active[a] && !set.active[b] && scheme.conduction.is_none();
    // Pairs whose first particle lies before the block: the block's side of them.
    if first > off {
        for a in lists.first_reaching(first)..first {
            for &b in lists.of(a) {
                let b = b as usize;
                if b < first || b >= end || skip(a, b) {
                    continue;
                }
                let Some(s) = shared(geometry, scheme, set, a, b) else {
                    continue;
                };
                let seen_from_b = SharedPair { g: swapped(&s.g), ..s };
                add(&mut out[b - first], &side(geometry, scheme, set, b, a, &seen_from_b), s.step_speed);
                pairs += 1;
            }
        }
    }
    for a in first..end {
        for &b in lists.of(a) {
            let b = b as usize;
            let b_real = b >= off && b < off + n;
            if b_real && b < a {
                continue; // visited from b
            }
            if skip(a, b) {
                continue;
            }
            let Some(s) = shared(geometry, scheme, set, a, b) else {
                continue;
            };
            add(&mut out[a - first], &side(geometry, scheme, set, a, b, &s), s.step_speed);
            pairs += 1;
            // A partner after the block: its own task adds its side.
            if b_real && b < end {
                let seen_from_b = SharedPair { g: swapped(&s.g), ..s };
                add(&mut out[b - first], &side(geometry, scheme, set, b, a, &seen_from_b), s.step_speed);
                pairs += 1;
            }
        }
    }
    let mut totals = RateTotals { pairs, min_time_step: f64::INFINITY, first_non_finite: None };
    for (k, r) in out.iter_mut().enumerate() {
        totals = RateTotals::merge(totals, finish(geometry, scheme, set, start + k, first + k, r));
    }
    totals
}

/// Particles per block of the 2D/3D loop: a fixed number, so the order of every sum is
/// the same for any number of threads. 4096 particles in Morton order are about a cube
/// of 16³ particles; in 3D about a fifth of its pairs cross its surface (evaluated
/// twice), and a run of 10⁵ particles has 24 blocks to balance over the threads.
pub const BLOCK: usize = 4096;

/// 2D/3D, on full lists: blocks of `BLOCK` consecutive particles, one task each. A pair
/// of two particles of the block is evaluated once and serves both; a pair with a
/// particle outside the block (another block's, or a ghost) is evaluated for the
/// block's own particle only. Each task writes only its own block.
fn compute_in_blocks<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    rates: &mut [Rates<D>],
) -> RateTotals {
    let none = RateTotals { pairs: 0, min_time_step: f64::INFINITY, first_non_finite: None };
    let off = set.first_real;
    // Both at rest without pressure (and no conduction): every term is exactly 0.
    let skip = |a: usize, b: usize| !set.active[a] && !set.active[b] && scheme.conduction.is_none();
    rates
        .par_chunks_mut(BLOCK)
        .enumerate()
        .map(|(k, out)| {
            let start = k * BLOCK;
            let (first, end) = (off + start, off + start + out.len());
            out.fill(empty());
            let mut pairs = 0u64;
            for a in first..end {
                // a's sums in a local, so that they stay in registers (the writes to
                // its partners could alias them); the order of the additions is the same.
                let mut sums = out[a - first];
                let (x_a, h_a) = (&set.x[a], set.h[a]);
                for group in lists.of(a).chunks(64) {
                    // The pairs to evaluate, as a bit mask first: within the support
                    // (the test `pair_gradients` makes, and makes again), not visited
                    // from b, not both at rest. Branches on these tests, taken in no
                    // pattern, were mispredicted.
                    let mut todo = 0u64;
                    for (t, &b) in group.iter().enumerate() {
                        let b = b as usize;
                        let inside = b >= first && b < end;
                        let support = geometry.support_radius(0.5 * (h_a + set.h[b]));
                        let near = norm2(&sub(x_a, &set.x[b])) < support * support;
                        todo |= ((near & !(inside && b < a) & !skip(a, b)) as u64) << t;
                    }
                    while todo != 0 {
                        let b = group[todo.trailing_zeros() as usize] as usize;
                        todo &= todo - 1;
                        let Some(s) = shared(geometry, scheme, set, a, b) else {
                            continue;
                        };
                        add(&mut sums, &side(geometry, scheme, set, a, b, &s), s.step_speed);
                        pairs += 1;
                        if b >= first && b < end {
                            let seen_from_b = SharedPair { g: swapped(&s.g), ..s };
                            add(&mut out[b - first], &side(geometry, scheme, set, b, a, &seen_from_b), s.step_speed);
                            pairs += 1;
                        }
                    }
                }
                out[a - first] = sums;
            }
            let mut totals = RateTotals { pairs, ..none };
            for (k, r) in out.iter_mut().enumerate() {
                totals = RateTotals::merge(totals, finish(geometry, scheme, set, start + k, first + k, r));
            }
            totals
        })
        .reduce(|| none, RateTotals::merge)
}

/// Threads: each particle sums over all its neighbours and writes only itself.
fn compute_gather<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    rates: &mut [Rates<D>],
) -> RateTotals {
    let off = set.first_real;
    let none = RateTotals { pairs: 0, min_time_step: f64::INFINITY, first_non_finite: None };
    let n = rates.len();
    rates
        .par_iter_mut()
        .enumerate()
        .with_min_len(chunk(n))
        .map(|(i, out)| {
            let a = off + i;
            *out = empty();
            let mut pairs = 0u64;
            let neighbours = lists.of(a);
            // At rest without pressure, with every neighbour likewise: all terms are
            // exactly zero (v_ij = 0, p = 0, Π = 0, no pressure or energy difference to
            // conduct), so the pair loop is skipped; the result is bitwise the same.
            let quiescent =
                !set.active[a] && neighbours.iter().all(|&b| !set.active[b as usize]) && scheme.conduction.is_none();
            if !quiescent {
                for &b in neighbours {
                    let b = b as usize;
                    if let Some(s) = shared(geometry, scheme, set, a, b) {
                        add(out, &side(geometry, scheme, set, a, b, &s), s.step_speed);
                        pairs += 1;
                    }
                }
            }
            RateTotals { pairs, ..finish(geometry, scheme, set, i, a, out) }
        })
        .reduce(|| none, RateTotals::merge)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::{Boundary, SymmetryPlane};
    use crate::conduction::PriceConductivity;
    use crate::engine::Simulation;
    use crate::eos::{Eos, IdealGas};
    use crate::geometry::{Planar, Spherical};
    use crate::kernel::CubicSpline;
    use crate::material::Material;
    use crate::neighbours::SortedSweep;
    use crate::particles::{InitialParticle, ParticleState};
    use std::f64::consts::PI;

    /// A rough 1D state on [0, 1]: jittered spacing, random velocities, densities and
    /// energies, and a tail at rest without pressure (u = 0), which the loops skip.
    /// `shell`: masses of spherical shells instead of slabs.
    fn rough_state(n: usize, shell: bool) -> ParticleState<1> {
        let mut seed = 12345u64;
        let mut next = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let dx = 1.0 / n as f64;
        let particles: Vec<_> = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5 + 0.3 * (next() - 0.5)) * dx;
                let at_rest = i >= n - n / 5;
                let density = 1.0 + 0.5 * next();
                let volume = if shell { 4.0 * PI * r * r * dx } else { dx };
                InitialParticle {
                    position: [r],
                    velocity: [if at_rest { 0.0 } else { next() - 0.5 }],
                    density,
                    specific_energy: if at_rest { 0.0 } else { 1.0 + 2.0 * next() },
                    mass: density * volume,
                    material: 0,
                }
            })
            .collect();
        ParticleState::new(&particles)
    }

    fn gas() -> Material {
        Material { name: "gas".into(), eos: Eos::IdealGas(IdealGas::new(1.4).unwrap()), explosive: None }
    }

    /// A 1D run on `state` with a mirror at x = 0 (the centre of a sphere), sorted sweep.
    fn mirrored<G: Geometry<1>>(
        geometry: G,
        scheme: SchemeConfig,
        materials: Vec<Material>,
        state: ParticleState<1>,
    ) -> Simulation<1, G, SortedSweep> {
        let mirror = vec![Boundary::Symmetry(SymmetryPlane::new([0.0], [1.0]))];
        Simulation::new(geometry, SortedSweep::default(), scheme, materials, None, mirror, None, state, true)
    }

    /// The pairwise loop (each pair once, on half lists) against the gather loop (each
    /// particle over all its neighbours, on full lists) for the same interaction set.
    /// Reference: the gather loop, which is the equations term by term. Measure: largest
    /// difference of each rate, relative to that rate's largest magnitude. Tolerance
    /// 1e-12 (the two differ only in the order of the additions).
    fn check_loops_agree<G: Geometry<1>>(geometry: G, scheme: SchemeConfig, shell: bool, what: &str) {
        let n = 300;
        let mut sim = mirrored(geometry, scheme, vec![gas()], rough_state(n, shell));
        assert!(pairwise(n), "the engine must take the pairwise loop for this test");
        sim.evaluate().unwrap();
        let pairwise_rates = sim.rates.clone();
        let mut full = NeighbourLists::default();
        full.build(&sim.search, &sim.set.x, &sim.set.h, sim.set.first_real, n, false);
        let mut gather_rates = vec![Rates::default(); n];
        compute_gather(&sim.geometry, &full, &sim.scheme, &sim.set, &mut gather_rates);
        type Read = fn(&Rates<1>) -> f64;
        let fields: [(&str, Read); 4] = [
            ("density rate", |r| r.density),
            ("acceleration", |r| r.acceleration[0]),
            ("energy rate", |r| r.specific_energy),
            ("time step", |r| r.time_step),
        ];
        for (name, get) in fields {
            // (The time step of the cold tail, without sound speed, is infinite.)
            let scale = gather_rates.iter().map(|r| get(r).abs()).filter(|v| v.is_finite()).fold(0.0, f64::max);
            assert!(scale > 0.0, "{what}: {name} is zero everywhere");
            for (i, (p, g)) in pairwise_rates.iter().zip(&gather_rates).enumerate() {
                if get(p) == get(g) {
                    continue;
                }
                let d = (get(p) - get(g)).abs() / scale;
                assert!(d <= 1e-12, "{what}: {name} of particle {i} differs by {d:e} of its largest value");
            }
        }
        // The tail at rest really is skipped by both: its rates are exactly zero.
        assert_eq!(pairwise_rates[n - 1].density, 0.0, "{what}");
        assert_eq!(gather_rates[n - 1].acceleration[0], 0.0, "{what}");
    }

    /// Contract (`SchemeConfig::riemann_materials`): with the solver on the outer of two
    /// materials, a particle of the inner one whose neighbours are all of its own
    /// material gets the viscosity's rates, and a particle of the outer one (all of
    /// whose pairs touch the solver's material) the solver's. Reference: the same state
    /// with the viscosity alone and with the solver on every pair, spherical, with the
    /// centre's mirror. Tolerance: none (bits: the same terms in the same order).
    #[test]
    fn the_riemann_solver_applies_to_the_pairs_of_its_materials_only() {
        let n = 300;
        let rates_of = |scheme: SchemeConfig| {
            let mut state = rough_state(n, true);
            for m in &mut state.material[n / 2..] {
                *m = 1;
            }
            let materials = vec![gas(), Material { name: "outer".into(), ..gas() }];
            let mut sim = mirrored(Spherical, scheme, materials, state);
            sim.evaluate().unwrap();
            sim.rates.iter().map(|r| [r.density, r.acceleration[0], r.specific_energy, r.time_step]).collect::<Vec<_>>()
        };
        let weighted = SchemeConfig { formulation: Formulation::DensityWeighted, ..Default::default() };
        let riemann = Some(RiemannSolver::default());
        let viscosity = rates_of(weighted.clone());
        let solver = rates_of(SchemeConfig { riemann, ..weighted.clone() });
        let mixed = rates_of(SchemeConfig { riemann, riemann_materials: vec![false, true], ..weighted });
        // Inner particles more than a support (2h < 5 spacings here) from the outer material.
        for i in 0..n / 2 - 10 {
            assert_eq!(mixed[i], viscosity[i], "inner particle {i}");
        }
        for i in n / 2..n {
            assert_eq!(mixed[i], solver[i], "outer particle {i}");
        }
        // The two pair terms really differ on this state (the test can fail).
        assert!((0..n / 2 - 10).any(|i| viscosity[i] != solver[i]));
    }

    /// Contract: the pairwise loop gives the same bits whatever its blocks (one task
    /// per block, so any number of threads), on half lists (continuity density) and full
    /// ones (summation density), planar and spherical, with ghosts. Reference: one
    /// block. Tolerance: none (bits).
    #[test]
    fn pairwise_blocks_give_the_same_bits_as_one_block() {
        fn bits(r: &[Rates<1>]) -> Vec<[u64; 4]> {
            let f = |r: &Rates<1>| [r.density, r.acceleration[0], r.specific_energy, r.time_step].map(f64::to_bits);
            r.iter().map(f).collect()
        }
        fn check<G: Geometry<1>>(geometry: G, shell: bool, half: bool) {
            let n = 300;
            let mut sim = mirrored(geometry, SchemeConfig::default(), vec![gas()], rough_state(n, shell));
            sim.evaluate().unwrap();
            let mut lists = NeighbourLists::default();
            lists.build(&sim.search, &sim.set.x, &sim.set.h, sim.set.first_real, n, half);
            let mut one = vec![Rates::default(); n];
            let t1 = compute_pairwise_in_blocks(&sim.geometry, &lists, &sim.scheme, &sim.set, &mut one, &[0]);
            let uneven = vec![0, 1, 3, 40, 41, 200, 299];
            let mut balanced = Vec::new();
            balanced_starts(&lists, &sim.scheme, &sim.set, n, 3, &mut balanced);
            assert_eq!(balanced.len(), 3, "three blocks");
            let equal = |block: usize| (0..n).step_by(block).collect::<Vec<_>>();
            for starts in [equal(1), equal(2), equal(7), equal(64), equal(299), uneven.clone(), balanced.clone()] {
                let mut many = vec![Rates::default(); n];
                let t = compute_pairwise_in_blocks(&sim.geometry, &lists, &sim.scheme, &sim.set, &mut many, &starts);
                assert_eq!(bits(&many), bits(&one), "blocks at {starts:?}, half lists {half}, shells {shell}");
                assert_eq!((t.pairs, t.min_time_step.to_bits()), (t1.pairs, t1.min_time_step.to_bits()));
            }
        }
        for half in [true, false] {
            check(Planar::new(CubicSpline), false, half);
            check(Spherical, true, half);
        }
    }

    /// Contract: the blocks of the 1D pairwise loop share the pair work, not the
    /// particles: on a state whose last fifth is at rest (its pairs skipped), the work
    /// of each of 2 and 3 blocks (`balanced_starts`' measure) is within one particle's
    /// largest work of the mean. Reference: the total work divided by the blocks.
    #[test]
    fn pairwise_blocks_share_the_work_of_a_state_partly_at_rest() {
        let n = 300;
        let mut sim = mirrored(Spherical, SchemeConfig::default(), vec![gas()], rough_state(n, true));
        sim.evaluate().unwrap();
        let mut lists = NeighbourLists::default();
        lists.build(&sim.search, &sim.set.x, &sim.set.h, sim.set.first_real, n, true);
        let off = sim.set.first_real;
        let work = |i: usize| if sim.set.active[off + i] { lists.of(off + i).len() + 1 } else { 1 };
        let mut starts = Vec::new();
        let largest = (0..n).map(work).max().unwrap();
        let total: usize = (0..n).map(work).sum();
        for blocks in [2, 3] {
            balanced_starts(&lists, &sim.scheme, &sim.set, n, blocks, &mut starts);
            assert_eq!(starts.len(), blocks);
            for (k, &s) in starts.iter().enumerate() {
                let end = starts.get(k + 1).copied().unwrap_or(n);
                let w: usize = (s..end).map(work).sum();
                let mean = total as f64 / blocks as f64;
                assert!((w as f64 - mean).abs() <= largest as f64, "{blocks} blocks: block {k} has {w}, mean {mean}");
            }
            // Equal counts would not do: the working particles come first, so the first
            // block holds fewer of them.
            assert!(starts[1] < n / blocks, "{blocks} blocks at {starts:?}");
        }
    }

    /// Contract: in 1D the kept neighbour lists of the skin change no bit. Reference:
    /// the same run with a skin of zero, which builds its lists at every evaluation.
    /// Measure: positions, rates and interpolated pressures after every step of a rough
    /// planar and a rough spherical state with a mirror at 0 (ghosts). Tolerance: none
    /// (bits); the kept run must really have kept its lists.
    #[test]
    fn kept_lists_give_the_same_bits_as_lists_built_at_every_step_in_1d() {
        fn run<G: Geometry<1>>(geometry: G, shell: bool, fraction: Option<f64>) -> (Vec<u64>, u64) {
            let n = 300;
            let mut sim = mirrored(geometry, SchemeConfig::default(), vec![gas()], rough_state(n, shell));
            if let Some(f) = fraction {
                sim.skin = crate::neighbours::Skin::new(f);
            }
            let mut bits = Vec::new();
            for _ in 0..40 {
                let dt = sim.evaluate().unwrap();
                bits.extend(sim.rates.iter().flat_map(|r| [r.density, r.acceleration[0], r.specific_energy]));
                bits.extend(
                    (0..50).filter_map(|k| sim.interpolate(&[k as f64 / 50.0], crate::engine::Field::Pressure)),
                );
                sim.advance(dt, None);
                bits.extend(sim.state.position.iter().map(|x| x[0]));
            }
            (bits.into_iter().map(f64::to_bits).collect(), sim.list_builds)
        }
        for shell in [false, true] {
            let (kept, kept_builds) =
                if shell { run(Spherical, true, None) } else { run(Planar::new(CubicSpline), false, None) };
            let (fresh, fresh_builds) =
                if shell { run(Spherical, true, Some(0.0)) } else { run(Planar::new(CubicSpline), false, Some(0.0)) };
            assert_eq!(fresh_builds, 40, "shells {shell}: a skin of zero builds at every evaluation");
            assert!(kept_builds < fresh_builds, "shells {shell}: the lists were kept ({kept_builds} builds)");
            let first = kept.iter().zip(&fresh).position(|(a, b)| a != b);
            assert!(kept == fresh, "shells {shell}: the kept lists changed the bits at {first:?} of {}", kept.len());
        }
    }

    #[test]
    fn pairwise_and_gather_loops_give_the_same_rates() {
        let conduction = Some(PriceConductivity { alpha_u: 1.0 });
        let seed = SchemeConfig::default();
        let weighted = SchemeConfig { formulation: Formulation::DensityWeighted, ..Default::default() };
        check_loops_agree(Planar::new(CubicSpline), seed.clone(), false, "planar, seed form");
        check_loops_agree(
            Planar::new(CubicSpline),
            SchemeConfig { conduction, ..weighted.clone() },
            false,
            "planar, weighted, conduction",
        );
        check_loops_agree(Spherical, seed.clone(), true, "spherical, seed form");
        check_loops_agree(Spherical, weighted.clone(), true, "spherical, weighted");
        check_loops_agree(
            Spherical,
            SchemeConfig { conduction, ..seed.clone() },
            true,
            "spherical, seed form, conduction",
        );
        let riemann = Some(RiemannSolver::default());
        check_loops_agree(Planar::new(CubicSpline), SchemeConfig { riemann, ..seed.clone() }, false, "planar, riemann");
        check_loops_agree(Spherical, SchemeConfig { riemann, ..weighted }, true, "spherical, weighted, riemann");
    }
}
