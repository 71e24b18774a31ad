//! The paper's figures (Figs. 1–6) and the extra ones, drawn from the runs' outputs, each
//! as PNG and as SVG.

use super::claims::ratios;
use super::{find, real_slab, water, Done};
use crate::analysis::profiles::{read_profile, Profile};
use crate::figure_units;
use crate::plot::{categorical_color, sequential_color, Figure, Panel, Series};
use std::path::Path;
use undex_core::reference::underwater_empirical::{
    cole_peak_pressure, cole_valid_range, penney_dasgupta_peak_pressure,
};

/// The CJ pressure line of the paper's Fig. 1 \[Pa\].
const PAPER_CJ_PRESSURE: f64 = 2.1e10;
/// The artificial model's initial pressure, seed \[Pa\].
const PAPER_ARTIFICIAL_PRESSURE: f64 = 8.3759e9;

fn profiles(d: &Done) -> Result<Vec<Profile>, String> {
    d.outcome.summary.profiles.iter().map(|p| read_profile(&d.dir.join(&p.path), p.time_s)).collect()
}

fn hline(label: &str, y: f64, x0: f64, x1: f64) -> Series {
    Series::line(label, vec![(x0, y), (x1, y)])
}

/// Gauge history column `name` from a run's gauges.csv.
fn gauge_history(d: &Done, name: &str) -> Result<Vec<(f64, f64)>, String> {
    let path = d.dir.join("gauges.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or("empty gauges.csv")?.split(',').collect();
    let col = header.iter().position(|h| *h == format!("{name}_pa")).ok_or_else(|| format!("no gauge {name}"))?;
    Ok(lines
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((f.first()?.parse().ok()?, f.get(col)?.parse().ok()?))
        })
        .collect())
}

fn peaks(d: &Done) -> Vec<(f64, f64)> {
    let gauges = water(d).map(|k| k.gauges).unwrap_or_default();
    gauges.iter().filter_map(|g| Some((g.r_over_a, g.peak_pressure_pa?))).collect()
}

/// One figure as written: its name, its PNG and SVG (paths relative to the output
/// directory) and its caption.
pub struct Drawn {
    pub name: String,
    pub png: String,
    pub svg: String,
    pub caption: String,
}

/// Draw every figure into `dir/figures`, each as PNG and SVG.
pub fn draw(dir: &Path, done: &[Done]) -> Result<Vec<Drawn>, String> {
    std::fs::create_dir_all(dir.join("figures")).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    let mut save = |name: &str, caption: &str, fig: Figure| -> Result<(), String> {
        let png = format!("figures/{name}.png");
        fig.save_png_and_svg(&dir.join(&png)).map_err(|e| e.to_string())?;
        let svg = format!("figures/{name}.svg");
        out.push(Drawn { name: name.to_string(), png, svg, caption: caption.to_string() });
        Ok(())
    };
    // Figs. 1-3: the slab detonation profiles.
    if let Some(real) = find(done, "slab_detonation", "real") {
        let profs: Vec<Profile> = profiles(real)?.into_iter().filter(|p| p.time > 0.0).collect();
        let n = profs.len();
        let x1 = profs.iter().flat_map(|p| p.x.iter().cloned()).fold(0.0, f64::max);
        // The profiles are labelled at their peaks (14 sequential shades cannot be told apart in
        // a legend); the reference lines keep a legend.
        let panel = |y: String, scale: f64, f: fn(&Profile) -> &Vec<f64>| {
            let mut p = Panel::new("x [m]", y).legend(true).curve_labels(true);
            for (k, prof) in profs.iter().enumerate() {
                let pts = prof.x.iter().zip(f(prof)).map(|(&x, &v)| (x, v / scale)).collect();
                p = p.with_series(
                    Series::line(figure_units::time_value(prof.time), pts).color(sequential_color(k, n)).width(1),
                );
            }
            p
        };
        let gpa = figure_units::pressure(PAPER_CJ_PRESSURE);
        let key = real_slab(real);
        let particles = key.as_ref().map_or("null".to_string(), |k| k.particles_in_charge.to_string());
        // A horizontal reference line at pressure p [Pa], labelled with its value in GPa.
        let pressure_line =
            |name: &str, p: f64| hline(&format!("{name} {} GPa", figure_units::number(gpa.of(p))), gpa.of(p), 0.0, x1);
        let fig1 = Figure::new(
            format!("Fig. 1: pressure along the TNT slab, real detonation model, {particles} particles"),
            1400,
            800,
        )
        .with_panel(
            panel(gpa.axis("pressure"), gpa.factor, |p| &p.pressure)
                .with_series(pressure_line("C-J pressure", PAPER_CJ_PRESSURE).dashed().color(crate::plot::Rgb(0, 0, 0)))
                .with_series(
                    pressure_line("artificial model", PAPER_ARTIFICIAL_PRESSURE)
                        .dotted()
                        .color(crate::plot::Rgb(200, 0, 0)),
                ),
        );
        save("fig1_pressure", "Fig. 1: pressure along the slab at 1, 2, …, 14 µs (real model); dashed: C-J pressure; dotted: the artificial model's pressure.", fig1)?;
        let rho0 = key.as_ref().map_or(0.0, |k| k.mass.initial_kg_m2) / x1.max(1e-30);
        let fig2 = Figure::new("Fig. 2: density along the TNT slab, real detonation model", 1400, 800).with_panel(
            panel("density [kg/m³]".into(), 1.0, |p| &p.density).with_series(
                hline("artificial model (rho0)", rho0, 0.0, x1).dotted().color(crate::plot::Rgb(200, 0, 0)),
            ),
        );
        save(
            "fig2_density",
            "Fig. 2: density along the slab (real model); dotted: the artificial model's density ρ0.",
            fig2,
        )?;
        let fig3 = Figure::new("Fig. 3: velocity along the TNT slab, real detonation model", 1400, 800)
            .with_panel(panel("velocity [m/s]".into(), 1.0, |p| &p.velocity));
        save(
            "fig3_velocity",
            "Fig. 3: particle velocity along the slab (real model); the artificial model starts at rest.",
            fig3,
        )?;
        // Extra: the last profile over the exact Taylor wave.
        if let (Some(last), Ok(wave)) = (profs.last(), crate::analysis::slab::taylor_wave(&real.case).map(|(w, _)| w)) {
            let xs: Vec<f64> = (0..=2000).map(|k| x1 * k as f64 / 2000.0).collect();
            let ex: Vec<_> = xs.iter().map(|&x| wave.sample(x, last.time)).collect();
            // The same slab at h = 2 Δx (the study's first variant of the slab), drawn over it
            // when that run is in the study.
            let h2 = super::variants(done, "slab_detonation", "real")
                .first()
                .and_then(|(d, _)| profiles(d).ok())
                .and_then(|p| p.into_iter().rev().find(|p| (p.time - last.time).abs() < 1e-9));
            let n_seed = &particles;
            let panel = |y: String,
                         scale: f64,
                         pick: fn(&Profile) -> &Vec<f64>,
                         f: &dyn Fn(&undex_core::reference::taylor_wave::WaveState) -> f64| {
                let mut p = Panel::new("x [m]", y).legend(true).with_series(
                    Series::line(
                        format!("SPH, h = 1.5 dx (seed), {n_seed} particles"),
                        last.x.iter().zip(pick(last)).map(|(&x, &v)| (x, v / scale)).collect(),
                    )
                    .markers()
                    .color(categorical_color(0)),
                );
                if let Some(h2) = &h2 {
                    p = p.with_series(
                        Series::line(
                            format!("SPH, h = 2 dx, beta burn, {} particles", h2.x.len()),
                            h2.x.iter().zip(pick(h2)).map(|(&x, &v)| (x, v / scale)).collect(),
                        )
                        .color(categorical_color(2)),
                    );
                }
                p.with_series(
                    Series::line(
                        "exact CJ detonation + Taylor wave",
                        xs.iter().zip(&ex).map(|(&x, e)| (x, f(e) / scale)).collect(),
                    )
                    .color(categorical_color(1)),
                )
            };
            let fig = Figure::new(
                format!(
                    "Slab at {} against the exact CJ detonation with its Taylor wave",
                    figure_units::time_value(last.time)
                ),
                1500,
                500,
            )
            .with_panel(panel(gpa.axis("pressure"), gpa.factor, |p| &p.pressure, &|e| e.pressure))
            .with_panel(panel("density [kg/m³]".into(), 1.0, |p| &p.density, &|e| e.density))
            .with_panel(panel("velocity [m/s]".into(), 1.0, |p| &p.velocity, &|e| e.velocity))
            .columns(3);
            save("fig_taylor_wave", "Beyond the paper: the 14 µs profile against the exact solution (CJ state from the JWL set; rigid wall at x = 0), at the seed's h = 1.5 Δx and at h = 2 Δx.", fig)?;
        }
    }
    // Fig. 4: slab peak pressures; Fig. 5: history at R/a = 2.5.
    if let (Some(r), Some(a)) = (find(done, "slab_in_water", "real"), find(done, "slab_in_water", "artificial")) {
        let (pr, pa) = (peaks(r), peaks(a));
        let pu = figure_units::pressure(pr.iter().chain(&pa).map(|q| q.1).fold(0.0, f64::max));
        let scaled = |v: &[(f64, f64)]| v.iter().map(|&(q, p)| (q, pu.of(p))).collect::<Vec<_>>();
        let fig4 = Figure::new("Fig. 4: peak pressure in the water, TNT slab", 1100, 700).with_panel(
            Panel::new("R/a [-]", pu.axis("peak pressure"))
                .y_log()
                .legend(true)
                .with_series(Series::line("real detonation model", scaled(&pr)).color(categorical_color(0)))
                .with_series(Series::line("real (gauges)", scaled(&pr)).markers().color(categorical_color(0)))
                .with_series(
                    Series::line("artificial detonation model", scaled(&pa)).dashed().color(categorical_color(1)),
                )
                .with_series(Series::line("artificial (gauges)", scaled(&pa)).markers().color(categorical_color(1))),
        );
        save(
            "fig4_slab_peak_pressure",
            "Fig. 4: peak pressure in the water against distance from the detonation end (a = 0.1 m), both models.",
            fig4,
        )?;
        let (hr, ha) = (gauge_history(r, "R/a=2.5")?, gauge_history(a, "R/a=2.5")?);
        let tu = figure_units::time(hr.iter().chain(&ha).map(|q| q.0).fold(0.0, f64::max));
        let pu = figure_units::pressure(hr.iter().chain(&ha).map(|q| q.1).fold(0.0, f64::max));
        let scaled = |v: &[(f64, f64)]| v.iter().map(|&(t, p)| (tu.of(t), pu.of(p))).collect::<Vec<_>>();
        let fig5 = Figure::new("Fig. 5: pressure history at R/a = 2.5 (0.25 m), TNT slab", 1100, 700).with_panel(
            Panel::new(tu.axis("time"), pu.axis("pressure"))
                .legend(true)
                .with_series(Series::line("real detonation model", scaled(&hr)).color(categorical_color(0)))
                .with_series(
                    Series::line("artificial detonation model", scaled(&ha)).dashed().color(categorical_color(1)),
                ),
        );
        save("fig5_slab_history_2.5a", "Fig. 5: pressure history at R/a = 2.5, both models.", fig5)?;
    }
    // Fig. 6: sphere, log-log with Penney-Dasgupta and Cole.
    if let (Some(r), Some(a)) = (find(done, "sphere", "real"), find(done, "sphere", "artificial")) {
        let k = water(r);
        let (ca, w) = (k.as_ref().map_or(1.0, |k| k.charge_size_m), k.and_then(|k| k.charge_mass_kg).unwrap_or(137.0));
        let ras: Vec<f64> = (0..=200).map(|i| 10f64.powf(2.0 * i as f64 / 200.0)).collect();
        let mpa = figure_units::pressure(1e6);
        let scaled = |v: Vec<(f64, f64)>| v.into_iter().map(|(q, p)| (q, mpa.of(p))).collect::<Vec<_>>();
        let pd: Vec<(f64, f64)> =
            ras.iter().filter_map(|&q| Some((q, mpa.of(penney_dasgupta_peak_pressure(w, q * ca)?)))).collect();
        let mut panel = Panel::new("R/a [-]", mpa.axis("peak pressure"))
            .log_log()
            .legend(true)
            .with_series(Series::line("real detonation model (SPH)", scaled(peaks(r))).color(categorical_color(0)))
            .with_series(
                Series::line("artificial detonation model (SPH)", scaled(peaks(a)))
                    .dashed()
                    .color(categorical_color(1)),
            )
            .with_series(Series::line("Penney-Dasgupta (as in the seed)", pd).dotted().color(categorical_color(2)));
        // The same sphere with a converged far field (Riemann solver in the water,
        // h = 2 Δr), where the study has it: thicker lines of their own colours.
        if let (Some(fr), Some(fa)) =
            (find(done, "sphere_far_field", "real"), find(done, "sphere_far_field", "artificial"))
        {
            panel = panel
                .with_series(
                    Series::line("real, converged far field", scaled(peaks(fr))).color(categorical_color(4)).width(3),
                )
                .with_series(
                    Series::line("artificial, converged far field", scaled(peaks(fa)))
                        .dashed()
                        .color(categorical_color(5))
                        .width(3),
                );
        }
        if let Some((r0, r1)) = cole_valid_range(w) {
            let cole: Vec<(f64, f64)> = ras
                .iter()
                .filter(|&&q| q * ca >= r0 && q * ca <= r1)
                .filter_map(|&q| Some((q, mpa.of(cole_peak_pressure(w, q * ca)?))))
                .collect();
            panel = panel.with_series(
                Series::line("Cole's empirical fit to experiments (validity range)", cole)
                    .color(categorical_color(3))
                    .width(3),
            );
        }
        let fig6 =
            Figure::new(format!("Fig. 6: peak pressure in the water, {w} kg TNT sphere"), 1100, 800).with_panel(panel);
        save("fig6_sphere_peak_pressure", "Fig. 6: peak pressure against distance from the charge centre (a = charge radius), both models, Penney-Dasgupta and Cole's similitude curve over its validity range; thicker lines, the sphere with a converged far field (Riemann solver in the water, h = 2 Δr) where the study runs it.", fig6)?;
    }
    // Beyond the paper: the ratio real / artificial, one line and its gauges per job.
    let pairs = [
        ("slab (a = charge length)", "slab gauges", ratios(done, "slab_in_water")),
        ("sphere (a = charge radius)", "sphere gauges", ratios(done, "sphere")),
        ("sphere, converged far field", "converged far-field gauges", ratios(done, "sphere_far_field")),
    ];
    if pairs.iter().any(|p| !p.2.is_empty()) {
        let max_ra = pairs.iter().flat_map(|p| p.2.iter()).map(|x| x.0).fold(1.0, f64::max);
        let mut panel = Panel::new("R/a [-]", "p_m(real) / p_m(artificial) [-]").x_log().legend(true);
        for (k, (line, gauges, q)) in pairs.into_iter().enumerate() {
            if q.is_empty() {
                continue;
            }
            panel = panel
                .with_series(Series::line(line, q.clone()).color(categorical_color(k)))
                .with_series(Series::line(gauges, q).markers().color(categorical_color(k)));
        }
        let panel = panel
            .with_series(hline("±5 %", 1.05, 1.0, max_ra).dotted().color(crate::plot::Rgb(90, 90, 90)))
            .with_series(Series::new(vec![(1.0, 0.95), (max_ra, 0.95)]).dotted().color(crate::plot::Rgb(90, 90, 90)));
        let fig = Figure::new("Peak pressure ratio, real / artificial detonation model", 1100, 700).with_panel(panel);
        save(
            "fig_ratio_real_artificial",
            "Beyond the paper: ratio of the peak pressures of the two models, both geometries and the sphere with a converged far field; dotted: ±5 %.",
            fig,
        )?;
    }
    Ok(out)
}
