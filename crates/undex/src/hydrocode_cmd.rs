//! `undex reference hydrocode`: run a 1D case file with the Lagrangian finite-difference
//! hydrocode (`undex_core::reference::lagrangian_hydrocode`), the cross-code check of the
//! SPH. Materials, regions, initial states, boundaries, detonation, gauges and end time
//! come from the case (through the ordinary case loader); the SPH scheme settings do not
//! apply. Outputs (SI units): gauges.csv (time_s, then one column per gauge in Pa, as
//! undex's) and peaks.json; with several zone widths, one folder per width and a
//! convergence table (observed order, Richardson extrapolation).

use crate::case::line::cell_widths;
use crate::case::schema::{BoundaryKind, GeometryKind, Side};
use crate::case::Case;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;
use undex_core::reference::lagrangian_hydrocode::{ArtificialViscosity, End, Geometry, Hydrocode, Setup};

/// Courant number of the hydrocode runs (its own stability rule, not the case's SPH one).
pub const CFL: f64 = 0.5;

/// Most zones a run may have.
pub const MAX_ZONES: usize = 20_000_000;

/// One gauge's result.
#[derive(Clone, Debug, Serialize)]
pub struct GaugePeak {
    pub name: String,
    pub position_m: f64,
    /// "fixed" (pressure interpolated at the position) or "lagrangian" (the zone first there).
    pub kind: &'static str,
    /// R/a, where the case's analysis gives the charge size a.
    pub r_over_a: Option<f64>,
    pub peak_pressure_pa: f64,
    pub peak_time_s: f64,
}

/// One run's summary (peaks.json).
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    pub code: &'static str,
    pub case: String,
    pub geometry: &'static str,
    /// The uniform zone width asked for \[m\]; `None`: the case's own particle spacing.
    pub zone_m: Option<f64>,
    pub zones: usize,
    pub viscosity: &'static str,
    pub cfl: f64,
    pub end_time_s: f64,
    pub steps: u64,
    pub wall_time_s: f64,
    /// (E(t_end) − E(0)) / E(0), E = Σ m e + Σ M v²/2.
    pub energy_relative_change: f64,
    pub gauges: Vec<GaugePeak>,
}

/// Set up the hydrocode for a case: zones of `zone_m` \[m\] in each region (rounded to a
/// whole number per region) or, with `None`, one zone per SPH particle of the case.
pub fn setup(case: &Case, zone_m: Option<f64>, viscosity: ArtificialViscosity) -> Result<Setup, String> {
    let spec = &case.spec;
    let geometry = match case.geometry() {
        GeometryKind::Planar => Geometry::Planar,
        GeometryKind::Spherical => Geometry::Spherical,
        GeometryKind::Axisymmetric => return Err("the hydrocode is one-dimensional; an axisymmetric case is 2D".into()),
    };
    if let Some(dx) = zone_m {
        if !(dx.is_finite() && dx > 0.0) {
            return Err(format!("--zone-m must be a positive number of metres, got {dx}"));
        }
    }
    let mut order: Vec<usize> = (0..spec.regions.len()).collect();
    order.sort_by(|&a, &b| spec.regions[a].x_min().total_cmp(&spec.regions[b].x_min()));
    let line = case.line()?;
    let (lo, hi) = (line.extent.min[0], line.extent.max[0]);
    let span = hi - lo;
    for w in order.windows(2) {
        let (a, b) = (&spec.regions[w[0]], &spec.regions[w[1]]);
        if b.x_min() - a.x_max() > 1e-12 * span {
            return Err(format!(
                "region[{}] starts {:e} m after region[{}] ends: the hydrocode has no vacuum gaps between regions",
                w[1],
                b.x_min() - a.x_max(),
                w[0]
            ));
        }
    }
    let mut ends = [End::Free, End::Free];
    for (i, b) in spec.boundaries.iter().enumerate() {
        let end = if b.side == Side::Min { lo } else { hi };
        if let Some(p) = b.position_m {
            if (p - end).abs() > 1e-12 * span.max(end.abs()) {
                return Err(format!(
                    "boundary[{i}] is at {p} m, away from the material's end {end} m: the hydrocode has walls only at the material's ends"
                ));
            }
        }
        ends[b.side as usize] = match b.kind {
            BoundaryKind::Symmetry => End::Wall,
            BoundaryKind::Free => End::Free,
            BoundaryKind::Pressure | BoundaryKind::NonReflecting => {
                return Err(format!(
                    "boundary[{i}]: the hydrocode has walls and free ends only, not \"pressure\" or \"non_reflecting\" ends"
                ))
            }
        };
    }
    let (mut nodes, mut velocity) = (vec![lo], Vec::new());
    let (mut density, mut energy, mut material) = (Vec::new(), Vec::new(), Vec::new());
    let mut zone_velocity = Vec::new();
    for &k in &order {
        let r = &spec.regions[k];
        let length = r.x_max() - r.x_min();
        let widths = match zone_m {
            Some(dx) => {
                let n = (length / dx).round().max(1.0);
                if n > MAX_ZONES as f64 {
                    return Err(format!("--zone-m {dx} m gives {n:e} zones in region[{k}]; at most {MAX_ZONES}"));
                }
                vec![length / n; n as usize]
            }
            None => cell_widths(r, length),
        };
        // the region's uniform initial state, as the case builder made it
        let p = line
            .particles
            .iter()
            .find(|p| (r.x_min()..=r.x_max()).contains(&p.position[0]))
            .ok_or_else(|| format!("region[{k}] has no particles"))?;
        let mut x = r.x_min();
        for w in widths {
            x += w;
            nodes.push(x);
            density.push(p.density);
            energy.push(p.specific_energy);
            material.push(p.material);
            zone_velocity.push(p.velocity[0]);
        }
        *nodes.last_mut().expect("a node") = r.x_max();
    }
    if density.len() > MAX_ZONES {
        return Err(format!("{} zones; at most {MAX_ZONES}", density.len()));
    }
    let n = density.len();
    for i in 0..=n {
        let inner = if i > 0 { zone_velocity[i - 1] } else { zone_velocity[0] };
        let outer = if i < n { zone_velocity[i] } else { zone_velocity[n - 1] };
        velocity.push(0.5 * (inner + outer));
    }
    Ok(Setup {
        geometry,
        nodes,
        velocity,
        density,
        specific_energy: energy,
        material,
        materials: case.materials.clone(),
        detonation: case.line()?.detonation.clone(),
        burn_length_factor: case.scheme.h_factor,
        ends,
        viscosity,
        cfl: CFL,
    })
}

/// The viscosity named on the command line.
pub fn viscosity(name: &str) -> Result<(ArtificialViscosity, &'static str), String> {
    match name {
        "standard" => Ok((ArtificialViscosity::STANDARD, "standard")),
        "limited" => Ok((ArtificialViscosity::LIMITED, "limited")),
        other => Err(format!("--viscosity {other}: allowed: standard, limited")),
    }
}

/// Run a case from its set-up (`setup`); returns the summary and gauges.csv.
pub fn run(
    case: &Case,
    s: Setup,
    zone_m: Option<f64>,
    viscosity_name: &'static str,
) -> Result<(RunSummary, String), String> {
    let geometry = if s.geometry == Geometry::Planar { "planar" } else { "spherical" };
    let mut code = Hydrocode::new(s)?;
    let a = case.spec.analysis.as_ref().and_then(|an| an.charge_size_m);
    let probes: Vec<(f64, Option<usize>)> = case
        .gauges
        .iter()
        .map(|g| (g.position[0], g.particle.and_then(|_| code.zone_initially_at(g.position[0]))))
        .collect();
    let sample = |c: &Hydrocode, k: usize| match probes[k] {
        (_, Some(z)) => c.pressure()[z],
        (x, None) => c.pressure_at(x).unwrap_or(0.0),
    };
    let mut peaks = vec![(f64::NEG_INFINITY, 0.0); probes.len()];
    let mut csv = String::from("time_s");
    for g in &case.gauges {
        let _ = write!(csv, ",{}", g.name);
    }
    csv.push('\n');
    let write_row = |csv: &mut String, c: &Hydrocode| {
        let _ = write!(csv, "{:e}", c.time());
        for k in 0..probes.len() {
            let _ = write!(csv, ",{:e}", sample(c, k));
        }
        csv.push('\n');
    };
    for (k, peak) in peaks.iter_mut().enumerate() {
        *peak = (sample(&code, k), 0.0);
    }
    write_row(&mut csv, &code);
    let end = case.end_time();
    let interval = case.spec.output.gauge_interval_s.unwrap_or(end / 5000.0);
    let mut next_row = interval;
    let e0 = code.total_energy();
    let started = Instant::now();
    code.advance_to(end, case.spec.time.max_steps, |c| {
        for (k, peak) in peaks.iter_mut().enumerate() {
            let p = sample(c, k);
            if p > peak.0 {
                *peak = (p, c.time());
            }
        }
        if c.time() >= next_row * (1.0 - 1e-12) || c.time() >= end {
            write_row(&mut csv, c);
            while next_row <= c.time() * (1.0 + 1e-12) {
                next_row += interval.max(f64::MIN_POSITIVE);
            }
        }
    })?;
    let gauges = case
        .gauges
        .iter()
        .zip(&peaks)
        .map(|(g, &(p, t))| GaugePeak {
            name: g.name.clone(),
            position_m: g.position[0],
            kind: if g.particle.is_some() { "lagrangian" } else { "fixed" },
            r_over_a: a.map(|a| g.position[0] / a),
            peak_pressure_pa: p,
            peak_time_s: t,
        })
        .collect();
    let summary = RunSummary {
        code: "undex lagrangian_hydrocode (1D staggered-grid finite differences)",
        case: case.name().to_string(),
        geometry,
        zone_m,
        zones: code.zones(),
        viscosity: viscosity_name,
        cfl: CFL,
        end_time_s: end,
        steps: code.steps(),
        wall_time_s: started.elapsed().as_secs_f64(),
        energy_relative_change: (code.total_energy() - e0) / e0,
        gauges,
    };
    Ok((summary, csv))
}

/// The peaks table of a run, for standard output.
pub fn peaks_table(s: &RunSummary) -> String {
    let mut t = String::new();
    let width = s.zone_m.map(|dx| format!("{dx} m zones")).unwrap_or_else(|| "the case's spacing".into());
    let _ = writeln!(
        t,
        "{}: {} zones ({width}), {} viscosity, {} steps, {:.2} s, energy {:+.2e}",
        s.case, s.zones, s.viscosity, s.steps, s.wall_time_s, s.energy_relative_change
    );
    let _ = writeln!(t, "{:<16} {:>12} {:>8} {:>16} {:>14}", "gauge", "position_m", "R/a", "peak_pa", "peak_time_s");
    for g in &s.gauges {
        let ra = g.r_over_a.map(|v| format!("{v:.3}")).unwrap_or_else(|| "-".into());
        let _ = writeln!(
            t,
            "{:<16} {:>12.6} {:>8} {:>16.6e} {:>14.6e}",
            g.name, g.position_m, ra, g.peak_pressure_pa, g.peak_time_s
        );
    }
    t
}

/// One gauge across a resolution study.
#[derive(Clone, Debug, Serialize)]
pub struct GaugeConvergence {
    pub name: String,
    pub r_over_a: Option<f64>,
    /// Peaks \[Pa\], coarse to fine, in the order of `zone_m`.
    pub peak_pressure_pa: Vec<f64>,
    /// Observed order from the three finest grids (needs a constant refinement ratio).
    pub observed_order: Option<f64>,
    /// Richardson extrapolation p_f + (p_f − p_m)/(ρ^q − 1) from the two finest \[Pa\].
    pub richardson_pa: Option<f64>,
}

/// A resolution study (convergence.json).
#[derive(Clone, Debug, Serialize)]
pub struct Convergence {
    pub case: String,
    pub zone_m: Vec<f64>,
    pub viscosity: &'static str,
    pub gauges: Vec<GaugeConvergence>,
}

/// Observed order and Richardson value of the three finest of `runs` (coarse to fine).
pub fn convergence(runs: &[RunSummary]) -> Convergence {
    let zone_m: Vec<f64> = runs.iter().map(|r| r.zone_m.unwrap_or(f64::NAN)).collect();
    let m = runs.len();
    let ratio = if m >= 3 {
        let (r1, r2) = (zone_m[m - 3] / zone_m[m - 2], zone_m[m - 2] / zone_m[m - 1]);
        ((r1 / r2 - 1.0).abs() < 1e-6 && r2 > 1.0).then_some(r2)
    } else {
        None
    };
    let gauges = runs[0]
        .gauges
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let p: Vec<f64> = runs.iter().map(|r| r.gauges[k].peak_pressure_pa).collect();
            let (order, richardson) = match ratio {
                Some(rho) => {
                    let (c, md, f) = (p[m - 3], p[m - 2], p[m - 1]);
                    let q = ((md - c) / (f - md)).ln() / rho.ln();
                    if q.is_finite() && q > 0.0 {
                        (Some(q), Some(f + (f - md) / (rho.powf(q) - 1.0)))
                    } else {
                        (None, None)
                    }
                }
                None => (None, None),
            };
            GaugeConvergence {
                name: g.name.clone(),
                r_over_a: g.r_over_a,
                peak_pressure_pa: p,
                observed_order: order,
                richardson_pa: richardson,
            }
        })
        .collect();
    Convergence { case: runs[0].case.clone(), zone_m, viscosity: runs[0].viscosity, gauges }
}

/// The convergence table, for standard output (peaks in MPa).
pub fn convergence_table(c: &Convergence) -> String {
    let mut t = String::new();
    let _ = write!(t, "{:<16} {:>8}", "gauge", "R/a");
    for dx in &c.zone_m {
        let _ = write!(t, " {:>12}", format!("{dx} m"));
    }
    let _ = writeln!(t, " {:>8} {:>14}   (peak pressures in MPa)", "order", "Richardson");
    for g in &c.gauges {
        let ra = g.r_over_a.map(|v| format!("{v:.3}")).unwrap_or_else(|| "-".into());
        let _ = write!(t, "{:<16} {:>8}", g.name, ra);
        for p in &g.peak_pressure_pa {
            let _ = write!(t, " {:>12.4}", p / 1e6);
        }
        let q = g.observed_order.map(|q| format!("{q:.2}")).unwrap_or_else(|| "-".into());
        let r = g.richardson_pa.map(|p| format!("{:.4}", p / 1e6)).unwrap_or_else(|| "-".into());
        let _ = writeln!(t, " {q:>8} {r:>14}");
    }
    t
}

/// Write one run's outputs into `dir`.
pub fn write_run(dir: &Path, summary: &RunSummary, csv: &str) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    let path = dir.join("gauges.csv");
    crate::output::write_atomic(&path, csv.as_bytes()).map_err(|e| io(&path, e))?;
    let path = dir.join("peaks.json");
    let json = serde_json::to_string_pretty(summary).expect("json");
    crate::output::write_atomic(&path, json.as_bytes()).map_err(|e| io(&path, e))
}

/// `undex reference hydrocode`: the exit code (0, 2 for what it refuses or cannot read,
/// 1 when an output cannot be written, 3 when a run fails).
pub fn command(
    case_path: &Path,
    sets: &[String],
    zone_m: &[f64],
    out: Option<&Path>,
    viscosity_name: &str,
    force: bool,
) -> i32 {
    use crate::exit_code::{EXIT_BAD_INPUT, EXIT_ERROR, EXIT_FAILED, EXIT_OK};
    let case = match crate::case::load_case(case_path, sets) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let (visc, visc_name) = match viscosity(viscosity_name) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let widths: Vec<Option<f64>> =
        if zone_m.is_empty() { vec![None] } else { zone_m.iter().map(|&d| Some(d)).collect() };
    if widths.len() > 1 && zone_m.windows(2).any(|w| w[1] >= w[0]) {
        eprintln!("error: --zone-m: give several widths from coarse to fine (decreasing), got {zone_m:?}");
        return EXIT_BAD_INPUT;
    }
    let mut setups = Vec::new();
    for &dx in &widths {
        match setup(&case, dx, visc) {
            Ok(s) => setups.push(s),
            Err(e) => {
                eprintln!("error: {}: the hydrocode cannot run this case: {e}", case_path.display());
                return EXIT_BAD_INPUT;
            }
        }
    }
    let default_dir = Path::new("runs").join(format!("{}-hydrocode", case.name()));
    let dir = out.unwrap_or(&default_dir);
    let non_empty = std::fs::read_dir(dir).map(|mut d| d.next().is_some()).unwrap_or(false);
    if non_empty && !force {
        eprintln!("error: {}: the output directory is not empty; use --force to write into it", dir.display());
        return EXIT_BAD_INPUT;
    }
    if dir.exists() && !dir.is_dir() {
        eprintln!("error: {}: exists and is not a directory", dir.display());
        return EXIT_BAD_INPUT;
    }
    // the runs of a study in parallel, one thread each
    let results: Vec<Result<(RunSummary, String), String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = setups
            .into_iter()
            .zip(&widths)
            .map(|(s, &dx)| {
                let case = &case;
                scope.spawn(move || run(case, s, dx, visc_name))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err("a run panicked".into()))).collect()
    });
    let mut summaries = Vec::new();
    for (r, dx) in results.into_iter().zip(&widths) {
        let (summary, csv) = match r {
            Ok(x) => x,
            Err(e) => {
                eprintln!("error: {}: the hydrocode run failed: {e}", case.name());
                return EXIT_FAILED;
            }
        };
        let run_dir = match dx {
            Some(d) if widths.len() > 1 => dir.join(format!("zone_{d}m")),
            _ => dir.to_path_buf(),
        };
        if let Err(e) = write_run(&run_dir, &summary, &csv) {
            eprintln!("error: {e}");
            return EXIT_ERROR;
        }
        print!("{}", peaks_table(&summary));
        println!("outputs in {}", run_dir.display());
        summaries.push(summary);
    }
    if summaries.len() > 1 {
        let c = convergence(&summaries);
        println!("resolution study ({} viscosity):", c.viscosity);
        print!("{}", convergence_table(&c));
        let path = dir.join("convergence.json");
        if let Err(e) = crate::output::write_atomic(&path, serde_json::to_string_pretty(&c).expect("json").as_bytes()) {
            eprintln!("error: {}: {e}", path.display());
            return EXIT_ERROR;
        }
    }
    EXIT_OK
}
