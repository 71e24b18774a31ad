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
}
