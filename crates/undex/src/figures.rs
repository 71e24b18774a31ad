//! Figures of a case run (each as PNG and as SVG beside it, SI units on every axis), drawn
//! from the written outputs.
//!
//! Named figure sets a case can ask for in `[output] figures`:
//! * "profiles": pressure, density, velocity and specific energy along x at every output time;
//! * "exact": the last profile over the case's exact solution (Sod: Riemann; slab
//!   detonation: CJ/Taylor wave);
//! * "gauges": pressure histories at the gauges;
//! * "peak_pressure": peak pressure against distance (underwater cases);
//! * "field_maps": 2D runs: pressure and density maps at every output time, with colour
//!   bars (`field_map.rs`), as `figures/field_map_NNNN.png` for `profiles/profile_NNNN.csv`;
//! * "directivity": with `analysis.kind = "directivity"`, peak pressure and arrival time
//!   against the polar angle, one curve per distance.

use crate::analysis::directivity;
use crate::analysis::profiles::{read_profile, Profile};
use crate::case::schema::AnalysisKind;
use crate::case::Case;
use crate::checkpoint::RunRecord;
use crate::figure_units;
use crate::plot::{categorical_color, sequential_color, Figure, Panel, Series};
use crate::summary::Summary;
use std::path::Path;

/// Draw the figures the case asks for; returns their paths relative to `dir` (each PNG,
/// then its SVG).
pub fn case_figures(case: &Case, dir: &Path, record: &RunRecord, summary: &Summary) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir.join("figures")).map_err(|e| format!("{}: {e}", dir.display()))?;
    // Read once: field maps draw the files as written, the line figures 2D/3D profiles
    // against the distance from the origin.
    let written: Vec<Profile> =
        record.profiles.iter().map(|(t, p)| read_profile(&dir.join(p), *t)).collect::<Result<_, _>>()?;
    let profiles: Vec<Profile> = written.iter().map(Profile::radial).collect();
    let title = case.spec.case.title.clone().unwrap_or_else(|| case.name().to_string());
    let mut files = Vec::new();
    // figures/NAME.png and figures/NAME.svg, both listed
    let mut save = |name: &str, fig: Figure| -> Result<(), String> {
        let rel = format!("figures/{name}.png");
        fig.save_png_and_svg(&dir.join(&rel)).map_err(|e| e.to_string())?;
        files.extend([rel, format!("figures/{name}.svg")]);
        Ok(())
    };
    for set in &case.spec.output.figures {
        match set.as_str() {
            "profiles" => {
                let spherical = case.geometry() == crate::case::schema::GeometryKind::Spherical || case.dimension() > 1;
                save("profiles", profiles_figure(&title, &profiles, spherical))?;
            }
            "exact" => {
                if let Some(fig) = exact_figure(case, &title, profiles.last())? {
                    save("exact", fig)?;
                }
            }
            "gauges" if !case.gauges.is_empty() => save("gauges", gauges_figure(case, &title, record))?,
            "field_maps" => {
                let axisymmetric = case.geometry() == crate::case::schema::GeometryKind::Axisymmetric;
                for ((_, path), profile) in record.profiles.iter().zip(&written) {
                    let stem = Path::new(path).file_stem().and_then(|s| s.to_str()).unwrap_or("profile");
                    if let Some(fig) = crate::field_map::figure(&title, profile, axisymmetric) {
                        save(&stem.replacen("profile", "field_map", 1), fig)?;
                    }
                }
            }
            "directivity" => {
                let key_numbers = match &summary.key_numbers {
                    Some(crate::analysis::KeyNumbers::Directivity(k)) => Some(k),
                    _ => None,
                };
                if let Some(fig) = key_numbers.and_then(|k| directivity_figure(&title, k)) {
                    save("directivity", fig)?;
                }
            }
            _ => {}
        }
    }
    Ok(files)
}

/// Peak pressure and arrival time against the polar angle θ, one curve (with markers at
/// the gauges) per distance, from the directivity analysis; `None` without it.
fn directivity_figure(title: &str, key_numbers: &directivity::KeyNumbers) -> Option<Figure> {
    let rings = &key_numbers.distances;
    let points = |ring: &directivity::Ring, of: fn(&directivity::DirectionPulse) -> Option<f64>| -> Vec<(f64, f64)> {
        ring.gauges.iter().filter_map(|e| Some((e.polar_angle_deg, of(e)?))).collect()
    };
    let arrival_of = |e: &directivity::DirectionPulse| e.arrival_time_s;
    let peak_of = |e: &directivity::DirectionPulse| e.peak_pressure_pa;
    let top = rings.iter().filter_map(|r| r.peak_max_pa).fold(0.0, f64::max);
    let last = rings.iter().flat_map(|r| points(r, arrival_of)).map(|p| p.1).fold(0.0, f64::max);
    let (pu, tu) = (figure_units::pressure(top), figure_units::time(last));
    // log pressure: the rings' peaks differ by about the ratio of their distances squared
    let mut peak = Panel::new("polar angle θ from the axis [°]", pu.axis("peak pressure"))
        .x_range(0.0, 180.0)
        .y_log()
        .legend(true);
    let mut arrival =
        Panel::new("polar angle θ from the axis [°]", tu.axis("arrival (half peak)")).x_range(0.0, 180.0).legend(true);
    for (k, ring) in rings.iter().enumerate() {
        let r = ring.distance_m;
        let label = match ring.distance_over_a {
            Some(ra) => format!("R = {} m (R/a = {})", figure_units::number(r), figure_units::number(ra)),
            None => format!("R = {} m", figure_units::number(r)),
        };
        let color = categorical_color(k);
        let p: Vec<(f64, f64)> = points(ring, peak_of).into_iter().map(|(a, v)| (a, pu.of(v))).collect();
        let t: Vec<(f64, f64)> = points(ring, arrival_of).into_iter().map(|(a, v)| (a, tu.of(v))).collect();
        peak = peak.with_series(Series::line(label.clone(), p.clone()).color(color));
        peak = peak.with_series(Series::new(p).markers().color(color));
        arrival = arrival.with_series(Series::line(label, t.clone()).color(color));
        arrival = arrival.with_series(Series::new(t).markers().color(color));
    }
    Some(
        Figure::new(format!("{title}: peak pressure and arrival against polar angle"), 1400, 600)
            .with_panel(peak)
            .with_panel(arrival)
            .columns(2),
    )
}

/// Pressure, density, velocity and specific energy along x at every output time. Pressure
/// and energy in the unit that suits their range; more than six curves are labelled at the
/// curves (a legend cannot tell sequential shades apart). Planar runs show x up to a little
/// beyond the farthest disturbance; spherical ones a log radius (the charge is a small part
/// of the domain) and a log pressure (the peak falls by orders of magnitude).
pub fn profiles_figure(title: &str, profiles: &[Profile], spherical: bool) -> Figure {
    let n = profiles.len();
    let (pu, eu) = (
        figure_units::pressure(profiles.iter().map(|p| figure_units::max_abs(&p.pressure)).fold(0.0, f64::max)),
        figure_units::specific_energy(
            profiles.iter().map(|p| figure_units::max_abs(&p.specific_energy)).fold(0.0, f64::max),
        ),
    );
    let x_hi = disturbed_extent(profiles);
    let panel = |y: String, scale: f64, log_y: bool, f: fn(&Profile) -> &Vec<f64>| {
        let mut p = Panel::new(if spherical { "r [m]" } else { "x [m]" }, y).legend(n <= 6).curve_labels(n > 6);
        if spherical {
            p = p.x_log();
        } else if let Some((lo, hi)) = x_hi {
            p = p.x_range(lo, hi);
        }
        if log_y {
            // Four decades below the largest pressure: the pulses, not the precursor's 1e-300 Pa.
            let top = profiles.iter().map(|p| figure_units::max_abs(f(p))).fold(0.0, f64::max) / scale;
            p = p.y_log();
            if top > 0.0 {
                p = p.y_range(top * 1e-4, top * 2.0);
            }
        }
        for (k, prof) in profiles.iter().enumerate() {
            let pts = prof.x.iter().zip(f(prof)).map(|(&x, &v)| (x, v / scale)).collect();
            p = p.with_series(Series::line(figure_units::time_label(prof.time), pts).color(sequential_color(k, n)));
        }
        p
    };
    Figure::new(title, 1400, 1000)
        .with_panel(panel(pu.axis("pressure"), pu.factor, spherical, |p| &p.pressure))
        .with_panel(panel("density [kg/m³]".into(), 1.0, false, |p| &p.density))
        .with_panel(panel("velocity [m/s]".into(), 1.0, false, |p| &p.velocity))
        .with_panel(panel(eu.axis("specific internal energy"), eu.factor, false, |p| &p.specific_energy))
        .columns(2)
}

/// The x range over which any profile differs from its own far end (by more than 0.1 % of
/// its largest difference), widened by 10 % of the whole span; `None` when that is most of
/// the domain anyway.
fn disturbed_extent(profiles: &[Profile]) -> Option<(f64, f64)> {
    let lo = profiles.iter().flat_map(|p| p.x.iter().copied()).fold(f64::INFINITY, f64::min);
    let hi = profiles.iter().flat_map(|p| p.x.iter().copied()).fold(f64::NEG_INFINITY, f64::max);
    let mut reach = lo;
    for p in profiles {
        let Some(&far) = p.pressure.last() else { continue };
        let big = figure_units::max_abs(&p.pressure.iter().map(|v| v - far).collect::<Vec<_>>());
        if let Some(i) = p.pressure.iter().rposition(|v| (v - far).abs() > 1e-3 * big) {
            reach = reach.max(p.x[i]);
        }
    }
    let end = (reach + 0.1 * (hi - lo)).min(hi);
    (lo.is_finite() && end < lo + 0.7 * (hi - lo) && end > lo).then_some((lo, end))
}

fn exact_figure(case: &Case, title: &str, last: Option<&Profile>) -> Result<Option<Figure>, String> {
    let Some(p) = last else { return Ok(None) };
    let Some(kind) = case.spec.analysis.as_ref().map(|a| a.kind) else {
        return Ok(None);
    };
    let x_lo = p.x.iter().cloned().fold(f64::INFINITY, f64::min);
    let x_hi = p.x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let xs: Vec<f64> = (0..=2000).map(|k| x_lo + (x_hi - x_lo) * k as f64 / 2000.0).collect();
    let exact: Vec<[f64; 4]> = match kind {
        AnalysisKind::Sod => {
            let (ex, x0) = crate::analysis::sod::exact_solution(case)?;
            let g = match &case.materials[0].eos {
                undex_core::eos::Eos::IdealGas(g) => g.gamma,
                _ => return Ok(None),
            };
            xs.iter()
                .map(|&x| {
                    let s = ex.sample((x - x0) / p.time);
                    [s.pressure, s.density, s.velocity, s.pressure / ((g - 1.0) * s.density)]
                })
                .collect()
        }
        AnalysisKind::Noh | AnalysisKind::Sedov => {
            let g = crate::analysis::noh::ideal_gas_gamma(case)?;
            let sample: Box<dyn Fn(f64) -> undex_core::reference::riemann_ideal_gas::GasState> =
                if kind == AnalysisKind::Noh {
                    let ex = crate::analysis::noh::exact_solution(case)?;
                    Box::new(move |r| ex.sample(r, p.time))
                } else {
                    let ex = crate::analysis::sedov::exact_solution(case)?;
                    Box::new(move |r| ex.sample(r, p.time))
                };
            let rho_floor = 1e-2 * sample(x_hi).density;
            xs.iter()
                .map(|&r| {
                    let s = sample(r);
                    // e = p/((γ−1)ρ) is unbounded at the Sedov centre (ρ → 0, p finite).
                    let e = if s.density > rho_floor { s.pressure / ((g - 1.0) * s.density) } else { f64::NAN };
                    [s.pressure, s.density, s.velocity, e]
                })
                .collect()
        }
        _ => return Ok(None),
    };
    let (pu, eu) = (
        figure_units::pressure(figure_units::max_abs(&p.pressure)),
        figure_units::specific_energy(figure_units::max_abs(&p.specific_energy)),
    );
    let panel = |k: usize, y: String, scale: f64, sph: &Vec<f64>| {
        Panel::new(if case.dimension() > 1 { "r [m]" } else { "x [m]" }, y)
            .legend(true)
            .with_series(
                Series::line("SPH", p.x.iter().zip(sph).map(|(&x, &v)| (x, v / scale)).collect())
                    .markers()
                    .color(categorical_color(0)),
            )
            .with_series(
                Series::line("exact", xs.iter().zip(&exact).map(|(&x, e)| (x, e[k] / scale)).collect())
                    .color(categorical_color(1)),
            )
    };
    Ok(Some(
        Figure::new(format!("{title}: {} against the exact solution", figure_units::time_label(p.time)), 1400, 1000)
            .with_panel(panel(0, pu.axis("pressure"), pu.factor, &p.pressure))
            .with_panel(panel(1, "density [kg/m³]".into(), 1.0, &p.density))
            .with_panel(panel(2, "velocity [m/s]".into(), 1.0, &p.velocity))
            .with_panel(panel(3, eu.axis("specific internal energy"), eu.factor, &p.specific_energy))
            .columns(2),
    ))
}

/// Pressure histories at the gauges. Up to eight gauges: linear axes and a legend. More
/// (the sphere has 19, from R/a = 1 to 50): log time and log pressure, so that each pulse
/// gets room and its decay reads as a slope, each curve labelled with its gauge's name.
fn gauges_figure(case: &Case, title: &str, record: &RunRecord) -> Figure {
    let n = case.gauges.len();
    let many = n > 8;
    let t_end = record.gauge_time.last().copied().unwrap_or(0.0);
    let tu = figure_units::time(t_end);
    let pu = figure_units::pressure(record.gauge_pressure.iter().map(figure_units::max_abs).fold(0.0, f64::max));
    let mut panel = Panel::new(tu.axis("time"), pu.axis("pressure")).legend(!many).curve_labels(many);
    if many {
        panel = panel.log_log();
        // From half the first arrival (1 % of the gauge's peak) to the end.
        let first = (0..n)
            .filter_map(|k| {
                let g = &record.gauge_pressure[k];
                let peak = figure_units::max_abs(g);
                g.iter().position(|p| *p > 0.01 * peak).map(|i| record.gauge_time[i])
            })
            .filter(|t| *t > 0.0)
            .fold(f64::INFINITY, f64::min);
        if first.is_finite() && tu.of(t_end) > tu.of(0.5 * first) {
            panel = panel.x_range(tu.of(0.5 * first), tu.of(t_end));
        }
        // From 1/30 of the smallest peak (the pulses' decay, not the SPH precursor's 1e-300
        // Pa) to above the largest.
        // Gauges the shock has not reached (peak below 0.1 % of the largest) do not count.
        let all: Vec<f64> = record.gauge_pressure.iter().map(figure_units::max_abs).collect();
        let top = all.iter().copied().fold(0.0, f64::max);
        let peaks: Vec<f64> = all.into_iter().filter(|p| *p > 1e-3 * top).collect();
        let (lo, hi) = (peaks.iter().copied().fold(f64::INFINITY, f64::min), peaks.iter().copied().fold(0.0, f64::max));
        if lo.is_finite() && hi > 0.0 {
            panel = panel.y_range(pu.of(lo / 30.0), pu.of(1.5 * hi));
        }
    }
    for (k, g) in case.gauges.iter().enumerate() {
        let pts =
            record.gauge_time.iter().zip(&record.gauge_pressure[k]).map(|(&t, &p)| (tu.of(t), pu.of(p))).collect();
        let label = if many {
            g.name.clone()
        } else {
            let followed = g.particle.is_some();
            if case.dimension() == 1 {
                let at = if followed { "following the particle from x" } else { "x" };
                format!("{} ({at} = {} m)", g.name, figure_units::number(g.position[0]))
            } else {
                let at = if followed { "following the particle from" } else { "at" };
                let point: Vec<String> = g.position.iter().map(|&v| figure_units::number(v)).collect();
                format!("{} {at} ({}) m", g.name, point.join(", "))
            }
        };
        panel = panel.with_series(Series::line(label, pts).color(sequential_color(k, n)));
    }
    Figure::new(format!("{title}: gauge pressure histories"), 1200, 700).with_panel(panel)
}
