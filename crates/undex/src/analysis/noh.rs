//! Noh implosion check: the run against the exact solution of Noh (1987)
//! (`undex_core::reference::noh`), spherical (ν = 3) for 1D spherical and 3D runs,
//! cylindrical (ν = 2) for 2D runs, the implosion toward the origin.
//!
//! The inflow state (ρ0, −u0) is that of the outermost region in 1D (u0 = −velocity_m_s),
//! of the first region in 2D/3D (the others are painted into it; its velocity must be
//! the field `{ kind = "radial", speed_m_s = −u0, centre_m = origin }`); γ is that of the
//! case's ideal gas. 2D/3D profiles are read as functions of the distance r = |x| from
//! the origin (every particle, sorted by r). Measured at every output time t > 0, each
//! with its reference:
//! * shock radius: the outermost r where ρ crosses half-way between the exact pre-shock
//!   density at the shock, ρ0((γ+1)/(γ−1))^(ν−1), and the post-shock density
//!   ρ0((γ+1)/(γ−1))^ν (16 and 64 for γ = 5/3 and ν = 3; 4 and 16 for ν = 2), scanning
//!   inward from the outer edge and interpolating linearly; reference
//!   r_s = (γ − 1) u0 t/2 (t/3 for γ = 5/3, u0 = 1);
//! * shock radius from the velocity: the outermost r where the radial velocity crosses
//!   −u0/2 (half-way between the inflow −u0 and rest), the same scan; it does not
//!   depend on how close the post-shock density comes to the exact value, so it locates
//!   the shock in under-resolved 3D runs whose density never reaches the half-way mark;
//! * L1 density error: mean over the particles with r ≤ r_max = 1.5 r_s(t) of
//!   |ρ − ρ_exact(r, t)|. Nothing near the centre is excluded. r_max keeps the measured
//!   region away from the outer end of the particle set, which moves in with the inflow
//!   and is at R0 − u0 t: material inside 1.5 r_s came from r ≤ 1.5 r_s + u0 t, and the
//!   cold inflow carries no signal from the edge (sound speed ~1e-3 u0), so the exact
//!   infinite-medium solution applies there as long as 1.5 r_s + u0 t is a few
//!   smoothing lengths inside R0 (reported as `edge_margin_m`; in 2D/3D R0 is the
//!   nearest outer face of the particle set's bounding box, the radius of a disc or
//!   ball centred on the origin);
//! * post-shock plateau: median and mean density over 0.3 r_s ≤ r ≤ 0.8 r_s (away from
//!   the wall heating at the centre and from the smeared shock) vs ρ0((γ+1)/(γ−1))^ν;
//! * wall heating: the density and specific energy of the innermost particle vs the
//!   exact post-shock values (ρ = ρ0((γ+1)/(γ−1))^ν, e = u0²/2), and the L1 error over
//!   0.3 r_s ≤ r ≤ r_max alone, so that the error of the centre can be told apart from
//!   that of the shock (a diagnostic, not a replacement for the full L1).
//!
//! Energy conservation of the run is summary.json's "conservation" (the system is
//! closed: free outer end, no boundary at r = 0).

use super::profiles::{read_profile, Profile};

use crate::case::velocity::VelocityFieldKind;
use crate::case::{Case, Layout};
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::eos::Eos;
use undex_core::reference::noh::Noh;

/// Fraction of r_s(t) up to which the L1 error is measured.
pub const L1_RADIUS_OVER_SHOCK: f64 = 1.5;
/// Plateau window [a, b]·r_s(t).
pub const PLATEAU_WINDOW: (f64, f64) = (0.3, 0.8);

/// γ of the case's (first) ideal gas.
pub fn ideal_gas_gamma(case: &Case) -> Result<f64, String> {
    case.materials
        .iter()
        .find_map(|m| match &m.eos {
            Eos::IdealGas(g) => Some(g.gamma),
            _ => None,
        })
        .ok_or_else(|| "this analysis needs an ideal gas".to_string())
}

/// The inflow speed u0 > 0 \[m/s\]: −velocity_m_s in 1D, −speed_m_s of the inflow
/// region's radial field about the origin in 2D/3D.
fn inflow_speed(case: &Case) -> Result<f64, String> {
    let region = super::background_region(case)?;
    let u0 = if case.dimension() == 1 {
        -region.velocity_x()
    } else {
        match &region.velocity {
            Some(v) if v.kind == VelocityFieldKind::Radial && v.centre_m.iter().all(|&c| c == 0.0) => -v.speed_m_s,
            _ => {
                return Err("a 2D/3D Noh run needs the inflow region's velocity = { kind = \"radial\", speed_m_s < 0, centre_m = the origin }".into())
            }
        }
    };
    if u0.is_nan() || u0 <= 0.0 {
        return Err(format!("the Noh problem needs an inflow (a negative velocity), got {}", -u0));
    }
    Ok(u0)
}

/// The exact solution of the case: its ν, its γ and the inflow state of its inflow
/// region.
pub fn exact_solution(case: &Case) -> Result<Noh, String> {
    let gamma = ideal_gas_gamma(case)?;
    let rho0 = super::background_region(case)?.density_kg_m3.ok_or("the Noh analysis needs region density_kg_m3")?;
    Noh::new(super::similarity_nu(case), gamma, rho0, inflow_speed(case)?)
}

/// The initial outer radius of the particle set \[m\]: in 1D its outer end, in 2D/3D the
/// nearest outer face of its bounding box.
fn initial_outer_radius(case: &Case) -> f64 {
    fn nearest_face<const D: usize>(max: &[f64; D]) -> f64 {
        max.iter().copied().fold(f64::INFINITY, f64::min)
    }
    match &case.layout {
        Layout::Line(s) => s.extent.max[0],
        Layout::Plane(s) => nearest_face(&s.extent.max),
        Layout::Space(s) => nearest_face(&s.extent.max),
    }
}

/// The initial particle spacing \[m\]: in 1D the mean over the line, in 2D/3D the
/// inflow region's lattice spacing.
fn initial_spacing(case: &Case) -> f64 {
    match &case.layout {
        Layout::Line(s) => (s.extent.max[0] - s.extent.min[0]) / s.particles.len() as f64,
        _ => super::background_region(case).ok().and_then(|r| r.spacing_m).unwrap_or(f64::NAN),
    }
}

/// The outermost position where `f` crosses `threshold` going inward from the last
/// particle (from below `threshold` outside to at least `threshold` inside), linearly
/// interpolated; `None` when it never does.
pub fn outermost_crossing(x: &[f64], f: &[f64], threshold: f64) -> Option<f64> {
    let n = x.len().min(f.len());
    for i in (1..n).rev() {
        let (a, b) = (i - 1, i);
        if f[a] >= threshold && f[b] < threshold {
            let s = (f[a] - threshold) / (f[a] - f[b]);
            return Some(x[a] + s * (x[b] - x[a]));
        }
    }
    None
}

/// Median of a list (mean of the two middle values for an even count); NaN if empty.
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Mean of |ρ − ρ_exact| over the particles with lo ≤ r ≤ hi, and their count.
fn l1_between(p: &Profile, exact: &Noh, lo: f64, hi: f64) -> (f64, usize) {
    let (mut sum, mut n) = (0.0, 0usize);
    for (&r, &rho) in p.x.iter().zip(&p.density) {
        if r >= lo && r <= hi {
            sum += (rho - exact.sample(r, p.time).density).abs();
            n += 1;
        }
    }
    (if n > 0 { sum / n as f64 } else { f64::NAN }, n)
}

/// Key numbers of one profile at t > 0.
/// The key numbers of a Noh run: those of the last profile, and every profile's.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    pub reference: String,
    pub dimension: usize,
    pub gamma: f64,
    pub inflow_speed_m_s: f64,
    pub particles: usize,
    pub initial_spacing_m: f64,
    pub exact_post_shock: PostShock,
    pub initial_pressure_over_post_shock_pressure: f64,
    pub time_s: f64,
    pub l1_density: f64,
    pub l1_radius_m: f64,
    pub shock_radius_m: Option<f64>,
    pub exact_shock_radius_m: f64,
    pub shock_radius_relative_error: Option<f64>,
    pub velocity_shock_radius_relative_error: Option<f64>,
    pub plateau_median_density_kg_m3: f64,
    pub plateau_relative_error: f64,
    pub plateau_mean_density_kg_m3: f64,
    pub plateau_mean_relative_error: f64,
    pub energy_conservation: String,
    pub by_time: Vec<AtTime>,
}

/// The exact state behind the shock.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PostShock {
    pub density_kg_m3: f64,
    pub pressure_pa: f64,
    pub specific_energy_j_kg: f64,
}

/// One profile against the exact solution.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AtTime {
    pub time_s: f64,
    pub shock_radius_m: Option<f64>,
    pub exact_shock_radius_m: f64,
    pub shock_radius_relative_error: Option<f64>,
    pub shock_threshold_density_kg_m3: f64,
    pub velocity_shock_radius_m: Option<f64>,
    pub velocity_shock_radius_relative_error: Option<f64>,
    pub l1_density: f64,
    pub l1_radius_m: f64,
    pub l1_particles: usize,
    pub l1_density_outside_centre: f64,
    pub plateau_window_m: [f64; 2],
    pub plateau_particles: usize,
    pub plateau_median_density_kg_m3: f64,
    pub exact_post_shock_density_kg_m3: f64,
    pub plateau_relative_error: f64,
    pub plateau_mean_density_kg_m3: f64,
    pub plateau_mean_relative_error: f64,
    pub centre: Centre,
    pub outer_edge_m: f64,
    pub edge_margin_m: f64,
}

/// The innermost particle (the wall heating error sits there).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Centre {
    pub radius_m: Option<f64>,
    pub density_kg_m3: Option<f64>,
    pub specific_energy_j_kg: Option<f64>,
    pub density_over_exact: Option<f64>,
    pub specific_energy_over_exact: Option<f64>,
}

fn measure(p: &Profile, exact: &Noh, initial_outer_radius: f64, u0: f64) -> AtTime {
    let t = p.time;
    let rs = exact.shock_radius(t);
    let post = exact.post_shock_state();
    let pre = exact.sample(rs * (1.0 + 1e-9), t);
    let threshold = 0.5 * (pre.density + post.density);
    let shock = outermost_crossing(&p.x, &p.density, threshold);
    let velocity_shock = outermost_crossing(&p.x, &p.velocity, -0.5 * u0);
    let r_max = L1_RADIUS_OVER_SHOCK * rs;
    let (l1, n_l1) = l1_between(p, exact, 0.0, r_max);
    let (l1_outer, _) = l1_between(p, exact, PLATEAU_WINDOW.0 * rs, r_max);
    let plateau: Vec<f64> =
        p.x.iter()
            .zip(&p.density)
            .filter(|(&r, _)| r >= PLATEAU_WINDOW.0 * rs && r <= PLATEAU_WINDOW.1 * rs)
            .map(|(_, &d)| d)
            .collect();
    let n_plateau = plateau.len();
    let plateau_mean = plateau.iter().sum::<f64>() / n_plateau as f64;
    let plateau_median = median(plateau);
    let e_post = 0.5 * u0 * u0;
    let outer_edge = p.x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    AtTime {
        time_s: t,
        shock_radius_m: shock,
        exact_shock_radius_m: rs,
        shock_radius_relative_error: shock.map(|s| (s - rs) / rs),
        shock_threshold_density_kg_m3: threshold,
        velocity_shock_radius_m: velocity_shock,
        velocity_shock_radius_relative_error: velocity_shock.map(|s| (s - rs) / rs),
        l1_density: l1,
        l1_radius_m: r_max,
        l1_particles: n_l1,
        l1_density_outside_centre: l1_outer,
        plateau_window_m: [PLATEAU_WINDOW.0 * rs, PLATEAU_WINDOW.1 * rs],
        plateau_particles: n_plateau,
        plateau_median_density_kg_m3: plateau_median,
        exact_post_shock_density_kg_m3: post.density,
        plateau_relative_error: (plateau_median - post.density) / post.density,
        plateau_mean_density_kg_m3: plateau_mean,
        plateau_mean_relative_error: (plateau_mean - post.density) / post.density,
        centre: Centre {
            radius_m: p.x.first().copied(),
            density_kg_m3: p.density.first().copied(),
            specific_energy_j_kg: p.specific_energy.first().copied(),
            density_over_exact: p.density.first().map(|d| d / post.density),
            specific_energy_over_exact: p.specific_energy.first().map(|e| e / e_post),
        },
        outer_edge_m: outer_edge,
        // Material inside r_max started inside r_max + u0 t; how far that is from the
        // initial outer end of the particle set.
        edge_margin_m: initial_outer_radius - (r_max + u0 * t),
    }
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let exact = exact_solution(case)?;
    let u0 = inflow_speed(case)?;
    let outer_radius = initial_outer_radius(case);
    let mut per_time = Vec::new();
    for (t, path) in &record.profiles {
        if *t <= 0.0 {
            continue;
        }
        let p = read_profile(&dir.join(path), *t)?.radial();
        per_time.push(measure(&p, &exact, outer_radius, u0));
    }
    let last = per_time.last().cloned().ok_or("no profile after t = 0 was written")?;
    let post = exact.post_shock_state();
    let p0 = case.spec.regions.iter().filter_map(|r| r.pressure_pa).fold(0.0, f64::max);
    Ok(KeyNumbers {
        reference: format!(
            "exact Noh (1987) solution, {} (nu = {})",
            ["planar", "cylindrical", "spherical"][exact.nu() as usize - 1],
            exact.nu()
        ),
        dimension: case.dimension(),
        gamma: ideal_gas_gamma(case)?,
        inflow_speed_m_s: u0,
        particles: case.particle_count(),
        initial_spacing_m: initial_spacing(case),
        exact_post_shock: PostShock {
            density_kg_m3: post.density,
            pressure_pa: post.pressure,
            specific_energy_j_kg: 0.5 * u0 * u0,
        },
        initial_pressure_over_post_shock_pressure: p0 / post.pressure,
        time_s: last.time_s,
        l1_density: last.l1_density,
        l1_radius_m: last.l1_radius_m,
        shock_radius_m: last.shock_radius_m,
        exact_shock_radius_m: last.exact_shock_radius_m,
        shock_radius_relative_error: last.shock_radius_relative_error,
        velocity_shock_radius_relative_error: last.velocity_shock_radius_relative_error,
        plateau_median_density_kg_m3: last.plateau_median_density_kg_m3,
        plateau_relative_error: last.plateau_relative_error,
        plateau_mean_density_kg_m3: last.plateau_mean_density_kg_m3,
        plateau_mean_relative_error: last.plateau_mean_relative_error,
        energy_conservation: "see summary.json \"conservation\"".to_string(),
        by_time: per_time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: a linear ramp crosses the threshold at the interpolated point; the
    /// outermost of two crossings is returned.
    #[test]
    fn crossing_is_interpolated_and_outermost() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let f = [0.0, 10.0, 10.0, 10.0, 0.0];
        assert!((outermost_crossing(&x, &f, 5.0).unwrap() - 3.5).abs() < 1e-12);
        assert_eq!(outermost_crossing(&x, &f, 20.0), None);
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
