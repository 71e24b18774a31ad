//! Case-specific checks of a finished run against its reference solution. Each
//! analysis has its struct of key numbers (`underwater::KeyNumbers`, ...); [`KeyNumbers`]
//! is one of them, named by the analysis, as summary.json holds it (`crate::summary`).

use crate::case::schema::AnalysisKind;
use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub mod bubble;
pub mod directivity;
pub mod noh;
pub mod profiles;
pub mod sedov;
pub mod shock_wall;
pub mod slab;
pub mod sod;
pub mod surface_cutoff;
pub mod underwater;
pub mod wall_reflection;

/// The key numbers of a case's analysis, one variant per `[analysis] kind` and of the
/// same name: in summary.json `"analysis": "<kind>"` beside `"key_numbers": {...}`.
// A run has one of them: the variants' sizes (a few hundred bytes) do not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "analysis", content = "key_numbers", rename_all = "snake_case")]
pub enum KeyNumbers {
    Sod(sod::KeyNumbers),
    SlabDetonation(slab::KeyNumbers),
    Underwater(underwater::KeyNumbers),
    Noh(noh::KeyNumbers),
    Sedov(sedov::KeyNumbers),
    ShockWall(shock_wall::KeyNumbers),
    Bubble(bubble::KeyNumbers),
    WallReflection(wall_reflection::KeyNumbers),
    Directivity(directivity::KeyNumbers),
    SurfaceCutoff(surface_cutoff::KeyNumbers),
}

impl KeyNumbers {
    /// The underwater analysis' numbers: an underwater run's, or those a bubble run
    /// includes.
    pub fn underwater(&self) -> Option<&underwater::KeyNumbers> {
        match self {
            KeyNumbers::Underwater(k) => Some(k),
            KeyNumbers::Bubble(k) => Some(&k.underwater),
            _ => None,
        }
    }
}

/// Analyse a completed run; `None` when the case asks for no analysis.
pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<Option<KeyNumbers>, String> {
    let Some(spec) = &case.spec.analysis else {
        return Ok(None);
    };
    let k = match spec.kind {
        AnalysisKind::Sod => sod::analyse(case, dir, record).map(KeyNumbers::Sod),
        AnalysisKind::SlabDetonation => slab::analyse(case, dir, record).map(KeyNumbers::SlabDetonation),
        AnalysisKind::Noh => noh::analyse(case, dir, record).map(KeyNumbers::Noh),
        AnalysisKind::Sedov => sedov::analyse(case, dir, record).map(KeyNumbers::Sedov),
        AnalysisKind::Underwater => underwater::analyse(case, dir, record).map(KeyNumbers::Underwater),
        AnalysisKind::ShockWall => shock_wall::analyse(case, dir, record).map(KeyNumbers::ShockWall),
        AnalysisKind::Bubble => bubble::analyse(case, dir, record).map(KeyNumbers::Bubble),
        AnalysisKind::WallReflection => wall_reflection::analyse(case, dir, record).map(KeyNumbers::WallReflection),
        AnalysisKind::Directivity => directivity::analyse(case, dir, record).map(KeyNumbers::Directivity),
        AnalysisKind::SurfaceCutoff => surface_cutoff::analyse(case, dir, record).map(KeyNumbers::SurfaceCutoff),
    };
    k.map(Some)
}

/// The similarity geometry ν of a point problem (Noh, Sedov) in the case's coordinates:
/// 3 for a spherical problem (1D spherical, 2D axisymmetric with the centre on the axis,
/// 3D), 2 for 2D planar, 1 for 1D planar.
pub(crate) fn similarity_nu(case: &Case) -> u32 {
    use crate::case::schema::GeometryKind;
    match (case.dimension(), case.geometry()) {
        (1, GeometryKind::Spherical) | (2, GeometryKind::Axisymmetric) => 3,
        (d, _) => d as u32,
    }
}

/// The background region of a point problem: in 1D the outermost, in 2D/3D the first
/// (the others are painted into it).
pub(crate) fn background_region(case: &Case) -> Result<&crate::case::schema::RegionSpec, String> {
    let regions = &case.spec.regions;
    let region = if case.dimension() == 1 {
        regions.iter().max_by(|a, b| a.x_max().total_cmp(&b.x_max()))
    } else {
        regions.first()
    };
    region.ok_or_else(|| "the case has no region".to_string())
}
