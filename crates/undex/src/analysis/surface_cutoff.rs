//! A charge below a free surface (`[free_surface]`): each gauge's surface cut-off time
//! against image-source theory, and where the water cavitates.
//!
//! **Cut-off.** The free surface reflects the shock as a tension wave that seems to come
//! from the charge's image above the surface (Cole 1948, *Underwater Explosions*, §10.1,
//! surface reflection): at a gauge R_d from the charge and R_i from its image it cuts the
//! direct pulse off after t_c = (R_image − R_direct)/c. Two forms are reported: the
//! acoustic one with c the water's sound speed at the reference state, and one with the
//! shock's own speed, t_c = T(R_i) − T(R_d), T(R) the direct shock's arrival time at
//! distance R read (piecewise linearly) from every gauge's arrival in the run. Measured:
//! the arrival is the first time the gauge reaches half its first peak (the middle of the
//! smeared front); the cut-off needs a free-field partner, a gauge as far from the charge
//! (to 1e-3) but deeper, whose own cut-off comes later. The relative deficit δ(τ) =
//! (p_partner(τ) − p(τ))/p_partner(τ), τ the time since each one's arrival, rises as the
//! reflected tension arrives, to the tension over the free-field pressure or, where the
//! water cavitates, to about 1; the cut-off is when δ first reaches half the maximum of
//! its first rise (`cutoff`): the middle of the smeared cut-off, as the half-peak time is
//! the middle of the front, both measured on the same pulse.
//!
//! **Cavitation.** At the reflected front a point at depth d has the absolute pressure
//! p_atm + ρ g d + P(R_d) e^(−t_c/θ) − P(R_i) (the exponential pulse p = P e^(−τ/θ) of
//! both sources): the water cavitates where this is below zero (Cole 1948, §10.1; Kennard
//! 1943, Phys. Rev. 63, 172, with the water's tensile strength taken as zero). With P and
//! θ from Cole's similitude for TNT (`undex_core::reference::underwater_empirical`; its
//! stated range 3.4–138 MPa is exceeded within about 0.42 W^(1/3) m of the charge) this
//! gives, at each distance r off the axis, the depth down to which the reflection
//! cavitates the water; the run's deepest rings at the cavitation floor are set beside it.

use super::profiles::read_profile;
use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::eos::Eos;
use undex_core::reference::bubble::{ATMOSPHERIC_PRESSURE, STANDARD_GRAVITY};
use undex_core::reference::underwater_empirical::{cole_decay_time, cole_peak_pressure, cole_validity};

/// The cut-off's relative deficit must exceed this (the gauges at equal distance but
/// other polar angles agree to about 2 % through the pulse, docs/validation.md §14, so a
/// deficit of a quarter is the reflection).
pub const SIGNIFICANT: f64 = 0.25;

/// Water rings within this many kernel supports (2 h) of a products ring are counted
/// apart from the bulk cavitation.
pub const INTERFACE_SUPPORTS: f64 = 2.0;

/// The key numbers of a charge below a free surface.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    pub reference: String,
    pub surface_height_m: f64,
    pub charge_centre_m: Vec<f64>,
    /// c of the water at its reference state \[m/s\] (the acoustic t_c).
    pub sound_speed_m_s: f64,
    pub gauges: Vec<GaugeCutoff>,
    /// Charge mass \[kg\] for Cole's similitude (`analysis.charge_mass_kg`), when given.
    pub charge_mass_kg: Option<f64>,
    /// The water's cavitation floor \[Pa\] (gauge pressure), when it has one.
    pub cavitation_floor_pa: Option<f64>,
    /// At each output time, the rings at the floor.
    pub cavitation: Vec<CavitationAt>,
    /// The image-source criterion's depth of cavitation at distances r off the axis.
    pub cavitation_criterion: Vec<CriterionDepth>,
}

/// One gauge's arrival and cut-off.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GaugeCutoff {
    pub name: String,
    pub position_m: Vec<f64>,
    pub direct_distance_m: f64,
    pub image_distance_m: f64,
    pub peak_pressure_pa: f64,
    pub arrival_time_s: f64,
    /// The free-field partner (module documentation); `None`: no gauge is one.
    pub partner: Option<String>,
    /// `None`: no partner, or the gauge did not lose half of it before the end.
    pub cutoff_time_s: Option<f64>,
    pub measured_delay_s: Option<f64>,
    pub acoustic_delay_s: f64,
    pub acoustic_relative_error: Option<f64>,
    /// `None` where R_i lies beyond the farthest gauge's distance.
    pub shock_speed_delay_s: Option<f64>,
    pub shock_speed_relative_error: Option<f64>,
}

/// The cavitated rings at one output time.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CavitationAt {
    pub time_s: f64,
    /// Water rings at the floor farther than `INTERFACE_SUPPORTS` kernel supports from
    /// every products ring (the bulk) …
    pub rings_at_floor: usize,
    /// … and those nearer (the products–water contact's own tension, docs/validation.md
    /// §14: not cavitation by the surface).
    pub interface_rings_at_floor: usize,
    /// Their deepest depth below the surface \[m\] and largest distance off the axis \[m\].
    pub deepest_m: Option<f64>,
    pub farthest_off_axis_m: Option<f64>,
    /// Per band of r (width `band_m`, from the axis): the deepest ring at the floor \[m\].
    pub band_m: f64,
    pub deepest_by_band_m: Vec<Option<f64>>,
}

/// The image-source cavitation criterion at a distance r off the axis.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CriterionDepth {
    pub r_m: f64,
    /// The depth down to which the reflected front cavitates the water \[m\], scanned from
    /// the charge's depth up over the points where Cole's fits hold at R_d (`None`:
    /// nowhere there), among the points the reflected front has reached (R_i ≤ c t) by
    /// `at_time_s`, the last profile's time.
    pub depth_m: Option<f64>,
    pub at_time_s: f64,
}

/// The gauge's first peak \[Pa\], its index and the arrival time \[s\]: the first local
/// maximum above half the record's largest value (a later reflection may exceed it), and
/// the first sample at half that peak.
pub fn arrival(time: &[f64], p: &[f64]) -> Option<(f64, usize, f64)> {
    let largest = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let start = p.iter().position(|&v| v >= 0.5 * largest)?;
    let k_peak = (start..p.len()).find(|&k| k + 1 == p.len() || p[k + 1] < p[k])?;
    let peak = p[k_peak];
    let k_arrival = p.iter().position(|&v| v >= 0.5 * peak)?;
    Some((peak, k_peak, time[k_arrival]))
}

/// The cut-off time \[s\] of the gauge (`time`, `p`, arrival `t_a`, peak at `k_peak`)
/// against its free-field partner (`time_f`, `p_f`, arrival `t_af`), module
/// documentation: the first time its relative deficit δ = (p_partner − p)/p_partner
/// reaches half the maximum of δ's first hump, a hump being significant once its maximum
/// exceeds `SIGNIFICANT` and over once δ falls below half of it (or the records end, or
/// the partner's pressure is no longer positive). `None` without a significant hump.
pub fn cutoff(time: &[f64], p: &[f64], t_a: f64, k_peak: usize, partner: (&[f64], &[f64], f64)) -> Option<f64> {
    let (time_f, p_f, t_af) = partner;
    let at = |k: usize| {
        let tf = t_af + (time[k] - t_a);
        let j = time_f.partition_point(|&t| t < tf);
        if j == 0 || j >= time_f.len() {
            return None;
        }
        let w = (tf - time_f[j - 1]) / (time_f[j] - time_f[j - 1]);
        Some(p_f[j - 1] + w * (p_f[j] - p_f[j - 1]))
    };
    let mut deficit = Vec::new();
    let mut hump = f64::NEG_INFINITY;
    for k in k_peak..p.len() {
        let Some(free) = at(k) else { break };
        if free <= 0.0 {
            break;
        }
        let d = (free - p[k]) / free;
        deficit.push((time[k], d));
        hump = hump.max(d);
        if hump > SIGNIFICANT && d < 0.5 * hump {
            break;
        }
    }
    if hump <= SIGNIFICANT {
        return None;
    }
    deficit.iter().find(|&&(_, d)| d >= 0.5 * hump).map(|&(t, _)| t)
}

/// T(R) by linear interpolation in the (distance, arrival) pairs; `None` outside them.
fn arrival_at(pairs: &[(f64, f64)], r: f64) -> Option<f64> {
    let k = pairs.partition_point(|&(d, _)| d < r);
    if k == 0 {
        return (pairs.first()?.0 == r).then(|| pairs[0].1);
    }
    let (r1, t1) = *pairs.get(k)?;
    let (r0, t0) = pairs[k - 1];
    Some(t0 + (t1 - t0) * (r - r0) / (r1 - r0))
}

fn floor_of(eos: &Eos) -> Option<f64> {
    match eos {
        Eos::WaterPolynomial(w) => w.pressure_floor,
        Eos::Tait(w) => w.pressure_floor,
        Eos::MieGruneisen(w) => w.pressure_floor,
        Eos::IdealGas(_) | Eos::Jwl(_) => None,
    }
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let spec = case.spec.analysis.as_ref().ok_or("no [analysis]")?;
    let surface = case.spec.free_surface.as_ref().ok_or("\"surface_cutoff\" needs [free_surface]")?;
    let d = case.dimension();
    let up = d - 1;
    let centre = spec.centre_m.clone().unwrap_or_else(|| vec![0.0; d]);
    let mut image = centre.clone();
    image[up] = 2.0 * surface.height_m - centre[up];
    let water = case.materials.iter().find(|m| m.eos.liquid_reference_density().is_some()).ok_or("no water")?;
    let rho0 = water.eos.liquid_reference_density().expect("water");
    let (_, c0) = water.eos.pressure_and_sound_speed(rho0, water.eos.specific_energy(rho0, 0.0));
    let floor = floor_of(&water.eos);
    let dist = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
    let time = &record.gauge_time;
    let mut measured = Vec::new();
    for (k, g) in case.gauges.iter().enumerate() {
        let (peak, k_peak, arrival) =
            arrival(time, &record.gauge_pressure[k]).ok_or_else(|| format!("gauge {} has no record", g.name))?;
        measured.push((dist(&g.position, &centre), dist(&g.position, &image), peak, k_peak, arrival));
    }
    let mut pairs: Vec<(f64, f64)> = measured.iter().map(|m| (m.0, m.4)).collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut gauges = Vec::new();
    for (k, (g, &(rd, ri, peak, k_peak, arrival))) in case.gauges.iter().zip(&measured).enumerate() {
        // the deepest gauge as far from the charge, its cut-off later
        let partner = (0..measured.len())
            .filter(|&j| j != k && (measured[j].0 - rd).abs() <= 1e-3 * rd && measured[j].1 > ri)
            .max_by(|&a, &b| measured[a].1.total_cmp(&measured[b].1));
        let cut = partner.and_then(|j| {
            let partner = (time.as_slice(), record.gauge_pressure[j].as_slice(), measured[j].4);
            cutoff(time, &record.gauge_pressure[k], arrival, k_peak, partner)
        });
        let delay = cut.map(|c| c - arrival);
        let acoustic = (ri - rd) / c0;
        let shock = arrival_at(&pairs, ri).map(|ti| ti - arrival);
        gauges.push(GaugeCutoff {
            name: g.name.clone(),
            position_m: g.position.clone(),
            direct_distance_m: rd,
            image_distance_m: ri,
            peak_pressure_pa: peak,
            arrival_time_s: arrival,
            partner: partner.map(|j| case.gauges[j].name.clone()),
            cutoff_time_s: cut,
            measured_delay_s: delay,
            acoustic_delay_s: acoustic,
            acoustic_relative_error: delay.map(|m| m / acoustic - 1.0),
            shock_speed_delay_s: shock,
            shock_speed_relative_error: delay.zip(shock).map(|(m, s)| m / s - 1.0),
        });
    }
    let g = surface.gravity_m_s2.unwrap_or(STANDARD_GRAVITY);
    let depth_of = |y: f64| surface.height_m - y;
    let charge_depth = depth_of(centre[up]);
    let band = charge_depth / 6.0;
    let mut cavitation = Vec::new();
    if let Some(f) = floor {
        for (t, path) in &record.profiles {
            let p = read_profile(&dir.join(path), *t)?;
            let vertical = if d == 2 { &p.y } else { &p.z };
            let mut deepest_by_band: Vec<Option<f64>> = vec![None; 12];
            let (mut n, mut deepest, mut farthest) = (0, None::<f64>, None::<f64>);
            let products: Vec<(f64, f64)> =
                (0..p.x.len()).filter(|&i| p.material[i] != water.name).map(|i| (p.x[i], vertical[i])).collect();
            let mut at_interface = 0;
            for (i, &z) in vertical.iter().enumerate() {
                if p.pressure[i] > f + 1.0 || p.material[i] != water.name {
                    continue;
                }
                let reach = (2.0 * INTERFACE_SUPPORTS * p.smoothing_length[i]).powi(2);
                if products.iter().any(|&(x, y)| (x - p.x[i]).powi(2) + (y - z).powi(2) < reach) {
                    at_interface += 1;
                    continue;
                }
                n += 1;
                let (r, depth) = (p.x[i].abs(), depth_of(z));
                deepest = Some(deepest.map_or(depth, |v| v.max(depth)));
                farthest = Some(farthest.map_or(r, |v| v.max(r)));
                if let Some(b) = deepest_by_band.get_mut((r / band) as usize) {
                    *b = Some(b.map_or(depth, |v| v.max(depth)));
                }
            }
            cavitation.push(CavitationAt {
                time_s: *t,
                rings_at_floor: n,
                interface_rings_at_floor: at_interface,
                deepest_m: deepest,
                farthest_off_axis_m: farthest,
                band_m: band,
                deepest_by_band_m: deepest_by_band,
            });
        }
    }
    let mut criterion = Vec::new();
    let t_last = record.profiles.last().map_or(0.0, |p| p.0);
    if let Some(w) = spec.charge_mass_kg {
        for j in 0..12 {
            let r = (j as f64 + 0.5) * band;
            // from the charge's depth up: the deepest depth where the front cavitates
            let steps = 600;
            let depth = (0..=steps).rev().map(|s| charge_depth * s as f64 / steps as f64).find(|&dz| {
                let (rd, ri) =
                    ((r * r + (charge_depth - dz).powi(2)).sqrt(), (r * r + (charge_depth + dz).powi(2)).sqrt());
                match (cole_peak_pressure(w, rd), cole_peak_pressure(w, ri), cole_decay_time(w, rd)) {
                    (Some(pd), Some(pi), Some(theta)) if cole_validity(w, rd) && ri <= c0 * t_last => {
                        ATMOSPHERIC_PRESSURE + rho0 * g * dz + pd * (-(ri - rd) / (c0 * theta)).exp() - pi < 0.0
                    }
                    _ => false,
                }
            });
            criterion.push(CriterionDepth { r_m: r, depth_m: depth, at_time_s: t_last });
        }
    }
    Ok(KeyNumbers {
        reference: "image-source theory: cut-off after (R_image - R_direct)/c (Cole 1948, surface reflection)"
            .to_string(),
        surface_height_m: surface.height_m,
        charge_centre_m: centre,
        sound_speed_m_s: c0,
        gauges,
        charge_mass_kg: spec.charge_mass_kg,
        cavitation_floor_pa: floor,
        cavitation,
        cavitation_criterion: criterion,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic history: a front at 1 µs, an exponential decay, cut off to the floor
    /// from 5 µs on, against the same pulse uncut 0.5 µs later: the arrival is the
    /// half-peak crossing, the cut-off the first sample below half the partner's.
    #[test]
    fn arrival_and_cutoff_of_a_synthetic_pulse() {
        let floor = -ATMOSPHERIC_PRESSURE;
        let time: Vec<f64> = (0..1000).map(|k| k as f64 * 1e-8).collect();
        let pulse = |t: f64, t0: f64, cut: f64| {
            if t < t0 {
                0.0
            } else if t < cut {
                1e8 * (-(t - t0) / 2e-6).exp()
            } else {
                floor
            }
        };
        let p: Vec<f64> = time.iter().map(|&t| pulse(t, 1e-6, 5e-6)).collect();
        let free: Vec<f64> = time.iter().map(|&t| pulse(t, 1.5e-6, 1.0)).collect();
        let (peak, k_peak, a) = arrival(&time, &p).unwrap();
        let (_, _, af) = arrival(&time, &free).unwrap();
        assert_eq!(peak, 1e8);
        assert!((a - 1e-6).abs() < 1e-12 && (af - 1.5e-6).abs() < 1e-12, "{a} {af}");
        // the deficit jumps at 5 µs to its largest value: the cut-off is that sample
        let c = cutoff(&time, &p, a, k_peak, (&time, &free, af)).unwrap();
        assert!((c - 5e-6).abs() < 1e-12, "{c}");
        assert_eq!(cutoff(&time, &free, af, k_peak, (&time, &free, af)), None);
        assert_eq!(arrival_at(&[(1.0, 1.0), (2.0, 3.0)], 1.5), Some(2.0));
        assert_eq!(arrival_at(&[(1.0, 1.0), (2.0, 3.0)], 2.5), None);
    }
}
