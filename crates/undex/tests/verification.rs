//! Verification against exact solutions (each test names its reference, its measure
//! and its tolerance; the tolerances come from measured values with stated headroom).

mod common;
use common::*;

fn run_case(name: &str, rel: &str, sets: &[String]) -> serde_json::Value {
    let (o, s) = run_case_summary(name, rel, sets);
    assert_ok(&o, name);
    s
}

fn sod(n_left: u64) -> f64 {
    let s = run_case(
        &format!("sod{n_left}"),
        "cases/verification/sod_shock_tube/case.toml",
        &[format!("region[0].particles={n_left}"), format!("region[1].particles={}", n_left / 8)],
    );
    s["key_numbers"]["l1_density"].as_f64().unwrap()
}

/// Reference: exact Riemann solution of Sod's problem (Toro's solver). Measure: L1
/// density error, mean over particles, at t = 0.15. Tolerances: at N = 2880 the issue's
/// bound 1.2e-3 (measured 6.7e-4); the error falls under refinement with an observed
/// order above 0.5 between N = 720 and 2880 (measured ≈ 0.9 and 0.7).
#[test]
fn sod_shock_tube_converges_to_the_exact_solution() {
    let l1: Vec<f64> = [640u64, 1280, 2560].iter().map(|&n| sod(n)).collect();
    eprintln!("Sod L1(rho) at N = 720, 1440, 2880: {l1:?}");
    assert!(l1[2] <= 1.2e-3, "L1 at N = 2880: {}", l1[2]);
    let order = (l1[0] / l1[2]).log2() / 2.0;
    assert!(order > 0.5, "observed order {order} ({l1:?})");
    assert!(l1[1] < l1[0] && l1[2] < l1[1], "L1 decreases with N: {l1:?}");
}

fn slab(n: u64, h_factor: f64, burn: &str) -> serde_json::Value {
    let s = run_case(
        &format!("slab{n}-h{h_factor}-{burn}"),
        "cases/liu2003/tnt_slab_detonation/case.toml",
        &[format!("region[0].particles={n}"), format!("scheme.h_factor={h_factor}"), format!("detonation.burn={burn}")],
    );
    assert_eq!(s["status"], "completed");
    s
}

/// Reference: the exact planar CJ detonation with its Taylor wave (rigid wall), computed
/// from the seed's JWL set. Measures and tolerances at 1000 and 2000 particles:
/// front position within one spacing plus one smoothing length of D·t at every
/// microsecond; stagnant plateau within 2 % of 5.634 GPa (measured 0.6 %); L1 relative
/// pressure error below 3.5 % at 2000 particles (measured 2.6 %) and not larger than at
/// 1000; slab mass ∫ρ dx within 0.2 % of ρ0 L; total energy (E0 included from t = 0)
/// within 1e-4 (measured 2.4e-5).
///
/// Known deviation at the seed's h = 1.5 Δx (reported, not hidden): the front peak
/// settles at 0.85 p_CJ for every resolution and burn rule. At 1.5 Δx the lattice
/// gradient of the cubic spline is 80/81 of the exact one (kernel test), and near the
/// tangency of the Rayleigh line and the Hugoniot that 1.2 % turns the CJ state into a
/// weak detonation (docs/validation.md §3). So from 3 µs on the peak is checked to lie
/// between 0.8 and 1.05 p_CJ here, and the CJ convergence itself at h = 2 Δx in
/// `slab_detonation_at_two_spacings_converges_to_the_cj_state`.
#[test]
fn slab_detonation_matches_the_cj_taylor_wave() {
    let mut l1 = Vec::new();
    for n in [1000u64, 2000] {
        let s = slab(n, 1.5, "ramp");
        let k = &s["key_numbers"];
        let tol = k["front_tolerance_m"].as_f64().unwrap();
        let fronts = k["fronts"].as_array().unwrap();
        for f in fronts {
            let e = f["front_error_m"].as_f64().unwrap();
            assert!(e.abs() <= tol, "N = {n}, t = {}: front error {e} m > {tol} m", f["time_s"]);
        }
        // The peak rises as the front runs (start-up over the first microseconds), then
        // stays.
        let peaks: Vec<f64> = fronts.iter().map(|f| f["peak_over_cj"].as_f64().unwrap()).collect();
        assert!(peaks.last().unwrap() >= &(peaks[0] * 0.999), "N = {n}: peaks {peaks:?}");
        for (t, q) in fronts.iter().map(|f| f["time_s"].as_f64().unwrap()).zip(&peaks) {
            if t >= 3e-6 {
                assert!((0.8..=1.05).contains(q), "N = {n}, t = {t}: front peak / p_CJ = {q}");
            }
        }
        let plateau = k["plateau"]["relative_error"].as_f64().unwrap();
        assert!(plateau.abs() < 0.02, "N = {n}: plateau error {plateau}");
        assert!(k["mass"]["relative_error"].as_f64().unwrap().abs() < 2e-3, "N = {n}: mass");
        let de = s["conservation"]["relative_energy_change"].as_f64().unwrap();
        assert!(de.abs() < 1e-4, "N = {n}: energy change {de}");
        l1.push(k["l1_relative_pressure_error"].as_f64().unwrap());
    }
    eprintln!("slab L1 relative pressure error at 1000, 2000 particles: {l1:?}");
    assert!(l1[1] < 0.035, "L1 at 2000 particles: {}", l1[1]);
    assert!(l1[1] <= l1[0] * 1.01, "L1 does not grow with resolution: {l1:?}");
}

/// Reference: the exact planar CJ detonation with its Taylor wave (rigid wall), as above,
/// with h = 2 Δx, where the 1D lattice gradient of the cubic spline is exact, and the
/// β-burn (`ramp_beta`; the plain ramp piles up a growing spike at 2 Δx above 4000
/// particles). Measures and tolerances at 1000 and 2000 particles: front peak at 14 µs
/// within 5 % of p_CJ at 2000 particles and rising with resolution (measured 0.953,
/// 0.971; 0.980 and 0.983 at 4000 and 8000); front within one spacing plus one
/// smoothing length of D·t; plateau within 0.5 % of 5.634 GPa (measured 0.15 %,
/// 0.11 %); L1 relative pressure error below 1 % at 2000 (measured 1.34 %, 0.77 %)
/// with an observed order above 0.5 (measured 0.80).
#[test]
fn slab_detonation_at_two_spacings_converges_to_the_cj_state() {
    let (mut l1, mut peak) = (Vec::new(), Vec::new());
    for n in [1000u64, 2000] {
        let s = slab(n, 2.0, "ramp_beta");
        let k = &s["key_numbers"];
        let tol = k["front_tolerance_m"].as_f64().unwrap();
        for f in k["fronts"].as_array().unwrap() {
            let e = f["front_error_m"].as_f64().unwrap();
            assert!(e.abs() <= tol, "N = {n}, t = {}: front error {e} m > {tol} m", f["time_s"]);
        }
        let plateau = k["plateau"]["relative_error"].as_f64().unwrap();
        assert!(plateau.abs() < 0.005, "N = {n}: plateau error {plateau}");
        l1.push(k["l1_relative_pressure_error"].as_f64().unwrap());
        peak.push(k["final_peak_over_cj"].as_f64().unwrap());
    }
    eprintln!("h = 2 dx, beta burn, N = 1000, 2000: front peak / p_CJ {peak:?}, L1 {l1:?}");
    assert!((peak[1] - 1.0).abs() <= 0.05, "front peak / p_CJ at 2000 particles: {}", peak[1]);
    assert!(peak[1] > peak[0], "the front peak rises with resolution: {peak:?}");
    assert!(l1[1] < 0.01, "L1 at 2000 particles: {}", l1[1]);
    let order = (l1[0] / l1[1]).log2();
    assert!(order > 0.5, "observed order {order} ({l1:?})");
}

/// Reference: the artificial model's charge is JWL products at rest at (ρ0, E0):
/// p = 8.3759e9 Pa (seed). Tolerance 1e-4 relative, velocity exactly zero.
#[test]
fn artificial_model_starts_at_the_constant_volume_state() {
    let s = run_case(
        "slab-art",
        "cases/liu2003/tnt_slab_detonation/case.toml",
        &["detonation.model=artificial".into(), "region[0].particles=400".into(), "time.end_s=1e-6".into()],
    );
    let k = &s["key_numbers"];
    for key in ["initial_pressure_min_pa", "initial_pressure_max_pa"] {
        let p = k[key].as_f64().unwrap();
        assert!((p / 8.3759e9 - 1.0).abs() < 1e-4, "{key} = {p}");
    }
    assert_eq!(k["initial_max_speed_m_s"].as_f64(), Some(0.0));
}

/// Reference: exact Riemann problem between the products at rest at (ρ0, E0) and water
/// at rest (general-EOS solver): contact pressure 3.383 GPa, the first water shock.
/// Measure: peak at R/a = 1.25 between shock arrival and the contact. Tolerance: 3 %
/// (measured −0.5 % at 400 and at 100 particles in the charge; the run stops at 40 µs,
/// before the wave reflected from the initiation end returns).
#[test]
fn first_water_shock_matches_the_interface_riemann_problem() {
    let s = run_case(
        "slab-water-art",
        "cases/liu2003/tnt_slab_in_water/case.toml",
        &[
            "detonation.model=artificial".into(),
            "region[0].particles=100".into(),
            "region[1].grading.first_spacing_m=1e-3".into(),
            "region[1].grading.growth=1.04".into(),
            "region[1].grading.max_spacing_m=1e-2".into(),
            "time.end_s=4e-5".into(),
            "time.output_times_s=[1e-5, 2e-5]".into(),
        ],
    );
    let k = &s["key_numbers"]["interface_riemann"];
    let err = k["relative_error"].as_f64().unwrap();
    eprintln!("first water shock {} Pa vs exact {} Pa", k["first_water_shock_pressure_pa"], k["contact_pressure_pa"]);
    assert!(err.abs() < 0.03, "relative error {err}");
}

/// `--set` overrides that scale every particle spacing of a case by `f`: particle counts
/// divided by f; in a graded region the spacing grows linearly with the distance d from
/// its start, Δx = Δx_0 + (g − 1) d, so Δx_0, (g − 1) and the cap are scaled by f.
fn scaled_spacings(rel: &str, f: f64) -> Vec<String> {
    let spec: toml::Table = std::fs::read_to_string(case(rel)).unwrap().parse().unwrap();
    let mut sets = Vec::new();
    for (i, r) in spec["region"].as_array().unwrap().iter().enumerate() {
        if let Some(n) = r.get("particles").and_then(|v| v.as_integer()) {
            sets.push(format!("region[{i}].particles={}", (n as f64 / f).round()));
        }
        if let Some(g) = r.get("grading") {
            let get = |k: &str| g[k].as_float().unwrap();
            sets.push(format!("region[{i}].grading.first_spacing_m={:e}", f * get("first_spacing_m")));
            sets.push(format!("region[{i}].grading.growth={}", 1.0 + f * (get("growth") - 1.0)));
            sets.push(format!("region[{i}].grading.max_spacing_m={:e}", f * get("max_spacing_m")));
        }
    }
    sets
}

/// The gauge called `name` in a summary's analysis.
fn gauge<'a>(s: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    s["key_numbers"]["gauges"].as_array().unwrap().iter().find(|x| x["name"] == name).unwrap()
}

/// Peak pressure [Pa] at each of `gauges`, real model, run to `end_s`.
fn real_peaks(name: &str, rel: &str, end_s: f64, extra: &[String], gauges: &[&str]) -> Vec<f64> {
    let mut sets = vec![format!("time.end_s={end_s:e}"), format!("time.output_times_s=[{:e}]", 0.5 * end_s)];
    sets.extend_from_slice(extra);
    let s = run_case(name, rel, &sets);
    gauges.iter().map(|g| gauge(&s, g)["peak_pressure_pa"].as_f64().unwrap()).collect()
}

/// The resolution check of the issue: halving every spacing changes the peak pressure
/// at R/a = 2.5 and 10 by less than 3 %. Reference: the same case at twice the
/// resolution. Measure: relative change of the peak, real model, run until the R/a = 10
/// peak has passed. Tolerance 3 % (measured: sphere +1.9 % and +1.9 %, slab +1.8 % and
/// +1.2 %; the artificial model changes less near the charge, as much at R/a = 10 —
/// scripts/convergence_underwater.py has both models and more gauges).
fn check_peaks_converged(name: &str, rel: &str, end_s: f64) {
    let gauges = ["R/a=2.5", "R/a=10"];
    let case_peaks = real_peaks(&format!("{name}-x1"), rel, end_s, &[], &gauges);
    let fine_peaks = real_peaks(&format!("{name}-x05"), rel, end_s, &scaled_spacings(rel, 0.5), &gauges);
    for ((g, p), q) in gauges.iter().zip(&case_peaks).zip(&fine_peaks) {
        let change = q / p - 1.0;
        eprintln!("{name} {g}: {p:.4e} Pa, halved spacing {q:.4e} Pa ({:+.2} %)", 100.0 * change);
        assert!(
            change.abs() < 0.03,
            "{name} {g}: the peak changes by {:+.2} % when the resolution doubles",
            100.0 * change
        );
    }
}

#[test]
fn sphere_peaks_change_by_less_than_3_percent_when_the_resolution_doubles() {
    check_peaks_converged("sphere", "cases/liu2003/tnt_sphere_137kg/case.toml", 1.45e-3);
}

#[test]
fn slab_in_water_peaks_change_by_less_than_3_percent_when_the_resolution_doubles() {
    check_peaks_converged("slab-water", "cases/liu2003/tnt_slab_in_water/case.toml", 3.2e-4);
}

/// Reference: the in-project Lagrangian finite-difference hydrocode on the same model
/// (JWL products with the ramp burn, the paper's polynomial water; docs/validation.md
/// §10), its Richardson values from 8, 4 and 2 mm zones with the Christensen-limited
/// viscosity: 287.0, 108.3, 43.2, 25.9 and 13.9 MPa at R/a = 5, 10, 20, 30 and 50.
/// Measure: the peaks of the far-field case (`cases/underwater/tnt_sphere_137kg_far_field`,
/// real model) at 4 and 2 times its spacings (about 830 and 1670 shells), extrapolated to
/// zero spacing at first order, 2 p(2×) − p(4×): the order its own study observes at 1,
/// 1/2 and 1/4 times the spacings (case README). Tolerance 3 % (measured −1.8, −0.4,
/// −1.0, −1.5, −2.2 %; at the case's own spacing the peaks are −1.9 to −4.0 %). Also:
/// the peaks rise with resolution, and energy is kept to 1e-3. The paper's scheme
/// (`cases/liu2003/tnt_sphere_137kg`) extrapolated the same way is −4.6 % at R/a = 10
/// and −17 to −28 % from 20 to 50.
#[test]
fn far_field_sphere_peaks_extrapolate_to_the_finite_difference_peaks() {
    let rel = "cases/underwater/tnt_sphere_137kg_far_field/case.toml";
    let gauges = ["R/a=5", "R/a=10", "R/a=20", "R/a=30", "R/a=50"];
    let fd_mpa = [287.0, 108.3, 43.2, 25.9, 13.9];
    let peaks = |f: f64| -> Vec<f64> {
        let mut sets = scaled_spacings(rel, f);
        sets.push("time.output_times_s=[]".into());
        let s = run_case(&format!("far-field-x{f}"), rel, &sets);
        let de = s["conservation"]["relative_energy_change"].as_f64().unwrap();
        assert!(de.abs() < 1e-3, "spacing × {f}: relative energy change {de:e}");
        gauges.iter().map(|g| gauge(&s, g)["peak_pressure_pa"].as_f64().unwrap() / 1e6).collect()
    };
    let (coarse, fine) = (peaks(4.0), peaks(2.0));
    for (k, g) in gauges.iter().enumerate() {
        let extrapolated = 2.0 * fine[k] - coarse[k];
        let deviation = extrapolated / fd_mpa[k] - 1.0;
        eprintln!(
            "{g}: {:.2} / {:.2} MPa at 4× / 2× the spacing, extrapolated {extrapolated:.2} MPa, FD {} MPa ({:+.2} %)",
            coarse[k],
            fine[k],
            fd_mpa[k],
            100.0 * deviation
        );
        assert!(fine[k] > coarse[k], "{g}: the peak does not rise with resolution");
        assert!(deviation.abs() < 0.03, "{g}: extrapolated peak {:+.2} % from the FD hydrocode", 100.0 * deviation);
    }
}

/// Reference: Cole's similitude law for TNT (experiment; fitted for about
/// 3.4–138 MPa), p_m = 52.4 (W^(1/3)/R)^1.13 MPa = 108.0 MPa at R/a = 10 for 137 kg.
/// Measure: the real model's peak pressure at the R/a = 10 gauge at the case's
/// resolution. Tolerance 15 %: the sanity bound, not a target (measured −6.1 %;
/// the coarser grading before was at −16.8 %).
#[test]
fn sphere_peak_at_ten_charge_radii_is_within_15_percent_of_cole() {
    let s = run_case(
        "sphere-cole",
        "cases/liu2003/tnt_sphere_137kg/case.toml",
        &["time.end_s=1.45e-3".into(), "time.output_times_s=[1e-3]".into()],
    );
    let g = gauge(&s, "R/a=10");
    let deviation = g["cole"]["peak_deviation"].as_f64().unwrap();
    eprintln!(
        "R/a = 10: {} Pa, Cole {} Pa ({:+.1} %)",
        g["peak_pressure_pa"],
        g["cole"]["peak_pressure_pa"],
        100.0 * deviation
    );
    assert!(deviation.abs() < 0.15, "deviation from Cole {:+.1} %", 100.0 * deviation);
}

fn water_shock(u0: f64, h_factor: f64) -> serde_json::Value {
    let s = run_case(
        &format!("water-shock-{u0}-{h_factor}"),
        "cases/verification/water_shock_wall/case.toml",
        &[
            "region[0].particles=1000".to_string(),
            format!("region[0].velocity_m_s={}", -u0),
            format!("scheme.h_factor={h_factor}"),
        ],
    );
    s["key_numbers"].clone()
}

/// Reference: the exact collision of the seed's water with its mirror image (general-EOS
/// Riemann solver): the post-shock pressure p* and the shock speed S of a water column
/// stopped by a rigid wall, at 20 m/s (p* = 30.7 MPa) and 320 m/s (p* = 717 MPa).
/// Measures at 1000 particles, t = 0.2 ms: plateau pressure within 0.2 % of p*
/// (measured −0.03 % and −0.08 %); overshoot below 3 % (measured 0 % and 2.1–2.2 %);
/// shock position within 0.5 % of S t at h = 2 Δx (measured −0.32 % and −0.31 %) and
/// between 0.5 % and 2.5 % slow at the seed's h = 1.5 Δx (measured 1.48 % and 1.44 %), where
/// the cubic spline's lattice gradient is 80/81 of the exact one (docs/validation.md §3):
/// a shock that runs at the right speed at 1.5 Δx would mean that error was gone.
#[test]
fn water_shock_from_a_rigid_wall_matches_the_exact_state() {
    for u0 in [20.0, 320.0] {
        let seed = water_shock(u0, 1.5);
        let h2 = water_shock(u0, 2.0);
        eprintln!("water shock u0 = {u0} m/s: h = 1.5 dx {seed}\nh = 2 dx {h2}");
        for (k, what) in [(&seed, "h = 1.5 dx"), (&h2, "h = 2 dx")] {
            let plateau = k["plateau_pressure_error"].as_f64().unwrap();
            assert!(plateau.abs() < 2e-3, "u0 = {u0}, {what}: plateau error {plateau}");
            let over = k["overshoot"].as_f64().unwrap();
            assert!(over < 0.03, "u0 = {u0}, {what}: overshoot {over}");
        }
        let slow = -seed["shock_position_error"].as_f64().unwrap();
        assert!((0.005..0.025).contains(&slow), "u0 = {u0}: the seed's shock is {slow} slow");
        let err = h2["shock_position_error"].as_f64().unwrap();
        assert!(err.abs() < 5e-3, "u0 = {u0}: at h = 2 dx the shock position is off by {err}");
    }
}

fn water_shock_riemann(u0: f64) -> serde_json::Value {
    let s = run_case(
        &format!("water-shock-riemann-{u0}"),
        "cases/verification/water_shock_wall/case.toml",
        &[
            "region[0].particles=1000".to_string(),
            format!("region[0].velocity_m_s={}", -u0),
            "scheme.viscosity.model=riemann".to_string(),
        ],
    );
    s["key_numbers"].clone()
}

/// Reference: the exact collision of the seed's water with its mirror image (general-EOS
/// Riemann solver), as above, with the pairwise Riemann solver in the place of the
/// viscosity (`scheme.viscosity.model = "riemann"`, its defaults: minmod, shock switch
/// η = 20). Measures at 1000 particles, t = 0.2 ms, u0 = 5, 20, 80, 320 m/s (p* = 7.5,
/// 31, 135, 717 MPa): plateau within 0.5 % of p* (measured −0.01 to +0.21 %); overshoot
/// above p* below 2 % (measured +0.18, +0.32, +0.98, +1.25 %, docs/validation.md §5.1);
/// post-shock oscillation below 0.5 % (measured ≤ 0.004 %); and the front, 10–90 %,
/// narrower than 16 particles at 20 m/s (measured 10.0; the seed's viscosity: 29), so
/// that a solver that lost its reconstruction (first order: 42 particles) fails.
#[test]
fn riemann_solver_water_shock_is_sharp_and_monotone() {
    for u0 in [5.0, 20.0, 80.0, 320.0] {
        let k = water_shock_riemann(u0);
        eprintln!("riemann water shock u0 = {u0} m/s: {k}");
        let plateau = k["plateau_pressure_error"].as_f64().unwrap();
        assert!(plateau.abs() < 5e-3, "u0 = {u0}: plateau error {plateau}");
        let over = k["overshoot"].as_f64().unwrap();
        assert!(over < 0.02, "u0 = {u0}: overshoot {over}");
        let osc = k["post_shock_oscillation"].as_f64().unwrap();
        assert!(osc < 5e-3, "u0 = {u0}: post-shock oscillation {osc}");
        if u0 == 20.0 {
            let width = k["front_width_particles"].as_f64().unwrap();
            assert!(width < 16.0, "u0 = {u0}: front {width} particles wide");
        }
    }
}

/// Contract: with the Riemann solver the time-step rule follows the solver's own
/// dissipation (s w, `engine::rates`), so a large quadratic coefficient cannot push the
/// leapfrog past its stability limit. Reference: total energy, which the semi-discrete
/// equations conserve. Measure: its relative change over the first 50 µs of the 137 kg
/// sphere (the shipped case, real model, s = 60, Courant number 0.5), the detonation and
/// the first water shock. Tolerance 1e-3, the energy target of docs/validation.md §5.1:
/// measured 9.5e-6 (the seed's viscosity 1.9e-4); with the viscosity's β|μ| in the rule
/// the same run gained 3.7e-2 (1.2e-2 at Courant number 0.45, 5.6e-5 at 0.4).
#[test]
fn riemann_solver_time_step_keeps_the_sphere_s_energy_through_the_detonation() {
    let s = run_case(
        "sphere-riemann-s60-50us",
        "cases/liu2003/tnt_sphere_137kg/case.toml",
        &[
            "scheme.viscosity.model=riemann".to_string(),
            "scheme.viscosity.shock_slope=60".to_string(),
            "time.end_s=5e-5".to_string(),
            "time.output_times_s=[]".to_string(),
        ],
    );
    let de = s["conservation"]["relative_energy_change"].as_f64().unwrap();
    eprintln!("sphere, riemann s = 60, 50 µs: relative energy change {de:e}");
    assert!(de.abs() < 1e-3, "relative energy change {de:e}");
}

fn hmx_slab(name: &str, sets: &[&str]) -> serde_json::Value {
    let mut all: Vec<String> = ["detonation.use_cj_velocity=true", "scheme.h_factor=2.0", "detonation.burn=ramp_beta"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    all.extend(sets.iter().map(|s| s.to_string()));
    let s = run_case(name, "tests/inputs/good/hmx_handbook_velocity.toml", &all);
    s["key_numbers"].clone()
}

/// Reference: the exact planar CJ detonation of the HMX set with its Taylor wave, with
/// the end condition the case has at the initiation plane. Measures (500 particles,
/// h = 2 Δx, β-burn at the CJ speed): with the rigid wall, the stagnant plateau within 2 %
/// (measured +0.27 %) and the L1 pressure error below 5 % (measured 2.9 %), compared only
/// at the output times before the front leaves the 5 cm charge at L/D = 5.56 µs (the two
/// later ones are counted as not compared); without the wall, against the free-end
/// solution (no plateau), L1 below 5 % (measured 3.5 %).
#[test]
fn slab_analysis_compares_with_the_right_end_and_stops_at_the_charge_end() {
    let wall = hmx_slab("hmx-wall", &["time.end_s=8e-6", "time.output_times_s=[2e-6, 4e-6, 6e-6]"]);
    assert_eq!(wall["times_after_exit_not_compared"], 2, "{wall}");
    assert!(wall["note"].as_str().unwrap().contains("left the charge"), "{wall}");
    assert_eq!(wall["final_time_s"].as_f64(), Some(4e-6));
    assert!(wall["plateau"]["relative_error"].as_f64().unwrap().abs() < 0.02, "{wall}");
    assert!(wall["l1_relative_pressure_error"].as_f64().unwrap() < 0.05, "{wall}");
    let free = hmx_slab("hmx-free", &["time.end_s=4e-6", "time.output_times_s=[2e-6]", "boundary[0].kind=free"]);
    assert!(free["reference"].as_str().unwrap().contains("free initiation end"), "{free}");
    assert!(free["plateau"].is_null(), "{free}");
    assert!(free["l1_relative_pressure_error"].as_f64().unwrap() < 0.05, "{free}");
}

/// Reference: the exact Riemann problem at the products–water interface of the
/// artificial slab (products at rest at ρ0, E0 against water at rest: contact pressure
/// 3.383 GPa), which is the pressure of the first water shock. Measure: the peak of a
/// Lagrangian gauge — the water particle initially at R/a = 1.25, 1.5 — over the first
/// 60 µs, at the reproduce command's coarse resolution (546 particles). Tolerance 6 %
/// (measured +3.9 %; +2.8 % at the case's resolution). A fixed gauge there reads 4.35 GPa
/// (+29 %) once the contact passes it at 27 µs: the Shepard mix of the last, over-
/// compressed products particle and the first, under-compressed water particle, not a
/// pressure of either material (docs/validation.md §4); the Lagrangian gauge stays in the
/// water and never sees it.
#[test]
fn a_lagrangian_gauge_reads_the_first_water_shock_without_the_contact_blip() {
    let text = std::fs::read_to_string(case("cases/liu2003/tnt_slab_in_water/case.toml")).unwrap()
        + "\n[[gauge]]\nname = \"L1.25\"\nposition_m = 0.125\nkind = \"lagrangian\"\n"
        + "\n[[gauge]]\nname = \"L1.5\"\nposition_m = 0.15\nkind = \"lagrangian\"\n";
    let dir = temp_dir("lagrangian-gauge");
    let file = dir.join("case.toml");
    std::fs::write(&file, text).unwrap();
    let sets = [
        "detonation.model=artificial",
        "time.end_s=6e-5",
        "time.output_times_s=[3e-5]",
        "region[0].particles=100",
        "region[1].grading.first_spacing_m=1e-3",
        "region[1].grading.growth=1.04",
        "region[1].grading.max_spacing_m=1e-2",
    ];
    let out = dir.join("run");
    let mut c = undex();
    c.arg("run").arg(&file).arg("--out").arg(&out).args(["-q", "--no-figures"]);
    for s in sets {
        c.args(["--set", s]);
    }
    assert_ok(&c.output().unwrap(), "slab in water with Lagrangian gauges");
    let s = summary(&out);
    let exact = s["key_numbers"]["interface_riemann"]["contact_pressure_pa"].as_f64().unwrap();
    let peak = |name: &str| {
        let g = s["gauges"].as_array().unwrap().iter().find(|g| g["name"] == name).unwrap();
        g["peak_pressure_pa"].as_f64().unwrap()
    };
    for name in ["L1.25", "L1.5"] {
        let rel = peak(name) / exact - 1.0;
        eprintln!(
            "{name}: {:.4e} Pa, {:+.2} % of the exact {exact:.4e} Pa (fixed R/a=1.25: {:.4e})",
            peak(name),
            100.0 * rel,
            peak("R/a=1.25")
        );
        assert!(
            rel.abs() < 0.06,
            "{name}: the Lagrangian gauge's peak is {:+.2} % from the interface state",
            100.0 * rel
        );
    }
}
