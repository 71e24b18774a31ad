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
        let d = a - b;
        if d.abs() >= 2.0 * hij {
            return None;
        }
        let (ga, gb) = Self::kernel_gradients(a, b, hij);
        let dw_dr = 0.5 * (ga - gb) * d.signum();
        Some(PairGradients { grad_i: [ga], grad_j: [gb], x_ij: [d], r2: d * d, r: d.abs(), dw_dr })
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Shell average of W₃ by quadrature: ½ ∫₀^π W₃(√(a² + b² − 2ab cos θ)) sin θ dθ.
    fn shell_average(a: f64, b: f64, h: f64) -> f64 {
        let n = 20000;
        let mut s = 0.0;
        for k in 0..n {
            let th = PI * (k as f64 + 0.5) / n as f64;
            let d = (a * a + b * b - 2.0 * a * b * th.cos()).max(0.0).sqrt();
            s += w3(d, h) * th.sin();
        }
        0.5 * s * PI / n as f64
    }

    /// Reference: (S1) is the average of the 3D kernel over a shell (Omang et al. 2006).
    /// Measure: midpoint quadrature over the polar angle. Tolerance 1e-5 relative.
    #[test]
    fn kernel_is_the_shell_average_of_the_3d_kernel() {
        let h = 1.0;
        for &(a, b) in &[(0.3, 0.5), (1.0, 1.2), (0.2, 1.9), (5.0, 6.1), (0.05, 0.1), (2.0, 2.0)] {
            let exact = shell_average(a, b, h);
            let ws = Spherical::kernel(a, b, h);
            assert!((ws - exact).abs() < 1e-5 * exact.abs().max(1e-3), "a={a} b={b}: {ws} vs {exact}");
        }
    }

    /// Reference: definition of the derivative; (S2), (S3) and the self-gradient vs
    /// central differences of (S1). Tolerance 1e-6 relative.
    #[test]
    fn gradients_match_finite_differences() {
        let h = 0.7;
        for &(a, b) in &[(0.3, 0.5), (1.0, 1.2), (0.2, 1.3), (5.0, 6.1), (2.0, 2.0)] {
            let d: f64 = 1e-6;
            let fa = (Spherical::kernel(a + d, b, h) - Spherical::kernel(a - d, b, h)) / (2.0 * d);
            let fb = (Spherical::kernel(a, b + d, h) - Spherical::kernel(a, b - d, h)) / (2.0 * d);
            let (ga, gb) = Spherical::kernel_gradients(a, b, h);
            let scale = fa.abs().max(fb.abs()).max(1e-3);
            assert!((fa - ga).abs() < 1e-6 * scale, "∂a at a={a} b={b}: {ga} vs {fa}");
            assert!((fb - gb).abs() < 1e-6 * scale, "∂b at a={a} b={b}: {gb} vs {fb}");
        }
        let a = 0.4;
        let d: f64 = 1e-6;
        let fd = (Spherical::kernel(a + d, a, h) - Spherical::kernel(a - d, a, h)) / (2.0 * d);
        let gs = Spherical.self_gradient(&[a], h)[0];
        assert!((fd - gs).abs() < 1e-6 * fd.abs(), "self gradient {gs} vs {fd}");
    }

    /// Reference: a uniform density ρ = 1 represented by shells r_j = (j + ½)Δr with
    /// masses 4π r_j² ρ Δr and h = 1.5 Δr. Measure: summation density
    /// ρ_i = Σ_j m_j W_S(r_i, r_j) incl. the self-term, with no ghost particles at the
    /// centre. Tolerance: 0.5 % at every particle (the shell kernel reproduces the 3D
    /// sum; the residual is the usual discretisation error of the cubic spline).
    #[test]
    fn uniform_density_is_reproduced_up_to_the_centre() {
        let dr = 0.01;
        let h = 1.5 * dr;
        let n = 100;
        let r: Vec<f64> = (0..n).map(|j| (j as f64 + 0.5) * dr).collect();
        let m: Vec<f64> = r.iter().map(|&rj| 4.0 * PI * rj * rj * dr).collect();
        for i in 0..n - 5 {
            let rho: f64 = (0..n).map(|j| m[j] * Spherical::kernel(r[i], r[j], h)).sum();
            assert!((rho - 1.0).abs() < 5e-3, "rho at r = {} is {rho}", r[i]);
        }
    }
}
