//! `undex analyse DIR`: redo a completed run's analysis (summary.json "analysis" and
//! "key_numbers", or "analysis_error") and its figures from what the run wrote, without
//! running it again.
//!
//! A completed run keeps no checkpoint, so the run record the analysis and the figures
//! read is rebuilt from the directory: the case from case.toml (the case as run), the
//! profile and snapshot lists from summary.json, the gauge histories from gauges.csv.
//! gauges.csv keeps rows `output.gauge_interval_s` apart (and every gauge's peak), while
//! the run analysed every step's sample; where the file is thinned, the numbers drawn
//! from gauge histories (arrival, decay, impulse) can differ a little from the run's own.

use crate::case::{load_case, Case};
use crate::checkpoint::RunRecord;
use crate::exit_code::{EXIT_BAD_INPUT, EXIT_ERROR, EXIT_OK};
use crate::output::dir::OutputDir;
use crate::summary::{Figures, Status, Summary};
use std::path::Path;

/// A completed run as found in its directory: its case, its summary.json and the
/// record the analysis and figures read.
pub struct CompletedRun {
    pub case: Case,
    pub summary: Summary,
    pub record: RunRecord,
}

/// Read the completed run in `dir`; the error says which file is missing or wrong, and why.
pub fn completed_run(dir: &Path) -> Result<CompletedRun, String> {
    let summary_path = dir.join("summary.json");
    let bytes = std::fs::read(&summary_path).map_err(|e| {
        format!("{}: cannot read it ({e}); is {} an undex run directory?", summary_path.display(), dir.display())
    })?;
    let summary = match crate::summary::from_slice(&bytes, dir) {
        Ok(s) => s,
        Err(_) if is_study_summary(&bytes) => {
            return Err(format!(
                "{}: the summary of a study (`undex reproduce`), not of a run; analyse one of its runs' directories",
                summary_path.display()
            ))
        }
        Err(e) => return Err(format!("{}: not a summary written by undex: {e}", summary_path.display())),
    };
    match summary.status {
        Status::Completed => {}
        s @ (Status::Interrupted | Status::OutputFailed) => {
            return Err(format!(
                "{}: the run is not completed (status \"{}\"); finish it first with: undex resume {}",
                summary_path.display(),
                s.name(),
                dir.display()
            ))
        }
        Status::Failed => {
            return Err(format!(
                "{}: the run is not completed (status \"failed\"); there is nothing to analyse",
                summary_path.display()
            ))
        }
    }
    let case_path = dir.join("case.toml");
    let case = load_case(&case_path, &[]).map_err(|e| e.to_string())?;
    // An edited case.toml would analyse the outputs of one case as those of another.
    if let Some(hash) = &summary.provenance.case_sha256 {
        if &crate::provenance::sha256(&case.text) != hash {
            return Err(format!(
                "{}: not the case that was run (its SHA-256 differs from {} provenance.case_sha256)",
                case_path.display(),
                summary_path.display()
            ));
        }
    }
    let record = record_from_outputs(&case, dir, &summary)?;
    Ok(CompletedRun { case, summary, record })
}

/// The run record of a completed run, rebuilt from its files: what the analysis and the
/// figures use (gauge histories, profiles, snapshots) and the time-step range; the rest
/// (initial totals, wall time) is the run's and stays in summary.json.
fn record_from_outputs(case: &Case, dir: &Path, summary: &Summary) -> Result<RunRecord, String> {
    let summary_path = dir.join("summary.json");
    let listed = |list: &[crate::summary::Output], field: &str| -> Result<Vec<(f64, String)>, String> {
        list.iter()
            .map(|e| match dir.join(&e.path).is_file() {
                true => Ok((e.time_s, e.path.clone())),
                false => Err(format!(
                    "{}: missing (listed in {} \"{field}\")",
                    dir.join(&e.path).display(),
                    summary_path.display()
                )),
            })
            .collect()
    };
    let profiles = listed(&summary.profiles, "profiles")?;
    let snapshots = listed(&summary.snapshots.files, "snapshots.files")?;
    let names: Vec<&str> = case.gauges.iter().map(|g| g.name.as_str()).collect();
    let (gauge_time, gauge_pressure) = read_gauges(&dir.join("gauges.csv"), &names)?;
    let dt = &summary.time_step_s;
    Ok(RunRecord {
        gauge_time,
        gauge_pressure,
        next_output: profiles.len().max(snapshots.len()),
        profiles,
        snapshots,
        dt_range: (dt.min.unwrap_or(f64::NAN), dt.max.unwrap_or(f64::NAN)),
        ..Default::default()
    })
}

/// Times \[s\] and pressures \[Pa\] (one vector per gauge, in the case's order) from a
/// gauges.csv: `time_s`, then `<name>_pa` for each gauge.
fn read_gauges(path: &Path, names: &[&str]) -> Result<(Vec<f64>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read it: {e}", path.display()))?;
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("");
    let expected: Vec<String> =
        std::iter::once("time_s".to_string()).chain(names.iter().map(|n| format!("{n}_pa"))).collect();
    if header != expected.join(",") {
        return Err(format!(
            "{}: the header is `{header}`; the case's gauges need `{}`",
            path.display(),
            expected.join(",")
        ));
    }
    let (mut time, mut pressure) = (Vec::new(), vec![Vec::new(); names.len()]);
    for (k, line) in lines.enumerate() {
        let row = k + 2;
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != expected.len() {
            return Err(format!(
                "{}: line {row} has {} columns; the header has {}",
                path.display(),
                fields.len(),
                expected.len()
            ));
        }
        let number = |i: usize| {
            fields[i].parse::<f64>().map_err(|_| {
                format!("{}: line {row}, column {}: `{}` is not a number", path.display(), expected[i], fields[i])
            })
        };
        time.push(number(0)?);
        for (g, p) in pressure.iter_mut().enumerate() {
            p.push(number(g + 1)?);
        }
    }
    Ok((time, pressure))
}

/// `undex analyse DIR [--no-figures]`: returns the process exit code.
pub fn command(dir: &Path, draw_figures: bool) -> i32 {
    // The lock keeps a run or resume from writing here meanwhile.
    let _claim = match OutputDir::reopen(dir) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return e.exit_code();
        }
    };
    let CompletedRun { case, mut summary, record } = match completed_run(dir) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let mut problems = Vec::new();
    // As written: the key numbers' JSON (the analysis' structs are not comparable).
    let analysed = |s: &Summary| (serde_json::to_value(&s.key_numbers).ok(), s.analysis_error.clone());
    let before = analysed(&summary);
    let analysis = crate::analysis::analyse(&case, dir, &record);
    if let Err(e) = &analysis {
        problems.push(format!("the analysis failed: {e}"));
    }
    summary.set_analysis(analysis);
    if draw_figures && !case.spec.output.figures.is_empty() {
        let figures = match crate::figures::case_figures(&case, dir, &record, &summary) {
            Ok(files) => Figures::Files(files),
            Err(e) => {
                problems.push(format!("the figures failed: {e}"));
                Figures::Failed { error: e }
            }
        };
        summary.figures = Some(figures);
    }
    // The key numbers now come from this undex, which need not be the one that ran.
    summary.reanalysis = Some(crate::provenance::describe(None));
    let path = dir.join("summary.json");
    if let Err(e) = crate::output::write_atomic(&path, summary.to_text().as_bytes()) {
        eprintln!("error: {e}");
        return EXIT_ERROR;
    }
    let same = before == analysed(&summary);
    eprintln!(
        "undex: {} analysed again: key numbers {}{}; {}",
        case.name(),
        if same { "unchanged" } else { "changed" },
        thinned_note(&case, &summary, &record),
        path.display()
    );
    for p in &problems {
        eprintln!("error: {}: {p}", case.name());
    }
    if problems.is_empty() {
        EXIT_OK
    } else {
        EXIT_ERROR
    }
}

/// A note when gauges.csv holds fewer samples than the run took (one per step and t = 0).
fn thinned_note(case: &Case, summary: &Summary, record: &RunRecord) -> String {
    let steps = summary.steps as usize;
    if case.gauges.is_empty() || record.gauge_time.len() > steps {
        return String::new();
    }
    format!(
        " (gauge histories from gauges.csv: {} of {} samples, output.gauge_interval_s apart)",
        record.gauge_time.len(),
        steps + 1
    )
}

/// Whether summary.json is that of a study (`undex reproduce`): a list of runs.
fn is_study_summary(bytes: &[u8]) -> bool {
    #[derive(serde::Deserialize)]
    struct Study {
        #[allow(dead_code)]
        runs: Vec<serde_json::Value>,
    }
    serde_json::from_slice::<Study>(bytes).is_ok()
}
