//! The study file of `undex reproduce` (`studies/liu2003.toml` by default): its jobs,
//! their `--set` and `--quick` overrides, the variants, and the claims' thresholds with
//! why each is what it is. The file is data; what each claim id compares is in
//! `claims.rs`. A study that cannot be run is refused before anything is written, with
//! the file, the field and why.

use crate::case::error::{locate, InputError};
use crate::case::load::read_text_file;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

/// The study `undex reproduce` runs without `--study`, relative to the directory it is run in.
pub const DEFAULT_STUDY: &str = "studies/liu2003.toml";

/// The default study and its cases as they were when undex was built, for a
/// `undex reproduce` run where there is no `studies/liu2003.toml` (outside a checkout).
const BUILTIN_STUDY: &str = include_str!("../../../../studies/liu2003.toml");
const BUILTIN_CASES: [(&str, &str); 4] = [
    ("cases/liu2003/tnt_slab_detonation/case.toml", super::SLAB_DETONATION),
    ("cases/liu2003/tnt_slab_in_water/case.toml", super::SLAB_IN_WATER),
    ("cases/liu2003/tnt_sphere_137kg/case.toml", super::SPHERE),
    ("cases/underwater/tnt_sphere_137kg_far_field/case.toml", super::SPHERE_FAR_FIELD),
];

/// The detonation models a job may run.
const MODELS: [&str; 2] = ["real", "artificial"];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    job: Vec<JobSpec>,
    #[serde(default)]
    variant: Vec<VariantSpec>,
    #[serde(default)]
    claim: Vec<ClaimSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JobSpec {
    name: String,
    case: String,
    models: Vec<String>,
    #[serde(default)]
    set: Vec<String>,
    #[serde(default)]
    per_model: BTreeMap<String, Vec<String>>,
    #[serde(default)]
    quick: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VariantSpec {
    name: String,
    of: String,
    label: String,
    models: Vec<String>,
    #[serde(default)]
    set: Vec<String>,
    #[serde(default)]
    quick: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ClaimSpec {
    id: String,
    job: String,
    model: Option<String>,
    claim: String,
    #[serde(default)]
    threshold: BTreeMap<String, Threshold>,
    r_over_a: Option<f64>,
    reference_pa: Option<f64>,
    reason: String,
    details: String,
}

/// A number a claim's verdict turns on, and why it is that number.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threshold {
    pub value: f64,
    pub why: String,
}

/// What each claim id reads and which numbers it needs.
struct ClaimKind {
    id: &'static str,
    /// It reads one run (`model` required) rather than a job's real and artificial runs.
    one_run: bool,
    thresholds: &'static [&'static str],
    r_over_a: bool,
    reference_pa: bool,
}

const CLAIM_KINDS: [ClaimKind; 7] = [
    ClaimKind {
        id: "cj_convergence",
        one_run: true,
        thresholds: &["tolerance_percent"],
        r_over_a: false,
        reference_pa: false,
    },
    ClaimKind {
        id: "artificial_initial_pressure",
        one_run: true,
        thresholds: &["relative_tolerance"],
        r_over_a: false,
        reference_pa: true,
    },
    ClaimKind {
        id: "near_field_real_higher",
        one_run: false,
        thresholds: &["r_over_a_max", "min_ratio"],
        r_over_a: false,
        reference_pa: false,
    },
    ClaimKind {
        id: "earlier_arrival",
        one_run: false,
        thresholds: &["min_lead_s"],
        r_over_a: true,
        reference_pa: false,
    },
    ClaimKind {
        id: "far_field_agreement",
        one_run: false,
        thresholds: &["r_over_a_min", "tolerance_percent"],
        r_over_a: false,
        reference_pa: false,
    },
    ClaimKind {
        id: "cole_agreement",
        one_run: true,
        thresholds: &["tolerance_percent"],
        r_over_a: true,
        reference_pa: false,
    },
    ClaimKind {
        id: "penney_dasgupta_above",
        one_run: true,
        thresholds: &["min_ratio"],
        r_over_a: false,
        reference_pa: false,
    },
];

/// One run of the study.
#[derive(Clone, Debug)]
pub struct Job {
    /// The job's name ("slab_detonation", "sphere", or a variant's, "slab_detonation_h2").
    pub study: String,
    /// "real" or "artificial".
    pub model: String,
    /// The case file (for messages and the run's records).
    pub case_path: PathBuf,
    pub case_text: String,
    /// `--set` overrides, in order: detonation.model=MODEL first.
    pub overrides: Vec<String>,
    /// For a variant: the job it varies, and its label in the report.
    pub variant_of: Option<(String, String)>,
    /// Where it is in the study file (`job[2]`, `variant[0]`), for messages.
    pub field: String,
    /// How many of `overrides` come from `--quick` (the last ones).
    pub quick_overrides: usize,
}

impl Job {
    pub fn label(&self) -> String {
        format!("{}/{}", self.study, self.model)
    }
}

/// A claim of the study: the check `id` makes on the run(s) of `job`, with its numbers.
#[derive(Clone, Debug)]
pub struct Claim {
    pub id: String,
    pub job: String,
    pub model: Option<String>,
    pub claim: String,
    pub thresholds: BTreeMap<String, Threshold>,
    pub r_over_a: Option<f64>,
    pub reference_pa: Option<f64>,
    pub reason: String,
    pub details: String,
}

impl Claim {
    /// A threshold this claim's id needs (checked present when the study was read).
    pub fn threshold(&self, name: &str) -> &Threshold {
        &self.thresholds[name]
    }
}

/// A study, read and checked.
pub struct Study {
    /// The study file as named (or `studies/liu2003.toml` for the built-in copy).
    pub path: PathBuf,
    /// Whether it is the copy built into undex (no study file where undex was run).
    pub builtin: bool,
    pub text: String,
    pub jobs: Vec<Job>,
    pub claims: Vec<Claim>,
}

/// `a/b/../c` → `a/c` (without touching the file system: the case may not exist yet,
/// and the path is for messages as well).
fn normalize(p: &Path) -> PathBuf {
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    if out.is_empty() {
        PathBuf::from(".")
    } else {
        out.iter().collect()
    }
}

/// Read the study: `study` if given, else `studies/liu2003.toml` here, else the copy
/// built into undex. `quick` adds the jobs' quick overrides.
pub fn read(study: Option<&Path>, quick: bool) -> Result<Study, InputError> {
    match study {
        Some(p) => {
            let text = read_text_file(p, "study file")?;
            parse(p, text, quick, false)
        }
        None if Path::new(DEFAULT_STUDY).is_file() => {
            let p = Path::new(DEFAULT_STUDY);
            let text = read_text_file(p, "study file")?;
            parse(p, text, quick, false)
        }
        None => parse(Path::new(DEFAULT_STUDY), BUILTIN_STUDY.to_string(), quick, true),
    }
}

/// The overrides of one run of job `j` under `model`, in order: the model, the job's
/// `set`, its `per_model` entry, a variant's `set`, then (under --quick) the job's and the
/// variant's `quick`; with how many of them are quick ones.
fn run_overrides(j: &JobSpec, model: &str, set: &[String], quick_set: &[String], quick: bool) -> (Vec<String>, usize) {
    let mut overrides = vec![format!("detonation.model={model}")];
    overrides.extend(j.set.iter().cloned());
    overrides.extend(j.per_model.get(model).into_iter().flatten().cloned());
    overrides.extend(set.iter().cloned());
    if !quick {
        return (overrides, 0);
    }
    overrides.extend(j.quick.iter().cloned());
    overrides.extend(quick_set.iter().cloned());
    (overrides, j.quick.len() + quick_set.len())
}

/// Check the study text `text` of the file `path` and resolve its jobs.
pub fn parse(path: &Path, text: String, quick: bool, builtin: bool) -> Result<Study, InputError> {
    let err = |field: &str, message: String| {
        let mut e = InputError::new(path, Some(field), message);
        e.line = locate(&text, field);
        e
    };
    let file: StudyFile = toml::from_str(&text).map_err(|e| {
        let line = e.span().map(|s| crate::case::error::line_of(&text, s.start));
        let field = e.span().and_then(|s| crate::case::load::path_at(&text, s.start));
        let mut err = InputError::new(path, field.as_deref(), e.message().trim().to_string());
        err.line = line;
        err
    })?;
    let known_name =
        |n: &str| !n.is_empty() && n.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    let check_models = |field: &str, models: &[String]| -> Result<(), InputError> {
        if models.is_empty() {
            return Err(err(field, "no model: give \"real\" and/or \"artificial\"".into()));
        }
        for (k, m) in models.iter().enumerate() {
            if !MODELS.contains(&m.as_str()) {
                return Err(err(
                    &format!("{field}[{k}]"),
                    format!("unknown model `{m}`; allowed: \"real\", \"artificial\""),
                ));
            }
            if models[..k].contains(m) {
                return Err(err(&format!("{field}[{k}]"), format!("`{m}` is listed twice")));
            }
        }
        Ok(())
    };
    let mut names: Vec<(String, String)> = Vec::new(); // (name, field)
    let mut check_name = |field: &str, name: &str| -> Result<(), InputError> {
        if !known_name(name) {
            return Err(err(
                &format!("{field}.name"),
                format!("`{name}`: a job's name is lower-case letters, digits and _ (it names the run's directory)"),
            ));
        }
        if let Some((_, other)) = names.iter().find(|(n, _)| n == name) {
            return Err(err(&format!("{field}.name"), format!("`{name}` is already the name of {other}")));
        }
        names.push((name.to_string(), field.to_string()));
        Ok(())
    };
    if file.job.is_empty() {
        return Err(err("job", "the study has no [[job]]".into()));
    }
    // Each case file once: (as named in the study, normalized path, text).
    let base = path.parent().unwrap_or(Path::new(""));
    let mut cases: Vec<(PathBuf, String)> = Vec::new();
    let mut job_cases = Vec::new();
    for (k, j) in file.job.iter().enumerate() {
        let field = format!("job[{k}]");
        check_name(&field, &j.name)?;
        check_models(&format!("{field}.models"), &j.models)?;
        for m in j.per_model.keys() {
            if !j.models.contains(m) {
                return Err(err(
                    &format!("{field}.per_model.{m}"),
                    format!("`{m}` is not one of this job's models ({})", j.models.join(", ")),
                ));
            }
        }
        let case_path = normalize(&base.join(&j.case));
        let case_text = match cases.iter().find(|(p, _)| *p == case_path) {
            Some((_, t)) => t.clone(),
            None => {
                let t = if builtin {
                    let rel = case_path.to_string_lossy().replace('\\', "/");
                    BUILTIN_CASES.iter().find(|(p, _)| *p == rel).map(|(_, t)| t.to_string()).ok_or_else(|| {
                        err(&format!("{field}.case"), format!("{}: no such case is built into undex", j.case))
                    })?
                } else {
                    read_text_file(&case_path, "case file").map_err(|e| {
                        err(
                            &format!("{field}.case"),
                            format!(
                                "`{}` (relative to the study file's directory, that is {}): {}",
                                j.case,
                                case_path.display(),
                                e.message
                            ),
                        )
                    })?
                };
                cases.push((case_path.clone(), t.clone()));
                t
            }
        };
        job_cases.push((case_path, case_text));
    }
    // The runs of job k's case under the name `study`, one per model, with `set` and
    // `quick_set` after the job's own overrides (a variant's; none for the job itself).
    let runs_of = |k: usize,
                   study: &str,
                   models: &[String],
                   (set, quick_set): (&[String], &[String]),
                   variant_of: Option<(String, String)>,
                   field: &str| {
        models
            .iter()
            .map(|m| {
                let (overrides, quick_overrides) = run_overrides(&file.job[k], m, set, quick_set, quick);
                Job {
                    study: study.to_string(),
                    model: m.clone(),
                    case_path: job_cases[k].0.clone(),
                    case_text: job_cases[k].1.clone(),
                    overrides,
                    variant_of: variant_of.clone(),
                    field: field.to_string(),
                    quick_overrides,
                }
            })
            .collect::<Vec<_>>()
    };
    let mut jobs = Vec::new();
    for (k, j) in file.job.iter().enumerate() {
        jobs.extend(runs_of(k, &j.name, &j.models, (&[], &[]), None, &format!("job[{k}]")));
    }
    for (k, v) in file.variant.iter().enumerate() {
        let field = format!("variant[{k}]");
        check_name(&field, &v.name)?;
        check_models(&format!("{field}.models"), &v.models)?;
        let Some(b) = file.job.iter().position(|j| j.name == v.of) else {
            return Err(err(
                &format!("{field}.of"),
                format!(
                    "no job is named `{}`; the jobs are {}",
                    v.of,
                    file.job.iter().map(|j| format!("`{}`", j.name)).collect::<Vec<_>>().join(", ")
                ),
            ));
        };
        let variant_of = Some((v.of.clone(), v.label.clone()));
        jobs.extend(runs_of(b, &v.name, &v.models, (&v.set, &v.quick), variant_of, &field));
    }
    let mut claims = Vec::new();
    for (k, c) in file.claim.into_iter().enumerate() {
        let field = format!("claim[{k}]");
        let Some(kind) = CLAIM_KINDS.iter().find(|x| x.id == c.id) else {
            return Err(err(
                &format!("{field}.id"),
                format!(
                    "unknown claim id `{}`; undex checks: {}",
                    c.id,
                    CLAIM_KINDS.iter().map(|x| x.id).collect::<Vec<_>>().join(", ")
                ),
            ));
        };
        let runs: Vec<&Job> = jobs.iter().filter(|j| j.study == c.job).collect();
        if runs.is_empty() {
            let mut all: Vec<&str> = jobs.iter().map(|j| j.study.as_str()).collect();
            all.dedup();
            return Err(err(
                &format!("{field}.job"),
                format!(
                    "no job or variant is named `{}`; the study's are {}",
                    c.job,
                    all.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        let has = |m: &str| runs.iter().any(|j| j.model == m);
        match (&c.model, kind.one_run) {
            (Some(m), true) if !has(m) => {
                return Err(err(&format!("{field}.model"), format!("job `{}` has no `{m}` run", c.job)));
            }
            (Some(_), true) => {}
            (None, true) => {
                return Err(err(&field, format!("claim `{}` reads one run: give its `model`", c.id)));
            }
            (Some(_), false) => {
                return Err(err(
                    &format!("{field}.model"),
                    format!("claim `{}` compares the job's real and artificial runs: leave `model` out", c.id),
                ));
            }
            (None, false) => {
                if !(has("real") && has("artificial")) {
                    return Err(err(
                        &format!("{field}.job"),
                        format!(
                            "claim `{}` compares the real and artificial runs of a job; `{}` does not have both",
                            c.id, c.job
                        ),
                    ));
                }
            }
        }
        for t in kind.thresholds {
            if !c.threshold.contains_key(*t) {
                return Err(err(
                    &field,
                    format!(
                        "claim `{}` needs threshold.{t} = {{ value = ..., why = \"...\" }}; its thresholds: {}",
                        c.id,
                        kind.thresholds.join(", ")
                    ),
                ));
            }
        }
        for (name, t) in &c.threshold {
            let tf = format!("{field}.threshold.{name}");
            if !kind.thresholds.contains(&name.as_str()) {
                return Err(err(
                    &tf,
                    format!(
                        "claim `{}` has no threshold `{name}`; its thresholds: {}",
                        c.id,
                        kind.thresholds.join(", ")
                    ),
                ));
            }
            if !t.value.is_finite() {
                return Err(err(&format!("{tf}.value"), "not a finite number".into()));
            }
            if t.why.trim().is_empty() {
                return Err(err(&format!("{tf}.why"), "empty: say why the threshold is what it is".into()));
            }
        }
        for (present, wanted, name) in
            [(c.r_over_a, kind.r_over_a, "r_over_a"), (c.reference_pa, kind.reference_pa, "reference_pa")]
        {
            match (present, wanted) {
                (None, true) => {
                    return Err(err(&field, format!("claim `{}` needs `{name}`", c.id)));
                }
                (Some(_), false) => {
                    return Err(err(&format!("{field}.{name}"), format!("claim `{}` does not use `{name}`", c.id)));
                }
                (Some(x), true) if !x.is_finite() => {
                    return Err(err(&format!("{field}.{name}"), "not a finite number".into()));
                }
                _ => {}
            }
        }
        claims.push(Claim {
            id: c.id,
            job: c.job,
            model: c.model,
            claim: c.claim,
            thresholds: c.threshold,
            r_over_a: c.r_over_a,
            reference_pa: c.reference_pa,
            reason: c.reason,
            details: c.details,
        });
    }
    Ok(Study { path: path.to_path_buf(), builtin, text, jobs, claims })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    #[test]
    fn paths_are_normalized_lexically() {
        assert_eq!(normalize(Path::new("studies/../cases/a/case.toml")), PathBuf::from("cases/a/case.toml"));
        assert_eq!(normalize(Path::new("../cases/./a")), PathBuf::from("../cases/a"));
        assert_eq!(normalize(Path::new("a/..")), PathBuf::from("."));
    }

    /// The checkout's study parses, its jobs are the seven runs of the paper's study and
    /// the two of the converged far-field sphere on the cases on disk, and every run's case builds, with and without --quick. The
    /// built-in copy is that file, with those cases.
    #[test]
    fn the_default_study_runs_the_cases_on_disk() {
        let path = root().join(DEFAULT_STUDY);
        for quick in [false, true] {
            let st = read(Some(&path), quick).unwrap();
            assert!(!st.builtin);
            let labels: Vec<String> = st.jobs.iter().map(Job::label).collect();
            assert_eq!(
                labels,
                [
                    "sphere_far_field/real",
                    "sphere_far_field/artificial",
                    "sphere/real",
                    "sphere/artificial",
                    "slab_in_water/real",
                    "slab_in_water/artificial",
                    "slab_detonation/real",
                    "slab_detonation/artificial",
                    "slab_detonation_h2/real"
                ]
            );
            for j in &st.jobs {
                assert!(j.case_path.is_file(), "{}: {}", j.label(), j.case_path.display());
                assert_eq!(std::fs::read_to_string(&j.case_path).unwrap(), j.case_text, "{}", j.label());
                assert_eq!(j.overrides[0], format!("detonation.model={}", j.model));
            }
            let cases = super::super::build_cases(&st).unwrap();
            // The h = 2 Δx variant is the slab with its own scheme, 2000 particles (400 quick).
            let h2 = &cases[8];
            assert_eq!(h2.spec.scheme.h_factor, 2.0);
            assert_eq!(h2.particle_count(), if quick { 400 } else { 2000 });
            assert_eq!(cases[7].spec.time.end_s, 2e-6, "the artificial slab stops at 2 µs");
            // The far-field sphere keeps its own scheme under the study's overrides.
            assert_eq!(cases[0].spec.scheme.h_factor, 2.0);
            assert_eq!(st.claims.len(), 17);
        }
        let on_disk = std::fs::read_to_string(&path).unwrap();
        assert_eq!(on_disk, BUILTIN_STUDY);
        for (p, t) in BUILTIN_CASES {
            assert_eq!(std::fs::read_to_string(root().join(p)).unwrap(), t, "{p}");
        }
        // The built-in copy gives the same runs.
        let builtin = parse(Path::new(DEFAULT_STUDY), BUILTIN_STUDY.to_string(), true, true).unwrap();
        let disk = read(Some(&path), true).unwrap();
        for (a, b) in builtin.jobs.iter().zip(&disk.jobs) {
            assert_eq!((&a.case_text, &a.overrides), (&b.case_text, &b.overrides), "{}", a.label());
        }
    }

    #[test]
    fn an_unused_or_missing_threshold_is_refused() {
        let t = BUILTIN_STUDY.replace("threshold.min_lead_s", "threshold.lead_s");
        let e = parse(Path::new(DEFAULT_STUDY), t, false, true).err().expect("refused");
        assert!(e.message.contains("needs threshold.min_lead_s"), "{e}");
        let t = BUILTIN_STUDY.replace(
            "threshold.min_lead_s = { value = 0,",
            "threshold.tolerance_percent = { value = 1, why = \"x\" }\nthreshold.min_lead_s = { value = 0,",
        );
        let e = parse(Path::new(DEFAULT_STUDY), t, false, true).err().expect("refused");
        assert!(
            e.to_string().contains("claim[5].threshold.tolerance_percent: claim `earlier_arrival` has no threshold"),
            "{e}"
        );
    }
}
