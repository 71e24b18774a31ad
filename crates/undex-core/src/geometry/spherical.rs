//! One-dimensional spherical symmetry with the shell-integrated kernel.
//!
//! Reference: M. Omang, S. Børve, J. Trulsen, "SPH in spherical and cylindrical
//! coordinates", J. Comput. Phys. 213 (2006) 391–412, §2: each particle is a spherical
//! shell of radius r and mass m (the whole shell, kg), and the kernel is the 3D kernel
//! averaged over that shell. For the 3D cubic spline W₃ this gives, with
//! G(s) = ∫₀^s s' W₃(s', h) ds' = (3/(2πh)) I(s/h) and I the first moment of the shape
//! (`CubicSpline::first_moment`):
//!
//!   (S1)  W_S(a, b) = [G(a + b) − G(|a − b|)] / (2ab),          a = r_i, b = r_j,
//!   (S2)  ∂W_S/∂a = [(a + b) W₃(a + b) − (a − b) W₃(|a − b|)] / (2ab) − W_S/a,
//!   (S3)  ∂W_S/∂b = [(a + b) W₃(a + b) + (a − b) W₃(|a − b|)] / (2ab) − W_S/b.
//!
//! ρ_i = Σ_j m_j W_S(r_i, r_j) is then exactly the 3D SPH density of a spherically
//! symmetric particle set. The G(a + b) term is the contribution of the shell's far
//! side through the origin: no ghost particles are needed at r = 0. W_S is symmetric in
//! (a, b) but its gradients are not antisymmetric, which is why the pair physics is
//! written with both ∂W/∂x_i and ∂W/∂x_j (see `docs/spherical_sph.md` for the equations of
//! motion derived from this density, numbered (S4)–(S6) there). The derivation and
//! numbering are ours; the paper's own equation numbers are not reproduced here.

use super::{Geometry, PairGradients};
use crate::kernel::CubicSpline;
use std::f64::consts::PI;

/// 1D spherical geometry (radius r ≥ 0 in x[0]) with the shell-integrated cubic spline.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spherical;

/// 3D cubic spline W₃(s, h).
#[inline(always)]
fn w3(s: f64, h: f64) -> f64 {
    3.0 / (2.0 * PI * h * h * h) * CubicSpline::shape(s / h)
}

/// G(s) = ∫₀^s s' W₃(s', h) ds'.
#[inline(always)]
fn g(s: f64, h: f64) -> f64 {
    3.0 / (2.0 * PI * h) * CubicSpline::first_moment(s / h)
}

impl Spherical {
    /// (S1).
    #[inline(always)]
    pub fn kernel(a: f64, b: f64, h: f64) -> f64 {
        (g(a + b, h) - g((a - b).abs(), h)) / (2.0 * a * b)
    }

    /// (S2) and (S3): (∂W_S/∂a, ∂W_S/∂b).
    #[inline(always)]
    pub fn kernel_gradients(a: f64, b: f64, h: f64) -> (f64, f64) {
        let sum = a + b;
        let diff = a - b;
        let inv_2ab = 1.0 / (2.0 * a * b);
        let w = (g(sum, h) - g(diff.abs(), h)) * inv_2ab;
        let t_sum = sum * w3(sum, h);
        let t_diff = diff * w3(diff.abs(), h);
        ((t_sum - t_diff) * inv_2ab - w / a, (t_sum + t_diff) * inv_2ab - w / b)
    }
}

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
        let (a, b) = (xi[0], xj[0]);
        if (a - b).abs() >= 2.0 * hij {
            return None;
        }
        let (ga, gb) = Self::kernel_gradients(a, b, hij);
        Some(PairGradients { grad_i: [ga], grad_j: [gb] })
    }

    #[inline(always)]
    fn pair_value(&self, xi: &[f64; 1], xj: &[f64; 1], hij: f64) -> f64 {
        if (xi[0] - xj[0]).abs() >= 2.0 * hij {
            return 0.0;
        }
        Self::kernel(xi[0], xj[0], hij)
    }

    const HAS_SELF_GRADIENT: bool = true;

    /// ∂W_S(a, b)/∂a at b = a: W₃(2a)/a − G(2a)/(2a³).
    #[inline(always)]
    fn self_gradient(&self, xi: &[f64; 1], hi: f64) -> [f64; 1] {
        let a = xi[0];
        [w3(2.0 * a, hi) / a - g(2.0 * a, hi) / (2.0 * a * a * a)]
    }

    #[inline(always)]
    fn coordinate_volume(&self, x: &[f64; 1], mass: f64, density: f64) -> f64 {
        mass / (4.0 * PI * x[0] * x[0] * density)
    }

    fn mass_of(&self, x: &[f64; 1], coordinate_volume: f64, density: f64) -> f64 {
        4.0 * PI * x[0] * x[0] * coordinate_volume * density
    }

    /// Radial interpolation uses the 1D cubic spline in r (Shepard-normalised by the caller).
    #[inline(always)]
    fn interpolation_kernel(&self, point: &[f64; 1], xj: &[f64; 1], hj: f64) -> f64 {
        CubicSpline::shape((point[0] - xj[0]).abs() / hj) / hj
    }
}
