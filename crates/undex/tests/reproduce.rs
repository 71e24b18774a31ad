//! `undex reproduce --quick`: the whole study at coarse resolution produces its report,
//! figures and machine-readable summary, with every claim evaluated from measurements.

mod common;
use common::*;

#[test]
fn reproduce_quick_writes_the_report() {
    let out = temp_dir("reproduce").join("out");
    let o = run(&["reproduce", "--quick", "-q", "--out", out.to_str().unwrap()]);
    assert_ok(&o, "reproduce --quick");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for fig in [
        "fig1_pressure",
        "fig2_density",
        "fig3_velocity",
        "fig4_slab_peak_pressure",
        "fig5_slab_history_2.5a",
        "fig6_sphere_peak_pressure",
        "fig_taylor_wave",
        "fig_ratio_real_artificial",
    ] {
        assert!(out.join(format!("figures/{fig}.png")).exists(), "{fig}.png");
        assert!(report.contains(&format!("figures/{fig}.png")), "report shows {fig}");
        // The same figure as SVG beside it, with its text as text.
        let svg = std::fs::read_to_string(out.join(format!("figures/{fig}.svg")))
            .unwrap_or_else(|e| panic!("{fig}.svg: {e}"));
        assert!(svg.starts_with("<?xml") && svg.contains("<svg ") && svg.trim_end().ends_with("</svg>"), "{fig}.svg");
        assert!(report.contains(&format!("figures/{fig}.svg")), "report links {fig}.svg");
    }
    let fig1 = std::fs::read_to_string(out.join("figures/fig1_pressure.svg")).unwrap();
    assert!(
        fig1.contains("<title>Fig. 1: pressure along the TNT slab") && fig1.contains(">\nC-J pressure 21 GPa\n</text>")
    );
    // A case run lists both files of each figure in its summary.
    let case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sphere_real/summary.json")).unwrap()).unwrap();
    assert_eq!(
        case["figures"],
        serde_json::json!(["figures/profiles.png", "figures/profiles.svg", "figures/gauges.png", "figures/gauges.svg"])
    );
    // A claim that does not hold carries its reason in the report, with the section that
    // has the details: the seed's weak detonation front (docs/validation.md §3).
    let reason = report.lines().find(|l| l.starts_with("- **Claim 1 — does not hold.**")).expect("reason of claim 1");
    assert!(reason.contains("80/81 of exact") && reason.contains("Details: `docs/validation.md §3"), "{reason}");
    // Thresholds say why, and a | inside a cell does not break the claims table.
    assert!(report.contains("(1e-4: a few times the rounding of the paper's five digits)"));
    assert!(report.contains("\\|p_m / p_Cole − 1\\|"));
    assert!(report.contains("## The paper's claims"));
    // The methods come from the cases as run: the sphere's departures from the paper show.
    assert!(report.contains("## Methods"));
    let sphere =
        report.lines().find(|l| l.starts_with("| sphere/real | spherical |")).expect("methods row of sphere/real");
    assert!(sphere.contains("density-weighted") && sphere.contains("| 0.5 |"), "{sphere}");
    assert!(report.contains("`tnt_liu2003`: JWL: A = 371.2 GPa"));
    // The sphere with a converged far field: its methods row, its gauge table, its key
    // number, its series in Fig. 6 and its claim rows, each with a verdict.
    let far = report
        .lines()
        .find(|l| l.starts_with("| sphere_far_field/real | spherical |"))
        .expect("methods row, far field");
    assert!(far.contains("| Riemann solver on pairs with water_liu2003; viscosity elsewhere |"), "{far}");
    assert!(report.contains(
        "### Gauges: 137 kg TNT sphere in water, converged far field (Riemann solver in the water, h = 2 Δr;"
    ));
    assert!(report.contains("| sphere_far_field: models agree within 5 % beyond R/a |"));
    let fig6 = std::fs::read_to_string(out.join("figures/fig6_sphere_peak_pressure.svg")).unwrap();
    assert!(fig6.contains("real, converged far field") && fig6.contains("artificial, converged far field"));
    let rows: Vec<&str> =
        report.lines().filter(|l| l.contains("(converged far field: Riemann solver in the water, h = 2 Δr)")).collect();
    let claims_rows: Vec<&&str> = rows.iter().filter(|l| l.starts_with("| 1")).collect();
    assert_eq!(claims_rows.len(), 5, "{rows:#?}");
    for r in claims_rows {
        assert!(r.ends_with("| **holds** |") || r.ends_with("| **does not hold** |"), "{r}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let claims = s["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 17, "the study's claims");
    for c in claims {
        let v = c["verdict"].as_str().unwrap();
        assert!(["holds", "does not hold"].contains(&v), "every claim is decided from a measurement: {c}");
        assert!(!c["measured"].as_str().unwrap().is_empty());
        assert_eq!(c["reason"].is_string(), v != "holds", "a reason exactly where the claim does not hold: {c}");
    }
    assert_eq!(
        s["runs"].as_array().unwrap().len(),
        9,
        "three cases × two models, the slab at h = 2 Δx, and the far-field sphere × two models"
    );
    for f in s["figures"].as_array().unwrap() {
        assert!(f["svg_path"].as_str().unwrap().ends_with(".svg"), "{f}");
    }
    for r in s["runs"].as_array().unwrap() {
        assert_eq!(r["status"], "completed", "{}", r["run"]);
    }
    // Refuses to overwrite its own output without --force.
    let o = run(&["reproduce", "--quick", "-q", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
}

/// `--continue` finishes a study: it keeps the completed runs of the cases as they would
/// be run now (their summaries in the form of an earlier undex too), resumes an
/// interrupted one, runs again the ones that are missing or of another case, then writes
/// the report.
#[test]
fn reproduce_continue_redoes_only_what_is_not_done() {
    let base = temp_dir("reproduce-continue");
    let out = base.join("out");
    let reproduce = |extra: &[&str]| {
        let mut args = vec!["reproduce", "--quick", "-q", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        run(&args)
    };
    // A directory undex did not make is no study to continue, and is left alone.
    let mine = base.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "mine").unwrap();
    let o = run(&["reproduce", "--quick", "-q", "--continue", "--out", mine.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no .undex-output marker"));
    assert_eq!(std::fs::read_dir(&mine).unwrap().count(), 1);
    assert_eq!(reproduce(&["--continue", "--force"]).status.code(), Some(2), "--continue or --force, not both");

    // Into a missing directory, --continue runs the whole study.
    let o = reproduce(&["--continue"]);
    assert_ok(&o, "reproduce --quick --continue (new)");
    assert_eq!(String::from_utf8_lossy(&o.stderr).matches("run again: not run yet").count(), 9);
    // Make every summary one of an undex before summaries named their analysis: still kept.
    for entry in std::fs::read_dir(&out).unwrap() {
        let dir = entry.unwrap().path();
        if dir.join("case.toml").is_file() {
            let mut s = summary(&dir);
            assert!(s.as_object_mut().unwrap().remove("analysis").is_some(), "{}", dir.display());
            std::fs::write(dir.join("summary.json"), serde_json::to_string_pretty(&s).unwrap()).unwrap();
        }
    }
    let kept_summary = std::fs::read(out.join("sphere_real/summary.json")).unwrap();
    let kept_time = std::fs::metadata(out.join("sphere_real/summary.json")).unwrap().modified().unwrap();
    let slab_numbers = summary(&out.join("slab_detonation_artificial"))["key_numbers"].clone();

    // Damage three runs: one lost its summary, one is of another case, one was interrupted.
    std::fs::remove_file(out.join("sphere_artificial/summary.json")).unwrap();
    let water = out.join("slab_in_water_real");
    let mut s = summary(&water);
    s["provenance"]["case_sha256"] = "0".repeat(64).into();
    std::fs::write(water.join("summary.json"), serde_json::to_string_pretty(&s).unwrap()).unwrap();
    let slab = out.join("slab_detonation_artificial");
    let mut cmd = undex();
    cmd.arg("run").arg(case("cases/liu2003/tnt_slab_detonation/case.toml")).arg("--out").arg(&slab);
    // the job's case: reproduce's --quick overrides for the artificial slab
    for set in
        ["detonation.model=artificial", "region[0].particles=400", "time.output_interval_s=2e-6", "time.end_s=2e-6"]
    {
        cmd.args(["--set", set]);
    }
    let o = cmd.args(["--force", "-q", "--stop-after", "20"]).output().unwrap();
    assert_eq!(o.status.code(), Some(4), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_file(out.join("report.md")).unwrap();

    let o = reproduce(&["--continue"]);
    assert_ok(&o, "reproduce --quick --continue");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("sphere/artificial: run again: ") && stderr.contains("summary.json: missing"), "{stderr}");
    assert!(
        stderr.contains("slab_in_water/real: run again: ") && stderr.contains("provenance.case_sha256"),
        "{stderr}"
    );
    assert!(stderr.contains("slab_detonation/artificial: resumed from t = "), "{stderr}");
    assert_eq!(stderr.matches("kept (completed, the same case)").count(), 6, "{stderr}");
    // The kept run is untouched; the resumed one ends as the uninterrupted run did.
    assert_eq!(std::fs::read(out.join("sphere_real/summary.json")).unwrap(), kept_summary);
    assert_eq!(std::fs::metadata(out.join("sphere_real/summary.json")).unwrap().modified().unwrap(), kept_time);
    assert_eq!(summary(&slab)["key_numbers"], slab_numbers);
    assert!(!slab.join("checkpoint").exists(), "a completed run keeps no checkpoint");
    assert!(out.join("report.md").is_file());
    let s = summary(&out);
    assert_eq!(s["runs"].as_array().unwrap().len(), 9);
    for r in s["runs"].as_array().unwrap() {
        assert_eq!(r["status"], "completed", "{}", r["run"]);
    }
    let _ = std::fs::remove_dir_all(&base);
}
