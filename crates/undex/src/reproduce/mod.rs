//! `undex reproduce`: the whole study of the seed paper (Liu, Liu, Lam & Zong 2003) —
//! the TNT slab detonation, the slab in water and the 137 kg sphere, each with the real
//! and the artificial detonation model — with its figures (the paper's Figs. 1–6 and
//! more) and a report (`report.md`) that puts every key number next to its reference and
//! checks the paper's claims one by one.
//!
//! The runs are independent, so they run side by side (one per core), each on one
//! thread; results do not depend on how they are scheduled.
//!
//! `--continue` finishes an earlier study in the same directory without redoing what is
//! done: each job directory is kept, resumed or run again as `plan` decides.

mod claims;
mod figures;
mod plan;
mod report;
pub mod study;

use crate::case::{build::build_case, error::InputError, load::parse_case_text, Case};
use crate::output::dir::{Layout, OutputDir};
use crate::run::{resume_case, run_case, RunOptions, RunOutcome, RunStatus};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use plan::{plan, Plan};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

pub use study::Job;

/// The paper's three cases as they were when undex was built: the cases of the built-in
/// copy of the default study (`study::read`), so `undex reproduce` works from any directory.
pub const SLAB_DETONATION: &str = include_str!("../../../../cases/liu2003/tnt_slab_detonation/case.toml");
pub const SLAB_IN_WATER: &str = include_str!("../../../../cases/liu2003/tnt_slab_in_water/case.toml");
pub const SPHERE: &str = include_str!("../../../../cases/liu2003/tnt_sphere_137kg/case.toml");
/// The 137 kg sphere with a converged far field (not the paper's scheme; the study runs it
/// beside the paper's).
pub const SPHERE_FAR_FIELD: &str = include_str!("../../../../cases/underwater/tnt_sphere_137kg_far_field/case.toml");

/// Check every run's case (the study's overrides applied) before anything runs; a case
/// the study's overrides break is blamed on the study file's field that holds them.
fn build_cases(st: &study::Study) -> Result<Vec<Case>, InputError> {
    let build = |j: &Job, overrides: &[String]| {
        parse_case_text(&j.case_path, &j.case_text, overrides).and_then(|(t, f)| build_case(&j.case_path, t, f))
    };
    let mut cases = Vec::new();
    for j in &st.jobs {
        match build(j, &j.overrides) {
            Ok(c) => cases.push(c),
            Err(e) => {
                // The overrides as they are without --quick: are the quick ones to blame?
                let full = &j.overrides[..j.overrides.len() - j.quick_overrides];
                let part = if j.quick_overrides > 0 && build(j, full).is_ok() { "quick" } else { "set" };
                let field = format!("{}.{part}", j.field);
                let mut err = InputError::new(
                    &st.path,
                    Some(&field),
                    format!("the case of {} as the study runs it is refused: {e}", j.label()),
                );
                if !st.builtin {
                    err.line = crate::case::error::locate(&st.text, &field);
                }
                return Err(err);
            }
        }
    }
    Ok(cases)
}

/// A finished run.
pub struct Done {
    pub job: Job,
    pub case: Case,
    pub outcome: RunOutcome,
    pub dir: PathBuf,
}

/// Read the study (`study_file`, or the default; see `study::read`) and check every
/// run's case, before any output directory is touched.
pub fn prepare(study_file: Option<&Path>, quick: bool) -> Result<(study::Study, Vec<Case>), InputError> {
    let st = study::read(study_file, quick)?;
    let cases = build_cases(&st)?;
    Ok((st, cases))
}

/// Run the study `st` (its cases checked: `cases`) into the claimed directory `out_dir`;
/// with `continue_study`, keep and resume what an earlier study there left (see `plan`).
/// Returns the process exit code.
#[allow(clippy::too_many_arguments)]
pub fn command(
    st: &study::Study,
    cases: Vec<Case>,
    out_dir: &mut OutputDir,
    quick: bool,
    continue_study: bool,
    jobs_wanted: Option<usize>,
    show_progress: bool,
    interrupt: Option<crate::run::InterruptFlag>,
) -> i32 {
    let start = Instant::now();
    let all = &st.jobs;
    // Every case is good: only now does an earlier study's output go.
    if let Err(e) = out_dir.begin("reproduce") {
        eprintln!("error: {}: cannot replace the earlier outputs: {e}", out_dir.path().display());
        return crate::exit_code::EXIT_ERROR;
    }
    let out = out_dir.path();
    let plans: Vec<Plan> = all
        .iter()
        .zip(&cases)
        .map(|(job, case)| {
            if !continue_study {
                return Plan::Run(String::new());
            }
            let p = plan(&job_dir(out, job), case);
            match &p {
                Plan::Keep(_) => eprintln!("undex: {}: kept (completed, the same case)", job.label()),
                Plan::Resume(ck) => {
                    eprintln!("undex: {}: resumed from t = {:e} s (step {})", job.label(), ck.time(), ck.step())
                }
                Plan::Run(why) => eprintln!("undex: {}: run again: {why}", job.label()),
            }
            p
        })
        .collect();
    let plans = Mutex::new(plans.into_iter().map(Some).collect::<Vec<_>>());
    let workers = jobs_wanted
        .unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1))
        .clamp(1, all.len());
    let multi = MultiProgress::with_draw_target(if show_progress {
        ProgressDrawTarget::stderr_with_hz(5)
    } else {
        ProgressDrawTarget::hidden()
    });
    let overall = multi.add(ProgressBar::new(all.len() as u64));
    overall.set_style(
        ProgressStyle::with_template(
            "reproduce {bar:30.green/white} {pos}/{len} runs [{elapsed_precise}, ETA {eta}] {msg}",
        )
        .expect("template"),
    );
    overall.set_message(format!("{workers} at a time"));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Done, String>>>> = Mutex::new((0..all.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                if k >= all.len() {
                    break;
                }
                let job = &all[k];
                let case = cases[k].clone();
                let dir = job_dir(out, job);
                let plan = plans.lock().expect("plans lock")[k].take().expect("each job is taken once");
                let bar = multi.insert_before(&overall, ProgressBar::new(1));
                let r = (|| {
                    let opts = RunOptions {
                        threads: Some(1),
                        checkpoint_every: None,
                        show_progress,
                        draw_figures: true,
                        interrupt: interrupt.clone(),
                        label: format!("{:<26}", job.label()),
                        bar: Some(bar.clone()),
                        stop_after: None,
                    };
                    match plan {
                        Plan::Keep(summary) => Ok(RunOutcome {
                            status: RunStatus::Completed,
                            summary: *summary,
                            out_dir: dir.clone(),
                            problems: Vec::new(),
                        }),
                        Plan::Resume(ck) => {
                            let mut job_dir = OutputDir::reopen(&dir).map_err(|e| e.to_string())?;
                            resume_case(&case, &mut job_dir, &opts, *ck).map_err(|e| e.to_string())
                        }
                        Plan::Run(_) => {
                            // `force`: a job directory kept by the clearing (or by `plan`)
                            // loses only what undex wrote; one undex did not make is refused
                            let mut job_dir =
                                OutputDir::create(&dir, true, Layout::Run, None).map_err(|e| e.to_string())?;
                            run_case(&case, &mut job_dir, &opts).map_err(|e| e.to_string())
                        }
                    }
                })();
                bar.finish_and_clear();
                overall.inc(1);
                let r = r.map(|outcome| Done { job: job.clone(), case, outcome, dir });
                results.lock().expect("results lock")[k] = Some(r);
            });
        }
    });
    overall.finish_and_clear();
    let mut done = Vec::new();
    for r in results.into_inner().expect("results") {
        match r {
            Some(Ok(d)) => done.push(d),
            Some(Err(e)) => {
                eprintln!("error: {e}");
                return crate::exit_code::EXIT_ERROR;
            }
            None => {
                eprintln!("error: a run did not finish");
                return crate::exit_code::EXIT_ERROR;
            }
        }
    }
    let interrupted = done.iter().find(|d| matches!(d.outcome.status, RunStatus::Interrupted(_)));
    if let Some(d) = interrupted {
        eprintln!(
            "undex: reproduce interrupted ({} and any other unfinished run keep a checkpoint); finish the study with: undex reproduce --continue{}{} --out {}",
            d.job.label(),
            if quick { " --quick" } else { "" },
            if st.builtin || st.path == Path::new(study::DEFAULT_STUDY) {
                String::new()
            } else {
                format!(" --study {}", st.path.display())
            },
            out.display()
        );
        if let RunStatus::Interrupted(sig) = d.outcome.status {
            return 128 + sig as i32;
        }
    }
    let failed: Vec<&Done> = done.iter().filter(|d| matches!(d.outcome.status, RunStatus::Failed(_))).collect();
    let run_time = start.elapsed().as_secs_f64();
    match report::write(out, st, &done, quick, run_time, workers) {
        Ok(summary) => {
            print_screen_summary(&summary, out);
            if !failed.is_empty() {
                for d in failed {
                    eprintln!("undex: {} failed: see {}", d.job.label(), d.dir.join("summary.json").display());
                }
                return crate::exit_code::EXIT_FAILED;
            }
            crate::exit_code::EXIT_OK
        }
        Err(e) => {
            eprintln!("error: writing the report: {e}");
            crate::exit_code::EXIT_ERROR
        }
    }
}

fn print_screen_summary(summary: &report::StudySummary, out: &Path) {
    println!(
        "undex reproduce: Liu, Liu, Lam & Zong (2003), {} runs in {:.1} s",
        summary.runs.len(),
        summary.run_time_s
    );
    println!("  the paper's claims:");
    for c in &summary.claims {
        println!("  [{}] {} — {}", c.verdict, c.claim, c.measured);
    }
    println!("  report: {}", out.join("report.md").display());
}

/// The run directory of `job` in the study directory `out`.
fn job_dir(out: &Path, job: &Job) -> PathBuf {
    out.join(format!("{}_{}", job.study, job.model))
}

pub(crate) fn find<'a>(done: &'a [Done], study: &str, model: &str) -> Option<&'a Done> {
    done.iter().find(|d| d.job.study == study && d.job.model == model)
}

/// The runs of the variants of the job `of` in `model`, in the study's order, with
/// their labels.
pub(crate) fn variants<'a>(done: &'a [Done], of: &str, model: &str) -> Vec<(&'a Done, &'a str)> {
    done.iter()
        .filter(|d| d.job.model == model)
        .filter_map(|d| match &d.job.variant_of {
            Some((o, label)) if o == of => Some((d, label.as_str())),
            _ => None,
        })
        .collect()
}

/// The underwater analysis' key numbers of a run (`None`: none, or of another analysis).
pub(crate) fn water(d: &Done) -> Option<crate::analysis::underwater::KeyNumbers> {
    d.outcome.summary.key_numbers.as_ref()?.underwater().cloned()
}

/// The key numbers of a slab detonation (`None`: none, or of another analysis).
fn slab(d: &Done) -> Option<&crate::analysis::slab::KeyNumbers> {
    match d.outcome.summary.key_numbers.as_ref()? {
        crate::analysis::KeyNumbers::SlabDetonation(k) => Some(k),
        _ => None,
    }
}

/// The key numbers of a real-model slab detonation.
pub(crate) fn real_slab(d: &Done) -> Option<crate::analysis::slab::Real> {
    match slab(d)? {
        crate::analysis::slab::KeyNumbers::Real(k) => Some(k.clone()),
        crate::analysis::slab::KeyNumbers::Artificial(_) => None,
    }
}

/// The key numbers of an artificial-model slab detonation.
pub(crate) fn artificial_slab(d: &Done) -> Option<crate::analysis::slab::Artificial> {
    match slab(d)? {
        crate::analysis::slab::KeyNumbers::Artificial(k) => Some(k.clone()),
        crate::analysis::slab::KeyNumbers::Real(_) => None,
    }
}
