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

use super::InteractionSet;
use crate::engine::{chunk, Formulation, SchemeConfig};
use crate::geometry::Geometry;
use crate::neighbours::NeighbourLists;
use crate::particles::Rates;
use crate::vector::{dot, sub};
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

/// Accumulated rates of one particle.
#[derive(Clone, Copy)]
struct Acc<const D: usize> {
    drho: f64,
    dv: [f64; D],
    du: f64,
    mu_max: f64,
}

/// The contribution of neighbour b to particle a.
#[inline(always)]
fn pair<const D: usize, G: Geometry<D>>(
    geometry: &G,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    a: usize,
    b: usize,
    acc: &mut Acc<D>,
) -> bool {
    let (h_a, da) = (set.h[a], &set.data[a]);
    let h_ab = 0.5 * (h_a + set.h[b]);
    let Some(g) = geometry.pair_gradients(&set.x[a], &set.x[b], h_ab) else {
        return false;
    };
    let db = &set.data[b];
    let vab = sub(&da.v, &db.v);
    let inv_rho_mean = 2.0 / (da.rho + db.rho);
    let v =
        scheme.viscosity.term_with_inverse_density(dot(&vab, &g.x_ij), g.r2, h_ab, 0.5 * (da.c + db.c), inv_rho_mean);
    acc.mu_max = acc.mu_max.max(v.mu_abs);
    let va_gi = dot(&da.v, &g.grad_i);
    let vg = va_gi + dot(&db.v, &g.grad_j);
    // Spherical geometry: the pair's forces differ by a hoop force; its work, with the
    // factor hoop_k = 1 − A_j/A_i, is shared between the two (geometry::spherical (S6)).
    // Planar: hoop_k = 0.
    let hoop_k = if G::HAS_SOURCE_TERMS { 1.0 - geometry.area_ratio(&set.x[a], &set.x[b]) } else { 0.0 };
    match scheme.formulation {
        Formulation::Seed => {
            let f = db.m * (da.p_over_rho2 + db.p_over_rho2 + v.pi);
            acc.drho += db.m * vg;
            for k in 0..D {
                acc.dv[k] -= f * g.grad_i[k];
            }
            acc.du += 0.5 * f * (vg + hoop_k * va_gi);
        }
        Formulation::DensityWeighted => {
            let volume_b = db.m / db.rho;
            let f = db.m * ((da.p + db.p) / (da.rho * db.rho) + v.pi);
            acc.drho += da.rho * volume_b * vg;
            for k in 0..D {
                acc.dv[k] -= f * g.grad_i[k];
            }
            acc.du += (da.p / da.rho * volume_b + 0.5 * db.m * v.pi) * vg;
            if G::HAS_SOURCE_TERMS {
                // The pressure sum with i's velocity, the pressure difference with j's.
                let vb_gi = dot(&db.v, &g.grad_i);
                acc.du += 0.5 * hoop_k * (f * va_gi + db.m * (da.p - db.p) / (da.rho * db.rho) * vb_gi);
            }
        }
    }
    if let Some(cond) = &scheme.conduction {
        // Spherical: the mean of the two pair masses m/A, so that the heat i gains is
        // the heat j loses (planar: 1 − hoop_k/2 = 1).
        let m_b = db.m * (1.0 - 0.5 * hoop_k);
        acc.du += m_b * cond.coefficient_with_inverse_density(da.u, db.u, da.p, db.p, inv_rho_mean) * g.dw_dr;
    }
    true
}

/// Fill `rates` for the real particles of `set`.
pub(super) fn compute<const D: usize, G: Geometry<D>>(
    geometry: &G,
    lists: &NeighbourLists,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    rates: &mut [Rates<D>],
) -> RateTotals {
    let visc = scheme.viscosity;
    let off = set.first_real;
    let none = RateTotals { pairs: 0, min_time_step: f64::INFINITY, first_non_finite: None };
    let n = rates.len();
    rates
        .par_iter_mut()
        .enumerate()
        .with_min_len(chunk(n))
        .map(|(i, out)| {
            let a = off + i;
            let (h_a, da) = (set.h[a], set.data[a]);
            let mut acc = Acc { drho: 0.0, dv: [0.0; D], du: 0.0, mu_max: 0.0 };
            let mut pairs = 0u64;
            let neighbours = lists.of(a);
            // At rest without pressure, with every neighbour likewise: all terms are
            // exactly zero (v_ij = 0, p = 0, Π = 0, no pressure or energy difference to
            // conduct), so the pair loop is skipped; the result is bitwise the same.
            let quiescent =
                !set.active[a] && neighbours.iter().all(|&b| !set.active[b as usize]) && scheme.conduction.is_none();
            if !quiescent {
                for &b in neighbours {
                    pairs += pair(geometry, scheme, set, a, b as usize, &mut acc) as u64;
                }
            }
            if G::HAS_SOURCE_TERMS && !quiescent {
                acc.drho += geometry.density_source(&set.x[a], &da.v, da.rho);
            }
            let Acc { drho, dv, du, mu_max, .. } = acc;
            let div_v = -drho / da.rho;
            let denom = h_a * div_v.abs() + da.c + 1.2 * (visc.alpha * da.c + visc.beta * mu_max);
            let time_step = if denom > 0.0 { scheme.cfl * h_a / denom } else { f64::INFINITY };
            *out = Rates { density: drho, acceleration: dv, specific_energy: du, time_step };
            let finite = drho.is_finite() && du.is_finite() && crate::vector::is_finite(&dv);
            RateTotals { pairs, min_time_step: time_step, first_non_finite: (!finite).then_some(i) }
        })
        .reduce(|| none, RateTotals::merge)
}
