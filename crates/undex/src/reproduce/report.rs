//! report.md and summary.json of `undex reproduce`.

use super::claims::{agreement_distance, evaluate, ratios, Checked};
use super::study::Study;
use super::{artificial_slab, find, real_slab, variants, water, Done};
use crate::output::write_atomic;
use crate::summary::{Conservation, Machine, Provenance, Status};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// summary.json of a study (its fields in alphabetical order, as it has always been written).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StudySummary {
    pub claims: Vec<Checked>,
    pub figures: Vec<FigureEntry>,
    pub machine: Machine,
    pub paper: String,
    pub provenance: Provenance,
    pub quick: bool,
    pub ratio_real_over_artificial: Ratios,
    pub run_time_s: f64,
    pub runs: Vec<RunEntry>,
    pub study: StudyFile,
    pub undex_version: String,
    pub workers: usize,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FigureEntry {
    pub caption: String,
    pub name: String,
    pub path: String,
    pub svg_path: String,
}

/// p_m(real)/p_m(artificial) against R/a, and from where on they agree within 5 %.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Ratios {
    pub agreement_within_5_percent_beyond_r_over_a: Agreement,
    pub slab_in_water: Vec<(f64, f64)>,
    pub sphere: Vec<(f64, f64)>,
    pub sphere_far_field: Vec<(f64, f64)>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Agreement {
    pub slab_in_water: Option<f64>,
    pub sphere: Option<f64>,
    pub sphere_far_field: Option<f64>,
}

/// One run of the study, with its key numbers (as in its own summary.json).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunEntry {
    /// Why the run's analysis failed (then no key numbers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_error: Option<String>,
    pub conservation: Option<Conservation>,
    /// As in the run's summary.json: `"analysis"` and `"key_numbers"`.
    #[serde(flatten, with = "crate::summary::tagged")]
    pub key_numbers: Option<crate::analysis::KeyNumbers>,
    pub particle_steps_per_s: f64,
    pub particles: usize,
    pub run: String,
    pub status: Status,
    pub steps: u64,
    pub summary: String,
    pub wall_time_s: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StudyFile {
    pub builtin: bool,
    pub path: String,
    pub sha256: String,
}

fn g(v: impl Into<Option<f64>>) -> String {
    match v.into() {
        Some(x) if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-2) => format!("{x:.4e}"),
        Some(x) => format!("{x:.4}"),
        None => "—".into(),
    }
}

/// A value in `unit` (its factor in SI), 4 significant digits: "101.5", "14103", "—".
fn in_unit(v: impl Into<Option<f64>>, factor: f64) -> String {
    v.into().map(|x| crate::figure_units::number(x / factor)).unwrap_or("—".into())
}

/// A text for a Markdown table cell: a `|` in it (as in |p/p_Cole − 1|) would end the cell.
fn cell(v: &str) -> String {
    v.replace('|', "\\|")
}

/// Yes/no for a flag, "—" where it was not measured (raw true/false/null read as code).
fn yes_no(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "yes",
        Some(false) => "no",
        None => "—",
    }
}

/// A small relative change, in scientific notation (energy drifts of 1e-5 would read
/// "+0.00 %").
fn rel(v: Option<f64>) -> String {
    v.map(|x| format!("{x:+.1e}")).unwrap_or("—".into())
}

fn pct(v: Option<f64>) -> String {
    v.map(|x| format!("{:+.2} %", x * 100.0)).unwrap_or("—".into())
}

/// Front peak, plateau and L1 rows of one real-model slab run, labelled with its set-up.
fn slab_rows(w: &mut String, d: &Done, setup: &str) {
    let k = real_slab(d);
    let k = k.as_ref();
    if let Some((k, f)) = k.and_then(|k| Some((k, k.fronts.last()?))) {
        let _ = writeln!(
            w,
            "| front peak pressure at {:.0} µs, {setup}, {} particles [Pa] | {} | {} | {} | CJ state of the JWL set (Rayleigh line tangent to the Hugoniot) |",
            f.time_s * 1e6,
            k.particles_in_charge,
            g(f.peak_pressure_pa),
            g(k.cj.pressure_pa),
            pct(Some(f.peak_over_cj - 1.0))
        );
    }
    let plateau = k.and_then(|k| k.plateau.as_ref());
    let _ = writeln!(
        w,
        "| stagnant plateau pressure, {setup} [Pa] | {} | {} | {} | Taylor wave, rigid wall (x < 0.522 D t) |",
        g(plateau.map(|p| p.sph_mean_pressure_pa)),
        g(plateau.map(|p| p.exact_pressure_pa)),
        pct(plateau.map(|p| p.relative_error))
    );
    let _ = writeln!(
        w,
        "| L1 relative pressure error over the slab, {setup} | {} | 0 | — | exact CJ detonation + Taylor wave |",
        pct(k.and_then(|k| k.l1_relative_pressure_error))
    );
}

/// The equation of state of a material with its constants, in SI units.
fn describe_eos(eos: &undex_core::eos::Eos) -> String {
    use crate::figure_units::number as n;
    use undex_core::eos::Eos;
    match eos {
        Eos::Jwl(j) => format!(
            "JWL: A = {} GPa, B = {} GPa, R1 = {}, R2 = {}, ω = {}, ρ0 = {} kg/m³",
            n(j.a / 1e9),
            n(j.b / 1e9),
            n(j.r1),
            n(j.r2),
            n(j.omega),
            n(j.rho0)
        ),
        Eos::WaterPolynomial(w) => format!(
            "polynomial water: A1 = {} GPa, A2 = {} GPa, A3 = {} GPa, B0 = {}, B1 = {}, ρ0 = {} kg/m³{}",
            n(w.a1 / 1e9),
            n(w.a2 / 1e9),
            n(w.a3 / 1e9),
            n(w.b0),
            n(w.b1),
            n(w.rho0),
            w.pressure_floor.map(|f| format!(", pressure floor {} Pa", n(f))).unwrap_or_default()
        ),
        Eos::Tait(t) => format!(
            "Tait water: n = {}, B = {} MPa, ρ0 = {} kg/m³{}",
            n(t.n),
            n(t.b / 1e6),
            n(t.rho0),
            t.pressure_floor.map(|f| format!(", pressure floor {} Pa", n(f))).unwrap_or_default()
        ),
        Eos::MieGruneisen(m) => format!(
            "Mie–Grüneisen (Us = c0 + s up): c0 = {} m/s, s = {}, Γ0 = {}, ρ0 = {} kg/m³{}",
            n(m.c0),
            n(m.s),
            n(m.gamma0),
            n(m.rho0),
            m.pressure_floor.map(|f| format!(", pressure floor {} Pa", n(f))).unwrap_or_default()
        ),
        Eos::IdealGas(g) => format!("ideal gas: γ = {}", n(g.gamma)),
    }
}

/// How a run's pairs dissipate: the paper's viscosity, or the Riemann solver (on the
/// pairs with a particle of the listed materials; the others keep the viscosity).
fn dissipation(v: &crate::case::schema::ViscositySpec) -> String {
    match (v.model, &v.riemann_materials) {
        (crate::case::schema::ViscosityModel::Monaghan, _) => "Monaghan viscosity".to_string(),
        (_, None) => "Riemann solver".to_string(),
        (_, Some(m)) => format!("Riemann solver on pairs with {}; viscosity elsewhere", m.join(", ")),
    }
}

/// The methods: the scheme every run shares, then each run's settings and its materials,
/// all read from the cases as run (so `--set` and `--quick` show).
fn methods(w: &mut String, done: &[Done]) {
    use crate::case::schema::{ConductionModel, DensityKind, FormulationKind, SmoothingLengthKind};
    use crate::figure_units::number as n;
    let _ = writeln!(w, "\n## Methods\n");
    let _ = writeln!(
        w,
        "Every run solves the 1D Euler equations (planar, or spherically symmetric with r² volume factors) with \
         the paper's SPH: cubic-spline kernel, Monaghan's artificial viscosity (linear α and quadratic β terms, \
         μ = h v·x/(x² + η²), η a fraction η/h of h), leapfrog (kick–drift) time stepping with the CFL limit of the paper, \
         a symmetry plane (mirror particles) at the charge's initiation end or centre and a free outer end. \
         The real detonation model lights each explosive particle when the front, moving at the detonation \
         velocity D from the initiation point, reaches it (burn fraction F, p = F·p_JWL); the artificial model \
         starts the whole charge as products at ρ0 and E0. Each run's settings, where they depart from the \
         paper's (h = 1.5 Δx, CFL 0.3, continuity density, the paper's equations, the viscosity on every pair; \
         the Riemann solver is Parshikov & Medin's (2002) pairwise acoustic one in the place of the viscosity):\n"
    );
    let _ = writeln!(
        w,
        "| run | geometry | particles | density | equations | h/Δx | h law | CFL | pair dissipation | α | β | η/h | heat conduction | burn | end [ms] |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for d in done {
        let (sc, spec) = (&d.case.spec.scheme, &d.case.spec);
        let v = &sc.viscosity;
        let burn = match &spec.detonation {
            Some(det) if det.model == crate::case::schema::DetonationKind::Real => match det.burn {
                crate::case::schema::BurnKind::Instant => "programmed, instant".to_string(),
                crate::case::schema::BurnKind::Ramp => format!("programmed, ramp over {} h", n(det.ramp_width_h)),
                crate::case::schema::BurnKind::RampBeta => {
                    format!("programmed, ramp over {} h, β-burn", n(det.ramp_width_h))
                }
            },
            Some(_) => "constant volume".to_string(),
            None => "—".to_string(),
        };
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            d.job.label(),
            format!("{:?}", d.case.geometry()).to_lowercase(),
            d.case.particle_count(),
            match sc.density {
                DensityKind::Continuity => "continuity",
                DensityKind::Summation => "summation",
            },
            match sc.formulation {
                FormulationKind::Standard => "paper's",
                FormulationKind::DensityWeighted => "density-weighted (Colagrossi & Landrini 2003)",
            },
            n(sc.h_factor),
            match sc.smoothing_length {
                SmoothingLengthKind::Variable => "variable",
                SmoothingLengthKind::Constant => "constant",
                SmoothingLengthKind::VariableNotBelowInitial => "variable, not below initial",
            },
            n(sc.cfl),
            dissipation(v),
            n(v.alpha),
            n(v.beta),
            n(v.eta_factor),
            match sc.conduction.model {
                ConductionModel::None => "none".to_string(),
                ConductionModel::Price2008 => format!("Price 2008, α_u = {}", n(sc.conduction.alpha_u)),
            },
            burn,
            n(spec.time.end_s * 1e3),
        );
    }
    let _ = writeln!(w, "\nMaterials (SI units; the same in every run that uses them):\n");
    let mut seen: Vec<String> = Vec::new();
    for m in done.iter().flat_map(|d| d.case.materials.iter()) {
        if seen.contains(&m.name) {
            continue;
        }
        seen.push(m.name.clone());
        let det = m
            .explosive
            .as_ref()
            .map(|x| {
                format!(
                    "; D = {} m/s, E0 = {} MJ/kg, ρ0 = {} kg/m³",
                    n(x.detonation_velocity),
                    n(x.specific_energy / 1e6),
                    n(x.density)
                )
            })
            .unwrap_or_default();
        let _ = writeln!(w, "- `{}`: {}{det}", m.name, describe_eos(&m.eos));
    }
}

/// Why each claim that does not hold fails, one paragraph per claim, numbered as in the
/// claims table, with the section of docs/validation.md that has the measurements.
fn reasons(w: &mut String, claims: &[Checked], quick: bool) {
    let failed: Vec<(usize, &Checked)> = claims.iter().enumerate().filter(|(_, c)| c.reason.is_some()).collect();
    if failed.is_empty() {
        return;
    }
    let _ = writeln!(
        w,
        "\nWhy the claims that do not hold fail{}:\n",
        if quick {
            " (the reasons found at the study's full resolution; quick mode's coarse runs fail more claims)"
        } else {
            ""
        }
    );
    for (k, c) in failed {
        let _ = writeln!(
            w,
            "- **Claim {} — {}.** {} Details: `{}`.",
            k + 1,
            c.verdict,
            c.reason.as_deref().unwrap_or(""),
            c.details.as_deref().unwrap_or("")
        );
    }
}

/// Write the report and the summary; returns the summary.
pub fn write(
    dir: &Path,
    study: &Study,
    done: &[Done],
    quick: bool,
    run_time: f64,
    workers: usize,
) -> Result<StudySummary, String> {
    let figures = super::figures::draw(dir, done)?;
    let claims = evaluate(done, &study.claims);
    let mut md = String::new();
    let w = &mut md;
    let _ = writeln!(w, "# undex: reproduction of Liu, Liu, Lam & Zong (2003)\n");
    let _ = writeln!(
        w,
        "*Comparative study of the real and artificial detonation models in underwater explosion simulations*, Electronic Modeling 25(2), 2003 — \
         the 1D TNT slab detonation, the slab in water and the 137 kg TNT sphere, each with the real (programmed burn) and the artificial \
         (constant volume) detonation model{}.\n",
        if find(done, "sphere_far_field", "real").is_some() {
            "; and, beyond the paper, the sphere once more with a far field that converges (the Riemann solver in the water, h = 2 Δr)"
        } else {
            ""
        }
    );
    let _ = writeln!(
        w,
        "Produced by `undex reproduce{}` (undex {}), {} runs, {:.1} s of run time on {} cores ({} runs at a time, one thread each). SI units throughout.{}\n",
        if quick { " --quick" } else { "" },
        env!("CARGO_PKG_VERSION"),
        done.len(),
        run_time,
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        workers,
        if quick { " **Quick mode: coarse resolutions, for a first look and for tests — not the paper's resolution.**" } else { "" }
    );
    methods(w, done);
    let _ = writeln!(w, "\n## The paper's claims\n");
    let _ = writeln!(w, "| # | claim (paper) | criterion | undex measured | verdict |\n|---|---|---|---|---|");
    for (k, c) in claims.iter().enumerate() {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | **{}** |",
            k + 1,
            cell(&c.claim),
            cell(&c.criterion),
            cell(&c.measured),
            cell(&c.verdict)
        );
    }
    reasons(w, &claims, quick);

    // Key numbers against references
    let _ = writeln!(w, "\n## Key numbers against references\n");
    let _ =
        writeln!(w, "| quantity | undex | reference | difference | source of the reference |\n|---|---|---|---|---|");
    if let Some(d) = find(done, "slab_detonation", "real") {
        slab_rows(w, d, "h = 1.5 Δx (seed)");
    }
    for (d, label) in variants(done, "slab_detonation", "real") {
        slab_rows(w, d, label);
    }
    if let Some(d) = find(done, "slab_detonation", "real") {
        let k = real_slab(d);
        let k = k.as_ref();
        if let Some((k, f)) = k.and_then(|k| Some((k, k.fronts.last()?))) {
            let _ = writeln!(
                w,
                "| front position at {:.0} µs [m] | {} | {} | {} m (tolerance {} m) | D·t, D = 6930 m/s |",
                f.time_s * 1e6,
                g(f.front_m),
                g(f.expected_front_m),
                g(f.front_error_m),
                g(k.front_tolerance_m)
            );
        }
        let mass = k.map(|k| &k.mass);
        let _ = writeln!(
            w,
            "| slab mass ∫ρ dx [kg/m²] | {} | {} | {} | ρ0 L (paper: equal shaded areas of Fig. 2) |",
            g(mass.map(|m| m.final_kg_m2)),
            g(mass.map(|m| m.initial_kg_m2)),
            pct(mass.map(|m| m.relative_error))
        );
        let _ = writeln!(
            w,
            "| total energy change (incl. E0), real slab | {} | 0 | — | energy conservation |",
            rel(d.outcome.summary.conservation.as_ref().and_then(|c| c.relative_energy_change))
        );
    }
    // The paper's initial pressure of the artificial model: the study's claim has it.
    let initial = study.claims.iter().find(|c| c.id == "artificial_initial_pressure");
    if let Some((d, p0)) =
        initial.and_then(|c| Some((find(done, &c.job, c.model.as_deref().unwrap_or("artificial"))?, c.reference_pa?)))
    {
        let p = artificial_slab(d).and_then(|k| k.initial_pressure_max_pa);
        let _ = writeln!(
            w,
            "| artificial model initial pressure [Pa] | {} | {} | {} | seed: JWL at ρ/ρ0 = 1 |",
            g(p),
            super::claims::num(p0),
            pct(p.map(|p| p / p0 - 1.0))
        );
    }
    if let Some(d) = find(done, "slab_in_water", "artificial") {
        let k = water(d).and_then(|k| k.interface_riemann);
        let k = k.as_ref();
        let _ = writeln!(w, "| first water shock pressure (slab, artificial, {}) [Pa] | {} | {} | {} | exact Riemann problem products/water |", k.and_then(|k| k.gauge.as_deref()).unwrap_or("?"), g(k.and_then(|k| k.first_water_shock_pressure_pa)), g(k.map(|k| k.contact_pressure_pa)), pct(k.and_then(|k| k.relative_error)));
    }
    // How far out the models agree, within the tolerance of the study's far-field claim.
    for name in ["slab_in_water", "sphere", "sphere_far_field"] {
        let Some(c) = study.claims.iter().find(|c| c.id == "far_field_agreement" && c.job == name) else {
            continue;
        };
        let tol = c.threshold("tolerance_percent").value;
        let q = ratios(done, name);
        if let Some(dist) = agreement_distance(&q, tol / 100.0) {
            let _ = writeln!(
                w,
                "| {name}: models agree within {} % beyond R/a | {dist} | 8–10 | — | paper |",
                super::claims::num(tol)
            );
        }
    }

    // Gauge tables
    for (study, title) in [
        ("slab_in_water", "TNT slab in water (a = 0.1 m; R from the detonation end)"),
        ("sphere", "137 kg TNT sphere in water (a = charge radius; R from the centre)"),
        (
            "sphere_far_field",
            "137 kg TNT sphere in water, converged far field (Riemann solver in the water, h = 2 Δr; a = charge radius; R from the centre)",
        ),
    ] {
        let (Some(r), Some(a)) = (find(done, study, "real"), find(done, study, "artificial")) else {
            continue;
        };
        let (gr, ga) = (
            water(r).map(|k| k.gauges).unwrap_or_default(),
            water(a).map(|k| k.gauges).unwrap_or_default(),
        );
        let _ = writeln!(w, "\n### Gauges: {title}\n");
        let _ = writeln!(
            w,
            "Gauges fixed in space (not following the material). p_m: peak pressure (the largest over every step); arrival: when p first reaches p_m/2; θ: from the peak \
             until p falls to p_m/e; I = ∫p dt and E = ∫p² dt/(ρ_w c_w), the impulse and energy flux density, from the \
             arrival to the peak + 6.7 θ (Cole's window), or to the run's end where that comes first.\n"
        );
        if matches!(study, "sphere" | "sphere_far_field") {
            let _ = writeln!(w, "| R/a | p_m real [MPa] | p_m artificial [MPa] | real/artificial | Cole [MPa] | real vs Cole | artificial vs Cole | Penney–Dasgupta [MPa] | real/PD | θ real [µs] | I real [kPa·s] | E real [kJ/m²] |\n|---|---|---|---|---|---|---|---|---|---|---|---|");
            for (x, y) in gr.iter().zip(&ga) {
                let ratio = x.peak_pressure_pa.zip(y.peak_pressure_pa).map(|(p, q)| p / q);
                let (sx, sy) = (x.similitude.as_ref(), y.similitude.as_ref());
                let cole_x = sx.and_then(|s| s.cole.as_ref());
                let _ = writeln!(
                    w,
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                    in_unit(x.r_over_a, 1.0),
                    in_unit(x.peak_pressure_pa, 1e6),
                    in_unit(y.peak_pressure_pa, 1e6),
                    ratio.map(|q| format!("{q:.3}")).unwrap_or("—".into()),
                    in_unit(cole_x.map(|c| c.peak_pressure_pa), 1e6),
                    pct(cole_x.map(|c| c.peak_deviation)),
                    pct(sy.and_then(|s| s.cole.as_ref()).map(|c| c.peak_deviation)),
                    in_unit(sx.and_then(|s| s.penney_dasgupta_peak_pa), 1e6),
                    sx.and_then(|s| s.peak_over_penney_dasgupta).map(|q| format!("{q:.3}")).unwrap_or("—".into()),
                    in_unit(x.decay_time_s, 1e-6),
                    in_unit(x.impulse_pa_s, 1e3),
                    in_unit(x.energy_flux_j_m2, 1e3),
                );
            }
            let _ = writeln!(w, "\nCole's similitude (W in kg, R in m) is used only inside its validity range, about 3.4 MPa < p_m < 138 MPa.");
            if !quick {
                let resolution = if study == "sphere" {
                    "Resolution (`python3 scripts/convergence_underwater.py sphere`, not rerun here): halving every spacing \
                     changes these peaks by less than 2.2 % at R/a = 2.5 and 10, but by 8–10 % at R/a = 25 and 50, where \
                     the water shells grow to 1 cm; beyond R/a ≈ 12 the deviation from Cole is mostly discretisation \
                     error (docs/validation.md §5)."
                } else {
                    // The converged case's own study: its numbers are in the case's README.
                    "Resolution (`python3 scripts/convergence_underwater.py far_field --factors 4,2,1,0.5`, not rerun \
                     here): halving every spacing changes these peaks by about 1 % from R/a = 5 to 50 (real +0.85 to \
                     +1.35 %, artificial +1.2 to +1.6 %), and extrapolated to zero spacing the real model's agree with \
                     the in-project finite-difference hydrocode within 1.2 %; the real model's near field (R/a <= 2.5) \
                     still changes by 2.4–9.9 % (the case's README, docs/validation.md §5.2)."
                };
                let _ = writeln!(w, "{resolution}");
            }
        } else {
            let _ = writeln!(w, "| R/a | p_m real [MPa] | p_m artificial [MPa] | real/artificial | arrival real [µs] | arrival artificial [µs] | θ real [µs] | I real [kPa·s] | E real [kJ/m²] | window cut by the run's end |\n|---|---|---|---|---|---|---|---|---|---|");
            for (x, y) in gr.iter().zip(&ga) {
                let ratio = x.peak_pressure_pa.zip(y.peak_pressure_pa).map(|(p, q)| p / q);
                let _ = writeln!(
                    w,
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                    in_unit(x.r_over_a, 1.0),
                    in_unit(x.peak_pressure_pa, 1e6),
                    in_unit(y.peak_pressure_pa, 1e6),
                    ratio.map(|q| format!("{q:.3}")).unwrap_or("—".into()),
                    in_unit(x.arrival_time_s, 1e-6),
                    in_unit(y.arrival_time_s, 1e-6),
                    in_unit(x.decay_time_s, 1e-6),
                    in_unit(x.impulse_pa_s, 1e3),
                    in_unit(x.energy_flux_j_m2, 1e3),
                    yes_no(x.window_truncated)
                );
            }
        }
    }

    let _ = writeln!(w, "\n## Figures\n");
    for f in &figures {
        let _ = writeln!(w, "![{}]({})\n\n{} ([SVG]({}))\n", f.caption, f.png, f.caption, f.svg);
    }

    let _ = writeln!(w, "## Runs\n\n| run | particles | steps | wall time [s] | particle-steps/s | relative energy change | output |\n|---|---|---|---|---|---|---|");
    let mut runs = Vec::new();
    for d in done {
        let s = &d.outcome.summary;
        let out_rel = d.dir.strip_prefix(dir).unwrap_or(&d.dir).display().to_string();
        let _ = writeln!(
            w,
            "| {} | {} | {} | {:.2} | {:.3e} | {} | `{out_rel}/` |",
            d.job.label(),
            s.particles,
            s.steps,
            s.performance.wall_time_s,
            s.performance.particle_steps_per_s,
            rel(s.conservation.as_ref().and_then(|c| c.relative_energy_change))
        );
        runs.push(RunEntry {
            run: d.job.label(),
            status: s.status,
            particles: s.particles,
            steps: s.steps,
            wall_time_s: s.performance.wall_time_s,
            particle_steps_per_s: s.performance.particle_steps_per_s,
            summary: format!("{out_rel}/summary.json"),
            key_numbers: s.key_numbers.clone(),
            analysis_error: s.analysis_error.clone(),
            conservation: s.conservation.clone(),
        });
    }
    let m = crate::machine::describe();
    let _ = writeln!(
        w,
        "\nMachine: {}, {} cores, {} {}.",
        m.cpu.as_deref().unwrap_or("unknown CPU"),
        m.cores,
        m.os,
        m.arch
    );
    let prov = crate::provenance::describe(None);
    let dirty = match prov.git_dirty {
        Some(true) => " (with uncommitted changes)",
        Some(false) => "",
        None => " (checkout state unknown)",
    };
    let _ = writeln!(
        w,
        "\nProvenance: undex {} built from commit {}{dirty} with {}; run on {}. Case files (SHA-256 of the text as run, after the study's overrides):\n",
        prov.undex_version,
        prov.git_commit,
        prov.rustc,
        prov.date_utc
    );
    for d in done {
        let _ = writeln!(w, "- {}: `{}`", d.job.label(), crate::provenance::sha256(&d.case.text));
    }
    let _ = writeln!(
        w,
        "\nStudy file (its jobs, overrides and the claims' thresholds): `{}`{}, SHA-256 `{}`.",
        study.path.display(),
        if study.builtin { " (the copy built into undex)" } else { "" },
        crate::provenance::sha256(&study.text)
    );
    write_atomic(&dir.join("report.md"), md.as_bytes()).map_err(|e| e.to_string())?;
    let summary = StudySummary {
        undex_version: env!("CARGO_PKG_VERSION").to_string(),
        paper: "M.B. Liu, G.R. Liu, K.Y. Lam, Z. Zong, Electronic Modeling 25(2), 2003".to_string(),
        quick,
        run_time_s: run_time,
        workers,
        machine: crate::machine::describe(),
        provenance: crate::provenance::describe(None),
        study: StudyFile {
            path: study.path.display().to_string(),
            builtin: study.builtin,
            sha256: crate::provenance::sha256(&study.text),
        },
        claims,
        runs,
        figures: figures
            .iter()
            .map(|f| FigureEntry {
                name: f.name.clone(),
                path: f.png.clone(),
                svg_path: f.svg.clone(),
                caption: f.caption.clone(),
            })
            .collect(),
        ratio_real_over_artificial: Ratios {
            slab_in_water: ratios(done, "slab_in_water"),
            sphere: ratios(done, "sphere"),
            sphere_far_field: ratios(done, "sphere_far_field"),
            agreement_within_5_percent_beyond_r_over_a: Agreement {
                slab_in_water: agreement_distance(&ratios(done, "slab_in_water"), 0.05),
                sphere: agreement_distance(&ratios(done, "sphere"), 0.05),
                sphere_far_field: agreement_distance(&ratios(done, "sphere_far_field"), 0.05),
            },
        },
    };
    write_atomic(&dir.join("summary.json"), serde_json::to_string_pretty(&summary).expect("json").as_bytes())
        .map_err(|e| e.to_string())?;
    Ok(summary)
}
