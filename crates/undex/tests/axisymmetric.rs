//! 2D axisymmetric (r, z) runs from case files (`geometry = "axisymmetric"`): spherical
//! problems run on the r–z quarter plane against their exact solutions. Each test names
//! its reference, its measure and its tolerance.

mod common;
use common::*;

const SEDOV_RZ: &str = "cases/verification/sedov_spherical_rz/case.toml";

fn number(s: &serde_json::Value, key: &str) -> f64 {
    s["key_numbers"][key].as_f64().unwrap_or_else(|| panic!("key_numbers.{key} in {s}"))
}

/// The r–z Sedov case at lattice spacing `s` [m] into `dir`: its summary.json and the
/// final profile's (r, z, ρ) rows.
fn sedov_rz(dir: &std::path::Path, s: f64) -> (serde_json::Value, Vec<[f64; 3]>) {
    let o = undex()
        .arg("run")
        .arg(case(SEDOV_RZ))
        .arg("--out")
        .arg(dir)
        .args(["--force", "-q", "--no-figures"])
        .args(["--set", &format!("region[0].spacing_m={s}"), "--set", &format!("region[1].spacing_m={s}")])
        .output()
        .expect("the undex binary runs");
    assert_ok(&o, &format!("sedov r-z at {s} m"));
    let text = std::fs::read_to_string(dir.join("profiles/profile_0002.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (x, y, rho) = (col("x_m"), col("y_m"), col("density_kg_m3"));
    let rows = lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            [x, y, rho].map(|k| v[k].parse::<f64>().unwrap())
        })
        .collect();
    (summary(dir), rows)
}

/// Largest density of the particles whose polar angle (from the axis) lies in each 15°
/// band, and the spherical radius where it stands.
fn peaks_by_polar_angle(rows: &[[f64; 3]]) -> Vec<(f64, f64)> {
    let mut peaks = vec![(0.0f64, 0.0f64); 6];
    for &[r, z, rho] in rows {
        let theta = r.atan2(z).to_degrees();
        let band = ((theta / 15.0) as usize).min(5);
        if rho > peaks[band].0 {
            peaks[band] = (rho, r.hypot(z));
        }
    }
    peaks
}

/// Reference: the exact spherical Sedov–Taylor solution (ν = 3, γ = 1.4, ξ0 = 1.0328,
/// `undex_core::reference::sedov`) at t = 0.2 s (R = 0.542 m), run in r–z on the
/// quarter plane r, z ≥ 0 (axis mirror, z = 0 symmetry plane) at lattice spacings 0.02
/// and 0.01 m (27 and 54 rings per shock radius). Measures and tolerances (measured
/// values in the case's README and docs/validation.md §14):
/// * deposited energy × 2 (the plane z = 0; the rings hold the whole circle) = E within
///   1e-4 (measured 1.6e-5, the cold ambient);
/// * total energy Σ m (u + |v|²/2) of the rings conserved to 1e-3 (measured −6.4e-4,
///   −3.8e-4: the time integration; the semi-discrete equations conserve it exactly);
/// * shock radius within 5 % at 0.01 m (measured +3.3 %) and closer than at 0.02 m
///   (+7.1 %); the peak density rising with resolution and above 0.55 × 6 at 0.01 m
///   (measured 0.485, 0.652); L1(ρ) over r ≤ 1.2 R falling (0.764 → 0.702);
/// * isotropy: at 0.01 m the density peak in each 15° band of polar angle within 6 % of
///   the bands' mean (measured ±3 %), and its radius within 2 % of the exact R
///   (measured 0.541–0.546 m). A wrong hoop term or axis treatment shows as a blast
///   elongated or flattened along the axis; an energy counted for the whole plane
///   instead of the half would move R by 2^(1/5), +15 %.
#[test]
fn a_spherical_point_blast_in_r_z_matches_sedov_and_converges() {
    let (dc, df) = (temp_dir("sedov-rz-coarse"), temp_dir("sedov-rz-fine"));
    let (coarse, _) = sedov_rz(&dc, 0.02);
    let (fine, rows) = sedov_rz(&df, 0.01);
    let _ = (std::fs::remove_dir_all(&dc), std::fs::remove_dir_all(&df));
    for s in [&coarse, &fine] {
        let e = number(s, "initial_energy_over_blast_energy");
        assert!((e - 1.0).abs() < 1e-4, "deposited energy / E = {e}");
        let de = s["conservation"]["relative_energy_change"].as_f64().unwrap();
        assert!(de.abs() < 1e-3, "energy change {de}");
    }
    let (shock_c, shock_f) =
        (number(&coarse, "shock_radius_relative_error"), number(&fine, "shock_radius_relative_error"));
    let (peak_c, peak_f) = (number(&coarse, "peak_density_over_exact"), number(&fine, "peak_density_over_exact"));
    let (l1c, l1f) = (number(&coarse, "l1_density"), number(&fine, "l1_density"));
    eprintln!(
        "r-z Sedov: shock {shock_c:+.4} -> {shock_f:+.4}; peak {peak_c:.3} -> {peak_f:.3}; L1 {l1c:.3} -> {l1f:.3}"
    );
    assert!(shock_f.abs() < 0.05, "shock radius error {shock_f}");
    assert!(shock_f.abs() < shock_c.abs(), "shock radius error falls: {shock_c} -> {shock_f}");
    assert!(peak_f > 0.55 && peak_f > peak_c, "peak density / exact {peak_c} -> {peak_f}");
    assert!(l1f < l1c, "L1 falls with resolution: {l1c} -> {l1f}");
    let peaks = peaks_by_polar_angle(&rows);
    let mean = peaks.iter().map(|p| p.0).sum::<f64>() / peaks.len() as f64;
    let r_exact = number(&fine, "exact_shock_radius_m");
    eprintln!("peaks by polar angle (0-15°, …, 75-90°): {peaks:.3?}, exact R {r_exact:.4}");
    for (band, &(rho, r)) in peaks.iter().enumerate() {
        assert!((rho / mean - 1.0).abs() < 0.06, "band {band}: peak {rho} against the mean {mean}");
        assert!((r / r_exact - 1.0).abs() < 0.02, "band {band}: peak at {r} m, exact shock at {r_exact} m");
    }
}

/// Peak of each gauge column of a run's gauges.csv [Pa], by column name.
fn gauge_peaks(dir: &std::path::Path) -> Vec<(String, f64)> {
    gauge_columns(dir).1.into_iter().map(|(name, p)| (name, p.into_iter().fold(f64::NEG_INFINITY, f64::max))).collect()
}

/// Reference: the 137 kg TNT sphere of `cases/liu2003/tnt_sphere_137kg`, its 1D
/// spherical run at the case's resolution (converged to about 2 %, docs/validation.md
/// §5): peak pressure 956 MPa at R/a = 2.5 and 277 MPa at R/a = 5 (real model). Measure:
/// the r–z run of `cases/verification/tnt_sphere_137kg_rz` at its coarse spacing a/20
/// (20 113 rings, t = 0.7 ms), fixed gauges at R/a = 2.5 and 5 at polar angles θ = 0°
/// (on the axis), 30°, 60°, 90° (in the plane z = 0). Tolerances (measured in the
/// case's README):
/// * isotropy: at each radius every angle's peak within 3 % of their mean (the issue's
///   bound at R/a = 5; measured ±0.8 % at 2.5, ±1.4 % at 5);
/// * against the converged 1D peaks: within 20 % at R/a = 2.5 and 12 % at R/a = 5
///   (measured −16 % and −7 %: at 20 particles per charge radius the shock is smeared;
///   the 1D run at the same spacing a/20 is lower still, 741 and 248 MPa);
/// * total energy conserved to 1e-3 (measured +3.1e-4).
#[test]
fn the_137_kg_tnt_sphere_in_r_z_is_isotropic_and_approaches_the_1d_peaks() {
    let dir = temp_dir("tnt-rz");
    let o = undex()
        .arg("run")
        .arg(case("cases/verification/tnt_sphere_137kg_rz/case.toml"))
        .arg("--out")
        .arg(&dir)
        .args(["--force", "-q", "--no-figures"])
        .output()
        .expect("the undex binary runs");
    assert_ok(&o, "TNT sphere in r-z");
    let s = summary(&dir);
    let peaks = gauge_peaks(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    let de = s["conservation"]["relative_energy_change"].as_f64().unwrap();
    assert!(de.abs() < 1e-3, "energy change {de}");
    for (radius, one_d, tolerance) in [("Ra2.5", 956e6, 0.20), ("Ra5", 277e6, 0.12)] {
        let at: Vec<f64> = peaks.iter().filter(|(n, _)| n.starts_with(&format!("{radius}_"))).map(|p| p.1).collect();
        assert_eq!(at.len(), 4, "{radius}: gauges {peaks:?}");
        let mean = at.iter().sum::<f64>() / 4.0;
        let mpa: Vec<f64> = at.iter().map(|p| p / 1e6).collect();
        eprintln!("{radius}: peaks at θ = 0, 30, 60, 90°: {mpa:.1?} MPa; mean / 1D {:.3}", mean / one_d);
        for p in &at {
            assert!((p / mean - 1.0).abs() < 0.03, "{radius}: peak {p} against the mean {mean} of {at:?}");
        }
        assert!((mean / one_d - 1.0).abs() < tolerance, "{radius}: mean peak {mean} against the 1D {one_d}");
    }
}

const WALL_RZ: &str = "cases/underwater/tnt_137kg_near_rigid_wall_rz/case.toml";

/// The 137 kg TNT sphere 2.5 a from a rigid wall (a symmetry plane) in r–z at a/20.
/// Reference: the normal reflection from a rigid wall of a plane shock of the free-field
/// peak p_i (the water's Rankine–Hugoniot relations by the exact Riemann solver,
/// `undex_core::reference::shock_reflection`, itself checked against the ideal gas's
/// closed form), p_r = 2.72 p_i here; the acoustic value is 2 p_i. Measures
/// (`analysis.kind = "wall_reflection"`): the wall gauge's peak at the foot of the normal
/// (normal incidence), and the free-field gauge's at the same distance on the other side.
/// Tolerances: the wall peak within 10 % of p_r (measured −6.8 %; −5.6 % at a/40, the
/// smeared front of a decaying pulse reflecting below the plane-shock value, README);
/// above the acoustic 2 p_i by at least 15 % (measured factor 2.54: a wall that did not
/// stop the flow, or reflected linearly, fails); the free-field peak equal to the
/// free-field r–z case's at θ = 0 within 1 % (799.1 against 798.8 MPa, docs/validation.md
/// §14: the wall does not disturb the incident side before its peak); energy to 1e-3.
#[test]
fn a_charge_near_a_rigid_wall_loads_it_with_the_reflected_shock_pressure() {
    let (o, s) = run_case_summary("wall-rz", WALL_RZ, &[]);
    assert_ok(&o, "wall r-z");
    let k = &s["key_numbers"];
    let f = |path: &[&str]| path.iter().fold(k, |v, p| &v[*p]).as_f64().unwrap_or_else(|| panic!("{path:?} in {k}"));
    let (incident, wall) = (f(&["incident_gauge", "peak_pressure_pa"]), f(&["wall_gauge", "peak_pressure_pa"]));
    let reference = f(&["reflected_pressure_pa"]);
    assert!((f(&["reflection_factor_reference"]) - 2.72).abs() < 0.02, "{k}");
    assert!((wall / reference - 1.0).abs() < 0.10, "wall {wall:e} Pa against p_r = {reference:e} Pa");
    assert!(wall > 1.15 * 2.0 * incident, "wall {wall:e} Pa against 2 p_i = {:e} Pa", 2.0 * incident);
    assert!((incident / 798.8e6 - 1.0).abs() < 0.01, "free field {incident:e} Pa");
    let energy = s["conservation"]["relative_energy_change"].as_f64().unwrap();
    assert!(energy.abs() < 1e-3, "energy {energy}");
}

const CYLINDER_LD3_RZ: &str = "cases/underwater/tnt_137kg_cylinder_ld3_rz/case.toml";

/// Peak pressure [Pa] and half-peak arrival [s] by polar angle [°] on the ring at
/// `r_over_a` of a directivity analysis.
fn ring(k: &serde_json::Value, r_over_a: f64) -> (serde_json::Value, Vec<(f64, f64, f64)>) {
    let rings = k["distances"].as_array().expect("distances");
    let r = rings
        .iter()
        .find(|r| (r["distance_over_a"].as_f64().unwrap() - r_over_a).abs() < 1e-3)
        .unwrap_or_else(|| panic!("no ring at R/a = {r_over_a}: {k}"))
        .clone();
    let g = r["gauges"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| {
            let f = |key: &str| g[key].as_f64().unwrap_or_else(|| panic!("{key} of {g}"));
            (f("polar_angle_deg"), f("peak_pressure_pa"), f("arrival_time_s"))
        })
        .collect();
    (r, g)
}

/// A 137 kg TNT cylinder of length/diameter 3 (`cases/underwater/tnt_137kg_cylinder_ld3_rz`)
/// at a coarse spacing R/8 (a/13.2), lit at one end and at its centre, the
/// `directivity` analysis on rings at 2.5 a and 5 a (a: the radius of the sphere of equal
/// mass), every 15° of polar angle. References, measures and tolerances:
/// * centre initiation: the problem is symmetric about the plane z = 0, the lattice too,
///   so the peaks and arrivals at θ and 180° − θ agree to the gauges' 1e-6 m rounding
///   (measured 8e-7; tolerance 1e-5);
/// * end initiation: the programmed burn reaches the far face L/D_CJ = 142.5 µs after
///   the near one, so the pulse ahead of the detonation (θ = 0°) arrives later than the
///   one behind it (180°), though from the same 0.186 m of water, by less than L/D (the
///   forward-driven pulse is the faster one): measured 0.79 L/D; bounds 0.3–1.0 L/D. It
///   is also the stronger, driven by the detonation front's normal incidence on the far
///   face where the near face sees the products at the rear of the Taylor wave: measured
///   2.0× at 2.5 a; bound 1.5× (a burn that ignored the initiation point fails both);
/// * centre initiation, 5 a: the long charge radiates more strongly sideways than along
///   its axis (its side has 6 times the area of its two end faces): 90° over 0° measured 1.32; bound 1.15;
/// * the solid-angle mean peak at 5 a against the converged 1D sphere of equal mass
///   (277 MPa, docs/validation.md §5): within 15 % for both initiations (measured −7.6 %
///   and −6.1 %; at the shipped spacing R/12, −0.6 % and +1.0 %: the case's README; the
///   r–z sphere at that spacing reads −7.7 %, so part of the difference is the shape's);
/// * total energy conserved to 1e-3 (measured 3.2e-4 and 3.4e-4).
#[test]
fn a_cylindrical_charge_s_shock_depends_on_direction_and_initiation() {
    let s = 0.164592966 / 8.0;
    let spacing = [format!("region[0].spacing_m={s}"), format!("region[1].spacing_m={s}")];
    let (o, end) = run_case_summary("cylinder-end", CYLINDER_LD3_RZ, &spacing);
    assert_ok(&o, "cylinder, end-initiated");
    let mut centre_sets = spacing.to_vec();
    centre_sets.push("detonation.initiation[0].position_m=[0.0, 0.0]".to_string());
    let (o, centre) = run_case_summary("cylinder-centre", CYLINDER_LD3_RZ, &centre_sets);
    assert_ok(&o, "cylinder, centre-initiated");

    for (name, run) in [("end", &end), ("centre", &centre)] {
        let energy = run["conservation"]["relative_energy_change"].as_f64().unwrap();
        assert!(energy.abs() < 1e-3, "{name}: energy {energy}");
        let (r5, _) = ring(&run["key_numbers"], 5.0);
        let mean = r5["mean_peak_over_directions_pa"].as_f64().expect("a mean over 0-180°");
        eprintln!(
            "{name}: mean peak at 5 a {:.1} MPa ({:+.1} % of the 1D sphere)",
            mean / 1e6,
            (mean / 277e6 - 1.0) * 100.0
        );
        assert!((mean / 277e6 - 1.0).abs() < 0.15, "{name}: mean peak at 5 a {mean:e} Pa");
    }

    for r_over_a in [2.5, 5.0] {
        let (_, g) = ring(&centre["key_numbers"], r_over_a);
        assert_eq!(g.len(), 13, "every 15° from 0 to 180°");
        for (a, b) in g.iter().zip(g.iter().rev()) {
            assert!((a.0 + b.0 - 180.0).abs() < 1e-3, "{a:?} {b:?}");
            assert!((a.1 / b.1 - 1.0).abs() < 1e-5 && (a.2 / b.2 - 1.0).abs() < 1e-5, "mirror: {a:?} {b:?}");
        }
    }
    let (_, g) = ring(&centre["key_numbers"], 5.0);
    assert!(g[6].1 > 1.15 * g[0].1, "centre-lit, 5 a: side-on {:e} Pa against end-on {:e} Pa", g[6].1, g[0].1);

    let (_, g) = ring(&end["key_numbers"], 2.5);
    let (ahead, behind) = (g[0], g[12]);
    let burn = 6.0 * 0.164592966 / 6930.0;
    let lag = (ahead.2 - behind.2) / burn;
    eprintln!("end-lit, 2.5 a: ahead/behind peak {:.2}, arrival lag {lag:.2} L/D", ahead.1 / behind.1);
    assert!(ahead.1 > 1.5 * behind.1, "ahead {ahead:?} behind {behind:?}");
    assert!(lag > 0.3 && lag < 1.0, "arrival lag {lag} L/D: ahead {ahead:?} behind {behind:?}");
}
