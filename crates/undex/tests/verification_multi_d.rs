//! Verification of 2D and 3D runs against exact solutions (issue 14, item 4): the Noh
//! implosion in 2D (cylindrical) and 3D (spherical), and the Sod shock tube along each
//! axis of a thin 2D and 3D box against the 1D run at the same spacing. Each test names
//! its reference, its measure and its tolerance; the measured values are in the cases'
//! READMEs and docs/validation.md §12.

mod common;
use common::*;

const NOH_2D: &str = "cases/verification/noh_cylindrical_2d/case.toml";
const NOH_3D: &str = "cases/verification/noh_spherical_3d/case.toml";
const SOD_1D: &str = "cases/verification/sod_shock_tube/case.toml";
const SOD_2D: &str = "cases/verification/sod_shock_tube_2d/case.toml";
const SOD_3D: &str = "cases/verification/sod_shock_tube_3d/case.toml";

fn run_ok(name: &str, rel: &str, sets: &[String]) -> serde_json::Value {
    let (o, s) = run_case_summary(name, rel, sets);
    assert_ok(&o, name);
    s
}

fn number(v: &serde_json::Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v}"))
}

/// The Noh key numbers of output time `t` [s].
fn at_time(s: &serde_json::Value, t: f64) -> serde_json::Value {
    s["key_numbers"]["by_time"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| (number(m, "time_s") - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no output at t = {t}"))
        .clone()
}

fn energy_change(s: &serde_json::Value) -> f64 {
    s["conservation"]["relative_energy_change"].as_f64().unwrap()
}

/// Reference: the exact Noh solution for ν = 2, γ = 5/3, u0 = 1
/// (`undex_core::reference::noh`): shock at r_s = t/3 (0.2 at t = 0.6), post-shock
/// density 16. Measures (`analysis/noh.rs`), at t = 0.6 in quadrant runs at lattice
/// spacings 0.02 and 0.01 m (10 and 20 initial spacings per shock radius):
/// * post-shock density: mean over the plateau window 0.3 r_s ≤ r ≤ 0.8 r_s, which
///   leaves out the wall-heating dip at the centre (ρ ≈ 0.27 × 16 there at every
///   resolution, a known defect of artificial viscosity without heat flux) and the
///   smeared shock. Within 10 % of 16 at 0.01 m (measured −7.0 %; −19.4 % at 0.02 m,
///   −2.6 % at 0.005 m in the README): a margin of 3 points over the measurement, which
///   an error that stopped converging would exceed;
/// * shock radius (where ρ crosses 10, half-way between 4 ahead and 16 behind) within
///   8 % at 0.01 m (measured +5.3 %; +12.0 % at 0.02 m, +2.2 % at 0.005 m);
/// * convergence: both errors fall by at least 1.5× when the spacing is halved
///   (measured 2.8× and 2.3×), and L1(ρ) over r ≤ 1.5 r_s falls;
/// * total energy conserved to 1e-4 (measured 3e-6 and 2e-6).
#[test]
fn a_2d_cylindrical_implosion_converges_to_the_noh_solution() {
    let coarse = at_time(&run_ok("noh2d-0.02", NOH_2D, &["region[0].spacing_m=0.02".into()]), 0.6);
    let fine_run = run_ok("noh2d-0.01", NOH_2D, &[]);
    let fine = at_time(&fine_run, 0.6);
    assert_eq!(fine_run["key_numbers"]["reference"], "exact Noh (1987) solution, cylindrical (nu = 2)");
    assert_eq!(number(&fine, "exact_post_shock_density_kg_m3"), 16.0);
    assert!(energy_change(&fine_run).abs() < 1e-4, "energy change {}", energy_change(&fine_run));
    let plateau = |m: &serde_json::Value| number(m, "plateau_mean_relative_error");
    let shock = |m: &serde_json::Value| number(m, "shock_radius_relative_error");
    let l1 = |m: &serde_json::Value| number(m, "l1_density");
    eprintln!(
        "2D Noh: plateau {:+.4} -> {:+.4}, shock {:+.4} -> {:+.4}, L1 {:.3} -> {:.3}, velocity shock {:+.4}",
        plateau(&coarse),
        plateau(&fine),
        shock(&coarse),
        shock(&fine),
        l1(&coarse),
        l1(&fine),
        number(&fine, "velocity_shock_radius_relative_error")
    );
    assert!(plateau(&fine).abs() < 0.10, "post-shock density error {}", plateau(&fine));
    assert!(shock(&fine).abs() < 0.08, "shock radius error {}", shock(&fine));
    assert!(plateau(&fine).abs() * 1.5 < plateau(&coarse).abs(), "plateau error does not converge");
    assert!(shock(&fine).abs() * 1.5 < shock(&coarse).abs(), "shock radius error does not converge");
    assert!(l1(&fine) < l1(&coarse), "L1 does not fall");
}

/// Reference: the exact Noh solution for ν = 3, γ = 5/3, u0 = 1: shock at r_s = t/3,
/// post-shock density 64. An octant run at its coarse spacing 0.04 m (8,219 particles,
/// the most a test can afford), measured at t = 0.3 and 0.6 s, 2.5 and 5 initial spacings
/// per shock radius (the Noh problem has no length scale, so a later time of one run is
/// a finer resolution of the same flow: in 2D the run at 0.01 m gives at t = 0.3 the
/// numbers of the run at 0.02 m at t = 0.6 to 1e-4, in 3D to a few per cent). The
/// density stays far below 64 at this resolution (the README: 13 at 0.04 m, 24 at
/// 0.025 m, 31 at 0.02 m), so the shock is located by the velocity, where the radial
/// velocity crosses −u0/2. Measures and tolerances:
/// * shock radius (velocity) at t = 0.6 ahead of r_s by less than 100 % (measured
///   +75 %; +144 % at t = 0.3; +41 % at 0.025 m and +31 % at 0.02 m in the README), and
///   its error smaller than at t = 0.3;
/// * plateau mean density (0.3 r_s ≤ r ≤ 0.8 r_s) rising from t = 0.3 to 0.6, and above
///   0.15 × 64 = 9.6 at t = 0.6 (measured 5.8 and 13.1; 24.5 at 0.025 m, 31.3 at 0.02 m);
/// * total energy conserved to 1e-3 (measured 4e-5).
///
/// These are bounds on a coarse run, set from its measurement with a margin of about a
/// third, not accuracy claims: they catch a broken inflow, octant or energy equation.
/// A run without the radial inflow has no shock; one with a wrong octant (a missing
/// mirror) loses the pile-up at the symmetry planes.
#[test]
fn a_3d_spherical_implosion_approaches_the_noh_solution() {
    let s = run_ok("noh3d", NOH_3D, &[]);
    assert_eq!(s["key_numbers"]["reference"], "exact Noh (1987) solution, spherical (nu = 3)");
    assert!(energy_change(&s).abs() < 1e-3, "energy change {}", energy_change(&s));
    let (early, late) = (at_time(&s, 0.3), at_time(&s, 0.6));
    let shock = |m: &serde_json::Value| number(m, "velocity_shock_radius_relative_error");
    let plateau = |m: &serde_json::Value| number(m, "plateau_mean_density_kg_m3");
    eprintln!(
        "3D Noh at 0.04 m: velocity shock {:+.4} -> {:+.4}, plateau {:.2} -> {:.2}, density shock {:?}",
        shock(&early),
        shock(&late),
        plateau(&early),
        plateau(&late),
        late["shock_radius_relative_error"]
    );
    assert!(shock(&late) > 0.0 && shock(&late) < 1.0, "velocity shock radius error {}", shock(&late));
    assert!(shock(&late) < shock(&early), "the shock radius error does not fall with r_s/spacing");
    assert!(plateau(&late) > plateau(&early), "the post-shock density does not rise with r_s/spacing");
    assert!(plateau(&late) > 0.15 * 64.0, "post-shock density {}", plateau(&late));
}

/// `--set` overrides that turn the x-tube of a case into one along `axis`: the boxes'
/// corners permuted (x ↔ axis) and the boundaries' axes swapped likewise.
fn along_axis(dimension: usize, axis: usize, boxes: &[([f64; 3], [f64; 3])], walls: &[usize]) -> Vec<String> {
    let names = ["x", "y", "z"];
    let swap = |k: usize| {
        if k == 0 {
            axis
        } else if k == axis {
            0
        } else {
            k
        }
    };
    let vector = |v: &[f64; 3]| {
        let mut out = [0.0; 3];
        for k in 0..dimension {
            out[swap(k)] = v[k];
        }
        format!("[{}]", out[..dimension].iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(","))
    };
    let mut sets = Vec::new();
    for (i, (lo, hi)) in boxes.iter().enumerate() {
        sets.push(format!("region[{i}].shape.min_m={}", vector(lo)));
        sets.push(format!("region[{i}].shape.max_m={}", vector(hi)));
    }
    for (i, &k) in walls.iter().enumerate() {
        sets.push(format!("boundary[{i}].axis={}", names[swap(k)]));
    }
    sets
}

/// The L1(ρ) at t = 0.15 and the tube axis of a Sod run.
fn sod_l1(name: &str, rel: &str, sets: &[String]) -> (f64, String) {
    let s = run_ok(name, rel, sets);
    assert!(energy_change(&s).abs() < 1e-4, "{name}: energy change {}", energy_change(&s));
    (number(&s["key_numbers"], "l1_density"), s["key_numbers"]["tube_axis"].as_str().unwrap_or("-").to_string())
}

/// Reference: the exact Riemann solution of Sod's problem (Toro's solver,
/// `undex_core::reference::riemann_ideal_gas`), through the 1D run at the same uniform
/// spacing. Measure: L1(ρ) at t = 0.15 over every particle, read along the tube axis
/// (`analysis/sod.rs`), of a thin box with symmetry walls across (2D: 0.04 m = 8
/// spacings of 0.005 m, 1,600 particles; 3D: 0.06 × 0.06 m = 6 × 6 spacings of 0.01 m,
/// 3,600 particles), the tube along x, y (and z). Tolerances: each axis within 20 % of
/// the 1D L1 at that spacing (the criterion; measured 2D 0.00803 vs 1D 0.00879,
/// −8.7 %; 3D 0.01332 vs 0.01453, −8.3 %), and the axes equal to 1e-9 relative (the
/// lattice and the walls are the same up to a permutation of the axes, so the runs
/// differ only in the order of floating-point sums: measured 1e-14).
#[test]
fn sod_along_every_axis_of_a_2d_and_a_3d_box_matches_the_1d_tube() {
    let n = |k: u32| vec![format!("region[0].particles={k}"), format!("region[1].particles={k}")];
    let (one_d_2, _) = sod_l1("sod1d-100", SOD_1D, &n(100));
    let (one_d_3, _) = sod_l1("sod1d-50", SOD_1D, &n(50));
    let w2 = 0.04;
    let boxes_2 = [([-0.5, 0.0, 0.0], [0.0, w2, 0.0]), ([0.0, 0.0, 0.0], [0.5, w2, 0.0])];
    let w3 = 0.06;
    let boxes_3 = [([-0.5, 0.0, 0.0], [0.0, w3, w3]), ([0.0, 0.0, 0.0], [0.5, w3, w3])];
    let mut problems = Vec::new();
    for (dimension, rel, boxes, walls, one_d) in
        [(2, SOD_2D, &boxes_2, &[0, 0, 1, 1][..], one_d_2), (3, SOD_3D, &boxes_3, &[0, 0, 1, 1, 2, 2][..], one_d_3)]
    {
        let mut l1 = Vec::new();
        for axis in 0..dimension {
            let sets = along_axis(dimension, axis, boxes, walls);
            let (e, tube) = sod_l1(&format!("sod{dimension}d-{axis}"), rel, &sets);
            assert_eq!(tube, ["x", "y", "z"][axis], "the analysis found the tube along {tube}");
            eprintln!(
                "Sod {dimension}D along {tube}: L1 {e:.6} (1D at the same spacing {one_d:.6}, {:+.2} %)",
                100.0 * (e / one_d - 1.0)
            );
            if (e / one_d - 1.0).abs() > 0.2 {
                problems.push(format!("{dimension}D along {tube}: L1 {e} vs 1D {one_d}"));
            }
            l1.push(e);
        }
        for e in &l1[1..] {
            if (e / l1[0] - 1.0).abs() > 1e-9 {
                problems.push(format!("{dimension}D: the axes differ, L1 {l1:?}"));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Reference: the radial velocity field's definition, v = speed_m_s (x − c)/|x − c|
/// (`case/velocity.rs`). Measure: the initial profile of the 2D Noh case at spacing
/// 0.05 m: every particle's velocity is −1 m/s along its radius, to 1e-12. And bad
/// input is refused with the key named: a centre of the wrong length, a field together
/// with velocity_m_s, a field in a 1D case.
#[test]
fn a_radial_velocity_field_points_every_particle_at_the_centre() {
    let dir = temp_dir("radial-field");
    let o = undex()
        .arg("run")
        .arg(case(NOH_2D))
        .arg("--out")
        .arg(&dir)
        .args(["-q", "--no-figures", "--force", "--set", "region[0].spacing_m=0.05", "--set", "time.end_s=1e-3"])
        .args(["--set", "time.output_times_s=[1e-3]"])
        .output()
        .unwrap();
    assert_ok(&o, "noh 2D, initial state");
    let text = std::fs::read_to_string(dir.join("profiles/profile_0000.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (x, y, vx, vy) = (col("x_m"), col("y_m"), col("velocity_x_m_s"), col("velocity_y_m_s"));
    let mut count = 0;
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|v| v.parse().unwrap_or(f64::NAN)).collect();
        let r = v[x].hypot(v[y]);
        assert!((v[vx] + v[x] / r).abs() < 1e-12 && (v[vy] + v[y] / r).abs() < 1e-12, "{l}");
        count += 1;
    }
    assert!(count > 200, "{count} particles");
    let _ = std::fs::remove_dir_all(&dir);
    for (sets, key, message) in [
        (vec!["region[0].velocity.centre_m=[0.0]"], "region[0].velocity.centre_m", "must be an array of 2 numbers"),
        (vec!["region[0].velocity_m_s=[0.0,0.0]"], "region[0].velocity", "not both"),
    ] {
        let mut cmd = undex();
        cmd.arg("check").arg(case(NOH_2D));
        for s in sets {
            cmd.arg("--set").arg(s);
        }
        let o = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(key) && err.contains(message), "{err}");
    }
    let o = undex()
        .arg("check")
        .arg(case("cases/verification/noh_spherical/case.toml"))
        .args(["--set", "region[0].velocity={ kind = \"radial\", speed_m_s = -1.0, centre_m = [0.0] }"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("region[0].velocity") && err.contains("2D/3D"), "{err}");
}

const SLAB_1D: &str = "cases/liu2003/tnt_slab_in_water/case.toml";
const SLAB_2D: &str = "cases/verification/tnt_slab_in_water_2d/case.toml";

/// The exact products–water Riemann state of the seed's slab (artificial model) as the
/// 1D case's analysis reports it: contact pressure p* [Pa], contact velocity u* [m/s],
/// water shock speed [m/s] (a run of a few steps into `name`).
fn exact_products_water_state(name: &str) -> (f64, f64, f64) {
    let reference = run_ok(
        name,
        SLAB_1D,
        &["detonation.model=artificial".into(), "time.end_s=1e-7".into(), "time.output_times_s=[]".into()],
    );
    let rs = &reference["key_numbers"]["interface_riemann"];
    (number(rs, "contact_pressure_pa"), number(rs, "contact_velocity_m_s"), number(rs, "water_shock_speed_m_s"))
}

/// The 2D code's products–water interface off any axis, on the seed's slab in water run as
/// a strip of a 2D lattice (symmetry planes at y = 0 and 0.01 m, spacing 1 mm, h = 1.5 Δx),
/// artificial (constant-volume) model.
/// Reference: the exact Riemann problem of the products at rest at (ρ0, E0) against water
/// at rest — p* = 3.3828 GPa, u* = 971.7 m/s, water shock 3481.2 m/s — from the general-EOS
/// Riemann solver, as the 1D case's underwater analysis reports it.
/// Measures, at the gauges R/a = 1.25 and 1.5 (on the strip's midline):
/// * the plateau: mean pressure from 3 µs after the shock (p > p*/2) to 90 % of the time
///   the contact needs to reach the gauge (the contact carries the SPH interface blip).
///   Within 2 % of p* (measured +1.32 % and +1.30 %; the same at 0.5 mm, +1.30 / +1.31 %:
///   an error of the lattice at h = 1.5 Δx, not of the spacing — at h = 2 Δx it is −0.6 %;
///   the 1D code at 1 mm gives −0.54 / −0.51 %; docs/validation.md §12.4);
/// * the water shock speed between the two gauges (arrival at p*/2): within 0.5 % of the
///   exact 3481.2 m/s (measured −0.04 %, −0.09 % at 0.5 mm; the 1D code at the same
///   spacing −0.9 %, its lattice gradient of docs/validation.md §3).
#[test]
fn a_2d_slab_in_water_reaches_the_exact_products_water_state() {
    let (p_star, u_star, shock) = exact_products_water_state("slab-reference");
    assert!((p_star / 3.3828e9 - 1.0).abs() < 1e-4, "p* = {p_star}");

    let out = temp_dir("slab2d-artificial");
    let o = undex()
        .arg("run")
        .arg(case(SLAB_2D))
        .arg("--out")
        .arg(&out)
        .args(["--force", "-q", "--no-figures"])
        .args(["--set", "detonation.model=artificial", "--set", "time.end_s=4.8e-5"])
        .args(["--set", "time.output_times_s=[4.8e-5]", "--set", "region[1].shape.max_m=[0.45, 0.01]"])
        .output()
        .unwrap();
    assert_ok(&o, "2D slab in water");
    let (time, gauges) = gauge_columns(&out);
    let mut arrival = Vec::new();
    for (name, x) in [("R/a=1.25_pa", 0.125), ("R/a=1.5_pa", 0.15)] {
        let p = &gauges.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no column {name}")).1;
        let k = p.iter().position(|&v| v > 0.5 * p_star).unwrap_or_else(|| panic!("{name}: no shock"));
        // The crossing of p*/2, interpolated between samples.
        let t_shock = time[k - 1] + (time[k] - time[k - 1]) * (0.5 * p_star - p[k - 1]) / (p[k] - p[k - 1]);
        arrival.push(t_shock);
        let t_contact = (x - 0.1) / u_star;
        let window: Vec<f64> = time
            .iter()
            .zip(p)
            .filter(|(t, _)| **t > t_shock + 3e-6 && **t < 0.9 * t_contact)
            .map(|(_, &v)| v)
            .collect();
        assert!(window.len() > 50, "{name}: {} samples in the plateau window", window.len());
        let plateau = window.iter().sum::<f64>() / window.len() as f64;
        assert!((plateau / p_star - 1.0).abs() < 0.02, "{name}: plateau {plateau:e} Pa against p* = {p_star:e} Pa");
    }
    let speed = 0.025 / (arrival[1] - arrival[0]);
    assert!((speed / shock - 1.0).abs() < 0.005, "water shock {speed} m/s against {shock} m/s");
    let _ = std::fs::remove_dir_all(&out);
}

const SLAB_FINITE: &str = "cases/underwater/tnt_slab_finite_width_2d/case.toml";

/// Front pressure [Pa] of a gauge: the largest pressure within `window` [s] of its
/// half-peak arrival (the front's rise, before anything that follows it).
fn front_pressure(time: &[f64], p: &[f64], window: f64) -> f64 {
    let peak = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let k = p.iter().position(|&v| v >= 0.5 * peak).expect("the pulse arrives");
    time.iter().zip(p).filter(|(t, _)| **t >= time[k] && **t <= time[k] + window).map(|(_, &v)| v).fold(0.0, f64::max)
}

/// Where the 1D slab stops holding: the seed's slab in water made 0.1 m wide
/// (`cases/underwater/tnt_slab_finite_width_2d`, W/a = 1, 2 mm), artificial model, the
/// water shock's front pressure on the axis y = 0.
/// References:
/// * the exact 1D products–water state (general-EOS Riemann solver, as the 1D case's
///   analysis reports it): p* = 3.3828 GPa, u* = 971.7 m/s, shock U = 3481.2 m/s;
/// * causality: the charge's edge (x = a, y = W/2) sends its rarefaction along the shock
///   front at the lateral speed √(c₂² − (U − u*)²) of a signal in the shocked water (c₂
///   its sound speed there, from the seed's polynomial water, data/materials/
///   water_liu2003.toml, at ρ₂ = ρ0 U/(U − u*)): c₂ = 4118 m/s, 3265 m/s laterally, so it
///   reaches the axis at x_c = a + U (W/2)/3265 = 1.53 a. Before x_c the axis cannot know
///   the charge is finite; after it the front must fall.
///
/// Measures and tolerances (measured in the case's README):
/// * the front at R/a = 1.2 and 1.3 within 5 % of p* (measured +3.5 %, +2.1 %; the 2D
///   lattice at 2 mm reads +3 % on the infinite strip too);
/// * the onset, the first gauge whose front is 2 % below the mean of those two, lies
///   at or before x_c and after 1.3 a (measured 1.4 a; at 1 mm the 1 % onset moves from
///   1.32 a to 1.42 a, halving its distance to x_c);
/// * beyond x_c the front falls: at R/a = 1.6 more than 10 % below p* (measured −15.8 %),
///   and it keeps falling to R/a = 2 (a width that had no effect, as on the strip, fails).
#[test]
fn a_slab_of_finite_width_departs_from_the_1d_answer_after_its_edge_signal() {
    let (p_star, u_star, shock) = exact_products_water_state("slab-finite-reference");
    // the seed's polynomial water (data/materials/water_liu2003.toml) in compression:
    // p = a1 μ + a2 μ² + a3 μ³ + (b0 + b1 μ) ρ0 e, μ = ρ/ρ0 − 1
    let (a1, a2, a3, b0, b1, rho0) = (2.2e9, 9.54e9, 1.457e10, 0.28, 0.28, 1000.0);
    let rho2 = rho0 * shock / (shock - u_star);
    let (mu, e2) = (rho2 / rho0 - 1.0, 0.5 * u_star * u_star);
    let dp_drho = (a1 + 2.0 * a2 * mu + 3.0 * a3 * mu * mu + b1 * rho0 * e2) / rho0;
    let dp_de = (b0 + b1 * mu) * rho0;
    let c2 = (dp_drho + p_star / (rho2 * rho2) * dp_de).sqrt();
    let lateral = (c2 * c2 - (shock - u_star).powi(2)).sqrt();
    let (a, half_width) = (0.1, 0.05);
    let x_c = (a + shock * half_width / lateral) / a;
    eprintln!("c2 = {c2:.0} m/s, lateral {lateral:.0} m/s, edge signal on the axis at R/a = {x_c:.3}");
    assert!((c2 - 4118.0).abs() < 5.0 && (x_c - 1.533).abs() < 0.005, "c2 {c2}, x_c {x_c}");

    let out = temp_dir("slab-finite");
    let o = undex()
        .arg("run")
        .arg(case(SLAB_FINITE))
        .arg("--out")
        .arg(&out)
        .args(["--force", "-q", "--no-figures"])
        .args(["--set", "detonation.model=artificial", "--set", "time.end_s=3.5e-5", "--set", "time.output_times_s=[]"])
        .output()
        .expect("the undex binary runs");
    assert_ok(&o, "finite slab");
    let (time, columns) = gauge_columns(&out);
    let front: Vec<(f64, f64)> = columns
        .iter()
        .filter_map(|(name, p)| {
            let r_over_a: f64 = name.strip_prefix("Ra")?.strip_suffix("_pa")?.parse().ok()?;
            (r_over_a <= 2.0).then(|| (r_over_a, front_pressure(&time, p, 4e-6)))
        })
        .collect();
    eprintln!("front on the axis (R/a, p/p*): {:?}", front.iter().map(|(r, p)| (*r, p / p_star)).collect::<Vec<_>>());
    let at = |r: f64| front.iter().find(|(x, _)| (x - r).abs() < 1e-9).map(|f| f.1).expect("a gauge there");
    for r in [1.2, 1.3] {
        assert!((at(r) / p_star - 1.0).abs() < 0.05, "R/a = {r}: front {:e} Pa against p* {p_star:e}", at(r));
    }
    let plateau = 0.5 * (at(1.2) + at(1.3));
    let onset = front.iter().find(|(_, p)| *p < 0.98 * plateau).map(|f| f.0).expect("the front falls");
    assert!(onset > 1.3 && onset <= x_c, "onset at R/a = {onset}, edge signal at {x_c}");
    assert!(at(1.6) < 0.9 * p_star, "R/a = 1.6: front {:e} Pa", at(1.6));
    let beyond: Vec<f64> = front.iter().filter(|(r, _)| *r >= 1.6).map(|f| f.1).collect();
    assert!(beyond.windows(2).all(|w| w[1] < w[0]), "the front keeps falling: {beyond:?}");
}
