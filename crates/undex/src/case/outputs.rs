//! The `[output]` figures and probe lines and the `[analysis]` section, checked against
//! the case they read.

use super::build::{Checker, Gauge, ProbeLine, MAX_LINE_POINTS};
use super::error::InputError;
use super::schema::*;

/// Every figure set of `[output] figures` is known and has what it draws.
pub(super) fn check_figures(ck: &Checker, spec: &CaseFile) -> Result<(), InputError> {
    const FIGURES: &[&str] = &["profiles", "gauges", "exact", "peak_pressure", "field_maps", "directivity"];
    for (i, f) in spec.output.figures.iter().enumerate() {
        if !FIGURES.contains(&f.as_str()) {
            return Err(ck.err(
                &format!("output.figures[{i}]"),
                format!("unknown figure set \"{f}\"; allowed: {}", FIGURES.join(", ")),
            ));
        }
        let dimension = spec.case.dimension;
        if f == "directivity" && spec.analysis.as_ref().map(|a| a.kind) != Some(AnalysisKind::Directivity) {
            return Err(ck.err(
                &format!("output.figures[{i}]"),
                "\"directivity\" draws the directivity analysis: it needs [analysis] kind = \"directivity\"",
            ));
        }
        if f == "field_maps" && (dimension != 2 || !spec.output.profiles) {
            return Err(ck.err(
                &format!("output.figures[{i}]"),
                format!(
                    "\"field_maps\" maps a 2D run from its profiles (dimension 2, output.profiles = true); this case \
                     has dimension {dimension}{} (for 3D, open the snapshots in ParaView)",
                    if spec.output.profiles { "" } else { " and no profiles" }
                ),
            ));
        }
    }
    Ok(())
}

/// The probe lines of `[output]`: CSV-safe unique names, D-component ends, a point count in range.
pub(super) fn probe_lines(ck: &Checker, spec: &CaseFile) -> Result<Vec<ProbeLine>, InputError> {
    let mut lines: Vec<ProbeLine> = Vec::new();
    for (i, l) in spec.output.lines.iter().enumerate() {
        let f = |k: &str| format!("output.line[{i}].{k}");
        ck.name(&f("name"), "the line name", &l.name)?;
        if !l.name.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c)) || l.name.starts_with('.') {
            return Err(ck.err(
                &f("name"),
                "may contain only letters, digits, '_', '-' and '.': it names a file lines/<name>_NNNN.csv",
            ));
        }
        if lines.iter().any(|o| o.name == l.name) {
            return Err(ck.err(&f("name"), format!("\"{}\" is the name of another line", l.name)));
        }
        let d = spec.case.dimension as usize;
        for (key, c) in [("from_m", &l.from_m), ("to_m", &l.to_m)] {
            if c.components().len() != d {
                return Err(
                    ck.err(&f(key), format!("must have {d} component(s) in a {d}D case, got {}", c.components().len()))
                );
            }
            for &x in c.components() {
                ck.finite(&f(key), x)?;
            }
        }
        if !(2..=MAX_LINE_POINTS).contains(&l.points) {
            return Err(ck.err(&f("points"), format!("must be 2 to {MAX_LINE_POINTS}, got {}", l.points)));
        }
        lines.push(ProbeLine {
            name: l.name.clone(),
            from: l.from_m.components().to_vec(),
            to: l.to_m.components().to_vec(),
            points: l.points as usize,
        });
    }
    Ok(lines)
}

/// The `[analysis]` section `a`: a kind of the case's dimension and the keys it reads.
pub(super) fn check_analysis(
    ck: &Checker,
    spec: &CaseFile,
    a: &AnalysisSpec,
    gauges: &[Gauge],
    ambient_pa: f64,
) -> Result<(), InputError> {
    let any_dimension = matches!(
        a.kind,
        AnalysisKind::Sedov
            | AnalysisKind::Noh
            | AnalysisKind::Sod
            | AnalysisKind::WallReflection
            | AnalysisKind::Directivity
            | AnalysisKind::SurfaceCutoff
    );
    if spec.case.dimension > 1 && !any_dimension {
        return Err(ck.err(
            "analysis.kind",
            format!(
                "\"{}\" is an analysis of 1D runs; a {}D case can ask for \"sedov\", \"noh\", \"sod\", \"wall_reflection\" or \"directivity\" (or no analysis)",
                snake_case(&format!("{:?}", a.kind)),
                spec.case.dimension
            ),
        ));
    }
    if let Some(v) = a.charge_size_m {
        ck.positive("analysis.charge_size_m", v)?;
    }
    if let Some(v) = a.charge_mass_kg {
        ck.positive("analysis.charge_mass_kg", v)?;
    }
    if let Some(v) = a.blast_energy_j {
        ck.positive("analysis.blast_energy_j", v)?;
    }
    if a.kind == AnalysisKind::Directivity {
        if spec.case.dimension == 1 {
            return Err(ck.err(
                "analysis.kind",
                "\"directivity\" compares directions around a charge: it needs a 2D or 3D case",
            ));
        }
        if gauges.is_empty() {
            return Err(ck.err("analysis.kind", "\"directivity\" reads the gauges: add [[gauge]] entries"));
        }
        if let Some(c) = &a.centre_m {
            let centre = match spec.case.dimension {
                2 => ck.vector::<2>("analysis.centre_m", c)?.to_vec(),
                _ => ck.vector::<3>("analysis.centre_m", c)?.to_vec(),
            };
            if let Some(g) = gauges.iter().find(|g| g.position == centre) {
                return Err(ck.err(
                    "analysis.centre_m",
                    format!("gauge \"{}\" sits at the centre: it has no direction", g.name),
                ));
            }
        }
    } else if a.kind == AnalysisKind::SurfaceCutoff {
        if spec.free_surface.is_none() || spec.case.dimension == 1 {
            return Err(ck.err("analysis.kind", "\"surface_cutoff\" needs a 2D or 3D case with [free_surface]"));
        }
        if gauges.is_empty() {
            return Err(ck.err("analysis.kind", "\"surface_cutoff\" reads the gauges: add [[gauge]] entries"));
        }
        if let Some(c) = &a.centre_m {
            match spec.case.dimension {
                2 => ck.vector::<2>("analysis.centre_m", c).map(|_| ())?,
                _ => ck.vector::<3>("analysis.centre_m", c).map(|_| ())?,
            }
        }
    } else if a.centre_m.is_some() {
        return Err(ck.err("analysis.centre_m", "is a key of the \"directivity\" and \"surface_cutoff\" analyses only"));
    }
    if a.kind == AnalysisKind::WallReflection {
        if ambient_pa != 0.0 {
            return Err(
                ck.err("analysis.kind", "\"wall_reflection\" takes the water at rest at p = 0 (no [ambient]) for now")
            );
        }
        for (field, name) in [("analysis.incident_gauge", &a.incident_gauge), ("analysis.wall_gauge", &a.wall_gauge)] {
            match name {
                None => return Err(ck.err(field, "\"wall_reflection\" needs it: the name of a [[gauge]]")),
                Some(n) if !gauges.iter().any(|g| &g.name == n) => {
                    return Err(ck.err(field, format!("no [[gauge]] is named \"{n}\"")))
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// `SlabDetonation` → `slab_detonation`: an enumeration value as the case file spells it.
fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.extend(c.to_lowercase());
    }
    out
}
