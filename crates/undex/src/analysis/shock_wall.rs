//! A planar shock reflected from a rigid wall, in any material: a uniform region moving
//! at −u0 onto a symmetry plane at its `min` end. The wall stops the material behind a
//! shock that runs back into it. The exact solution is the collision of the material
//! with its own mirror image, the general-EOS Riemann problem of
//! `undex_core::reference::riemann_general` (Menikoff & Plohr 1989): behind the shock
//! the material is at rest at p*, ρ*; the shock is at x_w + S t, S its speed in the
//! wall's frame (= ρ0 u0/(ρ* − ρ0), mass conservation).
//!
//! Measured on the last profile, each against that reference:
//! * shock position: the outermost x where p crosses p0 + ½(p* − p0), scanning in from
//!   the free end, against x_w + S t (relative to S t);
//! * plateau pressure: the median over x_w + [0.2, 0.6] S t, against p*;
//! * overshoot: the largest pressure between x_w + 0.2 S t and the front, over p*, − 1
//!   (0 for a monotone front);
//! * post-shock oscillation: (max − min)/(2 p*) over x_w + [0.2, 0.8] S t;
//! * front width: the distance between the crossings of p0 + 0.1 Δp and p0 + 0.9 Δp, in
//!   metres, in smoothing lengths of the particle at the front and in particles. A
//!   shock-capturing scheme spreads a shock over a width that should not grow as the
//!   shock weakens; the seed's viscosity, whose linear term acts as a bulk viscosity
//!   ν ≈ α c h/2, spreads a weak one over ν/Δu.

use super::noh::outermost_crossing;
use super::profiles::read_profile;
use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::reference::riemann_general::{solve_riemann, Side};

/// Plateau window [a, b]·S t behind the wall.
pub const PLATEAU_WINDOW: (f64, f64) = (0.2, 0.6);
/// Window of the post-shock oscillation [a, b]·S t.
pub const OSCILLATION_WINDOW: (f64, f64) = (0.2, 0.8);

/// The exact post-shock state and shock speed of the case: (p0, p*, ρ*, S).
pub fn exact_state(case: &Case) -> Result<(f64, f64, f64, f64), String> {
    let [r] = &case.spec.regions[..] else {
        return Err("the shock-wall analysis needs exactly one region".into());
    };
    let u0 = -r.velocity_x();
    if u0.is_nan() || u0 <= 0.0 {
        return Err(format!(
            "the shock-wall problem needs the region moving onto the wall (velocity_m_s < 0), got {}",
            r.velocity_x()
        ));
    }
    let p = case.line()?.particles.first().ok_or("the case has no particles")?;
    let eos = &case.materials[p.material as usize].eos;
    let side = |v: f64| Side { eos: eos.clone(), density: p.density, velocity: v, specific_energy: p.specific_energy };
    let (left, right) = (side(u0), side(-u0));
    let s = solve_riemann(&left, &right)?;
    let speed = s.right_shock_speed.ok_or("the collision gives no shock")?;
    Ok((right.pressure(), s.pressure, s.right_density, speed))
}

/// The key numbers of a shock-on-a-wall run (the last profile against the exact state).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    pub reference: String,
    pub time_s: f64,
    pub particles: usize,
    pub wall_speed_m_s: f64,
    pub post_shock_pressure_exact_pa: f64,
    pub post_shock_density_exact_kg_m3: f64,
    pub shock_speed_exact_m_s: f64,
    pub shock_position_m: f64,
    pub shock_position_exact_m: f64,
    pub shock_position_error: f64,
    pub plateau_pressure_pa: f64,
    pub plateau_pressure_error: f64,
    pub overshoot: f64,
    pub post_shock_oscillation: f64,
    pub front_width_m: f64,
    pub front_width_smoothing_lengths: f64,
    pub front_width_particles: f64,
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let (p0, p_star, rho_star, speed) = exact_state(case)?;
    let x_wall = case.line()?.bounds.min[0];
    let (t, path) = record.profiles.last().ok_or("no profiles were written")?;
    let prof = read_profile(&dir.join(path), *t)?;
    let travel = speed * t;
    let dp = p_star - p0;
    let cross = |frac: f64| outermost_crossing(&prof.x, &prof.pressure, p0 + frac * dp);
    let front = cross(0.5).ok_or("no shock front in the last profile")?;
    let (x10, x90) = (cross(0.1).ok_or("no 10 % crossing")?, cross(0.9).ok_or("no 90 % crossing")?);
    let width = x10 - x90;
    let in_window = |(a, b): (f64, f64)| {
        let (lo, hi) = (x_wall + a * travel, x_wall + b * travel);
        prof.x.iter().zip(&prof.pressure).filter(move |(x, _)| **x >= lo && **x <= hi).map(|(_, p)| *p)
    };
    let mut plateau: Vec<f64> = in_window(PLATEAU_WINDOW).collect();
    plateau.sort_by(f64::total_cmp);
    let median = *plateau.get(plateau.len() / 2).ok_or("no particles in the plateau window")?;
    let behind = prof.x.iter().zip(&prof.pressure).filter(|(x, _)| **x >= x_wall + 0.2 * travel && **x <= front);
    let peak = behind.map(|(_, p)| *p).fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) =
        in_window(OSCILLATION_WINDOW).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p), b.max(p)));
    let k = prof.x.partition_point(|&x| x < front).min(prof.x.len() - 1);
    let h = prof.smoothing_length[k];
    let spacing = if k + 1 < prof.x.len() { prof.x[k + 1] - prof.x[k] } else { prof.x[k] - prof.x[k - 1] };
    Ok(KeyNumbers {
        reference: "exact Riemann solution of the material against its mirror image (general EOS)".to_string(),
        time_s: *t,
        particles: prof.x.len(),
        wall_speed_m_s: -case.spec.regions[0].velocity_x(),
        post_shock_pressure_exact_pa: p_star,
        post_shock_density_exact_kg_m3: rho_star,
        shock_speed_exact_m_s: speed,
        shock_position_m: front,
        shock_position_exact_m: x_wall + travel,
        shock_position_error: (front - x_wall - travel) / travel,
        plateau_pressure_pa: median,
        plateau_pressure_error: (median - p_star) / p_star,
        overshoot: peak / p_star - 1.0,
        post_shock_oscillation: (hi - lo) / (2.0 * p_star),
        front_width_m: width,
        front_width_smoothing_lengths: width / h,
        front_width_particles: width / spacing,
    })
}
