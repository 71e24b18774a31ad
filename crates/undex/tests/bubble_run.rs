//! The gas bubble in an SPH run: a TNT sphere at 50 m depth through its first period
//! (`cases/bubble/tnt_1kg_50m` at a coarse resolution, its non-reflecting end at 300 a).

mod common;

use common::run_case_summary;

const CASE: &str = "cases/bubble/tnt_1kg_50m/case.toml";

/// The bubble's key numbers of the case scaled to `mass` [kg] at a coarse resolution:
/// every length and time ∝ a ∝ W^(1/3) (gauges, spacing, sampling, end time), so that
/// the two runs are the same problem in units of a.
fn coarse_bubble(mass: f64) -> serde_json::Value {
    let f = mass.cbrt();
    let a = 0.05271 * f;
    let sets = vec![
        format!("region[0].x_max_m={a}"),
        format!("region[1].x_min_m={a}"),
        format!("region[1].x_max_m={}", 300.0 * a),
        "region[0].particles=20".to_string(),
        format!("region[1].grading.first_spacing_m={}", a / 20.0),
        "region[1].grading.growth=1.04".to_string(),
        format!("region[1].grading.max_spacing_m={}", 2.0 * f),
        format!("time.output_interval_s={}", 1e-3 * f),
        format!("time.end_s={}", 0.08 * f),
        format!("analysis.charge_size_m={a}"),
        format!("analysis.charge_mass_kg={mass}"),
        format!("gauge[0].position_m={}", 5.0 * a),
        format!("gauge[1].position_m={}", 25.0 * a),
        format!("gauge[2].position_m={}", 50.0 * a),
    ];
    let (o, s) = run_case_summary(&format!("bubble-{mass}"), CASE, &sets);
    common::assert_ok(&o, "coarse bubble run");
    s["key_numbers"]["bubble"].clone()
}

/// References: (1) Hopkinson–Sachs scaling at equal depth: the water, its p∞ and the
/// explosive the same, every length ∝ W^(1/3) and every time likewise, so T and R_max of
/// 137 kg are 137^(1/3) = 5.155 times those of 1 kg; measured to 1.3e-4 (T) and asserted to
/// 0.1 % (the gauges' 1 µs sampling is not scaled, so the step sequences differ slightly).
/// (2) Cole's similitude for TNT at 50 m, T = 2.11 W^(1/3)/(Z + 10.1)^(5/6) = 69.5 ms,
/// R_max = 3.38 W^(1/3)/(Z + 10.1)^(1/3) = 0.863 m for 1 kg, an empirical fit to
/// experiments: within 10 % (measured at this resolution: T +1.6 %, R_max −3.7 %).
/// (3) The in-project Keller–Miksis bubble from the CJ state (T = 58.4 ms, R_max =
/// 0.724 m), which radiates too much in its first 50 µs (docs/validation.md §13), is a
/// lower bound: the SPH bubble is larger and slower.
#[test]
fn a_bubble_at_depth_scales_with_the_cube_root_of_the_charge_and_follows_cole() {
    let (small, large) = std::thread::scope(|s| {
        let small = s.spawn(|| coarse_bubble(1.0));
        let large = s.spawn(|| coarse_bubble(137.0));
        (small.join().unwrap(), large.join().unwrap())
    });
    eprintln!("1 kg: {small}\n137 kg: {large}");
    let num = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}: {v}"));
    let f = 137f64.cbrt();
    for key in ["period_s", "max_radius_m", "max_radius_time_s"] {
        let ratio = num(&large, key) / num(&small, key) / f;
        assert!((ratio - 1.0).abs() < 1e-3, "{key}: 137 kg over 1 kg is {ratio} of 137^(1/3)");
    }
    for what in ["period_deviation", "max_radius_deviation"] {
        let d = small["cole"][what].as_f64().unwrap();
        assert!(d.abs() < 0.10, "against Cole: {what} {d}");
    }
    assert!(num(&small, "period_s") > num(&small["keller_miksis"], "period_s"), "{small}");
    assert!(num(&small, "max_radius_m") > num(&small["keller_miksis"], "max_radius_m"), "{small}");
}
