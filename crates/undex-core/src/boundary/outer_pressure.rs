//! The outer end of a 1D run (planar or spherical) held at an external pressure p∞,
//! optionally absorbing the waves that reach it.
//!
//! **Pressure.** A free SPH end has vacuum beyond it: the particles within a kernel
//! support of the end miss their neighbours outside, and the pair sums push them out
//! with their own pressure. For each of these particles l (the end layer) the response
//! G_l of its momentum sum to a uniform unit pressure (the acceleration −Σ_j μ_j
//! (1/ρ_l² + 1/ρ_j²) ∂W_lj/∂x_l of the seed's form, −Σ_j 2 μ_j/(ρ_l ρ_j) ∂W_lj/∂x_l of the
//! density-weighted one, over its actual neighbours) is what that missing outside would
//! have cancelled; the boundary adds −p_b G_l. A uniform state at p_b is then in
//! equilibrium exactly (its sums give p_b G_l, by linearity), whatever the kernel's
//! deficiency near the end: the outermost particles feel p_b outside instead of vacuum,
//! spread over the layer as SPH spreads a free surface's force. Nothing changes away from
//! the end. The boundary's work on the particles, Σ_l m_l (−p_b G_l) v_l = −p_b dV/dt
//! (dV/dt = Σ_l m_l G_l v_l, the end's volume flux as the sums see it), is counted.
//!
//! **Absorbing (non-reflecting).** The first-order absorbing condition of Engquist &
//! Majda (Math. Comp. 31, 1977, 629–651) for the 1D wave equation, ∂p/∂t + c ∂p/∂x = 0
//! at the outer end, is, with the outgoing characteristic p' = Z u of linear acoustics,
//! the impedance (dashpot) condition p_b = p∞ + Z u_n, Z = ρ∞ c∞: the "transmitting" or
//! "viscous" boundary of Lagrangian hydrocodes and finite elements (Lysmer & Kuhlemeyer,
//! J. Eng. Mech. Div. ASCE 95, 1969, 859–877; LS-DYNA's non-reflecting boundary). Here
//! u_n = u_b = Σ_l m_l G_l v_l / Σ_l m_l G_l, the layer's velocity weighted as its share
//! of the surface force, so that the absorbing part's work is −Z A u_b² ≤ 0 (A = Σ_l m_l
//! G_l, the end's area as the sums see it: 1 per unit area in planar runs, ≈ 4π r² in
//! spherical ones). In 1D planar acoustics it absorbs exactly; a shock (U > c) is absorbed
//! up to the mismatch of ρ0 U and ρ c. For a spherical wave the impedance at radius r is
//! ρc · ikr/(1 + ikr): ρc is its leading order at kr ≫ 1 only. The part of the flow with
//! kr ≲ 1 (the near field of a breathing bubble, incompressible, whose outflow is
//! ≈ V̇/(4π r²)) meets too stiff a boundary: p_b − p∞ = ρc V̇/(4π r_b²) instead of the
//! near field's ρ V̈/(4π r_b) (docs/validation.md).

use crate::engine::{Formulation, InteractionSet};
use crate::geometry::Geometry;

/// The outer (largest-x) end of a 1D run: the external pressure and, optionally, the
/// impedance of the absorbing condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OuterPressure {
    /// p∞ \[Pa\]: the pressure outside the material.
    pub pressure: f64,
    /// Z = ρ∞ c∞ \[Pa·s/m\] of the absorbing condition p_b = p∞ + Z u_n; 0: a plain
    /// pressure boundary (which reflects a wave inverted, as a free surface does).
    pub impedance: f64,
    /// Spherical runs: c∞ \[m/s\] of the spherical-wave condition (below); `None`:
    /// the plane-wave condition.
    pub spherical_sound_speed: Option<f64>,
}

impl OuterPressure {
    /// A plain pressure boundary at `pressure` \[Pa\].
    pub fn pressure(pressure: f64) -> Self {
        assert!(pressure.is_finite() && pressure >= 0.0, "the outer pressure must be finite and >= 0");
        OuterPressure { pressure, impedance: 0.0, spherical_sound_speed: None }
    }

    /// An absorbing boundary at `pressure` \[Pa\] with impedance ρ∞ c∞ \[Pa·s/m\].
    pub fn non_reflecting(pressure: f64, impedance: f64) -> Self {
        assert!(impedance.is_finite() && impedance > 0.0, "the impedance must be finite and positive");
        OuterPressure { impedance, ..Self::pressure(pressure) }
    }

    /// The spherical-wave form of the absorbing condition, with c∞ = `sound_speed`
    /// \[m/s\] (module documentation).
    pub fn spherical(self, sound_speed: f64) -> Self {
        assert!(sound_speed.is_finite() && sound_speed > 0.0, "the sound speed must be finite and positive");
        OuterPressure { spherical_sound_speed: Some(sound_speed), ..self }
    }

    /// The pressure the boundary exerts on a face moving outwards at `normal_velocity`
    /// \[m/s\] under the plane-wave condition: p_b = p∞ + Z u_n \[Pa\].
    #[inline]
    pub fn boundary_pressure(&self, normal_velocity: f64) -> f64 {
        self.pressure + self.impedance * normal_velocity
    }

    /// The excess p' = p_b − p∞ \[Pa\] at the end's velocity `u` \[m/s\], from the
    /// previous evaluation's (p', u) a time `dt` \[s\] before (`None` at the first),
    /// at radius `radius` \[m\]. Plane waves: p' = Z u. Spherical waves: ∂p'/∂t = Z ∂u/∂t
    /// − (c/r) p', integrated as p' ← p' e^(−c dt/r) + Z Δu (unconditionally stable);
    /// the first evaluation takes p' = Z u.
    pub fn excess(&self, previous: Option<(f64, f64)>, u: f64, dt: f64, radius: f64) -> f64 {
        match (self.spherical_sound_speed, previous) {
            (Some(c), Some((p, u0))) if radius > 0.0 => p * (-c * dt / radius).exp() + self.impedance * (u - u0),
            _ => self.impedance * u,
        }
    }
}

/// Most particles of the end layer (h up to about 4 Δ).
pub const LAYER: usize = 8;

/// The end layer of a 1D interaction set and each particle's response to a uniform unit
/// pressure, G_l \[m²/kg\] (outwards positive), l = 0 the outermost real particle: the
/// particles within a kernel support of the outermost one, at most `LAYER`. Returns the
/// layer's size.
pub fn free_surface_response<const D: usize, G: Geometry<D>>(
    geometry: &G,
    formulation: Formulation,
    set: &InteractionSet<D>,
    n: usize,
    out: &mut [f64; LAYER],
) -> usize {
    *out = [0.0; LAYER];
    if n == 0 {
        return 0;
    }
    let last = set.first_real + n - 1;
    let x_end = set.x[last][0];
    let mut layer = 0;
    for (l, g_l) in out.iter_mut().enumerate().take(n) {
        let a = last - l;
        if x_end - set.x[a][0] >= geometry.support_radius(set.h[a]) {
            break;
        }
        let da = &set.data[a];
        let mut g = 0.0;
        // the set is sorted along x in 1D: the neighbours lie next to a
        for b in a.saturating_sub(4 * LAYER)..set.len() {
            if b == a {
                continue;
            }
            let Some(pg) = geometry.pair_gradients(&set.x[a], &set.x[b], 0.5 * (set.h[a] + set.h[b])) else {
                continue;
            };
            let db = &set.data[b];
            let coefficient = match formulation {
                Formulation::Standard => db.m * (da.inv_rho * da.inv_rho + db.inv_rho * db.inv_rho),
                Formulation::DensityWeighted => 2.0 * db.m * da.inv_rho * db.inv_rho,
            };
            g -= coefficient * pg.grad_i[0];
        }
        *g_l = g;
        layer = l + 1;
    }
    layer
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_boundary_pressure_is_the_outgoing_characteristic() {
        // Reference: linear acoustics, p' = ρ c u for a wave running out (+x). Tolerance:
        // round-off.
        let b = OuterPressure::non_reflecting(1e5, 1000.0 * 1500.0);
        assert_eq!(b.boundary_pressure(0.0), 1e5);
        assert!((b.boundary_pressure(2.0) - (1e5 + 3e6)).abs() < 1e-9);
        assert_eq!(OuterPressure::pressure(5.0).impedance, 0.0);
    }

    #[test]
    fn the_spherical_condition_is_the_radiation_impedance_of_a_pulsating_sphere() {
        // Reference: a sphere of radius r pulsating at ω radiates with the impedance
        // p/u = ρc · ikr/(1 + ikr) (k = ω/c; Kinsler et al., Fundamentals of Acoustics,
        // §7.4). Measure: the amplitude ratio |p|/(ρc |u|) of the integrated condition
        // over the last of 40 periods at kr = 0.5, against kr/√(1 + k²r²) = 0.4472.
        // Tolerance 1 % (time step T/2000).
        let (rho_c, c, r) = (1.5e6, 1500.0, 3.0);
        let b = OuterPressure::non_reflecting(0.0, rho_c).spherical(c);
        let k = 0.5 / r;
        let omega = k * c;
        let period = 2.0 * std::f64::consts::PI / omega;
        let dt = period / 2000.0;
        let mut prev = None;
        let mut amplitude: f64 = 0.0;
        for n in 0..80_000 {
            let u = (omega * n as f64 * dt).sin();
            let p = b.excess(prev, u, dt, r);
            prev = Some((p, u));
            if n >= 78_000 {
                amplitude = amplitude.max(p.abs());
            }
        }
        let expected = 0.5 / (1.0f64 + 0.25).sqrt();
        assert!((amplitude / rho_c / expected - 1.0).abs() < 0.01, "{} vs {expected}", amplitude / rho_c);
    }
}
