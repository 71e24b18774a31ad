//! `undex reproduce --continue`: what to do with each job directory an earlier study
//! left. A completed run of the job's case as it would be run now is kept; an
//! interrupted one with a usable checkpoint of that case is resumed; anything else is
//! run again (within the output-safety rules of `output::dir`).

use crate::case::Case;
use crate::checkpoint::{resumable, Checkpoint};
use crate::summary::{Status, Summary};
use std::path::Path;

/// The decision for one job directory.
pub enum Plan {
    /// A completed run of this case by this undex, with its outputs: its summary.json.
    Keep(Box<Summary>),
    /// An interrupted run of this case: its checkpoint.
    Resume(Box<Checkpoint>),
    /// Run from t = 0; why.
    Run(String),
}

/// Decide what to do with `dir`, the directory of the job whose case is `case`.
pub fn plan(dir: &Path, case: &Case) -> Plan {
    if !dir.exists() {
        return Plan::Run("not run yet".to_string());
    }
    let summary_path = dir.join("summary.json");
    let summary = crate::summary::read(&summary_path).ok();
    if let Some(summary) = summary.as_ref().filter(|s| s.status == Status::Completed) {
        return match keepable(dir, case, summary) {
            Ok(()) => Plan::Keep(Box::new(summary.clone())),
            Err(why) => Plan::Run(why),
        };
    }
    if dir.join(crate::run::CHECKPOINT).is_file() {
        return match resumable(dir) {
            Ok((_, ck)) if ck.case_text == case.text => Plan::Resume(Box::new(ck)),
            Ok(_) => Plan::Run("its checkpoint is of another case than the study's now".to_string()),
            Err(e) => Plan::Run(e),
        };
    }
    Plan::Run(match summary {
        None => format!("{}: missing or unreadable", summary_path.display()),
        Some(s) => format!("the run is not completed (status \"{}\") and has no checkpoint", s.status.name()),
    })
}

/// Why a completed run cannot stand for the job, if it cannot: another undex version,
/// another case (its SHA-256 in summary.json provenance.case_sha256), or outputs that
/// are not all there.
fn keepable(dir: &Path, case: &Case, summary: &Summary) -> Result<(), String> {
    let summary_path = dir.join("summary.json");
    let version = &summary.undex_version;
    if version != env!("CARGO_PKG_VERSION") {
        return Err(format!(
            "{}: written by undex {version}, this is undex {}",
            summary_path.display(),
            env!("CARGO_PKG_VERSION")
        ));
    }
    if summary.provenance.case_sha256.as_deref() != Some(&crate::provenance::sha256(&case.text)) {
        return Err(format!(
            "{}: provenance.case_sha256 is not that of the study's case now (another --quick, or another undex)",
            summary_path.display()
        ));
    }
    crate::analyse_cmd::completed_run(dir).map(|_| ())
}
