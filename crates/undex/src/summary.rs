//! summary.json of a run, as typed structs: `undex run` and `undex resume` write it,
//! `undex analyse`, `undex reproduce` and the CLI read it back. A key renamed here is a
//! compile error in every reader, not a missing number in a report.
//!
//! The fields of each struct are in alphabetical order: the order summary.json has
//! always had (it was written from a `serde_json::Value`, whose maps are sorted).
//! Numbers that can be missing or not finite are `Option<f64>` (null in the file).
//! Reading accepts older summaries: a missing optional field is `None`, a missing
//! list empty, and keys this undex does not know are kept aside (`Summary::other`);
//! the keys earlier summaries wrote otherwise are brought to the current form first
//! (`upgrade`).

use crate::analysis::KeyNumbers;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// summary.json of one run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Summary {
    /// Why the case's analysis failed (then no `key_numbers`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_error: Option<String>,
    pub case: CaseInfo,
    /// The checkpoint to resume from, relative to the run directory.
    pub checkpoint: Option<String>,
    /// Null when the run failed (no final state to total).
    pub conservation: Option<Conservation>,
    pub end_time_s: f64,
    pub failure: Option<FailureInfo>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub figures: Option<Figures>,
    pub final_time_s: f64,
    #[serde(default)]
    pub gauges: Vec<Gauge>,
    pub gauges_csv: String,
    /// The key numbers of the case's analysis: in the file `"analysis"` (the case's
    /// `[analysis] kind`) and `"key_numbers"` (absent without them).
    #[serde(flatten, with = "tagged")]
    pub key_numbers: Option<KeyNumbers>,
    pub last_good: Option<LastGood>,
    #[serde(default)]
    pub lines: Vec<Line>,
    pub machine: Machine,
    pub particles: usize,
    pub performance: Performance,
    #[serde(default)]
    pub profiles: Vec<Output>,
    pub provenance: Provenance,
    /// Written by `undex analyse`: who redid the analysis, and when.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reanalysis: Option<Provenance>,
    pub snapshots: Snapshots,
    pub status: Status,
    pub steps: u64,
    pub time_step_s: TimeStepRange,
    pub undex_version: String,
    #[serde(default)]
    pub warnings: Vec<String>,
    /// Keys this undex does not write (a summary of another version), kept as they
    /// were when `undex analyse` rewrites the summary.
    #[serde(flatten)]
    pub other: serde_json::Map<String, Value>,
}

impl Summary {
    /// The outcome of the case's analysis: its key numbers, or why it failed.
    pub fn set_analysis(&mut self, analysis: Result<Option<KeyNumbers>, String>) {
        (self.key_numbers, self.analysis_error) = match analysis {
            Ok(k) => (k, None),
            Err(e) => (None, Some(e)),
        };
    }

    /// The text of summary.json (pretty-printed, as it has always been).
    pub fn to_text(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary serialises")
    }
}

/// Read a run's summary.json (of this undex or an earlier one: see [`from_slice`]).
pub fn read(path: &Path) -> Result<Summary, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    from_slice(&bytes, dir).map_err(|e| format!("{}: not a run's summary: {e}", path.display()))
}

/// The summary in the text of a summary.json of the run in `dir`, written by this undex
/// or an earlier one (then brought to the current form by `upgrade`, which may read the
/// case as run, `dir`/case.toml).
pub fn from_slice(bytes: &[u8], dir: &Path) -> Result<Summary, String> {
    let mut v: Value = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
    upgrade(&mut v, dir)?;
    serde_json::from_value(v).map_err(|e| e.to_string())
}

/// Bring the JSON of an earlier undex's summary to the current form (a current one is
/// left as it is):
/// - a failed analysis was `"key_numbers": {"error": ...}`; it is now `"analysis_error"`;
/// - key numbers did not name their analysis; which it was is the `[analysis] kind` of
///   the case as run (case.toml in the run directory), never a guess from their keys.
fn upgrade(v: &mut Value, dir: &Path) -> Result<(), String> {
    let Value::Object(summary) = v else {
        return Ok(()); // not a summary: reading it says why
    };
    if !summary.contains_key("analysis_error") {
        if let Some(Value::Object(k)) = summary.get("key_numbers") {
            if let (1, Some(Value::String(e))) = (k.len(), k.get("error")) {
                let e = Value::String(e.clone());
                summary.remove("key_numbers");
                summary.insert("analysis_error".to_string(), e);
            }
        }
    }
    if summary.get("key_numbers").is_some_and(|k| !k.is_null()) && !summary.contains_key("analysis") {
        let kind = case_analysis(&dir.join("case.toml"))?;
        summary.insert("analysis".to_string(), serde_json::to_value(kind).expect("a kind serialises"));
    }
    Ok(())
}

/// The `[analysis] kind` of the case file at `path`. Only that is read, so that the case
/// of an earlier undex, with keys this one no longer takes, still names it.
fn case_analysis(path: &Path) -> Result<crate::case::schema::AnalysisKind, String> {
    #[derive(Deserialize)]
    struct Case {
        analysis: Option<Analysis>,
    }
    #[derive(Deserialize)]
    struct Analysis {
        kind: crate::case::schema::AnalysisKind,
    }
    let why = |e: String| {
        format!("its key numbers name no analysis (written before summaries named it) and {}: {e}", path.display())
    };
    let text = std::fs::read_to_string(path).map_err(|e| why(format!("cannot read the case as run ({e})")))?;
    let case: Case = toml::from_str(&text).map_err(|e| why(e.message().trim().to_string()))?;
    case.analysis.map(|a| a.kind).ok_or_else(|| why("the case has no [analysis]".to_string()))
}

/// `Option<KeyNumbers>` as two keys of the summary, `"analysis"` and `"key_numbers"`
/// (neither when there are none). Written through a `Value`, whose maps are sorted, so
/// that the key numbers keep the order of keys summary.json has always had. Read
/// strictly: a flattened `Option` alone would read numbers that do not fit their
/// analysis as none. An `"analysis"` without numbers (removed by hand, for `undex
/// analyse` to redo them) is none: there is nothing to lose.
pub(crate) mod tagged {
    use super::KeyNumbers;
    use serde::de::Error as _;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use serde_json::Value;

    pub fn serialize<S: Serializer>(k: &Option<KeyNumbers>, s: S) -> Result<S::Ok, S::Error> {
        k.as_ref().map(serde_json::to_value).transpose().map_err(serde::ser::Error::custom)?.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<KeyNumbers>, D::Error> {
        #[derive(Deserialize)]
        struct Pair {
            analysis: Option<Value>,
            key_numbers: Option<Value>,
        }
        match Pair::deserialize(d)? {
            Pair { analysis: _, key_numbers: None } => Ok(None),
            Pair { analysis: Some(analysis), key_numbers: Some(key_numbers) } => {
                let pair = serde_json::json!({ "analysis": analysis, "key_numbers": key_numbers });
                KeyNumbers::deserialize(pair).map(Some).map_err(|e| D::Error::custom(format!("key_numbers: {e}")))
            }
            Pair { analysis: None, key_numbers: Some(_) } => {
                Err(D::Error::custom("\"key_numbers\" without \"analysis\", the analysis they are of"))
            }
        }
    }
}

/// How a run ended (`crate::run::RunStatus` without its details).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Completed,
    Interrupted,
    Failed,
    OutputFailed,
}

impl Status {
    /// The name summary.json gives it.
    pub fn name(self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Interrupted => "interrupted",
            Status::Failed => "failed",
            Status::OutputFailed => "output_failed",
        }
    }
}

/// The case as run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseInfo {
    pub ambient_pressure_pa: f64,
    pub detonation_model: Option<String>,
    pub dimension: usize,
    pub file: String,
    pub geometry: String,
    pub name: String,
    pub title: Option<String>,
}

/// A number in 1D, a vector in 2D/3D (momenta, gauge positions).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Components {
    One(f64),
    Many(Vec<f64>),
}

/// What went wrong: the simulation's failure or an output that could not be written.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FailureInfo {
    pub message: String,
    pub particle: Option<FailedParticle>,
    pub problem: String,
    pub quantity: String,
    pub step: u64,
    pub time_s: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FailedParticle {
    pub id: u32,
    pub index: usize,
    pub material: String,
    pub position_m: Vec<f64>,
}

/// The last good state of a failed run, written as a snapshot and a profile.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LastGood {
    pub profile: String,
    pub snapshot: String,
    pub step: u64,
    pub time_s: f64,
}

/// Conserved totals at the start and at the end.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Conservation {
    /// The work of an outer pressure boundary on the particles (1D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary_work_j: Option<f64>,
    #[serde(rename = "final")]
    pub last: Totals,
    pub initial: Totals,
    pub momentum_change_kg_m_s: Components,
    /// (E1 − E0 − W_b)/|E0| with an outer pressure boundary.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relative_energy_balance: Option<f64>,
    pub relative_energy_change: Option<f64>,
    pub relative_mass_change: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Totals {
    pub internal_energy_j: f64,
    pub kinetic_energy_j: f64,
    pub mass_kg: f64,
    pub momentum_kg_m_s: Components,
    pub total_energy_j: f64,
}

/// The figures of a run: their files, or why there are none.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Figures {
    Files(Vec<String>),
    Failed { error: String },
}

/// A gauge and its peak.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Gauge {
    /// "fixed" or "lagrangian".
    pub kind: String,
    pub name: String,
    pub particle_id: Option<u32>,
    pub peak_pressure_pa: Option<f64>,
    pub peak_time_s: Option<f64>,
    pub position_m: Components,
}

/// A probe line and its files.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Line {
    #[serde(default)]
    pub files: Vec<Output>,
    pub from_m: Vec<f64>,
    pub name: String,
    pub points: usize,
    pub to_m: Vec<f64>,
}

/// An output file at a time, its path relative to the run directory.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Output {
    pub path: String,
    pub time_s: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshots {
    /// The ParaView collection (null when the case writes no snapshots).
    pub collection: Option<String>,
    #[serde(default)]
    pub files: Vec<Output>,
}

/// The smallest and largest time step taken (null before any step).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TimeStepRange {
    pub max: Option<f64>,
    pub min: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Performance {
    pub pair_interactions_per_s: f64,
    pub particle_steps_per_s: f64,
    pub peak_memory_bytes: Option<u64>,
    pub phase_times_s: PhaseTimes,
    pub threads: usize,
    pub wall_time_s: f64,
}

/// Wall time of each phase of the time step in this segment of the run \[s\].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PhaseTimes {
    pub boundaries: f64,
    pub gauges: f64,
    pub integrate: f64,
    pub neighbours: f64,
    pub outputs_and_rest: f64,
    pub predict_eos: f64,
    pub rates: f64,
}

/// The machine a run used (`crate::machine`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Machine {
    pub arch: String,
    pub cores: usize,
    pub cpu: Option<String>,
    pub os: String,
}

/// Where a result comes from (`crate::provenance`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Provenance {
    /// SHA-256 of the case as run (absent in a re-analysis' provenance).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case_sha256: Option<String>,
    pub date_utc: String,
    pub git_commit: String,
    /// Null where the build could not tell.
    pub git_dirty: Option<bool>,
    pub rustc: String,
    pub undex_version: String,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::schema::AnalysisKind;

    /// The fixtures of summaries of earlier undex versions.
    fn fixtures() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/inputs/summaries")
    }

    /// The summary.json of an analysis that failed (a Noh analysis of the Sod case),
    /// written by undex 0.1.0 at 3d11efb.
    const OLD_ANALYSIS_ERROR: &str = include_str!("../../../tests/inputs/summaries/analysis_error_in_key_numbers.json");

    /// The key numbers of a short, coarse run of a case of each analysis, by the case's
    /// `[analysis] kind`, as undex 0.1.0 at f138175 wrote them: samples of each form.
    const KEY_NUMBERS_BY_ANALYSIS: &str = include_str!("../../../tests/inputs/summaries/key_numbers_by_analysis.json");

    /// The analysis of the key numbers (a new one does not compile here until listed).
    fn kind_of(k: &KeyNumbers) -> AnalysisKind {
        match k {
            KeyNumbers::Sod(_) => AnalysisKind::Sod,
            KeyNumbers::SlabDetonation(_) => AnalysisKind::SlabDetonation,
            KeyNumbers::Underwater(_) => AnalysisKind::Underwater,
            KeyNumbers::Noh(_) => AnalysisKind::Noh,
            KeyNumbers::Sedov(_) => AnalysisKind::Sedov,
            KeyNumbers::ShockWall(_) => AnalysisKind::ShockWall,
            KeyNumbers::Bubble(_) => AnalysisKind::Bubble,
            KeyNumbers::WallReflection(_) => AnalysisKind::WallReflection,
            KeyNumbers::Directivity(_) => AnalysisKind::Directivity,
            KeyNumbers::SurfaceCutoff(_) => AnalysisKind::SurfaceCutoff,
        }
    }

    /// Every analysis kind of a case file (a new one does not compile here until listed).
    fn every_kind() -> Vec<AnalysisKind> {
        use AnalysisKind::*;
        let all = vec![
            Sod,
            SlabDetonation,
            Underwater,
            Noh,
            Sedov,
            ShockWall,
            Bubble,
            WallReflection,
            Directivity,
            SurfaceCutoff,
        ];
        for k in &all {
            match k {
                Sod | SlabDetonation | Underwater | Noh | Sedov | ShockWall | Bubble | WallReflection | Directivity
                | SurfaceCutoff => {}
            }
        }
        all
    }

    /// Contract: an older summary whose key numbers held the analysis' error reads with
    /// the error in `analysis_error` and no key numbers; written again, it says so in the
    /// new form, and reads back the same.
    #[test]
    fn an_old_summary_with_the_analysis_error_in_its_key_numbers_reads() {
        let s = from_slice(OLD_ANALYSIS_ERROR.as_bytes(), &fixtures()).unwrap();
        let error = s.analysis_error.as_deref().unwrap();
        assert!(error.starts_with("the Noh problem needs an inflow"), "{error}");
        assert!(s.key_numbers.is_none());
        let text = s.to_text();
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["analysis_error"], error);
        assert!(v.get("key_numbers").is_none() && v.get("analysis").is_none(), "{text}");
        let again = from_slice(text.as_bytes(), &fixtures()).unwrap();
        assert_eq!(again.analysis_error, s.analysis_error);
        assert!(again.key_numbers.is_none());
    }

    /// Contract: key numbers that merely include an "error" among others are numbers
    /// (here of the Sod analysis the case names).
    #[test]
    fn key_numbers_with_an_error_field_among_others_stay_key_numbers() {
        let dir = fixtures().join("untagged_sod");
        let mut v: Value = serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
        v["key_numbers"]["error"] = "x".into();
        let s = from_slice(v.to_string().as_bytes(), &dir).unwrap();
        assert!(s.analysis_error.is_none());
        assert!(matches!(s.key_numbers, Some(KeyNumbers::Sod(_))));
    }

    /// Contract: a summary written before summaries named the analysis of their key
    /// numbers reads them as the analysis its case.toml names (a Sod run; a slab
    /// detonation, whose numbers are themselves tagged by model), with the numbers as
    /// written; written again, it names the analysis and keeps every other key.
    #[test]
    fn an_old_summary_without_the_analysis_reads_as_its_case_names() {
        for (fixture, kind) in [("untagged_sod", AnalysisKind::Sod), ("untagged_slab", AnalysisKind::SlabDetonation)] {
            let dir = fixtures().join(fixture);
            let path = dir.join("summary.json");
            let s = read(&path).unwrap();
            let k = s.key_numbers.as_ref().unwrap_or_else(|| panic!("{fixture}: no key numbers"));
            assert_eq!(kind_of(k), kind, "{fixture}");
            let old: Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
            let mut new: Value = serde_json::from_str(&s.to_text()).unwrap();
            assert_eq!(new["analysis"], serde_json::to_value(kind).unwrap(), "{fixture}");
            new.as_object_mut().unwrap().remove("analysis");
            assert_eq!(new, old, "{fixture}: but for \"analysis\", the summary as it was");
        }
        match read(&fixtures().join("untagged_slab/summary.json")).unwrap().key_numbers {
            Some(KeyNumbers::SlabDetonation(crate::analysis::slab::KeyNumbers::Artificial(a))) => {
                assert_eq!(a.initial_pressure_max_pa, Some(8375948641.993766))
            }
            k => panic!("the artificial slab: {k:?}"),
        }
    }

    /// Contract: an old summary's key numbers are of the analysis its case names, not
    /// a guess from their keys: the Sod numbers under a case of another analysis do not
    /// read, and without the case beside them the error says what is missing.
    #[test]
    fn an_old_summary_without_its_case_or_of_another_case_does_not_read() {
        let bytes = std::fs::read(fixtures().join("untagged_sod/summary.json")).unwrap();
        let e = from_slice(&bytes, &fixtures()).unwrap_err();
        assert!(e.contains("name no analysis") && e.contains("case.toml"), "{e}");
        let e = from_slice(&bytes, &fixtures().join("untagged_slab")).unwrap_err();
        assert!(e.contains("key_numbers"), "{e}");
    }

    /// Contract: the key numbers of every analysis round-trip through summary.json:
    /// written with `"analysis"` the case file's name of the kind, read back as the same
    /// variant with the same numbers.
    #[test]
    fn the_key_numbers_of_every_analysis_round_trip() {
        let dir = fixtures().join("untagged_sod");
        let base = read(&dir.join("summary.json")).unwrap();
        let samples: serde_json::Map<String, Value> = serde_json::from_str(KEY_NUMBERS_BY_ANALYSIS).unwrap();
        let mut seen = Vec::new();
        for (name, numbers) in samples {
            let kind: AnalysisKind = serde_json::from_value(Value::String(name.clone())).unwrap();
            let tagged = serde_json::json!({ "analysis": name, "key_numbers": numbers });
            let k = KeyNumbers::deserialize(&tagged).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(kind_of(&k), kind, "{name}");
            let mut s = base.clone();
            s.key_numbers = Some(k);
            let text = s.to_text();
            let v: Value = serde_json::from_str(&text).unwrap();
            assert_eq!((&v["analysis"], &v["key_numbers"]), (&Value::String(name.clone()), &numbers), "{name}");
            // Read where no case.toml could say which analysis: the file names it.
            let again = from_slice(text.as_bytes(), &fixtures()).unwrap_or_else(|e| panic!("{name}: {e}"));
            let k = again.key_numbers.as_ref().unwrap();
            assert_eq!(kind_of(k), kind, "{name}");
            assert_eq!(serde_json::to_value(k).unwrap(), tagged, "{name}");
            seen.push(kind);
        }
        for kind in every_kind() {
            assert!(seen.contains(&kind), "no sample of {kind:?} in key_numbers_by_analysis.json");
        }
    }

    /// Contract: a summary that names an analysis its key numbers do not fit does not
    /// read (no silent loss of the numbers); one whose numbers were removed, leaving
    /// their analysis, reads with none (as `undex analyse` redoes them).
    #[test]
    fn key_numbers_of_another_analysis_do_not_read() {
        let dir = fixtures().join("untagged_sod");
        let mut v: Value = serde_json::from_str(&read(&dir.join("summary.json")).unwrap().to_text()).unwrap();
        v["analysis"] = "noh".into();
        let e = from_slice(v.to_string().as_bytes(), &dir).unwrap_err();
        assert!(e.contains("key_numbers"), "{e}");
        v.as_object_mut().unwrap().remove("key_numbers");
        let s = from_slice(v.to_string().as_bytes(), &dir).unwrap();
        assert!(s.key_numbers.is_none() && s.analysis_error.is_none());
    }
}
