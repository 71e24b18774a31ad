//! One-dimensional spherical symmetry: the radial Euler equations with their geometric
//! source terms, discretised with the planar 1D operators of the seed, and a mirror
//! (reflective) condition at the centre.
//!
//! In spherical symmetry (radius r ≥ 0, radial velocity v):
//!
//!   (S1)  Dρ/Dt = −ρ ∂v/∂r − 2ρv/r,
//!   (S2)  Dv/Dt = −(1/ρ) ∂p/∂r,
//!   (S3)  Du/Dt = −(p/ρ) ∂v/∂r − 2pv/(ρr).
//!
//! Each particle is a shell of mass m at radius r. The radial derivatives are the
//! seed's planar SPH sums (its continuity, momentum and energy equations, including the
//! artificial viscosity) taken with the shell's mass per unit area, μ = m/(4π r²), so
//! that μ/ρ is the shell's radial thickness (S4); the last terms of (S1) and (S3) are
//! added per particle (S5). The centre r = 0 is a symmetry point: particles within a
//! kernel support of it are mirrored to −r with reversed velocity (the symmetry-plane
//! ghosts of `boundary`), which gives ∂p/∂r = 0 and v = 0 at the centre and stops
//! shells from crossing it. h = η μ/ρ (the shell's thickness times η).
//!
//! A first version used the shell-integrated 3D kernel of Omang, Børve & Trulsen
//! (J. Comput. Phys. 213, 2006, 391–412). It conserves energy exactly, but its kernel
//! gradients vanish as r → 0 (the shell kernel is even in r), so nothing stops the
//! innermost shells once they move inward: in the 137 kg charge they crossed r = 0
//! within 10–450 µs. The source-term form above does not have that defect; its energy
//! conservation is approximate (measured in the spherical verification cases).

use super::{Geometry, PairGradients};
use crate::kernel::{CubicSpline, Kernel};
use std::f64::consts::PI;

/// 1D spherical geometry (radius r ≥ 0 in x[0]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spherical;

impl Geometry<1> for Spherical {
    fn name(&self) -> &'static str {
        "spherical"
    }

    #[inline(always)]
    fn support_radius(&self, h: f64) -> f64 {
        2.0 * h
    }

    #[inline(always)]
    fn pair_gradients(&self, xi: &[f64; 1], xj: &[f64; 1], hij: f64) -> Option<PairGradients<1>> {
        super::Planar::<1, CubicSpline>::new(CubicSpline).pair_gradients(xi, xj, hij)
    }

    #[inline(always)]
    fn pair_value(&self, xi: &[f64; 1], xj: &[f64; 1], hij: f64) -> f64 {
        Kernel::<1>::value(&CubicSpline, (xi[0] - xj[0]).abs(), hij)
    }

    const HAS_SELF_GRADIENT: bool = false;

    const HAS_SOURCE_TERMS: bool = true;

    #[inline(always)]
    fn self_gradient(&self, _xi: &[f64; 1], _hi: f64) -> [f64; 1] {
        [0.0]
    }

    /// (S4): the shell's mass per unit area μ = m/(4π r²) [kg/m²].
    #[inline(always)]
    fn pair_mass(&self, x: &[f64; 1], mass: f64) -> f64 {
        mass / (4.0 * PI * x[0] * x[0])
    }

    /// (S5): the geometric terms −2ρv/r of (S1) and −2pv/(ρr) of (S3).
    #[inline(always)]
    fn source_terms(&self, x: &[f64; 1], v: &[f64; 1], density: f64, pressure: f64) -> (f64, f64) {
        let f = 2.0 * v[0] / x[0];
        (-density * f, -pressure / density * f)
    }

    #[inline(always)]
    fn coordinate_volume(&self, x: &[f64; 1], mass: f64, density: f64) -> f64 {
        mass / (4.0 * PI * x[0] * x[0] * density)
    }

    fn mass_of(&self, x: &[f64; 1], coordinate_volume: f64, density: f64) -> f64 {
        4.0 * PI * x[0] * x[0] * coordinate_volume * density
    }

    #[inline(always)]
    fn interpolation_kernel(&self, point: &[f64; 1], xj: &[f64; 1], hj: f64) -> f64 {
        CubicSpline::shape((point[0] - xj[0]).abs() / hj) / hj
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the exact divergence of a homologous flow v = α r is 3α, so
    /// Dρ/Dt = −3αρ. Measure: (S1) evaluated by the seed's planar sum with shell masses
    /// plus (S5), on a uniform set with mirror particles at −r. Tolerance: 1 % relative
    /// away from the outer edge, including next to the centre (the residual is the
    /// cubic spline's lattice-sum error at h = 1.5 Δr, 0.4 %; a wrong source term or
    /// mirror would be off by tens of percent).
    #[test]
    fn homologous_expansion_has_the_exact_divergence() {
        let n = 80;
        let dr = 1.0 / n as f64;
        let h = 1.5 * dr;
        let alpha = 2.0;
        let r: Vec<f64> = (0..n).map(|k| (k as f64 + 0.5) * dr).collect();
        let m: Vec<f64> = r.iter().map(|&ri| 4.0 * PI * ri * ri * dr).collect();
        let g = Spherical;
        // Particles and their mirrors at −r (v → −v).
        let mut all: Vec<(f64, f64, f64)> = Vec::new();
        for k in 0..n {
            let mu = g.pair_mass(&[r[k]], m[k]);
            all.push((r[k], alpha * r[k], mu));
            all.push((-r[k], -alpha * r[k], mu));
        }
        for i in 0..n - 5 {
            let mut drho = 0.0;
            for &(xj, vj, muj) in &all {
                if let Some(pg) = g.pair_gradients(&[r[i]], &[xj], h) {
                    drho += muj * (alpha * r[i] - vj) * pg.grad_i[0];
                }
            }
            let (src, _) = g.source_terms(&[r[i]], &[alpha * r[i]], 1.0, 1.0);
            let total = drho + src;
            assert!((total + 3.0 * alpha).abs() < 1e-2 * 3.0 * alpha, "r = {}: Dρ/Dt = {total}", r[i]);
        }
    }

    /// Reference: uniform pressure exerts no force. With midpoint shell masses the
    /// masses per unit area μ = ρ Δr are uniform, the mirror particles make the set
    /// symmetric about r = 0, and Σ_j μ_j (p/ρ² + p/ρ²) ∂W_ij vanishes by symmetry down
    /// to the centre. Tolerance: round-off (1e-12 of one neighbour's term).
    #[test]
    fn uniform_pressure_is_in_equilibrium_down_to_the_centre() {
        let n = 40;
        let dr = 1.0 / n as f64;
        let h = 1.5 * dr;
        let g = Spherical;
        let r: Vec<f64> = (0..n).map(|k| (k as f64 + 0.5) * dr).collect();
        let mut all = Vec::new();
        for &rk in &r {
            let mu = g.pair_mass(&[rk], 4.0 * PI * rk * rk * dr);
            all.push((rk, mu));
            all.push((-rk, mu));
        }
        for i in 0..n - 4 {
            let mut a = 0.0;
            for &(xj, muj) in &all {
                if let Some(pg) = g.pair_gradients(&[r[i]], &[xj], h) {
                    a -= muj * 2.0 * pg.grad_i[0];
                }
            }
            let scale = dr / (h * h);
            assert!(a.abs() < 1e-12 * scale, "r = {}: {a}", r[i]);
        }
    }
}
