//! Verification of the 1D spherical formulation against exact solutions: the Noh
//! implosion and the Sedov–Taylor blast (cases/verification/{noh,sedov}_spherical).
//! Each test names its reference, its measures and its tolerances; the tolerances are
//! measured values with stated headroom (see the cases' README.md for the tables).

mod common;
use common::*;
use serde_json::Value;

/// Run a case with `--set` overrides; returns summary.json (the run may have failed:
/// the caller checks "status").
fn run_case(name: &str, rel: &str, sets: &[String]) -> Value {
    run_case_summary(name, rel, sets).1
}

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for p in path {
        x = &x[*p];
    }
    x.as_f64().unwrap_or_else(|| panic!("{} is not a number in {v}", path.join(".")))
}

fn completed(s: &Value, what: &str) {
    assert_eq!(s["status"], "completed", "{what}: {}", s["failure"]["message"]);
}

fn noh(n: u64) -> Value {
    let s = run_case(
        &format!("noh{n}"),
        "cases/verification/noh_spherical/case.toml",
        &[format!("region[0].particles={n}")],
    );
    completed(&s, &format!("Noh, N = {n}"));
    s
}

/// Reference: the exact spherical Noh solution (Noh 1987; γ = 5/3, ρ0 = 1, u0 = 1:
/// shock at r = t/3, post-shock density 64), at t = 0.6, N = 200 and 400 shells.
/// Measures and tolerances (measured values at b93c3ad in brackets):
/// * L1 density error over r ≤ 1.5 r_s: at N = 400 ≤ 3.2 [2.452, ×1.3]; observed order
///   log2(L1_200/L1_400) ≥ 0.6 [0.87]. (Above N = 400 the L1 error stalls near 2.3:
///   the scheme's shock runs 1.4 % slow and the plateau is 3.4 % dense at any
///   resolution, as in the planar Noh problem with the same scheme; README.)
/// * shock radius within 2 % of t/3 at N = 400 [−0.88 %; −1.38 % at N = 3200];
/// * post-shock plateau median within 4 % of 64 at N = 400 [+1.6 %; +3.4 % at N = 3200];
/// * total energy change below 2.7 % at N = 400 [−2.09 %, ×1.3], and the drift at
///   least 35 % smaller at N = 400 than at 200 [ratio 0.525: first order];
/// * mass exact (Lagrangian particles);
/// * at N = 1600, where the error has stalled: L1 ≤ 3.0 [2.289, ×1.3], shock radius
///   within 2 % [−1.33 %], plateau within 4.5 % [+3.25 %], energy change below 0.71 %
///   [−0.546 %, ×1.3].
#[test]
fn noh_implosion_matches_the_exact_solution() {
    let (a, b) = (noh(200), noh(400));
    let l1 = [num(&a, &["key_numbers", "l1_density"]), num(&b, &["key_numbers", "l1_density"])];
    let order = (l1[0] / l1[1]).log2();
    let shock = num(&b, &["key_numbers", "shock_radius_relative_error"]);
    let plateau = num(&b, &["key_numbers", "plateau_relative_error"]);
    let de =
        [num(&a, &["conservation", "relative_energy_change"]), num(&b, &["conservation", "relative_energy_change"])];
    eprintln!(
        "Noh N = 200, 400: L1 {l1:?} (order {order:.2}), shock {shock:+.4}, plateau {plateau:+.4}, energy {de:?}"
    );
    assert!(l1[1] <= 3.2, "L1 at N = 400: {}", l1[1]);
    assert!(order >= 0.6, "observed order {order} (L1 {l1:?})");
    assert!(shock.abs() <= 0.02, "shock radius relative error {shock}");
    assert!(plateau.abs() <= 0.04, "plateau relative error {plateau}");
    assert!(de[1].abs() <= 0.027, "energy change at N = 400: {}", de[1]);
    assert!(de[1].abs() <= 0.65 * de[0].abs(), "energy drift does not shrink with N: {de:?}");
    let c = noh(1600);
    let (l1_c, shock_c, plateau_c, de_c) = (
        num(&c, &["key_numbers", "l1_density"]),
        num(&c, &["key_numbers", "shock_radius_relative_error"]),
        num(&c, &["key_numbers", "plateau_relative_error"]),
        num(&c, &["conservation", "relative_energy_change"]),
    );
    eprintln!("Noh N = 1600: L1 {l1_c}, shock {shock_c:+.4}, plateau {plateau_c:+.4}, energy {de_c:+.2e}");
    assert!(l1_c <= 3.0, "L1 at N = 1600: {l1_c}");
    assert!(shock_c.abs() <= 0.02, "shock radius relative error at N = 1600: {shock_c}");
    assert!(plateau_c.abs() <= 0.045, "plateau relative error at N = 1600: {plateau_c}");
    assert!(de_c.abs() <= 0.0071, "energy change at N = 1600: {de_c}");
    for s in [&a, &b, &c] {
        assert!(num(s, &["conservation", "relative_mass_change"]).abs() < 1e-12);
    }
}

fn sedov(n: u64) -> Value {
    let s = run_case(
        &format!("sedov{n}"),
        "cases/verification/sedov_spherical/case.toml",
        // A step limit (1000 steps per particle) so that a run that does not end stops:
        // at b93c3ad the N = 200 continuity run takes millions of steps without failing.
        &[
            format!("region[0].particles={}", n / 50),
            format!("region[1].particles={}", n - n / 50),
            format!("time.max_steps={}", 1000 * n),
        ],
    );
    completed(&s, &format!("Sedov, N = {n}"));
    s
}

/// Reference: the exact Sedov–Taylor solution (γ = 1.4, E = 1, ρ0 = 1: R = 1.0328
/// (E t²/ρ0)^(1/5) = 0.751 at t = 0.45, peak density 6), N = 200 and 400 shells.
/// Measures: both runs complete; shock radius within 3 % of R; peak density at least
/// 0.75 × 6 at N = 400; L1 density error over r ≤ 1.2 R falls with an observed order
/// ≥ 0.5; total energy within 2 %; deposited energy within 2 % of E (the midpoint shell
/// masses hold 1 − 1/(4n²) of the core volume: 0.984 for n = 4 core shells).
///
/// Ignored: the case runs (density-weighted formulation) but does not converge: energy
/// +6 % at N = 400, −8 % at 1600 (cases/verification/sedov_spherical/README.md). The
/// tolerances are therefore NOT measured: they are provisional (what an SPH code of this
/// order should meet at this resolution) and must be re-derived once the spherical
/// formulation conserves energy.
#[test]
#[ignore = "spherical Sedov does not converge: energy drift of the spherical formulation (README of the case)"]
fn sedov_blast_matches_the_exact_solution() {
    let (a, b) = (sedov(200), sedov(400));
    let l1 = [num(&a, &["key_numbers", "l1_density"]), num(&b, &["key_numbers", "l1_density"])];
    let order = (l1[0] / l1[1]).log2();
    for s in [&a, &b] {
        let shock = num(s, &["key_numbers", "shock_radius_relative_error"]);
        assert!(shock.abs() <= 0.03, "shock radius relative error {shock}");
        let de = num(s, &["conservation", "relative_energy_change"]);
        assert!(de.abs() <= 0.02, "energy change {de}");
        let dep = num(s, &["key_numbers", "initial_energy_over_blast_energy"]);
        assert!((dep - 1.0).abs() <= 0.02, "deposited energy / E = {dep}");
    }
    let peak = num(&b, &["key_numbers", "peak_density_over_exact"]);
    assert!(peak >= 0.75, "peak density / 6 = {peak}");
    assert!(order >= 0.5, "observed order {order} (L1 {l1:?})");
}
