//! Case-specific checks of a finished run against its reference solution. The key
//! numbers go into summary.json under "key_numbers": each analysis has its struct of
//! them (`underwater::KeyNumbers`, ...), which the readers deserialize
//! (`crate::summary::Summary::key_numbers_as`).

use crate::case::Case;
use crate::checkpoint::RunRecord;
use serde_json::Value;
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

use crate::case::schema::AnalysisKind;

/// Analyse a completed run; `None` when the case asks for no analysis.
pub fn analyse(case: &Case, dir: &Path, record: &RunRecord) -> Result<Option<Value>, String> {
    let Some(spec) = &case.spec.analysis else {
        return Ok(None);
    };
    // As summary.json holds them (its maps sorted by key).
    fn value<T: serde::Serialize>(k: T) -> Value {
        serde_json::to_value(k).expect("key numbers serialise")
    }
    let k = match spec.kind {
        AnalysisKind::Sod => sod::analyse(case, dir, record).map(value),
        AnalysisKind::SlabDetonation => slab::analyse(case, dir, record).map(value),
        AnalysisKind::Noh => noh::analyse(case, dir, record).map(value),
        AnalysisKind::Sedov => sedov::analyse(case, dir, record).map(value),
        AnalysisKind::Underwater => underwater::analyse(case, dir, record).map(value),
        AnalysisKind::ShockWall => shock_wall::analyse(case, dir, record).map(value),
        AnalysisKind::Bubble => bubble::analyse(case, dir, record).map(value),
        AnalysisKind::WallReflection => wall_reflection::analyse(case, dir, record).map(value),
        AnalysisKind::Directivity => directivity::analyse(case, dir, record).map(value),
        AnalysisKind::SurfaceCutoff => surface_cutoff::analyse(case, dir, record).map(value),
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
