//! 1D slab detonation check (Liu et al. 2003, Figs. 1–3) against theory: the exact
//! planar CJ detonation with its Taylor wave (`undex_core::reference::taylor_wave`).
//!
//! Measures, each with its reference:
//! * front position at every output time (half-height of the pressure rise) vs D·t;
//! * peak pressure at the front vs p_CJ;
//! * the stagnant plateau behind the fan (rigid wall at x = 0) vs the exact plateau;
//! * L1 relative pressure error over the slab at the last time vs the Taylor wave:
//!   Σ|p − p_exact| / Σ p_exact over the particles;
//! * the density integral ∫ρ dx over the slab vs ρ0 L (the paper's "equal shaded
//!   areas" of its Fig. 2: mass conservation);
//! * artificial model: the initial pressure and velocity of the charge.
//!
//! The detonation must start at the charge's `x_min_m` end. The exact solution has a
//! rigid wall there when a symmetry plane stands at the initiation plane, and a free end
//! otherwise (no stagnant plateau then: the products escape behind a rarefaction). Only
//! output times before the front reaches the far end of the charge (t ≤ L/D) are
//! compared; after that the slab is no longer a CJ detonation, and the analysis says so.

use super::profiles::{read_profile, Profile};
use super::underwater::opt;
use crate::case::schema::DetonationKind;
use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::boundary::Boundary;
use undex_core::detonation::{Detonation, Initiation};
use undex_core::eos::{Eos, Jwl};
use undex_core::material::Explosive;
use undex_core::reference::taylor_wave::{TaylorEnd, TaylorWave};

/// The explosive of the case: its JWL set and detonation data.
pub fn explosive(case: &Case) -> Result<(Jwl, Explosive), String> {
    for m in &case.materials {
        if let (Eos::Jwl(j), Some(ex)) = (&m.eos, &m.explosive) {
            return Ok((*j, *ex));
        }
    }
    Err("the case has no explosive".into())
}

/// The end condition at the initiation plane x_init \[m\]: a rigid wall when a symmetry
/// plane stands there (within `tolerance` \[m\]), else free.
pub fn initiation_end(case: &Case, x_init: f64, tolerance: f64) -> TaylorEnd {
    let wall = case.line().is_ok_and(|line| {
        line.boundaries.iter().any(|b| match b {
            Boundary::Symmetry(plane) => (plane.point[0] - x_init).abs() <= tolerance,
        })
    });
    if wall {
        TaylorEnd::RigidWall
    } else {
        TaylorEnd::FreeEnd
    }
}

/// The exact solution of the case: its explosive's CJ detonation from the initiation
/// plane, with the end condition there (`initiation_end`, within one spacing of the
/// charge), and that end.
pub fn taylor_wave(case: &Case) -> Result<(TaylorWave, TaylorEnd), String> {
    let (jwl, ex) = explosive(case)?;
    let x_init = initiation_position(case).ok_or("no initiation plane")?;
    let spacing = case.line()?.particles.windows(2).map(|w| w[1].position[0] - w[0].position[0]).fold(0.0, f64::max);
    let end = initiation_end(case, x_init, spacing);
    Ok((TaylorWave::new(&jwl, ex.specific_energy, end)?, end))
}

/// The initiation plane of the real model \[m\].
fn initiation_position(case: &Case) -> Option<f64> {
    match &case.line().ok()?.detonation {
        Some(Detonation::Real { initiation, .. }) => initiation.first().map(|g| match g {
            Initiation::Point { position } => position[0],
            Initiation::Plane { point, .. } => point[0],
        }),
        _ => None,
    }
}

/// Front position: the largest x where p reaches half the profile's peak pressure
/// (linear interpolation between particles), and that peak.
pub fn front(p: &Profile, material: &str) -> Option<(f64, f64)> {
    let idx: Vec<usize> = (0..p.x.len()).filter(|&i| p.material[i] == material).collect();
    let peak = idx.iter().map(|&i| p.pressure[i]).fold(f64::NEG_INFINITY, f64::max);
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let half = 0.5 * peak;
    for w in idx.windows(2).rev() {
        let (a, b) = (w[0], w[1]);
        if p.pressure[a] >= half && p.pressure[b] < half {
            let s = (p.pressure[a] - half) / (p.pressure[a] - p.pressure[b]);
            return Some((p.x[a] + s * (p.x[b] - p.x[a]), peak));
        }
    }
    None
}

/// ∫ρ dx over the particles of a material (trapezoid between particle positions, plus
/// half a spacing at each end).
fn density_integral(p: &Profile, material: &str) -> f64 {
    let idx: Vec<usize> = (0..p.x.len()).filter(|&i| p.material[i] == material).collect();
    let mut s = 0.0;
    for w in idx.windows(2) {
        s += 0.5 * (p.density[w[0]] + p.density[w[1]]) * (p.x[w[1]] - p.x[w[0]]);
    }
    if idx.len() >= 2 {
        let (f, l) = (idx[0], idx[idx.len() - 1]);
        s += p.density[f] * 0.5 * (p.x[idx[1]] - p.x[f]) + p.density[l] * 0.5 * (p.x[l] - p.x[idx[idx.len() - 2]]);
    }
    s
}

/// The key numbers of a slab detonation, by detonation model (summary.json "model").
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "lowercase")]
pub enum KeyNumbers {
    Artificial(Artificial),
    Real(Real),
}

/// The artificial model: the charge's initial state against the JWL at (ρ0, E0).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Artificial {
    pub reference: String,
    pub initial_pressure_expected_pa: f64,
    pub initial_pressure_min_pa: Option<f64>,
    pub initial_pressure_max_pa: Option<f64>,
    pub initial_max_speed_m_s: f64,
    pub mass: MassCheck,
}

/// The real model: the front against the CJ detonation and its Taylor wave.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Real {
    pub burn: String,
    pub reference: String,
    pub front_exit_time_s: f64,
    pub times_after_exit_not_compared: usize,
    pub note: Option<String>,
    pub particles_in_charge: usize,
    pub spacing_m: f64,
    pub cj: Cj,
    pub front_tolerance_m: f64,
    pub fronts: Vec<Front>,
    pub final_time_s: f64,
    pub final_peak_over_cj: Option<f64>,
    /// With a rigid wall at the initiation end only.
    pub plateau: Option<Plateau>,
    pub l1_relative_pressure_error: Option<f64>,
    pub mass: MassCheck,
}

/// ∫ρ dx over the charge against ρ0 L.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MassCheck {
    pub reference: String,
    pub initial_kg_m2: f64,
    pub final_kg_m2: f64,
    pub relative_error: f64,
}

/// The Chapman–Jouguet state of the JWL set.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Cj {
    pub pressure_pa: f64,
    pub detonation_velocity_m_s: f64,
    pub density_kg_m3: f64,
    pub particle_velocity_m_s: f64,
}

/// The detonation front in one profile.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Front {
    pub time_s: f64,
    pub front_m: f64,
    pub expected_front_m: f64,
    pub front_error_m: f64,
    pub peak_pressure_pa: f64,
    pub peak_over_cj: f64,
}

/// The stagnant region behind the Taylor wave, SPH mean against exact.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plateau {
    pub exact_pressure_pa: f64,
    pub exact_density_kg_m3: f64,
    pub exact_edge_m: f64,
    pub sph_mean_pressure_pa: f64,
    pub relative_error: f64,
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let (jwl, ex) = explosive(case)?;
    let he = case.materials.iter().find(|m| m.explosive.is_some()).map(|m| m.name.clone()).unwrap_or_default();
    let region = case.spec.regions.iter().find(|r| r.material == he).ok_or("no explosive region")?;
    let length = region.x_max() - region.x_min();
    let x0 = region.x_min();
    let model = case.spec.detonation.as_ref().map(|d| d.model).ok_or("no detonation")?;
    let profiles: Vec<Profile> =
        record.profiles.iter().map(|(t, path)| read_profile(&dir.join(path), *t)).collect::<Result<_, _>>()?;
    let first = profiles.first().ok_or("no profiles")?;
    let last = profiles.last().ok_or("no profiles")?;
    let n = first.material.iter().filter(|m| **m == he).count();
    let spacing = length / n as f64;
    let h0 = case.scheme.h_factor * spacing;
    let mass_check = MassCheck {
        reference: "rho0 * L (mass conservation; the seed's 'equal shaded areas' of Fig. 2)".to_string(),
        initial_kg_m2: ex.density * length,
        final_kg_m2: density_integral(last, &he),
        relative_error: (density_integral(last, &he) - ex.density * length) / (ex.density * length),
    };
    if model == DetonationKind::Artificial {
        let p0 = first.pressure.iter().zip(&first.material).filter(|(_, m)| **m == he).map(|(p, _)| *p);
        let (pmin, pmax) = p0.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p), b.max(p)));
        let vmax = first.velocity.iter().map(|v| v.abs()).fold(0.0, f64::max);
        use undex_core::eos::EquationOfState;
        return Ok(KeyNumbers::Artificial(Artificial {
            reference: "JWL at rho/rho0 = 1, E = E0 (seed: 8.3759e9 Pa)".to_string(),
            initial_pressure_expected_pa: jwl.pressure(ex.density, ex.specific_energy),
            initial_pressure_min_pa: opt(Some(pmin)),
            initial_pressure_max_pa: opt(Some(pmax)),
            initial_max_speed_m_s: vmax,
            mass: mass_check,
        }));
    }
    let x_init = initiation_position(case).ok_or("no initiation plane")?;
    if (x_init - x0).abs() > spacing {
        return Err(format!(
            "the slab analysis compares a detonation started at the charge's x_min_m end ({x0} m); this one starts at {x_init} m"
        ));
    }
    let (exact, end) = taylor_wave(case)?;
    let cj = exact.cj();
    let d = ex.detonation_velocity;
    let tolerance = spacing + h0;
    // The front reaches the far end of the charge at L/D; after that there is no CJ
    // detonation to compare with.
    let exit_time = length / d;
    let compared: Vec<&Profile> = profiles.iter().filter(|p| p.time <= exit_time).collect();
    let last = *compared.last().ok_or("no profiles")?;
    let mut fronts = Vec::new();
    for p in &compared {
        if p.time == 0.0 {
            continue;
        }
        let (xf, peak) = front(p, &he).ok_or_else(|| format!("no detonation front at t = {} s", p.time))?;
        let expected = x0 + d * p.time;
        fronts.push(Front {
            time_s: p.time,
            front_m: xf,
            expected_front_m: expected,
            front_error_m: xf - expected,
            peak_pressure_pa: peak,
            peak_over_cj: peak / cj.pressure,
        });
    }
    let t = last.time;
    // Plateau (rigid wall only): mean pressure over the inner 80 % of the stagnant region.
    let plateau = match (exact.plateau(), exact.plateau_speed()) {
        (Some(plateau), Some(speed)) => {
            let x_edge = speed * t;
            let inner: Vec<f64> = last
                .x
                .iter()
                .zip(&last.pressure)
                .filter(|(&x, _)| x > x0 + 0.1 * x_edge && x < x0 + 0.8 * x_edge)
                .map(|(_, &p)| p)
                .collect();
            let plateau_sph = inner.iter().sum::<f64>() / inner.len().max(1) as f64;
            Some(Plateau {
                exact_pressure_pa: plateau.pressure,
                exact_density_kg_m3: plateau.density,
                exact_edge_m: x0 + x_edge,
                sph_mean_pressure_pa: plateau_sph,
                relative_error: (plateau_sph - plateau.pressure) / plateau.pressure,
            })
        }
        _ => None,
    };
    let (mut num, mut den) = (0.0, 0.0);
    for (i, &x) in last.x.iter().enumerate() {
        if last.material[i] != he {
            continue;
        }
        let pe = exact.sample(x - x0, t).pressure;
        num += (last.pressure[i] - pe).abs();
        den += pe.abs();
    }
    Ok(KeyNumbers::Real(Real {
        burn: format!("{:?}", case.spec.detonation.as_ref().map(|d| d.burn)).to_lowercase(),
        reference: match end {
            TaylorEnd::RigidWall => {
                "exact planar CJ detonation with its Taylor wave (rigid wall at the initiation end)"
            }
            TaylorEnd::FreeEnd => {
                "exact planar CJ detonation with its Taylor wave (free initiation end: no stagnant plateau)"
            }
        }
        .to_string(),
        front_exit_time_s: exit_time,
        times_after_exit_not_compared: profiles.len() - compared.len(),
        note: (compared.len() < profiles.len()).then(|| {
            format!(
                "the front left the charge at t = L/D = {exit_time:e} s: the {} later output times are not compared",
                profiles.len() - compared.len()
            )
        }),
        particles_in_charge: n,
        spacing_m: spacing,
        cj: Cj {
            pressure_pa: cj.pressure,
            detonation_velocity_m_s: cj.detonation_velocity,
            density_kg_m3: cj.density,
            particle_velocity_m_s: cj.particle_velocity,
        },
        front_tolerance_m: tolerance,
        final_peak_over_cj: opt(fronts.last().map(|f| f.peak_over_cj)),
        fronts,
        final_time_s: t,
        plateau,
        l1_relative_pressure_error: opt(Some(num / den)),
        mass: mass_check,
    }))
}
