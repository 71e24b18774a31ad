//! The outer end of a 1D run (planar or spherical) held at an external pressure p∞,
//! optionally absorbing the waves that reach it.
//!
//! **Pressure.** A free SPH end has vacuum beyond it: the particles within a kernel
//! support of the end miss the neighbours outside and are pushed out by their own
//! pressure. Here every pressure the pair sums read is p − p∞ (a background pressure
//! taken off, as weakly compressible SPH does): the momentum equation of the continuum
//! is unchanged (∇p∞ = 0) and the free end of the material then has exactly p∞ outside.
//! A water column at p∞ at rest has p − p∞ = 0 and no velocity everywhere: its rates are
//! exactly zero, whatever the kernel's deficiency near the end. The energy equation
//! takes the work of the full pressure: each particle's energy rate gets back
//! (p∞/ρ²) Dρ/Dt, the p∞ dV work the shifted sums left out (exact per particle in the
//! density-weighted form, where the pressure term is (p/ρ²) Dρ/Dt; in the seed's form
//! exact in the sum over particles). The energy of the particles then changes by the
//! work of the outside, −p∞ ΔV with V = Σ m/ρ: Σ m (u + v²/2) + p∞ V is conserved by
//! the semi-discrete equations (with continuity density).
//!
//! **Absorbing (non-reflecting).** The first-order absorbing condition of Engquist &
//! Majda (Math. Comp. 31, 1977, 629–651) for the 1D wave equation, ∂p/∂t + c ∂p/∂x = 0
//! at the outer end, is, with the outgoing characteristic p' = Z u of linear acoustics,
//! the impedance (dashpot) condition p_b = p∞ + Z u_n, Z = ρ∞ c∞: the "transmitting" or
//! "viscous" boundary of Lagrangian hydrocodes and finite elements (Lysmer & Kuhlemeyer,
//! J. Eng. Mech. Div. ASCE 95, 1969, 859–877; LS-DYNA's non-reflecting boundary). The
//! excess p_b − p∞ = Z u_b acts on the particles within a kernel support of the end as
//! the force −Z u_b A w_l (A: the area of the end, 1 per unit area in planar runs, 4π r²
//! in spherical ones), shared among them as SPH shares a free surface's pressure force:
//! w_l ∝ Σ_k |w'((l + k) Δ/h)| over the k ≥ 1 missing neighbours of the l-th particle from
//! the end, on the lattice of the outermost particle (thickness Δ, smoothing length h),
//! Σ w_l = 1; u_b = Σ w_l u_l. Its work −Z A u_b² ≤ 0 leaves the run and is counted. (On
//! the outermost particle alone it reflected 2.3 % of a weak pulse, shared among the layer 0.6 %:
//! docs/validation.md.) In 1D planar acoustics it absorbs exactly; a shock (U > c) is absorbed up to
//! the mismatch of ρ0 U and ρ c. For a spherical wave the impedance at radius r is
//! ρc · ikr/(1 + ikr): ρc is its leading order at kr ≫ 1, and the part of the wave with
//! kr ~ 1 (the long tail behind a charge's shock, the bubble's slow breathing) is
//! reflected, weakly, by the first-order condition.

/// The outer (largest-x) end of a 1D run: the external pressure and, optionally, the
/// impedance of the absorbing condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OuterPressure {
    /// p∞ \[Pa\]: the pressure outside the material.
    pub pressure: f64,
    /// Z = ρ∞ c∞ \[Pa·s/m\] of the absorbing condition p_b = p∞ + Z u_n; 0: a plain
    /// pressure boundary (which reflects a wave inverted, as a free surface does).
    pub impedance: f64,
}

impl OuterPressure {
    /// A plain pressure boundary at `pressure` \[Pa\].
    pub fn pressure(pressure: f64) -> Self {
        assert!(pressure.is_finite() && pressure >= 0.0, "the outer pressure must be finite and >= 0");
        OuterPressure { pressure, impedance: 0.0 }
    }

    /// An absorbing boundary at `pressure` \[Pa\] with impedance ρ∞ c∞ \[Pa·s/m\].
    pub fn non_reflecting(pressure: f64, impedance: f64) -> Self {
        assert!(impedance.is_finite() && impedance > 0.0, "the impedance must be finite and positive");
        OuterPressure { impedance, ..Self::pressure(pressure) }
    }

    /// The pressure the boundary exerts on a face moving outwards at `normal_velocity`
    /// \[m/s\]: p_b = p∞ + Z u_n \[Pa\].
    #[inline]
    pub fn boundary_pressure(&self, normal_velocity: f64) -> f64 {
        self.pressure + self.impedance * normal_velocity
    }
}

/// Most particles of the layer that shares the absorbing force (h up to 4 Δ).
pub const LAYER: usize = 8;

/// The shares w_l (Σ = 1) of the absorbing force among the particles l = 0, 1, … from the
/// outer end, for a lattice of spacing `thickness` \[m\] and smoothing length `h` \[m\]:
/// the weights of the free-surface force of a uniform pressure (the cubic spline's
/// gradients towards the missing neighbours). Returns how many are non-zero.
pub fn layer_weights(thickness: f64, h: f64, w: &mut [f64; LAYER]) -> usize {
    use crate::kernel::CubicSpline;
    let q = thickness / h;
    let mut count = 0;
    let mut sum = 0.0;
    for (l, wl) in w.iter_mut().enumerate() {
        let mut s = 0.0;
        let mut k = 1;
        while ((l + k) as f64) * q < 2.0 {
            s -= CubicSpline::shape_derivative((l + k) as f64 * q);
            k += 1;
        }
        *wl = s;
        sum += s;
        if s > 0.0 {
            count = l + 1;
        }
    }
    if sum > 0.0 {
        w.iter_mut().for_each(|x| *x /= sum);
    } else {
        // h below Δ/2: the outermost particle alone
        *w = [0.0; LAYER];
        w[0] = 1.0;
        count = 1;
    }
    count
}

impl OuterPressure {
    /// Take p∞ off every pressure the pair sums read (real particles and ghosts), and
    /// mark the entries that are now at rest without pressure as inactive.
    pub(crate) fn take_off<const D: usize>(&self, set: &mut crate::engine::InteractionSet<D>) {
        for (d, active) in set.data.iter_mut().zip(set.active.iter_mut()) {
            d.p -= self.pressure;
            d.p_over_rho2 = d.p * d.inv_rho * d.inv_rho;
            *active = d.p != 0.0 || d.v.iter().any(|&c| c != 0.0);
        }
    }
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
    fn the_layer_shares_add_up_and_follow_the_kernel_deficit() {
        // Reference: h = 1.5 Δ, the missing neighbours at S = 2/3, 4/3 for the end
        // particle and 4/3 for the next; w'(2/3) = −2/3, w'(4/3) = −2/9: shares 3/4, 1/4.
        // Tolerance: round-off.
        let mut w = [0.0; LAYER];
        assert_eq!(layer_weights(1.0, 1.5, &mut w), 2);
        assert!((w[0] - 0.75).abs() < 1e-14 && (w[1] - 0.25).abs() < 1e-14, "{w:?}");
        assert_eq!(layer_weights(1.0, 3.0, &mut w), 5);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(w.windows(2).all(|p| p[1] <= p[0]));
        assert_eq!(layer_weights(1.0, 0.4, &mut w), 1);
        assert_eq!(w[0], 1.0);
    }
}
