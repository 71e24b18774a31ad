//! The study file of `undex reproduce` (`studies/liu2003.toml`; `--study FILE`): a bad
//! one is refused with the file, the field and why, exit status 2 and nothing written; a
//! good one runs its jobs and checks its claims with its thresholds; `--continue` keeps
//! the runs whose case, as the study now runs it, is unchanged.
//!
//! * every `tests/inputs/bad_studies/*.toml` fixture is refused: exit status 2, its path
//!   and each `# expect:` line of its header in stderr, `<path>:<n>:` where it has a
//!   `# line: <n>`, and the output directory neither created nor touched;
//! * `--set` addresses regions by name as well as by index.

mod common;
use common::*;
use std::path::{Path, PathBuf};

fn bad_studies() -> Vec<PathBuf> {
    let dir = root().join("tests/inputs/bad_studies");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn bad_study_files_are_refused_before_anything_is_written() {
    let files = bad_studies();
    assert!(files.len() >= 5, "expected the fixtures in tests/inputs/bad_studies");
    let base = temp_dir("bad-studies");
    // An earlier directory of the user's, that --force would replace parts of.
    let mine = base.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "mine").unwrap();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let fresh = base.join("fresh");
        for (out, extra) in [(&fresh, None), (&mine, Some("--force"))] {
            let mut args =
                vec!["reproduce", "--quick", "-q", "--study", f.to_str().unwrap(), "--out", out.to_str().unwrap()];
            args.extend(extra);
            let o = run(&args);
            let stderr = String::from_utf8_lossy(&o.stderr);
            let name = f.display();
            assert_eq!(o.status.code(), Some(2), "{name}: {stderr}");
            assert!(stderr.starts_with(&format!("error: {}", f.display())), "{name}: the study file first: {stderr}");
            assert!(!stderr.contains("panicked"), "{name}: {stderr}");
            for want in text.lines().filter_map(|l| l.strip_prefix("# expect: ")) {
                assert!(stderr.contains(want.trim()), "{name}: expected {want:?} in\n{stderr}");
            }
            if let Some(n) = text.lines().find_map(|l| l.strip_prefix("# line: ")) {
                assert!(stderr.contains(&format!("{}:{}: ", f.display(), n.trim())), "{name}: line {n}: {stderr}");
            }
        }
        assert!(!fresh.exists(), "{}: the output directory was created", f.display());
        let left: Vec<_> = std::fs::read_dir(&mine).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, ["notes.txt"], "{}: the earlier directory was touched", f.display());
    }
    let o = run(&[
        "reproduce",
        "-q",
        "--study",
        base.join("none.toml").to_str().unwrap(),
        "--out",
        base.join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("none.toml: cannot read the study file"));
    let _ = std::fs::remove_dir_all(&base);
}

/// A study of one job: the artificial slab at t = 0 (a fraction of a second), with the
/// claim on its initial pressure at `tolerance` and `particles` particles.
fn one_job_study(dir: &Path, tolerance: &str, particles: u32) -> PathBuf {
    let case = root().join("cases/liu2003/tnt_slab_detonation/case.toml");
    let text = format!(
        r#"[[job]]
name = "slab_detonation"
case = "{}"
models = ["artificial"]
set = ["region[TNT].particles={particles}"]
per_model.artificial = ["time.end_s=2e-6"]

[[claim]]
id = "artificial_initial_pressure"
job = "slab_detonation"
model = "artificial"
claim = "The artificial model's initial pressure is around 8.3759e9 Pa"
reference_pa = 8.3759e9
threshold.relative_tolerance = {{ value = {tolerance}, why = "a test's own tolerance" }}
reason = "The test asked for more digits than the paper gives."
details = "the test"
"#,
        case.display().to_string().replace('\\', "/")
    );
    let p = dir.join("study.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// A claim's threshold is the study file's: changed there, the verdict and the report
/// change, with no rebuild; `--continue` reruns a job whose case the study changed and
/// keeps one it did not.
#[test]
fn a_study_file_sets_the_jobs_and_the_thresholds() {
    let base = temp_dir("study-file");
    let out = base.join("out");
    let study = one_job_study(&base, "1e-4", 200);
    let reproduce = |extra: &[&str]| {
        let mut args = vec!["reproduce", "-q", "--study", study.to_str().unwrap(), "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        run(&args)
    };
    let o = reproduce(&[]);
    assert_ok(&o, "reproduce --study (1e-4)");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains(
            "every charge particle within 1e-4 of 8.3759e9 Pa at t = 0, at rest (1e-4: a test's own tolerance)"
        ),
        "{report}"
    );
    assert!(report.contains("| **holds** |"));
    assert!(
        report.contains(&format!("Study file (its jobs, overrides and the claims' thresholds): `{}`", study.display()))
    );
    let s = summary(&out);
    assert_eq!(s["runs"].as_array().unwrap().len(), 1);
    assert_eq!(s["runs"][0]["run"], "slab_detonation/artificial");
    assert_eq!(s["runs"][0]["particles"], 200);
    assert_eq!(s["study"]["path"], study.display().to_string());

    // A tighter threshold than the paper's digits: the claim fails, with the study's reason.
    one_job_study(&base, "1e-9", 200);
    let o = reproduce(&["--continue"]);
    assert_ok(&o, "reproduce --study (1e-9) --continue");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("slab_detonation/artificial: kept (completed, the same case)"), "{stderr}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("within 1e-9 of 8.3759e9 Pa"));
    assert!(report.contains("| **does not hold** |"));
    assert!(report.contains(
        "- **Claim 1 — does not hold.** The test asked for more digits than the paper gives. Details: `the test`."
    ));

    // Another resolution in the study: --continue runs that job again.
    one_job_study(&base, "1e-9", 300);
    let o = reproduce(&["--continue"]);
    assert_ok(&o, "reproduce --study (300 particles) --continue");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("slab_detonation/artificial: run again: ") && stderr.contains("provenance.case_sha256"),
        "{stderr}"
    );
    assert_eq!(summary(&out)["runs"][0]["particles"], 300);
    let _ = std::fs::remove_dir_all(&base);
}

/// `--set` names an entry of an array of tables by its `name`: the same case as by index;
/// a name the case does not have is refused with the names it has.
#[test]
fn set_addresses_regions_by_name() {
    let case = case("cases/liu2003/tnt_sphere_137kg/case.toml");
    let case = case.to_str().unwrap();
    let by_index = run(&["check", case, "--set", "region[0].particles=120", "--set", "region[3].grading.growth=1.1"]);
    let by_name =
        run(&["check", case, "--set", "region[TNT].particles=120", "--set", "region[water, far].grading.growth=1.1"]);
    assert_ok(&by_index, "check by index");
    assert_ok(&by_name, "check by name");
    assert_eq!(by_name.stdout, by_index.stdout);
    let default = run(&["check", case]);
    assert_ne!(by_name.stdout, default.stdout, "the overrides change the case");
    let o = run(&["check", case, "--set", "region[water].particles=1"]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains(
            "--set region[water].particles=1: no `region` entry is named `water`; the names are `TNT`, `water, near`, `water, gauged`, `water, far`"
        ),
        "{stderr}"
    );
}
