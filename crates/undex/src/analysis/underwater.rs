//! Underwater explosion check: pulse analysis at every gauge (peak, arrival, decay
//! constant θ, impulse and energy flux density, the definitions of Cole 1948), the
//! empirical laws for spherical TNT charges (Cole's similitude within its validity range;
//! Penney–Dasgupta as the seed writes it), and, for the artificial model, the exact
//! Riemann problem at the products–water interface (its contact pressure is the first
//! water shock pressure, before any wave returns).

use crate::case::schema::{DetonationKind, GeometryKind};
use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::eos::{Eos, EquationOfState};
use undex_core::gauge_analysis::analyse_pulse;
use undex_core::reference::riemann_general::{solve_riemann, Side};
use undex_core::reference::underwater_empirical::{cole, cole_validity, penney_dasgupta_peak_pressure};

/// Water's reference density [kg/m³] and sound speed [m/s] from its EOS.
pub(super) fn water_impedance(case: &Case) -> Result<(f64, f64, Eos), String> {
    for m in &case.materials {
        if let Some(rho0) = m.eos.liquid_reference_density() {
            return Ok((rho0, m.eos.sound_speed_squared(rho0, 0.0).sqrt(), m.eos.clone()));
        }
    }
    Err("the case has no water".into())
}

/// Charge size a \[m\] and, for a sphere, mass W \[kg\].
pub fn charge(case: &Case) -> Result<(f64, Option<f64>), String> {
    let (_, ex) = super::slab::explosive(case)?;
    let spec = case.spec.analysis.as_ref();
    let he = case.materials.iter().find(|m| m.explosive.is_some()).map(|m| m.name.clone()).unwrap_or_default();
    let region = case.spec.regions.iter().find(|r| r.material == he).ok_or("no explosive region")?;
    let a = spec.and_then(|s| s.charge_size_m).unwrap_or(region.x_max() - region.x_min());
    let w = match case.geometry() {
        GeometryKind::Spherical => Some(
            spec.and_then(|s| s.charge_mass_kg).unwrap_or(4.0 / 3.0 * std::f64::consts::PI * a.powi(3) * ex.density),
        ),
        GeometryKind::Planar | GeometryKind::Axisymmetric => None,
    };
    Ok((a, w))
}

/// The exact interface Riemann problem of the artificial model.
pub fn interface_riemann(case: &Case) -> Result<undex_core::reference::riemann_general::RiemannSolution, String> {
    let (jwl, ex) = super::slab::explosive(case)?;
    let (rho_w, _, water) = water_impedance(case)?;
    let left = Side { eos: Eos::Jwl(jwl), density: ex.density, velocity: 0.0, specific_energy: ex.specific_energy };
    let right = Side { eos: water, density: rho_w, velocity: 0.0, specific_energy: 0.0 };
    solve_riemann(&left, &right)
}

/// A number for summary.json: `None` (null) where missing or not finite.
pub(super) fn opt(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite())
}

/// The key numbers of an underwater run (summary.json "key_numbers").
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    pub model: String,
    pub reference: String,
    pub charge_size_m: f64,
    /// `None` unless the charge is a sphere.
    pub charge_mass_kg: Option<f64>,
    pub water_density_kg_m3: f64,
    pub water_sound_speed_m_s: f64,
    pub ambient_pressure_pa: f64,
    pub gauges: Vec<GaugePulse>,
    /// The artificial model only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interface_riemann: Option<InterfaceRiemann>,
}

/// The pulse at one gauge (its numbers `None` where the pulse did not reach it).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GaugePulse {
    pub name: String,
    pub position_m: f64,
    pub r_over_a: f64,
    pub peak_pressure_pa: Option<f64>,
    pub peak_time_s: Option<f64>,
    pub arrival_time_s: Option<f64>,
    pub decay_time_s: Option<f64>,
    pub impulse_pa_s: Option<f64>,
    pub energy_flux_j_m2: Option<f64>,
    pub window_end_s: Option<f64>,
    pub window_truncated: Option<bool>,
    pub reached: bool,
    /// With a spherical charge of known mass.
    #[serde(flatten)]
    pub similitude: Option<Similitude>,
}

/// A gauge against the empirical laws of a spherical TNT charge.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Similitude {
    pub penney_dasgupta_peak_pa: Option<f64>,
    pub cole_valid: bool,
    /// Inside Cole's range, where the pulse arrived.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cole: Option<ColePulse>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_over_penney_dasgupta: Option<f64>,
}

/// Cole's similitude at a gauge, and the measured peak's deviation from it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ColePulse {
    pub peak_pressure_pa: f64,
    pub decay_time_s: f64,
    pub impulse_pa_s: f64,
    pub energy_flux_j_m2: f64,
    pub peak_deviation: f64,
}

/// The first water shock against the exact Riemann problem at the interface.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct InterfaceRiemann {
    pub reference: String,
    pub contact_pressure_pa: f64,
    pub contact_velocity_m_s: f64,
    pub water_shock_speed_m_s: Option<f64>,
    pub gauge: Option<String>,
    pub first_water_shock_pressure_pa: Option<f64>,
    pub relative_error: Option<f64>,
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let _ = dir;
    let (rho_w, c_w, _) = water_impedance(case)?;
    let (a, w) = charge(case)?;
    let p_inf = case.ambient_pressure_pa;
    let model = case.spec.detonation.as_ref().map(|d| d.model).ok_or("no detonation")?;
    let mut gauges = Vec::new();
    let t_end = record.gauge_time.last().copied().unwrap_or(0.0);
    for (k, g) in case.gauges.iter().enumerate() {
        // R/a to 4 significant digits (as the gauges are named).
        let r_over_a = format!("{:.3e}", g.position[0] / a).parse::<f64>().unwrap_or(g.position[0] / a);
        // A gauge counts as reached when its pulse has peaked before the record ends
        // (the last 2 % of the record excluded); otherwise its numbers are null.
        // Pulses are overpressures p − p∞ (Cole's definitions), zero without [ambient].
        let over: Vec<f64> = record.gauge_pressure[k].iter().map(|p| p - p_inf).collect();
        let pulse = analyse_pulse(&record.gauge_time, &over, rho_w, c_w)
            .filter(|p| p.peak_pressure > 0.0 && p.peak_time < 0.98 * t_end);
        let similitude = w.map(|w| {
            let c = cole(w, g.position[0]);
            let valid = cole_validity(w, g.position[0]);
            let pd = penney_dasgupta_peak_pressure(w, g.position[0]);
            Similitude {
                penney_dasgupta_peak_pa: opt(pd),
                cole_valid: valid,
                cole: match (c, pulse) {
                    (Some(c), Some(p)) if valid => Some(ColePulse {
                        peak_pressure_pa: c.peak_pressure,
                        decay_time_s: c.decay_time,
                        impulse_pa_s: c.impulse,
                        energy_flux_j_m2: c.energy_flux_density,
                        peak_deviation: (p.peak_pressure - c.peak_pressure) / c.peak_pressure,
                    }),
                    _ => None,
                },
                peak_over_penney_dasgupta: pd.zip(pulse).map(|(pd, p)| p.peak_pressure / pd),
            }
        });
        gauges.push(GaugePulse {
            name: g.name.clone(),
            position_m: g.position[0],
            r_over_a,
            peak_pressure_pa: opt(pulse.map(|p| p.peak_pressure)),
            peak_time_s: opt(pulse.map(|p| p.peak_time)),
            arrival_time_s: opt(pulse.map(|p| p.arrival_time)),
            decay_time_s: opt(pulse.and_then(|p| p.decay_time)),
            impulse_pa_s: opt(pulse.map(|p| p.impulse)),
            energy_flux_j_m2: opt(pulse.map(|p| p.energy_flux)),
            window_end_s: opt(pulse.map(|p| p.window_end)),
            window_truncated: pulse.map(|p| p.window_truncated),
            reached: pulse.is_some(),
            similitude,
        });
    }
    let mut out = KeyNumbers {
        model: format!("{model:?}").to_lowercase(),
        reference: "pulse definitions of Cole (1948); Cole's similitude and Penney-Dasgupta for spherical TNT"
            .to_string(),
        charge_size_m: a,
        charge_mass_kg: w,
        water_density_kg_m3: rho_w,
        water_sound_speed_m_s: c_w,
        ambient_pressure_pa: p_inf,
        gauges,
        interface_riemann: None,
    };
    if model == DetonationKind::Artificial {
        let rs = interface_riemann(case)?;
        // First water shock: at the first gauge at least 0.2 a into the water, the peak
        // between the shock's arrival and half the time the contact needs to get there
        // (the contact carries the SPH interface blip; the wave reflected from the
        // initiation end comes much later).
        let first = case
            .gauges
            .iter()
            .enumerate()
            .filter(|(_, g)| g.position[0] / a >= 1.2 - 1e-9)
            .min_by(|x, y| x.1.position[0].total_cmp(&y.1.position[0]));
        let measured = first.and_then(|(k, g)| {
            let p = analyse_pulse(&record.gauge_time, &record.gauge_pressure[k], rho_w, c_w)?;
            let t_contact = (g.position[0] - a) / rs.velocity.max(1e-30);
            let t_end = p.arrival_time + 0.5 * (t_contact - p.arrival_time).max(0.0);
            let peak = record
                .gauge_time
                .iter()
                .zip(&record.gauge_pressure[k])
                .filter(|(t, _)| **t >= p.arrival_time && **t <= t_end)
                .map(|(_, &v)| v)
                .fold(f64::NEG_INFINITY, f64::max);
            Some(peak)
        });
        out.interface_riemann = Some(InterfaceRiemann {
            reference: "exact Riemann problem: products at rest at (rho0, E0) against water at rest".to_string(),
            contact_pressure_pa: rs.pressure,
            contact_velocity_m_s: rs.velocity,
            water_shock_speed_m_s: rs.right_shock_speed,
            gauge: first.map(|(_, g)| g.name.clone()),
            first_water_shock_pressure_pa: opt(measured),
            relative_error: opt(measured.map(|m| (m - rs.pressure) / rs.pressure)),
        });
    }
    Ok(out)
}
