//! A charge below the free surface in r–z (`[free_surface]`, issue 15 item 3): the water
//! column at rest under gravity, and the surface cut-off against image-source theory.
//! Each test names its reference, its measure and its tolerance.

mod common;
use common::*;

const CASE: &str = "cases/underwater/tnt_1kg_below_free_surface_rz/case.toml";

/// p_atm \[Pa\]: the pressures of a `[free_surface]` run are above it.
const P_ATM: f64 = 101_325.0;

/// A profile's rows by particle id: (x, y, p, |v|).
fn profile(path: &std::path::Path) -> std::collections::BTreeMap<u64, [f64; 4]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (x, y, p, vx, vy, id) =
        (col("x_m"), col("y_m"), col("pressure_pa"), col("velocity_x_m_s"), col("velocity_y_m_s"), col("id"));
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            let f = |k: usize| v[k].parse::<f64>().unwrap();
            (v[id].parse().unwrap(), [f(x), f(y), f(p), f(vx).hypot(f(vy))])
        })
        .collect()
}

const COLUMN: &str = r#"
[case]
name = "column_at_rest"
dimension = 2
geometry = "axisymmetric"
[time]
end_s = 5.0e-4
output_times_s = [5.0e-4]
[scheme]
density = "continuity"
formulation = "density_weighted"
h_factor = 1.5
smoothing_length = "variable_not_below_initial"
cfl = 0.5
[free_surface]
height_m = 0.0
[[region]]
material = "water_liu2003"
shape = { kind = "box", min_m = [0.0, -0.4], max_m = [0.2, 0.0] }
spacing_m = 0.005
[[boundary]]
kind = "symmetry"
axis = "x"
side = "min"
position_m = 0.0
[[boundary]]
kind = "symmetry"
axis = "x"
side = "max"
position_m = 0.2
[[boundary]]
kind = "symmetry"
axis = "y"
side = "min"
position_m = -0.4
[output]
snapshots = false
"#;

/// Reference: hydrostatic equilibrium below a free surface, p = ρ g d (gauge pressure,
/// the water's EOS zero at the surface), ρ ≈ ρ0 = 1000 kg/m³, g = 9.80665 m/s²; the free
/// surface at p = 0, nothing above it. A water column 0.2 m × 0.4 m in r–z (5 mm rings,
/// walls at r = 0.2 m and z = −0.4 m), no charge, run for the charge case's duration,
/// 0.5 ms (436 steps). Measures and tolerances (measured in brackets):
/// * the initial pressure against ρ0 g d within 1e-5 of it (8.8e-7: the EOS-consistent
///   density, ρ(p) > ρ0, gives p slightly above ρ0 g d);
/// * after 0.5 ms the largest displacement of any ring below 1e-6 m, 2e-4 of a spacing
///   (4.7e-9 m; the surface row 4.6e-9 m), the largest speed below 1e-4 m/s (3.8e-6),
///   the largest pressure change below 1 % of p_atm (115 Pa, at the bottom next to the
///   axis). Without the body force the column would rise by ½ g t² = 1.2e-6 m and the
///   hydrostatic pressure (3.9 kPa at the bottom) would relax behind a wave from the
///   bottom; a free surface that felt the water's pressure from outside would move by
///   far more.
#[test]
fn a_water_column_under_gravity_stays_at_rest_below_its_free_surface() {
    let dir = temp_dir("column-at-rest");
    let file = dir.join("case.toml");
    std::fs::write(&file, COLUMN).unwrap();
    let out = dir.join("out");
    let o =
        undex().arg("run").arg(&file).arg("--out").arg(&out).args(["--force", "-q", "--no-figures"]).output().unwrap();
    assert_ok(&o, "column at rest");
    let (start, end) =
        (profile(&out.join("profiles/profile_0000.csv")), profile(&out.join("profiles/profile_0001.csv")));
    let _ = std::fs::remove_dir_all(&dir);
    let (rho0, g) = (1000.0, 9.80665);
    let (mut moved, mut speed, mut drift) = (0.0f64, 0.0f64, 0.0f64);
    for (id, a) in &start {
        let hydrostatic = rho0 * g * -a[1];
        assert!(
            (a[2] - hydrostatic).abs() <= 1e-5 * hydrostatic,
            "ring {id}: p = {} against ρ0 g d = {hydrostatic}",
            a[2]
        );
        let b = end[id];
        moved = moved.max((b[0] - a[0]).hypot(b[1] - a[1]));
        speed = speed.max(b[3]);
        drift = drift.max((b[2] - a[2]).abs());
    }
    eprintln!("largest displacement {moved:e} m, speed {speed:e} m/s, pressure change {drift} Pa");
    assert!(moved < 1e-6, "a ring moved {moved} m");
    assert!(speed < 1e-4, "a ring moves at {speed} m/s");
    assert!(drift < 0.01 * P_ATM, "a ring's pressure changed by {drift} Pa");
}

/// The coarse case (a/10, 19 200 rings) to `end` \[s\], with `extra` appended to the case
/// file: its summary.json.
fn coarse(name: &str, end: f64, extra: &str) -> serde_json::Value {
    let dir = temp_dir(name);
    let file = dir.join("case.toml");
    let text = std::fs::read_to_string(case(CASE)).unwrap();
    std::fs::write(&file, format!("{text}\n{extra}")).unwrap();
    let out = dir.join("out");
    let s = 0.005271181;
    let o = undex()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(["--force", "-q", "--no-figures"])
        .args(["--set", &format!("region[0].spacing_m={s}"), "--set", &format!("region[1].spacing_m={s}")])
        .args(["--set", &format!("time.end_s={end}"), "--set", "time.output_times_s=[1e-4]"])
        .args(["--set", "output.snapshots=false"])
        .output()
        .unwrap();
    assert_ok(&o, name);
    let summary = summary(&out);
    let _ = std::fs::remove_dir_all(&dir);
    summary
}

fn gauge<'a>(k: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    k["gauges"].as_array().unwrap().iter().find(|g| g["name"] == name).unwrap_or_else(|| panic!("gauge {name}"))
}

/// Reference: image-source theory (Cole 1948, surface reflection): the free surface cuts
/// the direct pulse off when the tension from the charge's image arrives, after
/// t_c = T(R_image) − T(R_direct), T(R) the shock's arrival time at distance R (read from
/// the run's own gauges, 4 a to 13 a); the acoustic form (R_image − R_direct)/c0 is
/// reported beside it. Measure (`analysis/surface_cutoff.rs`): the time from the
/// half-peak arrival to the moment the gauge has lost half of its free-field pulse (its
/// relative deficit against the free-field gauge as far from the charge reaches half of its
/// first maximum). Coarse case, a/10 (19 200 rings), to 0.42 ms (the charge-depth gauge's
/// deficit has passed its maximum by 0.41 ms): the gauges 4 a off the
/// axis at depths 1.5 a, 3 a and 6 a. Tolerance: 5 % of the shock-speed t_c (the issue's;
/// measured −2.3 %, −1.2 %, −2.4 % here, −2.7 %, −1.5 %, +3.2 % in the case's a/10 run with
/// its output times, +0.2 %, +1.9 %, +3.1 % at a/20, README).
/// The acoustic t_c is 10–17 % longer than measured at both spacings (the reflection runs
/// through the shocked water, faster than c0): reported, not asserted. With a rigid wall
/// in place of the free surface (a symmetry plane at z = 0) the gauge nearest the surface
/// never loses a quarter of its free-field pulse: no cut-off.
#[test]
fn the_surface_cuts_the_pulse_off_at_the_image_source_time() {
    let free = coarse("cutoff-free", 4.2e-4, "");
    let k = &free["key_numbers"];
    for name in ["r4a_d1.5a", "r4a_d3a", "r4a_d6a"] {
        let g = gauge(k, name);
        let error = g["shock_speed_relative_error"].as_f64().unwrap_or_else(|| panic!("no cut-off at {name}: {g}"));
        eprintln!(
            "{name}: measured {} s, shock-speed t_c {} s ({error:+.4}), acoustic {} s",
            g["measured_delay_s"], g["shock_speed_delay_s"], g["acoustic_delay_s"]
        );
        assert!(error.abs() < 0.05, "{name}: {g}");
    }
    let wall = "[[boundary]]\nkind = \"symmetry\"\naxis = \"y\"\nside = \"max\"\nposition_m = 0.0\n";
    let walled = coarse("cutoff-wall", 2.3e-4, wall);
    let g = gauge(&walled["key_numbers"], "r4a_d1.5a");
    assert!(g["cutoff_time_s"].is_null(), "r4a_d1.5a is cut off below a rigid wall: {g}");
}

/// Input checks of `[free_surface]`: a 1D case refuses it (1D takes `[ambient]`), and water
/// above the surface is refused, each with its message.
#[test]
fn a_free_surface_refuses_a_1d_case_and_water_above_it() {
    let dir = temp_dir("free-surface-inputs");
    let text = std::fs::read_to_string(case(CASE)).unwrap();
    let above = text.replace("height_m = 0.0                     # the plane z = 0", "height_m = -0.1");
    assert_ne!(above, text);
    let file = dir.join("above.toml");
    std::fs::write(&file, above).unwrap();
    let o = undex().arg("check").arg(&file).output().unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("free_surface.height_m") && err.contains("above the free surface"), "{err}");
    let line = "[case]\nname = \"l\"\ndimension = 1\n[time]\nend_s = 1e-6\n[free_surface]\nheight_m = 0.0\n\
                [[region]]\nmaterial = \"water_liu2003\"\nx_min_m = 0.0\nx_max_m = 1.0\nparticles = 10\n";
    let file = dir.join("line.toml");
    std::fs::write(&file, line).unwrap();
    let o = undex().arg("check").arg(&file).output().unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("free_surface") && err.contains("[ambient]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
