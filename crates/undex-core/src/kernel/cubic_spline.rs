//! The cubic B-spline kernel (Monaghan & Lattanzio 1985), as written in the seed paper
//! (Liu, Liu, Lam, Zong 2003, "Numerical approximation"):
//!
//! W(S, h) = α_d · { 2/3 − S² + S³/2          for 0 ≤ S < 1
//!                  { (2 − S)³ / 6            for 1 ≤ S < 2
//!                  { 0                       for S ≥ 2,        S = r/h,
//!
//! with α_d = 1/h, 15/(7πh²), 3/(2πh³) in one, two and three dimensions.

use super::Kernel;
use std::f64::consts::PI;

/// The seed's cubic spline kernel; support 2h.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CubicSpline;

impl CubicSpline {
    /// Normalisation α_d·h^D (dimensionless part of α_d).
    #[inline(always)]
    const fn norm<const D: usize>() -> f64 {
        match D {
            1 => 1.0,
            2 => 15.0 / (7.0 * PI),
            3 => 3.0 / (2.0 * PI),
            _ => panic!("cubic spline kernel is defined for D = 1, 2, 3"),
        }
    }

    /// Dimensionless shape w(S) with W = α_d w(S).
    #[inline(always)]
    pub fn shape(s: f64) -> f64 {
        if s < 1.0 {
            2.0 / 3.0 - s * s + 0.5 * s * s * s
        } else if s < 2.0 {
            let t = 2.0 - s;
            t * t * t / 6.0
        } else {
            0.0
        }
    }

    /// dw/dS.
    #[inline(always)]
    pub fn shape_derivative(s: f64) -> f64 {
        if s < 1.0 {
            -2.0 * s + 1.5 * s * s
        } else if s < 2.0 {
            let t = 2.0 - s;
            -0.5 * t * t
        } else {
            0.0
        }
    }

    /// I(q) = ∫₀^q q' w(q') dq', the first radial moment of the shape, used to integrate
    /// the 3D kernel over a spherical shell (see `geometry::spherical`). I(q ≥ 2) = 7/30.
    #[inline(always)]
    pub fn first_moment(q: f64) -> f64 {
        if q < 1.0 {
            let q2 = q * q;
            q2 / 3.0 - q2 * q2 / 4.0 + q2 * q2 * q / 10.0
        } else if q < 2.0 {
            let t = 2.0 - q;
            let t4 = t * t * t * t;
            11.0 / 60.0 + 1.0 / 20.0 - t4 / 12.0 + t4 * t / 30.0
        } else {
            7.0 / 30.0
        }
    }
}

impl<const D: usize> Kernel<D> for CubicSpline {
    #[inline(always)]
    fn support_factor(&self) -> f64 {
        2.0
    }

    #[inline(always)]
    fn value(&self, r: f64, h: f64) -> f64 {
        let inv_h = 1.0 / h;
        Self::norm::<D>() * inv_h.powi(D as i32) * Self::shape(r * inv_h)
    }

    #[inline(always)]
    fn derivative(&self, r: f64, h: f64) -> f64 {
        let inv_h = 1.0 / h;
        Self::norm::<D>() * inv_h.powi(D as i32 + 1) * Self::shape_derivative(r * inv_h)
    }

    /// Inside S < 1, w'(S)/S = −2 + 1.5 S needs no division.
    #[inline(always)]
    fn derivative_over_r(&self, r: f64, h: f64) -> (f64, f64) {
        let inv_h = 1.0 / h;
        let s = r * inv_h;
        let c = Self::norm::<D>() * inv_h.powi(D as i32 + 1);
        if s < 1.0 {
            let over = c * inv_h * (-2.0 + 1.5 * s);
            (over, over * r)
        } else if s < 2.0 {
            let t = 2.0 - s;
            let d = -0.5 * c * t * t;
            (d / r, d)
        } else {
            (0.0, 0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Kernel;
    use crate::quadrature::simpson;

    /// Reference: the normalisation ∫ W dV = 1 (seed: "normalization condition").
    /// Measure: Simpson quadrature over the support in each dimension. Tolerance 1e-10
    /// (the integrand is a piecewise cubic; Simpson with breakpoints at S = 1 is exact
    /// up to round-off).
    #[test]
    fn normalised_in_1d_2d_3d() {
        let h = 0.37;
        let k = CubicSpline;
        let n = 2000;
        let one_d = 2.0
            * (simpson(|r| Kernel::<1>::value(&k, r, h), 0.0, h, n)
                + simpson(|r| Kernel::<1>::value(&k, r, h), h, 2.0 * h, n));
        let two_d = simpson(|r| 2.0 * PI * r * Kernel::<2>::value(&k, r, h), 0.0, h, n)
            + simpson(|r| 2.0 * PI * r * Kernel::<2>::value(&k, r, h), h, 2.0 * h, n);
        let three_d = simpson(|r| 4.0 * PI * r * r * Kernel::<3>::value(&k, r, h), 0.0, h, n)
            + simpson(|r| 4.0 * PI * r * r * Kernel::<3>::value(&k, r, h), h, 2.0 * h, n);
        for (d, v) in [(1, one_d), (2, two_d), (3, three_d)] {
            assert!((v - 1.0).abs() < 1e-10, "∫W dV in {d}D = {v}");
        }
    }

    /// Reference: compact support λ = 2 (seed) and continuity of W and dW/dr at S = 1.
    #[test]
    fn compact_support_and_continuity() {
        let k = CubicSpline;
        let h = 1.0;
        assert_eq!(Kernel::<3>::value(&k, 2.0, h), 0.0);
        assert_eq!(Kernel::<3>::value(&k, 2.5, h), 0.0);
        assert_eq!(Kernel::<1>::derivative(&k, 2.0, h), 0.0);
        let e: f64 = 1e-12;
        assert!((CubicSpline::shape(1.0 - e) - CubicSpline::shape(1.0 + e)).abs() < 1e-11);
        assert!((CubicSpline::shape_derivative(1.0 - e) - CubicSpline::shape_derivative(1.0 + e)).abs() < 1e-11);
        assert!(Kernel::<1>::value(&k, 0.0, h) > 0.0);
    }

    /// Reference: definition of the derivative. Measure: central difference with step
    /// 1e-6 h. Tolerance 1e-6 relative to max |dW/dr|.
    #[test]
    fn derivative_matches_finite_differences() {
        let k = CubicSpline;
        let h = 0.8;
        let scale = Kernel::<3>::derivative(&k, 2.0 / 3.0 * h, h).abs();
        for i in 1..40 {
            let r = 2.0 * h * i as f64 / 40.0;
            let d: f64 = 1e-6 * h;
            let fd = (Kernel::<3>::value(&k, r + d, h) - Kernel::<3>::value(&k, r - d, h)) / (2.0 * d);
            assert!((fd - Kernel::<3>::derivative(&k, r, h)).abs() < 1e-6 * scale, "r = {r}");
        }
    }

    /// Reference: I(q) = ∫₀^q q' w(q') dq' by quadrature; I(2) = 7/30.
    #[test]
    fn first_moment_matches_quadrature() {
        for &q in &[0.3f64, 1.0, 1.4, 2.0, 3.0] {
            let num = simpson(|s| s * CubicSpline::shape(s), 0.0, q.min(1.0), 1000)
                + if q > 1.0 { simpson(|s| s * CubicSpline::shape(s), 1.0, q.min(2.0), 1000) } else { 0.0 };
            assert!((CubicSpline::first_moment(q) - num).abs() < 1e-12, "q = {q}");
        }
        assert!((CubicSpline::first_moment(2.0) - 7.0 / 30.0).abs() < 1e-15);
    }

    /// The discrete first moment on a uniform 1D lattice of spacing Δx: the SPH gradient
    /// of a linear field, Σ_j (m_j/ρ_j) (x_j − x_i) dW/dx_i, is exact when
    /// S = 2 Σ_{k≥1} k Δx² |W'(kΔx)| = 1. Reference (exact, by hand from the piecewise
    /// cubic): S = 80/81 at the seed's h = 1.5 Δx and S = 1 at h = 2 Δx. At 1.5 Δx every
    /// gradient, dρ/dt and the pressure force are 1.2 % short: enough to turn the planar
    /// CJ detonation into a weak one at 0.85 p_CJ (docs/validation.md §3), so the
    /// verification of the slab is also run at 2 Δx. Tolerance: round-off.
    #[test]
    fn lattice_gradient_sum_is_exact_at_two_spacings_and_80_81_at_one_and_a_half() {
        let k = CubicSpline;
        let s = |h_over_dx: f64| -> f64 {
            let (dx, h) = (1.0, h_over_dx);
            2.0 * (1..10).map(|j| j as f64 * dx * dx * Kernel::<1>::derivative(&k, j as f64 * dx, h).abs()).sum::<f64>()
        };
        assert!((s(1.5) - 80.0 / 81.0).abs() < 1e-14, "S(1.5) = {}", s(1.5));
        assert!((s(2.0) - 1.0).abs() < 1e-14, "S(2) = {}", s(2.0));
        // and the continuum limit: wide kernels are exact too
        assert!((s(3.0) - 1.0).abs() < 1e-12, "S(3) = {}", s(3.0));
    }
}
