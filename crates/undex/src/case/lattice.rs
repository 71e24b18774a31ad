//! The close-packed lattices of 2D and 3D regions: hexagonal (2D) and face-centred cubic
//! (3D), the densest packings of discs and spheres.
//!
//! Both are the points of a rectangular grid of steps δ whose indices have an even sum:
//! in 2D δ = (a/2, a √3/2), rows along x of nearest-neighbour distance a, every other row
//! shifted by a/2; in 3D δ = (c/2, c/2, c/2), the face-centred cubic lattice of cube side
//! c. The spacing s (`spacing_m`) fixes the volume per site, s^D, as in a square or cubic
//! lattice of spacing s, so a region has the same number of particles, each of mass
//! ρ s^D, and the same smoothing length h = h_factor · s, whatever its lattice: in 2D
//! a = (4/3)^¼ s ≈ 1.075 s, rows (3/4)^¼ s ≈ 0.931 s apart; in 3D c = 4^⅓ s and the
//! nearest-neighbour distance c/√2 = 2^⅙ s ≈ 1.122 s.
//!
//! A box has a site at its min corner and a layer of sites on each face: along each axis
//! the number of grid steps is L/δ rounded and the steps are stretched to fit, as a
//! square lattice's cells are. Balls and cylinders have a site at their centre. Every
//! mirror plane of these lattices passes through a layer of sites (unlike the square
//! lattice's planes midway between layers), so a symmetry plane must lie on a layer; its
//! sites stay on the plane with half their mass, the plane's mirror image giving the other
//! half (`space.rs`).

use super::shape::Shape;

/// The layers of sites of a close-packed lattice along each axis: at `origin` + n
/// `step` \[m\], n an integer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layers<const D: usize> {
    pub origin: [f64; D],
    pub step: [f64; D],
}

impl<const D: usize> Layers<D> {
    /// Relative distance within which a coordinate is on a layer (round-off of the
    /// stretched steps).
    pub const TOLERANCE: f64 = 1e-9;

    /// Whether `x` along `axis` is on a layer of sites.
    pub fn on_layer(&self, axis: usize, x: f64) -> bool {
        let n = (x - self.origin[axis]) / self.step[axis];
        (n - n.round()).abs() <= Self::TOLERANCE * n.abs().max(1.0)
    }
}

/// The grid steps δ of the close-packed lattice whose volume per site is s^D.
pub fn grid_steps<const D: usize>(s: f64) -> [f64; D] {
    if D == 2 {
        // a · (a √3/2) = s²
        let a = s * (4.0f64 / 3.0).powf(0.25);
        std::array::from_fn(|k| if k == 0 { 0.5 * a } else { 0.5 * 3f64.sqrt() * a })
    } else {
        // c³/4 = s³
        [0.5 * 4f64.powf(1.0 / 3.0) * s; D]
    }
}

/// One axis of the grid: `count` points, point `offset` on the lattice's origin (a
/// site).
struct GridAxis {
    first: f64,
    last: f64,
    step: f64,
    count: usize,
    offset: usize,
    /// A box's axis is tiled end to end (points interpolated between its faces, so the
    /// faces are hit exactly); a ball's is stepped from its centre.
    tiled: bool,
}

impl GridAxis {
    fn coordinate(&self, i: usize) -> f64 {
        if self.tiled {
            let t = i as f64 / (self.count - 1) as f64;
            (1.0 - t) * self.first + t * self.last
        } else {
            self.first + (i as f64 - self.offset as f64) * self.step
        }
    }
}

fn grid<const D: usize>(shape: &Shape<D>, s: f64) -> ([GridAxis; D], Layers<D>) {
    let delta = grid_steps::<D>(s);
    let (lo, hi) = shape.bounding_box();
    let axes: [GridAxis; D] = match shape {
        Shape::Box { .. } => std::array::from_fn(|k| {
            let n = ((hi[k] - lo[k]) / delta[k]).round().max(1.0) as usize;
            GridAxis {
                first: lo[k],
                last: hi[k],
                step: (hi[k] - lo[k]) / n as f64,
                count: n + 1,
                offset: 0,
                tiled: true,
            }
        }),
        Shape::Ball { centre, .. } | Shape::Cylinder { centre, .. } => std::array::from_fn(|k| {
            let n = ((centre[k] - lo[k]) / delta[k]).ceil() as usize;
            GridAxis { first: centre[k], last: centre[k], step: delta[k], count: 2 * n + 1, offset: n, tiled: false }
        }),
    };
    let origin = match shape {
        Shape::Box { .. } => lo,
        Shape::Ball { centre, .. } | Shape::Cylinder { centre, .. } => *centre,
    };
    let layers = Layers { origin, step: std::array::from_fn(|k| axes[k].step) };
    (axes, layers)
}

/// Upper bound on the number of sites of spacing `s` in the shape, computed without
/// placing them: half the grid's points, and one.
pub fn site_count_bound<const D: usize>(shape: &Shape<D>, s: f64) -> f64 {
    let (axes, _) = grid(shape, s);
    0.5 * axes.iter().map(|a| a.count as f64).product::<f64>() + 1.0
}

/// The sites of the close-packed lattice of spacing about `s` in the shape, the volume
/// per site (m² in 2D, m³ in 3D; 2 Πδ, half the grid's points being sites) and its
/// layers. Sites are ordered lexicographically, the last axis fastest.
pub fn sites<const D: usize>(shape: &Shape<D>, s: f64) -> (Vec<[f64; D]>, f64, Layers<D>) {
    let (axes, layers) = grid(shape, s);
    let volume = 2.0 * layers.step.iter().product::<f64>();
    let total: usize = axes.iter().map(|a| a.count).product();
    let mut out = Vec::new();
    let mut index = [0usize; D];
    for _ in 0..total {
        let parity: usize = (0..D).map(|k| index[k] + axes[k].offset).sum();
        if parity.is_multiple_of(2) {
            let p: [f64; D] = std::array::from_fn(|k| axes[k].coordinate(index[k]));
            if shape.contains(&p) {
                out.push(p);
            }
        }
        // odometer, last axis fastest
        for k in (0..D).rev() {
            index[k] += 1;
            if index[k] < axes[k].count {
                break;
            }
            index[k] = 0;
        }
    }
    (out, volume, layers)
}

#[cfg(test)]
mod tests {
    use super::*;
    use undex_core::kernel::{CubicSpline, Kernel};

    fn distance<const D: usize>(p: &[f64; D], q: &[f64; D]) -> f64 {
        (0..D).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt()
    }

    /// The summation density Σ m W(r, h) at the centre of a ball of radius 6 s (the
    /// kernel's support 2h = 3 s lies inside) against ρ0, with m = ρ0 × the volume per
    /// site. Reference: ρ0, up to the cubic spline's kernel-sum error on each lattice,
    /// computed by summing W over the ideal lattice (an independent script, not this
    /// code): at h = 1.5 s square +0.344 %, hexagonal +0.428 %, cubic +0.179 %, fcc
    /// +0.336 %; at h = 2 s all within 0.024 %. Tolerance: 0.5 % at 1.5 s and 0.03 % at
    /// 2 s; a wrong volume per site, row shift or parity rule is off by tens of per cent.
    #[test]
    fn the_summation_density_of_an_interior_site_is_the_density_up_to_the_kernel_sum_error() {
        fn sum<const D: usize>(sites: &[[f64; D]], volume: f64, h: f64) -> f64 {
            let k = CubicSpline;
            sites.iter().map(|p| volume * Kernel::<D>::value(&k, distance(p, &[0.0; D]), h)).sum()
        }
        let s = 1.0;
        let disc = Shape::Ball { centre: [0.0; 2], radius: 6.0 * s, inner_radius: 0.0 };
        let ball = Shape::Ball { centre: [0.0; 3], radius: 6.0 * s, inner_radius: 0.0 };
        for (eta, tolerance) in [(1.5, 5e-3), (2.0, 3e-4)] {
            let h = eta * s;
            // the square and cubic lattices of a ball have no site at the centre; shift
            // them by half a cell so that one is
            let shift2 = |v: Vec<[f64; 2]>| v.into_iter().map(|p| p.map(|c| c - 0.5 * s)).collect::<Vec<_>>();
            let shift3 = |v: Vec<[f64; 3]>| v.into_iter().map(|p| p.map(|c| c - 0.5 * s)).collect::<Vec<_>>();
            let (square, v_square) = disc.lattice(s);
            let (hexagonal, v_hex, _) = sites(&disc, s);
            let (cubic, v_cubic) = ball.lattice(s);
            let (fcc, v_fcc, _) = sites(&ball, s);
            let errors = [
                ("square", sum(&shift2(square), v_square, h) - 1.0),
                ("hexagonal", sum(&hexagonal, v_hex, h) - 1.0),
                ("cubic", sum(&shift3(cubic), v_cubic, h) - 1.0),
                ("fcc", sum(&fcc, v_fcc, h) - 1.0),
            ];
            for (name, e) in errors {
                eprintln!("h = {eta} s, {name}: summation density − ρ0 = {:+.4} %", 100.0 * e);
                assert!(e.abs() < tolerance, "h = {eta} s, {name}: {e}");
            }
        }
    }

    /// Reference: the close packings (hexagonal: 6 nearest neighbours at a = (4/3)^¼ s;
    /// fcc: 12 at 2^⅙ s), volume per site s^D. Tolerance: round-off.
    #[test]
    fn interior_sites_have_the_close_packed_neighbours_and_volume() {
        let s = 0.1;
        let (hexagonal, v2, _) = sites(&Shape::Ball { centre: [0.3, -0.2], radius: 0.5, inner_radius: 0.0 }, s);
        let (fcc, v3, _) = sites(&Shape::Ball { centre: [0.0, 0.1, 0.2], radius: 0.4, inner_radius: 0.0 }, s);
        assert!((v2 - s * s).abs() < 1e-15 && (v3 - s * s * s).abs() < 1e-16, "{v2} {v3}");
        let neighbours =
            |set: &[[f64; 2]], p: &[f64; 2], d: f64| set.iter().filter(|q| (distance(p, q) - d).abs() < 1e-12).count();
        let a = (4.0f64 / 3.0).powf(0.25) * s;
        assert_eq!(neighbours(&hexagonal, &[0.3, -0.2], a), 6);
        let nn = 2f64.powf(1.0 / 6.0) * s;
        let near: Vec<f64> =
            fcc.iter().map(|q| distance(q, &[0.0, 0.1, 0.2])).filter(|&d| d > 0.0 && d < 1.2 * nn).collect();
        assert_eq!(near.len(), 12);
        assert!(near.iter().all(|d| (d - nn).abs() < 1e-12), "{near:?}");
    }

    /// A ball's lattice is mirrored onto itself by each plane through its centre (the
    /// octant run is an eighth of the full one, sites on the planes counted in part), and
    /// a box's has layers on its faces: min corner and max corner on layers of every axis.
    #[test]
    fn planes_through_a_ball_centre_and_box_faces_are_on_layers() {
        let ball = Shape::Ball { centre: [0.0; 3], radius: 1.0, inner_radius: 0.0 };
        let (fcc, _, layers) = sites(&ball, 0.1);
        let key = |p: &[f64; 3]| p.map(|c| (c * 1e9).round() as i64);
        let mut set: Vec<[i64; 3]> = fcc.iter().map(key).collect();
        set.sort();
        for axis in 0..3 {
            assert!(layers.on_layer(axis, 0.0));
            let mut mirrored: Vec<[i64; 3]> = fcc
                .iter()
                .map(|p| {
                    let mut q = *p;
                    q[axis] = -q[axis];
                    key(&q)
                })
                .collect();
            mirrored.sort();
            assert_eq!(mirrored, set, "axis {axis}");
        }
        let b = Shape::Box { min: [-0.5, 0.0], max: [0.0, 0.04] };
        let (hexagonal, volume, layers) = sites(&b, 0.005);
        for axis in 0..2 {
            assert!(layers.on_layer(axis, [-0.5, 0.0][axis]) && layers.on_layer(axis, [0.0, 0.04][axis]));
        }
        assert!(hexagonal.contains(&[-0.5, 0.0]));
        // half the grid's points are sites, each of the stretched grid's volume × 2
        assert!((volume - 2.0 * layers.step[0] * layers.step[1]).abs() < 1e-18);
    }
}
