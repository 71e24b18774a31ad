//! The pair loop: SPH rates of the seed paper (Liu et al. 2003, "Equation of motion"),
//! written with both kernel gradients g_i = ∂W_ij/∂x_i and g_j = ∂W_ij/∂x_j so the same
//! code serves planar (g_j = −g_i) and spherical geometry:
//!
//!   Dρ_i/Dt = Σ_j m_j (v_i·g_i + v_j·g_j)                 [planar: Σ m_j v_ij·∇_i W_ij]
//!   Dv_i/Dt = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) g_i
//!   Du_i/Dt = ½ Σ_j m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) (v_i·g_i + v_j·g_j)
//!             [+ artificial conduction, optional]
//!
//! plus, in spherical geometry, the self-term j = i (see `geometry::spherical`).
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
use crate::engine::{SchemeConfig, MIN_CHUNK};
use crate::geometry::Geometry;
use crate::neighbours::NeighbourSearch;
use crate::particles::Rates;
use crate::vector::{dot, norm2, sub};
use rayon::prelude::*;

/// Fill `rates` for the real particles of `set`; returns the number of pair evaluations.
pub(super) fn compute<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    geometry: &G,
    search: &S,
    scheme: &SchemeConfig,
    set: &InteractionSet<D>,
    rates: &mut [Rates<D>],
) -> u64 {
    let visc = scheme.viscosity;
    let conduction = scheme.conduction;
    let off = set.first_real;
    rates
        .par_iter_mut()
        .enumerate()
        .with_min_len(super::MIN_CHUNK.min(MIN_CHUNK))
        .map(|(i, out)| {
            let a = off + i;
            let xa = set.x[a];
            let va = set.v[a];
            let (rho_a, pr_a, c_a, h_a, m_a) = (set.rho[a], set.p_over_rho2[a], set.c[a], set.h[a], set.m[a]);
            let mut drho = 0.0;
            let mut dv = [0.0; D];
            let mut du = 0.0;
            let mut mu_max: f64 = 0.0;
            let mut pairs = 0u64;
            search.for_each_neighbour(&set.x, &set.h, a, |b| {
                let h_ab = 0.5 * (h_a + set.h[b]);
                let Some(g) = geometry.pair_gradients(&xa, &set.x[b], h_ab) else {
                    return;
                };
                pairs += 1;
                let xab = sub(&xa, &set.x[b]);
                let vb = &set.v[b];
                let vab = sub(&va, vb);
                let r2 = norm2(&xab);
                let rho_mean = 0.5 * (rho_a + set.rho[b]);
                let v = visc.term(dot(&vab, &xab), r2, h_ab, 0.5 * (c_a + set.c[b]), rho_mean);
                mu_max = mu_max.max(v.mu_abs);
                let p_ab = pr_a + set.p_over_rho2[b] + v.pi;
                let m_b = set.m[b];
                let vg = dot(&va, &g.grad_i) + dot(vb, &g.grad_j);
                drho += m_b * vg;
                let f = m_b * p_ab;
                for k in 0..D {
                    dv[k] -= f * g.grad_i[k];
                }
                du += 0.5 * f * vg;
                if let Some(cond) = &conduction {
                    // F_ij = ½ (g_i − g_j)·x̂_ij (≤ 0)
                    let mut gx = 0.0;
                    for k in 0..D {
                        gx += (g.grad_i[k] - g.grad_j[k]) * xab[k];
                    }
                    let f_ij = 0.5 * gx / r2.sqrt();
                    du += m_b * cond.coefficient(set.u[a], set.u[b], set.p[a], set.p[b], rho_mean) * f_ij;
                }
            });
            if G::HAS_SELF_GRADIENT {
                let gs = geometry.self_gradient(&xa, h_a);
                let vgs = dot(&va, &gs);
                drho += 2.0 * m_a * vgs;
                for k in 0..D {
                    dv[k] -= 2.0 * m_a * pr_a * gs[k];
                }
                du += 2.0 * m_a * pr_a * vgs;
            }
            let div_v = -drho / rho_a;
            let denom = h_a * div_v.abs() + c_a + 1.2 * (visc.alpha * c_a + visc.beta * mu_max);
            let time_step = if denom > 0.0 { scheme.cfl * h_a / denom } else { f64::INFINITY };
            *out = Rates { density: drho, acceleration: dv, specific_energy: du, time_step };
            pairs
        })
        .sum()
}
