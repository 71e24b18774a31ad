//! Riemann-problem (Sod) check: the run against the exact solution of its two initial
//! states (Toro's exact solver in undex-core).
//!
//! In 1D the two regions are intervals. In 2D/3D they are two boxes side by side along
//! one axis, the tube's (the axis along which their centres differ; they must have the
//! same extent across it): the particles are read by their coordinate along that axis
//! and the velocity component along it, and measured as the 1D run's are (every
//! particle, so a thin box with walls across measures what a 1D tube at the same
//! spacing does).

use super::profiles::{read_profile, Profile};
use crate::case::schema::{RegionSpec, ShapeKind};
use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::eos::Eos;
use undex_core::reference::riemann_ideal_gas::{GasState, IdealGasRiemann};

/// A 2D/3D region's box (min, max) \[m\].
fn region_box(r: &RegionSpec) -> Result<(&[f64], &[f64]), String> {
    match &r.shape {
        Some(s) if s.kind == ShapeKind::Box => match (&s.min_m, &s.max_m) {
            (Some(a), Some(b)) => Ok((a, b)),
            _ => Err("a box needs min_m and max_m".into()),
        },
        _ => Err("a 2D/3D Riemann-problem analysis needs two box regions".into()),
    }
}

/// The tube axis of a 2D/3D case: the axis along which the two boxes' centres differ
/// (0 in 1D).
pub fn tube_axis(case: &Case) -> Result<usize, String> {
    if case.dimension() == 1 {
        return Ok(0);
    }
    let regions = &case.spec.regions;
    if regions.len() != 2 {
        return Err("a Riemann-problem analysis needs exactly two regions".into());
    }
    let ((a0, a1), (b0, b1)) = (region_box(&regions[0])?, region_box(&regions[1])?);
    let differ: Vec<usize> =
        (0..case.dimension()).filter(|&k| (a0[k] + a1[k] - b0[k] - b1[k]).abs() > 1e-12 * (a1[k] - a0[k])).collect();
    match differ[..] {
        [k] if (0..case.dimension()).all(|j| j == k || (a0[j] == b0[j] && a1[j] == b1[j])) => Ok(k),
        _ => Err("the two boxes of a 2D/3D Riemann problem must lie side by side along one axis, with the same extent across it".into()),
    }
}

/// The lower and upper end of region `r` along `axis` \[m\].
fn ends(r: &RegionSpec, dimension: usize, axis: usize) -> (f64, f64) {
    if dimension == 1 {
        (r.x_min(), r.x_max())
    } else {
        region_box(r).map_or((f64::NAN, f64::NAN), |(a, b)| (a[axis], b[axis]))
    }
}

/// The exact solution of the case's Riemann problem and the position of the initial
/// discontinuity along the tube axis \[m\].
pub fn exact_solution(case: &Case) -> Result<(IdealGasRiemann, f64), String> {
    if case.spec.regions.len() != 2 {
        return Err("a Riemann-problem analysis needs exactly two regions".into());
    }
    let (d, axis) = (case.dimension(), tube_axis(case)?);
    let mut regions: Vec<_> = case.spec.regions.iter().collect();
    regions.sort_by(|a, b| ends(a, d, axis).0.total_cmp(&ends(b, d, axis).0));
    let gamma = match &case.materials[0].eos {
        Eos::IdealGas(g) => g.gamma,
        _ => return Err("the Riemann-problem analysis needs an ideal gas".into()),
    };
    let state = |i: usize| -> Result<GasState, String> {
        let r = regions[i];
        let rho = r.density_kg_m3.ok_or("region density missing")?;
        let p = match (r.pressure_pa, r.specific_energy_j_kg) {
            (Some(p), _) => p,
            (None, Some(u)) => (gamma - 1.0) * rho * u,
            _ => return Err("region pressure missing".into()),
        };
        let velocity = r.velocity_m_s.as_ref().map_or(0.0, |v| v.components().get(axis).copied().unwrap_or(f64::NAN));
        Ok(GasState { density: rho, velocity, pressure: p })
    };
    Ok((IdealGasRiemann::new(state(0)?, state(1)?, gamma)?, ends(regions[0], d, axis).1))
}

/// A profile read along the tube: in 2D/3D `x` becomes the coordinate along `axis` and
/// `velocity` the component along it (a 1D profile is returned as it is).
fn along(p: Profile, axis: usize) -> Profile {
    if p.y.is_empty() {
        return p;
    }
    let (x, velocity) = match axis {
        0 => (p.x.clone(), p.velocity.clone()),
        1 => (p.y.clone(), p.velocity_y.clone()),
        _ => (p.z.clone(), p.velocity_z.clone()),
    };
    Profile { x, velocity, y: Vec::new(), z: Vec::new(), velocity_y: Vec::new(), velocity_z: Vec::new(), ..p }
}

/// L1 density error: mean over particles of |ρ − ρ_exact(x, t)|.
pub fn l1_density(p: &Profile, exact: &IdealGasRiemann, x0: f64) -> f64 {
    let t = p.time;
    let sum: f64 =
        p.x.iter()
            .zip(&p.density)
            .map(|(&x, &rho)| {
                let e = if t > 0.0 {
                    exact.sample((x - x0) / t)
                } else if x < x0 {
                    exact.left()
                } else {
                    exact.right()
                };
                (rho - e.density).abs()
            })
            .sum();
    sum / p.x.len() as f64
}

/// The key numbers of a Sod shock tube run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    pub reference: String,
    pub particles: usize,
    pub time_s: f64,
    pub l1_density: f64,
    pub l1_density_by_time: Vec<L1AtTime>,
    pub star_pressure_exact_pa: f64,
    pub star_velocity_exact_m_s: f64,
    pub star_region_m: [f64; 2],
    pub max_relative_pressure_deviation_in_star_region: f64,
    /// 2D/3D only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimension: Option<usize>,
    /// 2D/3D only: "x", "y" or "z".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tube_axis: Option<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct L1AtTime {
    pub time_s: f64,
    pub l1_density: f64,
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let (exact, x0) = exact_solution(case)?;
    let axis = tube_axis(case)?;
    let mut per_time = Vec::new();
    for (t, path) in &record.profiles {
        let p = along(read_profile(&dir.join(path), *t)?, axis);
        per_time.push(L1AtTime { time_s: *t, l1_density: l1_density(&p, &exact, x0) });
    }
    let (t_end, last) = record.profiles.last().ok_or("no profiles were written")?;
    let p = along(read_profile(&dir.join(last), *t_end)?, axis);
    let l1 = l1_density(&p, &exact, x0);
    // Pressure across the contact: the star region between the rarefaction tail and
    // the shock, where the exact pressure is p* everywhere.
    let star_p = exact.star_pressure();
    let (lo, hi) = star_region(&exact, x0, *t_end);
    let mut max_dev: f64 = 0.0;
    for (&x, &pr) in p.x.iter().zip(&p.pressure) {
        if x > lo && x < hi {
            max_dev = max_dev.max((pr - star_p).abs() / star_p);
        }
    }
    let multi_d = case.dimension() > 1;
    Ok(KeyNumbers {
        reference: "exact Riemann solution (Toro, ch. 4)".to_string(),
        particles: p.x.len(),
        time_s: *t_end,
        l1_density: l1,
        l1_density_by_time: per_time,
        star_pressure_exact_pa: star_p,
        star_velocity_exact_m_s: exact.star_velocity(),
        star_region_m: [lo, hi],
        max_relative_pressure_deviation_in_star_region: max_dev,
        dimension: multi_d.then(|| case.dimension()),
        tube_axis: multi_d.then(|| ["x", "y", "z"][axis].to_string()),
    })
}

/// Interval between the rarefaction tail (or left shock) and the right shock at t,
/// shrunk by 10 % of its width on each side so smeared fronts are excluded.
fn star_region(exact: &IdealGasRiemann, x0: f64, t: f64) -> (f64, f64) {
    use undex_core::reference::riemann_ideal_gas::Wave;
    let left = match exact.left_wave() {
        Wave::Shock { speed } => speed,
        Wave::Rarefaction { tail, .. } => tail,
    };
    let right = match exact.right_wave() {
        Wave::Shock { speed } => speed,
        Wave::Rarefaction { tail, .. } => tail,
    };
    let (a, b) = (x0 + left * t, x0 + right * t);
    let w = b - a;
    (a + 0.1 * w, b - 0.1 * w)
}
