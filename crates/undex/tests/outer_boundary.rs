//! The outer end of a 1D case held at the ambient pressure p∞ (`[[boundary]] kind =
//! "pressure"`), optionally absorbing (`kind = "non_reflecting"`: p_b = p∞ + ρ∞ c∞ u_n,
//! `undex_core::boundary::OuterPressure`). Planar water at p∞ = 1 MPa.

mod common;

use common::{assert_ok, case, files, gauge_columns, run, stable_summary, summary, temp_dir, undex};
use std::path::Path;

const AT_REST: &str = "tests/inputs/good/outer_boundary_at_rest.toml";
const PULSE: &str = "tests/inputs/good/outer_boundary_pulse.toml";
const P_INF: f64 = 1.0e6;

fn run_into(name: &str, rel: &str, sets: &[&str]) -> std::path::PathBuf {
    let out = temp_dir(name);
    let mut cmd = undex();
    cmd.arg("run").arg(case(rel)).arg("--out").arg(&out).args(["--force", "-q", "--no-figures"]);
    for s in sets {
        cmd.arg("--set").arg(s);
    }
    assert_ok(&cmd.output().unwrap(), name);
    out
}

/// (time \[s\], p − p∞ \[Pa\]) of the first gauge.
fn gauge(out: &Path) -> Vec<(f64, f64)> {
    let (t, cols) = gauge_columns(out);
    t.into_iter().zip(cols[0].1.iter().map(|p| p - P_INF)).collect()
}

/// The energy balance of summary.json: (E1 − E0 − W_b)/E0, W_b the boundary's work.
fn energy_balance(out: &Path) -> f64 {
    let s = summary(out);
    let c = &s["conservation"];
    assert!(c["boundary_work_j"].is_f64(), "no boundary work in {c}");
    c["relative_energy_balance"].as_f64().unwrap()
}

/// Reference: hydrostatic equilibrium (a uniform column at p∞ with p∞ outside stays at
/// rest). Measures over 50 acoustic transits of the 0.2 m column (6.75 ms, 49 000
/// steps): the largest |u| of the last profile, and the largest |p − p∞| of that profile
/// and of the gauge at 0.19 m over the whole run. Tolerance: |u| < 1e-8 m/s (1e-5 of the
/// velocity of a 1 % pressure wave, p/Z), |p − p∞| < 1e-9 p∞; measured 1.7e-11 m/s and
/// 2.6e-12 p∞ (round-off: the end layer's sums give p∞ G_l, which the boundary's −p∞ G_l
/// cancels). The energy balance E1 − E0 − W_b within 1e-8 of E0 (measured 3e-14).
#[test]
fn a_column_at_the_ambient_pressure_with_a_pressure_end_stays_at_rest() {
    let out = run_into("outer-rest", AT_REST, &[]);
    let profiles = out.join("profiles");
    let mut names: Vec<_> = std::fs::read_dir(&profiles).unwrap().map(|e| e.unwrap().path()).collect();
    names.sort();
    let text = std::fs::read_to_string(names.last().unwrap()).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (iu, ip, it) = (col("velocity_m_s"), col("pressure_pa"), col("time_s"));
    let (mut u_max, mut dp_max, mut time) = (0.0f64, 0.0f64, 0.0);
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let v = |k: usize| f[k].parse::<f64>().unwrap();
        u_max = u_max.max(v(iu).abs());
        dp_max = dp_max.max((v(ip) - P_INF).abs());
        time = v(it);
    }
    assert!((time - 6.75e-3).abs() < 1e-9, "last profile at {time} s");
    let gauge_max = gauge(&out).iter().map(|g| g.1.abs()).fold(0.0, f64::max);
    eprintln!("max |u| {u_max:e} m/s, max |p − p∞| {dp_max:e} Pa (profile), {gauge_max:e} Pa (gauge)");
    assert!(u_max < 1e-8, "max |u| = {u_max:e} m/s");
    assert!(dp_max < 1e-9 * P_INF && gauge_max < 1e-9 * P_INF, "{dp_max:e}, {gauge_max:e} Pa");
    let balance = energy_balance(&out);
    assert!(balance.abs() < 1e-8, "energy balance {balance:e}");
    let _ = std::fs::remove_dir_all(&out);
}

/// (incident peak of p − p∞ before 0.5 ms, the extreme of p − p∞ after 0.7 ms) at the
/// gauge at 0.6 m \[Pa\]: the pulse passes it at 0.20–0.27 ms; what the end at 1 m sends
/// back is there from 0.74 ms (and a small wave the pulse's edges sent towards the wall
/// at x = 0 at 0.52–0.66 ms, before the window: 0.6 % of the peak).
fn incident_and_reflected(out: &Path) -> (f64, f64) {
    let g = gauge(out);
    let incident = g.iter().filter(|s| s.0 < 0.5e-3).map(|s| s.1).fold(f64::NEG_INFINITY, f64::max);
    let reflected =
        g.iter().filter(|s| s.0 >= 0.7e-3).map(|s| s.1).fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a });
    (incident, reflected)
}

/// Reference: linear acoustics in 1D planar geometry, where the first-order absorbing
/// condition p_b = p∞ + Z u_n (Engquist & Majda 1977) is exact: nothing comes back; a
/// plain pressure boundary (p_b = p∞, a free surface at p∞) reflects the pulse inverted,
/// coefficient −1. The pulse: u0 = 0.1 m/s, p − p∞ = Z u0 = 148.7 kPa (1e-4 of the
/// water's bulk modulus), 100 particles wide, running out through x = 1 m. Measure: the
/// extreme p − p∞ at the gauge at 0.6 m after 0.7 ms over the incident peak. Tolerances:
/// non-reflecting |R| < 1 % (measured 0.60 %, which is the small wave the pulse's edges
/// sent to the wall at x = 0; the difference from a 3 m column whose end is not reached
/// is −0.28 %), pressure R < −95 % (measured −98.96 %). Both balance the boundary's work
/// to 1e-7 of E0 (measured −3.8e-9 and 1.3e-8).
#[test]
fn a_weak_pulse_leaves_through_the_non_reflecting_end_and_a_pressure_end_inverts_it() {
    let absorbing = run_into("outer-pulse-nr", PULSE, &[]);
    let pressure = run_into("outer-pulse-p", PULSE, &["boundary[1].kind=pressure"]);
    let (inc, refl) = incident_and_reflected(&absorbing);
    let (inc_p, refl_p) = incident_and_reflected(&pressure);
    eprintln!(
        "non_reflecting: incident {inc:.1} Pa, reflected {refl:.1} Pa ({:.3} %); pressure: {inc_p:.1} Pa, {refl_p:.1} Pa ({:.2} %)",
        100.0 * refl / inc,
        100.0 * refl_p / inc_p
    );
    assert!((inc - 148_693.0).abs() < 0.01 * 148_693.0, "incident peak {inc} Pa, not Z u0");
    assert!((refl / inc).abs() < 0.01, "non-reflecting end reflects {} %", 100.0 * refl / inc);
    assert!(refl_p / inc_p < -0.95, "pressure end reflects {} %", 100.0 * refl_p / inc_p);
    for out in [&absorbing, &pressure] {
        let balance = energy_balance(out);
        assert!(balance.abs() < 1e-7, "energy balance {balance:e}");
        let _ = std::fs::remove_dir_all(out);
    }
}

/// `undex check` names the outer end and its impedance ρ∞ c∞ (water_liu2003 at 1 MPa on
/// its isentrope: 1000.4536 kg/m³ × 1486.25 m/s = 1.486926e6 Pa·s/m, computed
/// independently by integrating du = p dρ/ρ²).
#[test]
fn check_reports_the_outer_end() {
    let o = run(&["check", case(PULSE).to_str().unwrap()]);
    assert_ok(&o, "check");
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("outer end: non-reflecting at p∞ = 1000000 Pa"), "{text}");
    assert!(text.contains("1.486926e6 Pa·s/m"), "{text}");
    let o = run(&["check", case(AT_REST).to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("outer end: pressure boundary at p∞ = 1000000 Pa"));
}

/// Contract: a run with an outer pressure boundary stopped and resumed from its
/// checkpoint gives the uninterrupted run's outputs byte for byte, and its boundary
/// work and energy balance are the whole run's. The case: `cases/bubble/tnt_1kg_50m`
/// (spherical, non-reflecting end at p∞ of 50 m depth) cut to a 1 m sphere, 58
/// particles and 1 ms (2201 steps), stopped at step 1500, after the shock has reached
/// the end (0.5 ms), so that the spherical condition's integrated state and the work so
/// far matter. Before the checkpoint kept the boundary's state, the resumed run gave
/// a boundary work of −3.03e5 J for −8.31e5 J, an energy balance of −0.13 for 4.3e-4,
/// and profiles whose pressure differed by up to 4.1 MPa (of 7.3 MPa).
#[test]
fn a_resumed_run_with_a_non_reflecting_end_equals_the_uninterrupted_run() {
    let bubble = "cases/bubble/tnt_1kg_50m/case.toml";
    let sets = [
        "region[0].particles=10",
        "region[1].x_max_m=1.0",
        "region[1].grading.first_spacing_m=0.005",
        "region[1].grading.growth=1.05",
        "region[1].grading.max_spacing_m=0.05",
        "time.end_s=1e-3",
        "time.output_interval_s=2.5e-4",
        "gauge[1].position_m=0.5",
        "gauge[2].position_m=0.9",
    ];
    let full = run_into("outer-resume-full", bubble, &sets);
    let part = temp_dir("outer-resume-part");
    let mut cmd = undex();
    cmd.arg("run").arg(case(bubble)).arg("--out").arg(&part).args(["--force", "-q", "--no-figures"]);
    for s in sets {
        cmd.arg("--set").arg(s);
    }
    let o = cmd.args(["--stop-after", "1500"]).output().unwrap();
    assert_eq!(o.status.code(), Some(4), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(summary(&part)["status"], "interrupted");
    let bytes = std::fs::read(part.join("checkpoint/checkpoint.bin")).unwrap();
    assert_eq!(&bytes[8..12], &4u32.to_le_bytes(), "a checkpoint with the outer boundary's state");
    assert_ok(&run(&["resume", part.to_str().unwrap(), "-q"]), "resume");
    assert_eq!(summary(&part)["status"], "completed");
    assert_eq!(summary(&full)["steps"], 2201);
    // every output file byte for byte (profiles, gauges, snapshots), but summary.json
    // (compared below without timings) and the marker that names the run
    let outputs = files(&full);
    assert_eq!(outputs, files(&part), "the same files");
    assert!(outputs.iter().any(|f| f.starts_with("profiles")) && outputs.iter().any(|f| f.ends_with("gauges.csv")));
    for f in outputs.iter().filter(|f| !(f.ends_with("summary.json") || f.ends_with(".undex-output"))) {
        assert!(
            std::fs::read(full.join(f)).unwrap() == std::fs::read(part.join(f)).unwrap(),
            "{} differs",
            f.display()
        );
    }
    let (cf, cp) = (&summary(&full)["conservation"], &summary(&part)["conservation"]);
    assert!(cf["boundary_work_j"].as_f64().unwrap() < -1e5, "{cf}");
    assert_eq!(cf["boundary_work_j"], cp["boundary_work_j"]);
    assert_eq!(cf["relative_energy_balance"], cp["relative_energy_balance"]);
    assert_eq!(stable_summary(&full), stable_summary(&part));
    let _ = std::fs::remove_dir_all(&full);
    let _ = std::fs::remove_dir_all(&part);
}
