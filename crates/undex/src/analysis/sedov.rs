//! Sedov–Taylor point-blast check: the run against the exact self-similar solution
//! (`undex_core::reference::sedov`), spherical (ν = 3) for 1D spherical and 3D runs,
//! cylindrical (ν = 2) for 2D runs, the blast at the origin.
//!
//! E is `analysis.blast_energy_j` (in 2D per unit length, J/m); ρ0 is the density of the
//! ambient region (1D: the outermost; 2D/3D: the first, which later regions are painted
//! into) and γ that of the case's ideal gas. The energy the case actually deposits,
//! Σ m_i u_i over the initial particles (the core's E plus the cold ambient's
//! p0 V/(γ − 1)), times 2 for each symmetry plane through the origin in 2D/3D (a
//! quadrant or octant run holds a quarter or an eighth of the blast; in axisymmetric
//! r–z runs the axis is not counted, the rings hold the whole circle), is reported next
//! to E so that a case whose core does not hold E is caught. 2D/3D profiles are read as
//! functions of the distance from the origin. Measured at every output time t > 0,
//! each with its reference:
//! * shock radius: the outermost r where ρ crosses half-way between ρ0 and the peak
//!   density of the profile (scanning inward from the outer edge, linear interpolation)
//!   vs R(t) = ξ0 (E t²/ρ0)^(1/5);
//! * peak density vs the strong-shock value ρ0 (γ + 1)/(γ − 1);
//! * L1 density error: mean over the particles with r ≤ 1.2 R(t) of |ρ − ρ_exact(r, t)|
//!   (nothing near the centre is excluded).
//!
//! Energy conservation of the run is summary.json's "conservation".

use super::noh::{ideal_gas_gamma, outermost_crossing};
use super::profiles::{read_profile, Profile};
use crate::case::schema::GeometryKind;
use crate::case::{Case, Layout, Setup};
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::boundary::Boundary;
use undex_core::reference::sedov::Sedov;

/// Radius, as a multiple of R(t), up to which the L1 error is measured.
pub const L1_RADIUS_OVER_SHOCK: f64 = 1.2;

/// Σ m u over the initial particles, times 2 per symmetry plane through the origin.
fn deposited_energy(case: &Case) -> f64 {
    fn total<const D: usize>(s: &Setup<D>, dimension: usize, axisymmetric: bool) -> f64 {
        let sum: f64 = s.particles.iter().map(|p| p.mass * p.specific_energy).sum();
        // (In r–z the axis is a mirror, but the rings already hold the whole circle.)
        let through_origin = s
            .boundaries
            .iter()
            .filter(|b| match b {
                Boundary::Symmetry(plane) => {
                    plane.point.iter().zip(&plane.normal).map(|(x, n)| x * n).sum::<f64>() == 0.0
                        && !(axisymmetric && plane.normal[0] != 0.0)
                }
            })
            .count();
        if dimension == 1 {
            sum
        } else {
            sum * 2f64.powi(through_origin as i32)
        }
    }
    let axisymmetric = case.geometry() == GeometryKind::Axisymmetric;
    match &case.layout {
        Layout::Line(s) => total(s, 1, false),
        Layout::Plane(s) => total(s, 2, axisymmetric),
        Layout::Space(s) => total(s, 3, false),
    }
}

/// The exact solution of the case and its blast energy E \[J\].
pub fn exact_solution(case: &Case) -> Result<Sedov, String> {
    let gamma = ideal_gas_gamma(case)?;
    let e = case
        .spec
        .analysis
        .as_ref()
        .and_then(|a| a.blast_energy_j)
        .ok_or("the Sedov analysis needs analysis.blast_energy_j")?;
    let rho0 = super::background_region(case)?.density_kg_m3.ok_or("the Sedov analysis needs region density_kg_m3")?;
    Sedov::new(super::similarity_nu(case), gamma, e, rho0)
}

/// Mean of |ρ − ρ_exact| over the particles with r ≤ r_max, and their count.
pub fn l1_density(p: &Profile, exact: &Sedov, r_max: f64) -> (f64, usize) {
    let (mut sum, mut n) = (0.0, 0usize);
    for (&r, &rho) in p.x.iter().zip(&p.density) {
        if r <= r_max {
            sum += (rho - exact.sample(r, p.time).density).abs();
            n += 1;
        }
    }
    (if n > 0 { sum / n as f64 } else { f64::NAN }, n)
}

/// The key numbers of a Sedov run: those of the last profile, and every profile's.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    pub reference: String,
    pub dimension: usize,
    pub gamma: f64,
    pub xi0: f64,
    pub blast_energy_j: f64,
    pub initial_internal_energy_j: f64,
    pub initial_energy_over_blast_energy: f64,
    pub particles: usize,
    pub time_s: f64,
    pub l1_density: f64,
    pub l1_radius_m: f64,
    pub shock_radius_m: Option<f64>,
    pub exact_shock_radius_m: f64,
    pub shock_radius_relative_error: Option<f64>,
    pub peak_density_kg_m3: f64,
    pub exact_peak_density_kg_m3: f64,
    pub peak_density_over_exact: f64,
    pub energy_conservation: String,
    pub by_time: Vec<AtTime>,
}

/// One profile against the exact solution.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AtTime {
    pub time_s: f64,
    pub shock_radius_m: Option<f64>,
    pub exact_shock_radius_m: f64,
    pub shock_radius_relative_error: Option<f64>,
    pub peak_density_kg_m3: f64,
    pub peak_radius_m: f64,
    pub exact_peak_density_kg_m3: f64,
    pub peak_density_over_exact: f64,
    pub l1_density: f64,
    pub l1_radius_m: f64,
    pub l1_particles: usize,
    pub centre: Centre,
}

/// The innermost particle against the exact centre pressure.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Centre {
    pub radius_m: Option<f64>,
    pub density_kg_m3: Option<f64>,
    pub pressure_pa: Option<f64>,
    pub exact_pressure_pa: f64,
}

fn measure(p: &Profile, exact: &Sedov, rho0: f64) -> AtTime {
    let t = p.time;
    let r_exact = exact.shock_radius(t);
    let g = exact.gamma();
    let jump = rho0 * (g + 1.0) / (g - 1.0);
    let (mut peak, mut peak_r) = (f64::NEG_INFINITY, f64::NAN);
    for (&r, &rho) in p.x.iter().zip(&p.density) {
        if rho > peak {
            peak = rho;
            peak_r = r;
        }
    }
    let shock = outermost_crossing(&p.x, &p.density, 0.5 * (rho0 + peak));
    let r_max = L1_RADIUS_OVER_SHOCK * r_exact;
    let (l1, n) = l1_density(p, exact, r_max);
    AtTime {
        time_s: t,
        shock_radius_m: shock,
        exact_shock_radius_m: r_exact,
        shock_radius_relative_error: shock.map(|s| (s - r_exact) / r_exact),
        peak_density_kg_m3: peak,
        peak_radius_m: peak_r,
        exact_peak_density_kg_m3: jump,
        peak_density_over_exact: peak / jump,
        l1_density: l1,
        l1_radius_m: r_max,
        l1_particles: n,
        centre: Centre {
            radius_m: p.x.first().copied(),
            density_kg_m3: p.density.first().copied(),
            pressure_pa: p.pressure.first().copied(),
            exact_pressure_pa: exact.sample(0.0, t).pressure,
        },
    }
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let exact = exact_solution(case)?;
    let e = case.spec.analysis.as_ref().and_then(|a| a.blast_energy_j).unwrap_or(f64::NAN);
    let rho0 = super::background_region(case)?.density_kg_m3.unwrap_or(f64::NAN);
    let deposited = deposited_energy(case);
    let mut per_time = Vec::new();
    for (t, path) in &record.profiles {
        if *t <= 0.0 {
            continue;
        }
        let p = read_profile(&dir.join(path), *t)?.radial();
        per_time.push(measure(&p, &exact, rho0));
    }
    let last = per_time.last().cloned().ok_or("no profile after t = 0 was written")?;
    Ok(KeyNumbers {
        reference: format!(
            "exact Sedov-Taylor self-similar solution, {} (nu = {})",
            ["planar", "cylindrical", "spherical"][exact.nu() as usize - 1],
            exact.nu()
        ),
        dimension: case.dimension(),
        gamma: exact.gamma(),
        xi0: exact.xi0(),
        blast_energy_j: e,
        initial_internal_energy_j: deposited,
        initial_energy_over_blast_energy: deposited / e,
        particles: case.particle_count(),
        time_s: last.time_s,
        l1_density: last.l1_density,
        l1_radius_m: last.l1_radius_m,
        shock_radius_m: last.shock_radius_m,
        exact_shock_radius_m: last.exact_shock_radius_m,
        shock_radius_relative_error: last.shock_radius_relative_error,
        peak_density_kg_m3: last.peak_density_kg_m3,
        exact_peak_density_kg_m3: last.exact_peak_density_kg_m3,
        peak_density_over_exact: last.peak_density_over_exact,
        energy_conservation: "see summary.json \"conservation\"".to_string(),
        by_time: per_time,
    })
}
