//! Directivity: the shock's peak pressure, impulse and energy flux against the polar angle
//! at fixed distances from a charge that is not a sphere (a cylinder, a charge lit at one
//! end), and what they add up to over the whole sphere of each distance.
//!
//! The polar angle θ of a gauge is the angle between its direction from the charge centre
//! `centre_m` and the last axis (+y in 2D, which is the axis z of an r–z run; +z in 3D),
//! from 0° to 180°. Gauges at the same distance (to 1e-3 relative) form one ring of
//! directions. Each gauge's pulse is read as the underwater analysis reads it
//! (`undex_core::gauge_analysis`: peak, half-peak arrival, impulse and energy flux density
//! E = (1/ρc) ∫ p² dt over Cole's window).
//!
//! Over a ring whose angles cover 0°–180° — or 0°–90° when the plane through the centre
//! normal to the axis is a symmetry plane — the solid-angle weights sin θ dθ (trapezoid)
//! give, for r–z and 3D runs, the mean peak over all directions and the shock energy
//! through the sphere of that radius, E_s = 2π R² ∫ E sin θ dθ (computed as 4π R² times
//! the weighted mean of E, so that the quadrature's error in ∫ sin θ dθ divides out). For
//! the sphere of equal mass E_s = 4π R² E: the comparison says how much of the charge's
//! energy the shock carries for each shape.

use crate::case::schema::{BoundaryKind, GeometryKind};
use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::path::Path;
use undex_core::gauge_analysis::{analyse_pulse, PulseAnalysis};

/// Gauges closer in distance than this (relative) share a ring.
const SAME_DISTANCE: f64 = 1e-3;

/// One gauge of a ring: its index in the case, polar angle \[rad\] and pulse.
struct Direction {
    gauge: usize,
    angle: f64,
    pulse: Option<PulseAnalysis>,
}

/// ∫ f(θ) sin θ dθ over the directions (sorted by angle) by the trapezoid rule, with its
/// weight ∫ sin θ dθ; None if any value is missing.
fn solid_angle_integral(dirs: &[Direction], f: impl Fn(&PulseAnalysis) -> f64) -> Option<(f64, f64)> {
    let values: Option<Vec<(f64, f64)>> = dirs.iter().map(|d| d.pulse.as_ref().map(|p| (d.angle, f(p)))).collect();
    let values = values?;
    let (mut integral, mut weight) = (0.0, 0.0);
    for w in values.windows(2) {
        let ((t0, f0), (t1, f1)) = (w[0], w[1]);
        integral += 0.5 * (f0 * t0.sin() + f1 * t1.sin()) * (t1 - t0);
        weight += 0.5 * (t0.sin() + t1.sin()) * (t1 - t0);
    }
    Some((integral, weight))
}

/// The key numbers of a directivity run: one ring of gauges per distance.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KeyNumbers {
    pub reference: String,
    pub centre_m: Vec<f64>,
    pub charge_size_m: Option<f64>,
    pub mirrored_about_the_centre_plane: bool,
    pub water_impedance_kg_m2_s: f64,
    pub distances: Vec<Ring>,
}

/// The gauges at one distance, by polar angle, and their solid-angle means.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Ring {
    pub distance_m: f64,
    pub distance_over_a: Option<f64>,
    pub gauges: Vec<DirectionPulse>,
    pub peak_min_pa: Option<f64>,
    pub peak_min_angle_deg: Option<f64>,
    pub peak_max_pa: Option<f64>,
    pub peak_max_angle_deg: Option<f64>,
    pub peak_max_over_min: Option<f64>,
    pub mean_peak_over_directions_pa: Option<f64>,
    pub shock_energy_through_sphere_j: Option<f64>,
    pub energy_window_truncated: bool,
}

/// The pulse at one gauge of a ring (`None` where it did not reach the gauge).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DirectionPulse {
    pub name: String,
    pub position_m: Vec<f64>,
    pub polar_angle_deg: f64,
    pub peak_pressure_pa: Option<f64>,
    pub peak_time_s: Option<f64>,
    pub arrival_time_s: Option<f64>,
    pub decay_time_s: Option<f64>,
    pub impulse_pa_s: Option<f64>,
    pub energy_flux_j_m2: Option<f64>,
}

pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<KeyNumbers, String> {
    let _ = dir;
    let spec = case.spec.analysis.as_ref().ok_or("no [analysis]")?;
    let d = case.dimension();
    let centre = spec.centre_m.clone().unwrap_or_else(|| vec![0.0; d]);
    let (rho_w, c_w, _) = super::underwater::water_impedance(case)?;
    let a = spec.charge_size_m;
    let t_end = record.gauge_time.last().copied().unwrap_or(0.0);
    let axis = d - 1;
    // the plane through the centre normal to the polar axis mirrors the upper half
    let mirrored = case.spec.boundaries.iter().any(|b| {
        b.kind == BoundaryKind::Symmetry
            && b.axis.map(|x| x as usize) == Some(axis)
            && b.position_m.is_some_and(|p| (p - centre[axis]).abs() < 1e-12)
    });
    let solid = d == 3 || case.geometry() == GeometryKind::Axisymmetric;

    // gauges by distance, then by angle
    let mut gauges: Vec<(f64, Direction)> = Vec::new();
    for (k, g) in case.gauges.iter().enumerate() {
        let rel: Vec<f64> = g.position.iter().zip(&centre).map(|(x, c)| x - c).collect();
        let distance = rel.iter().map(|v| v * v).sum::<f64>().sqrt();
        if distance == 0.0 {
            return Err(format!("gauge {} sits at the charge centre: it has no direction", g.name));
        }
        let angle = (rel[axis] / distance).clamp(-1.0, 1.0).acos();
        let pulse = analyse_pulse(&record.gauge_time, &record.gauge_pressure[k], rho_w, c_w)
            .filter(|p| p.peak_pressure > 0.0 && p.peak_time < 0.98 * t_end);
        gauges.push((distance, Direction { gauge: k, angle, pulse }));
    }
    gauges.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.angle.total_cmp(&y.1.angle)));
    let mut rings: Vec<(f64, Vec<Direction>)> = Vec::new();
    for (distance, direction) in gauges {
        match rings.last_mut() {
            Some((r, dirs)) if (distance - *r).abs() <= SAME_DISTANCE * *r => dirs.push(direction),
            _ => rings.push((distance, vec![direction])),
        }
    }
    // within a ring the distances differ by up to SAME_DISTANCE: sort by angle alone
    for (_, dirs) in &mut rings {
        dirs.sort_by(|x, y| x.angle.total_cmp(&y.angle));
    }

    let opt = super::underwater::opt;
    let deg = |rad: f64| (rad.to_degrees() * 1e6).round() / 1e6;
    let mut out = Vec::new();
    for (distance, directions) in &rings {
        let (lo, hi) = (directions[0].angle, directions[directions.len() - 1].angle);
        let covers = if lo < 1e-6 && hi > PI - 1e-6 {
            Some(1.0)
        } else if mirrored && lo < 1e-6 && (hi - PI / 2.0).abs() < 1e-6 {
            Some(2.0) // the lower half is the upper half's mirror image
        } else {
            None
        };
        let peaks: Vec<(f64, f64)> =
            directions.iter().filter_map(|d| d.pulse.map(|p| (d.angle, p.peak_pressure))).collect();
        let min = peaks.iter().copied().min_by(|x, y| x.1.total_cmp(&y.1));
        let max = peaks.iter().copied().max_by(|x, y| x.1.total_cmp(&y.1));
        let over_sphere = |f: fn(&PulseAnalysis) -> f64| {
            let factor = covers.filter(|_| solid)?;
            let (integral, weight) = solid_angle_integral(directions, f)?;
            Some((factor * integral, factor * weight))
        };
        let mean_peak = over_sphere(|p| p.peak_pressure).map(|(i, w)| i / w);
        // the mean flux over directions times the sphere's area: the quadrature's own
        // weight divides out, so an isotropic flux gives 4π R² E exactly
        let shock_energy = over_sphere(|p| p.energy_flux).map(|(i, w)| 4.0 * PI * distance * distance * i / w);
        let truncated = directions.iter().any(|d| d.pulse.is_some_and(|p| p.window_truncated));
        let entries: Vec<DirectionPulse> = directions
            .iter()
            .map(|d| DirectionPulse {
                name: case.gauges[d.gauge].name.clone(),
                position_m: case.gauges[d.gauge].position.clone(),
                polar_angle_deg: deg(d.angle),
                peak_pressure_pa: opt(d.pulse.map(|p| p.peak_pressure)),
                peak_time_s: opt(d.pulse.map(|p| p.peak_time)),
                arrival_time_s: opt(d.pulse.map(|p| p.arrival_time)),
                decay_time_s: opt(d.pulse.and_then(|p| p.decay_time)),
                impulse_pa_s: opt(d.pulse.map(|p| p.impulse)),
                energy_flux_j_m2: opt(d.pulse.map(|p| p.energy_flux)),
            })
            .collect();
        out.push(Ring {
            distance_m: *distance,
            distance_over_a: opt(a.map(|a| distance / a)),
            gauges: entries,
            peak_min_pa: opt(min.map(|m| m.1)),
            peak_min_angle_deg: opt(min.map(|m| deg(m.0))),
            peak_max_pa: opt(max.map(|m| m.1)),
            peak_max_angle_deg: opt(max.map(|m| deg(m.0))),
            peak_max_over_min: opt(min.zip(max).map(|(lo, hi)| hi.1 / lo.1)),
            mean_peak_over_directions_pa: opt(mean_peak),
            shock_energy_through_sphere_j: opt(shock_energy),
            energy_window_truncated: truncated,
        });
    }
    Ok(KeyNumbers {
        reference: "peak pressure against the polar angle from the axis at fixed distances from the charge centre; solid-angle means and the shock energy through each sphere, 4 pi R^2 times the solid-angle mean energy flux".to_string(),
        centre_m: centre,
        charge_size_m: opt(a),
        mirrored_about_the_centre_plane: mirrored,
        water_impedance_kg_m2_s: rho_w * c_w,
        distances: out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(values: &[(f64, f64)]) -> Vec<Direction> {
        values
            .iter()
            .map(|&(deg, v)| Direction {
                gauge: 0,
                angle: deg.to_radians(),
                pulse: Some(PulseAnalysis {
                    peak_pressure: v,
                    peak_time: 0.0,
                    arrival_time: 0.0,
                    decay_time: None,
                    impulse: 0.0,
                    energy_flux: v,
                    window_end: 0.0,
                    window_truncated: false,
                }),
            })
            .collect()
    }

    /// Reference: ∫_0^π sin θ dθ = 2 and ∫_0^π cos²θ sin θ dθ = 2/3 (exact), and the
    /// trapezoid rule's known error (Euler–Maclaurin): T = I + h²/12 (f'(π) − f'(0)) +
    /// O(h⁴), on 15° steps −0.57 % and −1.7 %; the sums must match that to 1e-4.
    #[test]
    fn the_solid_angle_weights_integrate_the_sphere() {
        let h = 15f64.to_radians();
        let angles: Vec<f64> = (0..=12).map(|k| 15.0 * k as f64).collect();
        let uniform = ring(&angles.iter().map(|&t| (t, 1.0)).collect::<Vec<_>>());
        let (i, w) = solid_angle_integral(&uniform, |p| p.peak_pressure).unwrap();
        // f = sin θ: f'(π) − f'(0) = −2
        assert!((w - (2.0 - 2.0 * h * h / 12.0)).abs() < 1e-4 && (i / w - 1.0).abs() < 1e-12, "{i} {w}");
        let dipole = ring(&angles.iter().map(|&t| (t, t.to_radians().cos().powi(2))).collect::<Vec<_>>());
        let (i, _) = solid_angle_integral(&dipole, |p| p.peak_pressure).unwrap();
        // f = cos²θ sin θ: f' = cos³θ − 2 cos θ sin²θ, f'(π) − f'(0) = −2
        assert!((i - (2.0 / 3.0 - 2.0 * h * h / 12.0)).abs() < 1e-4, "{i}");
        let mut missing = uniform;
        missing[3].pulse = None;
        assert!(solid_angle_integral(&missing, |p| p.peak_pressure).is_none());
    }
}
