//! Graded placement around a point: concentric shells (rings in 2D) whose radial widths
//! follow the 1D spacing rule, each shell cut into cells of near-equal size, one particle
//! per cell (`lattice = "shells"` on a ball or disc region).
//!
//! **Radial rule.** The shell widths Δr_k between the ball's inner radius (0 for a solid
//! ball) and its radius are those of a 1D region over that interval (`line::cell_widths`):
//! uniform with `spacing_m`, or the `[region.grading]` rule Δr_k = min(first · growth^k,
//! max), scaled by a common factor to tile the interval, growing outwards (`from = "min"`)
//! or inwards (`from = "max"`).
//!
//! **Tangential rule.** A shell [r_in, r_out] of width Δ = r_out − r_in is cut in the
//! quadrant 0 ≤ φ ≤ π/2 (2D) or the octant (3D) and mirrored into the other quadrants or
//! octants, so that every plane through the centre normal to an axis mirrors the set onto
//! itself and a symmetry-plane run is an exact quarter or eighth of the full one:
//! - 2D: n = max(1, round((π/2) r̄ / Δ)) arcs of equal angle, r̄ = (r_in + r_out)/2;
//! - 3D: a zonal partition of the octant (in the spirit of Leopardi's equal-area
//!   partition of the sphere, Electron. Trans. Numer. Anal. 25 (2006) 309): n_θ =
//!   max(1, round((π/2) r̄ / Δ)) polar bands of equal width in θ ∈ [0, π/2], band b cut
//!   into n_b = max(1, round(A_b / Δ²)) equal azimuthal cells, A_b = (π/2) r̄² (cos θ_b −
//!   cos θ_{b+1}) its area at r̄; so a cell is about Δ × Δ × Δ.
//!
//! A Fibonacci (golden-spiral) lattice would be more uniform on the sphere, but it has no
//! mirror symmetry about the coordinate planes: restricted to an octant, its points come
//! arbitrarily close to their mirror images across the planes, and its cells have no
//! closed-form volume. Here every point sits in the middle of its cell, at least half a
//! cell from each plane, so it is at least about one spacing from its own mirror image.
//!
//! **Particles.** Each cell's particle stands at the cell's middle angle (2D: φ in the
//! middle of the arc; 3D: φ in the middle, cos θ midway between the band's edges) and at
//! the radius that halves the cell's volume, ((r_in^D + r_out^D)/2)^(1/D). Its volume is
//! the cell's exact volume \[m^D\] (2D: (r_out² − r_in²)/2 · Δφ; 3D: (r_out³ − r_in³)/3 ·
//! (cos θ_b − cos θ_{b+1}) · Δφ), so the volumes sum to the ball's exactly; its mass is
//! ρ × volume \[kg, kg/m in 2D\], and its smoothing length follows from the engine's rule
//! h = h_factor · (m/ρ)^(1/D), about h_factor times the local spacing. Everything is
//! closed-form arithmetic in a fixed order: the placement is deterministic.

use super::line::cell_widths;
use super::schema::{RegionSpec, Side};
use std::f64::consts::{FRAC_PI_2, PI};

/// Past this many shells the particle count estimate stops counting and extrapolates.
pub const MAX_SHELLS: f64 = 1e7;

/// The particle positions \[m\] and volumes \[m^D\] of the full ball (or disc) of centre
/// `centre`, radii `inner`..`outer`, shells by `region`'s spacing rule. Ordered by shell
/// (inside out), then orthant, then cell.
pub fn sites<const D: usize>(
    region: &RegionSpec,
    centre: &[f64; D],
    inner: f64,
    outer: f64,
) -> (Vec<[f64; D]>, Vec<f64>) {
    let mut points = Vec::new();
    let mut volumes = Vec::new();
    let mut r_in = inner;
    let widths = cell_widths(region, outer - inner);
    for (k, w) in widths.iter().enumerate() {
        // the last shell ends on the radius exactly
        let r_out = if k + 1 == widths.len() { outer } else { r_in + w };
        let cells = shell_cells::<D>(r_in, r_out);
        for sign in 0..(1usize << D) {
            for (u, v) in &cells {
                // orthant `sign`: bit k set mirrors axis k
                let p: [f64; D] = std::array::from_fn(|a| centre[a] + if (sign >> a) & 1 == 1 { -u[a] } else { u[a] });
                points.push(p);
                volumes.push(*v);
            }
        }
        r_in = r_out;
    }
    (points, volumes)
}

/// The cells of the shell [r_in, r_out] in the positive quadrant (2D) or octant (3D):
/// each particle's offset from the centre and its volume.
pub fn shell_cells<const D: usize>(r_in: f64, r_out: f64) -> Vec<([f64; D], f64)> {
    let width = r_out - r_in;
    let mean = 0.5 * (r_in + r_out);
    let bands = ((FRAC_PI_2 * mean / width).round() as usize).max(1);
    let mut out = Vec::new();
    if D == 2 {
        let r = (0.5 * (r_in * r_in + r_out * r_out)).sqrt();
        let dphi = FRAC_PI_2 / bands as f64;
        let volume = 0.5 * (r_out * r_out - r_in * r_in) * dphi;
        for j in 0..bands {
            let phi = (j as f64 + 0.5) * dphi;
            out.push((std::array::from_fn(|a| if a == 0 { r * phi.cos() } else { r * phi.sin() }), volume));
        }
    } else {
        let r = (0.5 * (r_in.powi(3) + r_out.powi(3))).cbrt();
        let radial = (r_out.powi(3) - r_in.powi(3)) / 3.0;
        let dtheta = FRAC_PI_2 / bands as f64;
        for b in 0..bands {
            let (c0, c1) =
                ((b as f64 * dtheta).cos(), if b + 1 == bands { 0.0 } else { ((b + 1) as f64 * dtheta).cos() });
            let area = FRAC_PI_2 * mean * mean * (c0 - c1);
            let n = ((area / (width * width)).round() as usize).max(1);
            let dphi = FRAC_PI_2 / n as f64;
            let volume = radial * (c0 - c1) * dphi;
            let cos_t = 0.5 * (c0 + c1);
            let sin_t = (1.0 - cos_t * cos_t).sqrt();
            for j in 0..n {
                let phi = (j as f64 + 0.5) * dphi;
                let u = [r * sin_t * phi.cos(), r * sin_t * phi.sin(), r * cos_t];
                out.push((std::array::from_fn(|a| u[a]), volume));
            }
        }
    }
    out
}

/// Upper bound on the number of particles of the full ball, computed shell by shell from
/// the spacing rule without allocating (extrapolated past `MAX_SHELLS` shells): about
/// 1.1 × the sphere's (circle's) measure over (Δ/2)^(D−1), plus 2^D per shell.
pub fn site_count_bound<const D: usize>(region: &RegionSpec, inner: f64, outer: f64) -> f64 {
    let length = outer - inner;
    // the widths before the common scaling, which shrinks them by less than a factor 2
    let (first, growth, max, outward) = match (&region.spacing_m, &region.grading) {
        (Some(s), _) => (*s, 1.0, *s, true),
        (None, Some(g)) => (g.first_spacing_m, g.growth, g.max_spacing_m, g.from == Side::Min),
        (None, None) => return f64::INFINITY,
    };
    let (mut r, mut w, mut shells, mut count) = (0.0f64, first, 0.0f64, 0.0f64);
    while r < length {
        shells += 1.0;
        if shells > MAX_SHELLS {
            // far too many to run: the count so far, extrapolated over the rest
            return count * length / r;
        }
        // the shell's outer radius, from whichever end the widths grow
        let radius = if outward { inner + r + w } else { outer - r };
        let measure = if D == 2 { 2.0 * PI * radius } else { 4.0 * PI * radius * radius };
        count += 1.1 * measure / (0.5 * w).powi(D as i32 - 1) + (1u32 << D) as f64;
        r += w;
        w = (w * growth).min(max);
    }
    count
}
