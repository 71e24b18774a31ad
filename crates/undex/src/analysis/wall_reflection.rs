//! A charge near a rigid wall (a symmetry plane): the peak pressure a gauge on the wall
//! records against the normal reflection of the free-field peak at the same distance.
//!
//! Reference: the plane shock that takes the water from rest to the incident peak p_i
//! (measured at `incident_gauge`, in the free field, as far from the charge as the wall
//! gauge), reflected at normal incidence from a rigid wall — the water's Rankine–Hugoniot
//! relations, `undex_core::reference::shock_reflection` — gives p_r. The wall gauge sits at
//! the foot of the normal from the charge centre to the wall, where the incidence is
//! normal. The acoustic value 2 p_i is reported beside it. A spherical pulse decays behind
//! its front, and SPH smears the front over a few spacings, so the wall sees a reflection
//! of a pulse, not of a plane step: the measured ratio tells how far that matters.

use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::reference::shock_reflection::normal_reflection;

/// The key numbers of a wall-reflection run: the wall's peak against the normal
/// reflection of the free-field peak.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    pub reference: String,
    pub water: String,
    pub incident_gauge: GaugePeak,
    pub wall_gauge: GaugePeak,
    pub reflected_pressure_pa: f64,
    pub reflection_factor_reference: f64,
    pub reflection_factor_measured: f64,
    pub acoustic_reflected_pressure_pa: f64,
    pub relative_error: f64,
}

/// A gauge's peak and when it came.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GaugePeak {
    pub name: String,
    pub position_m: Vec<f64>,
    pub peak_pressure_pa: f64,
    pub peak_time_s: f64,
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let _ = dir;
    let spec = case.spec.analysis.as_ref().ok_or("no [analysis]")?;
    let gauge = |name: &Option<String>| -> Result<(usize, f64, f64), String> {
        let name = name.as_deref().ok_or("a gauge name is missing")?;
        let k = case.gauges.iter().position(|g| g.name == name).ok_or_else(|| format!("no gauge {name}"))?;
        let (peak, at) = record.gauge_pressure[k]
            .iter()
            .zip(&record.gauge_time)
            .fold((f64::NEG_INFINITY, f64::NAN), |(p, t), (&v, &tv)| if v > p { (v, tv) } else { (p, t) });
        Ok((k, peak, at))
    };
    let (ki, incident, incident_t) = gauge(&spec.incident_gauge)?;
    let (kw, wall, wall_t) = gauge(&spec.wall_gauge)?;
    let water = case
        .materials
        .iter()
        .find_map(|m| m.eos.liquid_reference_density().map(|rho| (m.name.clone(), m.eos.clone(), rho)))
        .ok_or("the case has no water")?;
    let (name, eos, rho0) = water;
    let r = normal_reflection(&eos, rho0, 0.0, incident)?;
    let peak = |k: usize, peak_pressure_pa: f64, peak_time_s: f64| GaugePeak {
        name: case.gauges[k].name.clone(),
        position_m: case.gauges[k].position.clone(),
        peak_pressure_pa,
        peak_time_s,
    };
    Ok(KeyNumbers {
        reference: "normal reflection from a rigid wall of a plane shock of the free-field peak pressure (Rankine-Hugoniot, exact Riemann solver)".to_string(),
        water: name,
        incident_gauge: peak(ki, incident, incident_t),
        wall_gauge: peak(kw, wall, wall_t),
        reflected_pressure_pa: r.reflected_pressure,
        reflection_factor_reference: r.factor(),
        reflection_factor_measured: wall / incident,
        acoustic_reflected_pressure_pa: 2.0 * incident,
        relative_error: (wall - r.reflected_pressure) / r.reflected_pressure,
    })
}
