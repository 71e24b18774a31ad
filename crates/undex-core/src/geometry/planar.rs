//! Cartesian geometry in D dimensions with a radial kernel K.

use super::{Geometry, PairGradients};
use crate::kernel::Kernel;
use crate::vector::{norm2, sub};

/// Cartesian space in `D` dimensions with kernel `K`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Planar<const D: usize, K> {
    pub kernel: K,
}

impl<const D: usize, K: Kernel<D>> Planar<D, K> {
    pub fn new(kernel: K) -> Self {
        Planar { kernel }
    }
}

impl<const D: usize, K: Kernel<D>> Geometry<D> for Planar<D, K> {
    fn name(&self) -> &'static str {
        "planar"
    }

    #[inline(always)]
    fn support_radius(&self, h: f64) -> f64 {
        self.kernel.support_factor() * h
    }

    #[inline(always)]
    fn pair_gradients(&self, xi: &[f64; D], xj: &[f64; D], hij: f64) -> Option<PairGradients<D>> {
        let xij = sub(xi, xj);
        let r2 = norm2(&xij);
        let support = self.kernel.support_factor() * hij;
        if r2 >= support * support || r2 == 0.0 {
            return None;
        }
        let r = r2.sqrt();
        let (f, dw_dr) = self.kernel.derivative_over_r(r, hij);
        let mut grad_i = [0.0; D];
        let mut grad_j = [0.0; D];
        for k in 0..D {
            grad_i[k] = f * xij[k];
            grad_j[k] = -grad_i[k];
        }
        Some(PairGradients { grad_i, grad_j, x_ij: xij, r2, r, dw_dr })
    }

    #[inline(always)]
    fn pair_value(&self, xi: &[f64; D], xj: &[f64; D], hij: f64) -> f64 {
        let r = norm2(&sub(xi, xj)).sqrt();
        self.kernel.value(r, hij)
    }

    #[inline(always)]
    fn coordinate_volume(&self, _x: &[f64; D], mass: f64, density: f64) -> f64 {
        mass / density
    }

    fn mass_of(&self, _x: &[f64; D], coordinate_volume: f64, density: f64) -> f64 {
        coordinate_volume * density
    }

    #[inline(always)]
    fn interpolation_kernel(&self, point: &[f64; D], xj: &[f64; D], hj: f64) -> f64 {
        self.pair_value(point, xj, hj)
    }
}
