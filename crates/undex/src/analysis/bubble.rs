//! Bubble analysis of a spherical charge at depth: the underwater shock analysis
//! (`underwater`), and the gas bubble's first period from the run's profiles.
//!
//! * Bubble radius R(t): the outermost explosive particle's radius in each profile
//!   (`time.output_interval_s` sets the sampling); the first maximum R_max and the
//!   first minimum after it (the collapse, whose time is the first period T) are refined
//!   by a parabola through the sample and its two neighbours.
//! * Bubble pulse: at each gauge, the largest overpressure after the time of R_max.
//! * Bubble energy E_b = (4/3) π R_max³ p∞ (Cole 1948, §8.3), also as a fraction of the
//!   charge's energy m E0; beside it the shock energy 4π r² E_flux at each gauge (the
//!   energy flux density of the underwater analysis, to 6.7 θ).
//! * References: the in-project Keller–Miksis bubble with the products on their JWL
//!   isentrope (`undex_core::reference::bubble`; constant-volume start for the
//!   artificial model, the CJ state for the real one) and Cole's TNT similitude (valid
//!   for TNT only; T and R_max), both at the case's water density, sound speed and p∞.

use super::profiles::read_profile;
use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::reference::bubble::{
    cole_bubble_period, cole_maximum_radius, Bubble, InitialState, Liquid, SolveOptions, ATMOSPHERIC_PRESSURE,
    STANDARD_GRAVITY,
};

/// A sample (t \[s\], R \[m\]) of the bubble radius.
type Sample = (f64, f64);

/// (t \[s\], R \[m\]) of the bubble from every profile of the run.
fn radius_history(case: &Case, dir: &Path, record: &RunRecord) -> Result<Vec<Sample>, String> {
    let he: Vec<&str> = case.materials.iter().filter(|m| m.explosive.is_some()).map(|m| m.name.as_str()).collect();
    let mut history = Vec::new();
    for (t, path) in &record.profiles {
        let p = read_profile(&dir.join(path), *t)?;
        let r =
            p.x.iter()
                .zip(&p.material)
                .filter(|(_, m)| he.contains(&m.as_str()))
                .map(|(x, _)| *x)
                .fold(f64::NEG_INFINITY, f64::max);
        if r.is_finite() {
            history.push((*t, r));
        }
    }
    Ok(history)
}

/// The vertex (t, R) of the parabola through samples k − 1, k, k + 1 (the sample itself
/// at either end of the record).
fn refined(h: &[Sample], k: usize) -> Sample {
    if k == 0 || k + 1 >= h.len() {
        return h[k];
    }
    let ((t0, r0), (t1, r1), (t2, r2)) = (h[k - 1], h[k], h[k + 1]);
    // Newton form R = r0 + d0 (t − t0) + c (t − t0)(t − t1): c the second divided
    // difference, R'(t1) = d0 + c (t1 − t0); the vertex is at t1 − R'(t1)/(2c).
    let d0 = (r1 - r0) / (t1 - t0);
    let c = ((r2 - r1) / (t2 - t1) - d0) / (t2 - t0);
    if c == 0.0 {
        return h[k];
    }
    let slope = d0 + c * (t1 - t0);
    let dt = -slope / (2.0 * c);
    (t1 + dt, r1 + slope * dt + c * dt * dt)
}

/// The first local maximum of R and the first minimum after it, refined; `None` where the
/// record does not reach them.
fn extrema(h: &[Sample]) -> (Option<Sample>, Option<Sample>) {
    let max = (1..h.len().saturating_sub(1)).find(|&k| h[k].1 >= h[k - 1].1 && h[k].1 > h[k + 1].1);
    let Some(kmax) = max else {
        return (None, None);
    };
    let min = (kmax + 1..h.len().saturating_sub(1)).find(|&k| h[k].1 <= h[k - 1].1 && h[k].1 < h[k + 1].1);
    (Some(refined(h, kmax)), min.map(|k| refined(h, k)))
}

/// A number for summary.json, `None` (null) where not finite.
fn num_or_null(v: f64) -> Option<f64> {
    super::underwater::opt(Some(v))
}

/// (a − b)/b, `None` where either is missing or b = 0.
fn pct(a: f64, b: f64) -> Option<f64> {
    num_or_null((a - b) / b)
}

/// The key numbers of a bubble run: the underwater analysis' and the bubble's.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    #[serde(flatten)]
    pub underwater: super::underwater::KeyNumbers,
    pub bubble: BubbleNumbers,
}

/// The bubble's first period, measured and from the references (`None`: not found).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BubbleNumbers {
    pub reference: String,
    pub depth_m: f64,
    pub radius_sampling_s: f64,
    pub max_radius_m: Option<f64>,
    pub max_radius_time_s: Option<f64>,
    pub period_s: Option<f64>,
    pub min_radius_m: Option<f64>,
    pub bubble_energy_j: Option<f64>,
    pub bubble_energy_fraction: Option<f64>,
    pub pulses: Vec<BubblePulse>,
    pub shock_energy: Vec<ShockEnergy>,
    pub keller_miksis: KellerMiksis,
    pub cole: ColeBubble,
}

/// The bubble pulse at a gauge: the largest overpressure after R_max.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BubblePulse {
    pub name: String,
    pub position_m: f64,
    pub pulse_peak_overpressure_pa: Option<f64>,
    pub pulse_peak_time_s: Option<f64>,
}

/// The shock's energy through the sphere of a gauge, and its share of the charge's.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShockEnergy {
    pub name: String,
    pub shock_energy_j: Option<f64>,
    pub shock_energy_fraction: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KellerMiksis {
    /// "constant-volume" or "cj".
    pub initial_state: String,
    pub max_radius_m: Option<f64>,
    pub period_s: Option<f64>,
    pub error: Option<String>,
    pub max_radius_deviation: Option<f64>,
    pub period_deviation: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ColeBubble {
    pub max_radius_m: Option<f64>,
    pub period_s: Option<f64>,
    pub max_radius_deviation: Option<f64>,
    pub period_deviation: Option<f64>,
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let out = super::underwater::analyse(case, dir, record)?;
    let (jwl, ex) = super::slab::explosive(case)?;
    let (_, w) = super::underwater::charge(case)?;
    let mass = w.ok_or("the bubble analysis needs a spherical charge")?;
    let (rho_w, c_w) = (out.water_density_kg_m3, out.water_sound_speed_m_s);
    let p_inf = case.ambient_pressure_pa;
    if p_inf <= 0.0 {
        return Err("the bubble analysis needs an ambient pressure ([ambient])".into());
    }
    let depth = match case.spec.ambient.as_ref().and_then(|a| a.depth_m) {
        Some(z) => z,
        None => (p_inf - ATMOSPHERIC_PRESSURE) / (rho_w * STANDARD_GRAVITY),
    };
    let history = radius_history(case, dir, record)?;
    let (max, min) = extrema(&history);
    let r_max = max.map_or(f64::NAN, |m| m.1);
    let period = min.map_or(f64::NAN, |m| m.0);
    let sampling = history.windows(2).map(|p| p[1].0 - p[0].0).fold(0.0, f64::max);

    // The bubble pulse at each gauge: the largest overpressure after R_max.
    let t_max = max.map_or(f64::INFINITY, |m| m.0);
    let pulses: Vec<BubblePulse> = case
        .gauges
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let (t, p) = record
                .gauge_time
                .iter()
                .zip(&record.gauge_pressure[k])
                .filter(|(t, _)| **t > t_max)
                .map(|(t, p)| (*t, p - p_inf))
                .fold((f64::NAN, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
            BubblePulse {
                name: g.name.clone(),
                position_m: g.position[0],
                pulse_peak_overpressure_pa: num_or_null(p),
                pulse_peak_time_s: num_or_null(t),
            }
        })
        .collect();

    // The shock's share of the energy at each gauge: 4π r² × the energy flux density
    // (Cole 1948, §7.4: the energy that has crossed the sphere of radius r, to 6.7 θ).
    let shock_energy: Vec<ShockEnergy> = out
        .gauges
        .iter()
        .map(|g| {
            let r = g.position_m;
            let flux = g.energy_flux_j_m2.unwrap_or(f64::NAN);
            let e = 4.0 * std::f64::consts::PI * r * r * flux;
            ShockEnergy {
                name: g.name.clone(),
                shock_energy_j: num_or_null(e),
                shock_energy_fraction: num_or_null(e / (mass * ex.specific_energy)),
            }
        })
        .collect();
    // Keller–Miksis with the case's water and explosive.
    let state = match case.spec.detonation.as_ref().map(|d| d.model) {
        Some(crate::case::schema::DetonationKind::Artificial) => InitialState::ConstantVolume,
        _ => InitialState::ChapmanJouguet,
    };
    let liquid = Liquid { density: rho_w, sound_speed: c_w, ambient_pressure: p_inf };
    let km = Bubble::explosive(&jwl, ex.specific_energy, mass, state, liquid)
        .and_then(|b| b.solve(&SolveOptions { extrema: 2, ..Default::default() }));
    let (km_rmax, km_period) = match &km {
        Ok(h) => (
            h.first_maximum().map_or(f64::NAN, |e| e.sample.radius),
            h.first_collapse().map_or(f64::NAN, |e| e.sample.time),
        ),
        Err(_) => (f64::NAN, f64::NAN),
    };
    let cole_t = cole_bubble_period(mass, depth).unwrap_or(f64::NAN);
    let cole_r = cole_maximum_radius(mass, depth).unwrap_or(f64::NAN);
    let e_b = 4.0 / 3.0 * std::f64::consts::PI * r_max.powi(3) * p_inf;
    let num = num_or_null;
    let bubble = BubbleNumbers {
        reference: "Keller-Miksis with the products on their JWL isentrope (in-project); Cole's TNT similitude"
            .to_string(),
        depth_m: depth,
        radius_sampling_s: sampling,
        max_radius_m: num(r_max),
        max_radius_time_s: num(max.map_or(f64::NAN, |m| m.0)),
        period_s: num(period),
        min_radius_m: num(min.map_or(f64::NAN, |m| m.1)),
        bubble_energy_j: num(e_b),
        bubble_energy_fraction: num(e_b / (mass * ex.specific_energy)),
        pulses,
        shock_energy,
        keller_miksis: KellerMiksis {
            initial_state: if state == InitialState::ConstantVolume { "constant-volume" } else { "cj" }.to_string(),
            max_radius_m: num(km_rmax),
            period_s: num(km_period),
            error: km.as_ref().err().cloned(),
            max_radius_deviation: pct(r_max, km_rmax),
            period_deviation: pct(period, km_period),
        },
        cole: ColeBubble {
            max_radius_m: num(cole_r),
            period_s: num(cole_t),
            max_radius_deviation: pct(r_max, cole_r),
            period_deviation: pct(period, cole_t),
        },
    };
    Ok(KeyNumbers { underwater: out, bubble })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: R(t) = 1 − (t − 0.3)² sampled every 0.1: the parabola's vertex (0.3, 1)
    /// exactly, whichever sample is nearest; and a minimum after it.
    #[test]
    fn extrema_are_the_vertices_of_sampled_parabolas() {
        let h: Vec<(f64, f64)> = (0..12)
            .map(|k| {
                let t = 0.07 + 0.1 * k as f64;
                (t, if t < 0.8 { 1.0 - (t - 0.3).powi(2) } else { 0.75 + 2.0 * (t - 0.95).powi(2) })
            })
            .collect();
        let (max, min) = extrema(&h);
        let (t, r) = max.unwrap();
        assert!((t - 0.3).abs() < 1e-12 && (r - 1.0).abs() < 1e-12, "({t}, {r})");
        let (t, r) = min.unwrap();
        assert!((t - 0.95).abs() < 1e-12 && (r - 0.75).abs() < 1e-12, "({t}, {r})");
    }
}
