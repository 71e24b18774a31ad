//! Checking a parsed case and turning it into particles, materials and a scheme.
//!
//! Every check names the field it rejects and says what is allowed. Nothing large is
//! allocated before the particle count has been estimated and found to fit in memory.

use super::error::{locate, InputError};
use super::schema::*;
use super::{outputs, scheme};
use crate::materials::{build_material, library_material, reference_density};
use std::path::{Path, PathBuf};
use undex_core::boundary::{Boundary, OuterPressure};
use undex_core::detonation::{BurnRule, Detonation, Initiation};
use undex_core::eos::EquationOfState;
use undex_core::material::Material;
use undex_core::particles::InitialParticle;
use undex_core::reference::bubble::{ATMOSPHERIC_PRESSURE, STANDARD_GRAVITY};
use undex_core::{Bounds, SchemeConfig};

/// Bytes of memory one particle of a D-dimensional run needs (state, work arrays,
/// neighbour lists, output buffers), rounded up; used to refuse runs that cannot fit.
/// Neighbour lists dominate: a 1D particle has ~6 neighbours, a 2D one ~30, a 3D one ~120.
pub fn bytes_per_particle(dimension: usize) -> u64 {
    match dimension {
        1 => 640,
        2 => 1200,
        _ => 2400,
    }
}

/// Longest case, material or gauge name (it names a directory or a CSV column).
pub const MAX_NAME_CHARS: usize = 100;

/// Most output times a case may ask for.
pub const MAX_OUTPUT_TIMES: usize = 100_000;

/// A pressure gauge: at a fixed position, or following a particle.
#[derive(Debug, Clone, PartialEq)]
pub struct Gauge {
    pub name: String,
    /// Fixed position, or the followed particle's initial position \[m\]: D components.
    pub position: Vec<f64>,
    /// The id of the particle a Lagrangian gauge follows (`None`: fixed).
    pub particle: Option<u32>,
}

/// What a case holds in D dimensions: its particles and what acts on them.
#[derive(Debug, Clone)]
pub struct Setup<const D: usize> {
    pub particles: Vec<InitialParticle<D>>,
    pub detonation: Option<Detonation<D>>,
    pub boundaries: Vec<Boundary<D>>,
    /// The box a particle may not leave \[m\].
    pub bounds: Bounds<D>,
    /// The bounding box of the initial particle set (in 1D: of the regions) \[m\].
    pub extent: Bounds<D>,
    /// 1D: the outer end held at p∞, optionally absorbing (`[[boundary]]` kind
    /// "pressure" or "non_reflecting"); `None` in 2D/3D.
    pub outer_pressure: Option<OuterPressure>,
}

/// The case's setup in its dimension: the one place where the dimension is a value
/// rather than a type parameter (the run dispatches on it once).
#[derive(Debug, Clone)]
pub enum Layout {
    Line(Setup<1>),
    Plane(Setup<2>),
    Space(Setup<3>),
}

/// A probe line: `points` evenly spaced points from `from` to `to` \[m\] (D components).
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeLine {
    pub name: String,
    pub from: Vec<f64>,
    pub to: Vec<f64>,
    pub points: usize,
}

impl ProbeLine {
    /// Point k of the line (k = 0 is `from`, k = points − 1 is `to`).
    pub fn point<const D: usize>(&self, k: usize) -> [f64; D] {
        let s = if self.points > 1 { k as f64 / (self.points - 1) as f64 } else { 0.0 };
        std::array::from_fn(|i| self.from[i] + s * (self.to[i] - self.from[i]))
    }
    /// The length of the line \[m\].
    pub fn length(&self) -> f64 {
        self.from.iter().zip(&self.to).map(|(a, b)| (b - a) * (b - a)).sum::<f64>().sqrt()
    }
    /// The output file of output number k, relative to the output directory.
    pub fn file(&self, k: usize) -> String {
        format!("lines/{}_{k:04}.csv", self.name)
    }
}

/// Most points of one probe line.
pub const MAX_LINE_POINTS: u32 = 1_000_000;

/// A checked case, ready to run.
#[derive(Debug, Clone)]
pub struct Case {
    /// The case file.
    pub path: PathBuf,
    /// The case as run (after `--set` overrides), stored with the outputs.
    pub text: String,
    pub spec: CaseFile,
    pub materials: Vec<Material>,
    pub scheme: SchemeConfig,
    pub layout: Layout,
    pub gauges: Vec<Gauge>,
    /// Probe lines written at every output time.
    pub lines: Vec<ProbeLine>,
    /// Sorted output times \[s\], starting at 0.
    pub output_times: Vec<f64>,
    /// What the check found questionable but not wrong (printed by `check` and `run`,
    /// and kept in summary.json).
    pub warnings: Vec<String>,
    /// p∞ \[Pa\] of `[ambient]`: the water's initial pressure (0 without the section).
    pub ambient_pressure_pa: f64,
}

impl Case {
    pub fn name(&self) -> &str {
        &self.spec.case.name
    }
    pub fn end_time(&self) -> f64 {
        self.spec.time.end_s
    }
    pub fn geometry(&self) -> GeometryKind {
        self.spec.case.geometry
    }
    /// The spatial dimension, 1, 2 or 3.
    pub fn dimension(&self) -> usize {
        match self.layout {
            Layout::Line(_) => 1,
            Layout::Plane(_) => 2,
            Layout::Space(_) => 3,
        }
    }
    pub fn particle_count(&self) -> usize {
        match &self.layout {
            Layout::Line(s) => s.particles.len(),
            Layout::Plane(s) => s.particles.len(),
            Layout::Space(s) => s.particles.len(),
        }
    }
    /// The setup of a 1D case; an error names the dimension otherwise (for the
    /// analyses and tools that exist in 1D only).
    pub fn line(&self) -> Result<&Setup<1>, String> {
        match &self.layout {
            Layout::Line(s) => Ok(s),
            _ => Err(format!("this is available for 1D cases only; the case is {}D", self.dimension())),
        }
    }

    /// A line for `undex check` on the outer end of a 1D case held at p∞ (`None`
    /// otherwise).
    pub fn outer_boundary_note(&self) -> Option<String> {
        let b = self.line().ok()?.outer_pressure?;
        Some(if let Some(c) = b.spherical_sound_speed {
            format!(
                "outer end: non-reflecting at p∞ = {} Pa, spherical waves (∂p'/∂t = Z ∂u_n/∂t − (c/r) p', \
                 Z = ρ∞ c∞ = {:.6e} Pa·s/m, c∞ = {c:.2} m/s)",
                b.pressure, b.impedance
            )
        } else if b.impedance > 0.0 {
            format!(
                "outer end: non-reflecting at p∞ = {} Pa (p_b = p∞ + Z u_n, Z = ρ∞ c∞ = {:.6e} Pa·s/m)",
                b.pressure, b.impedance
            )
        } else {
            format!("outer end: pressure boundary at p∞ = {} Pa (reflects waves inverted)", b.pressure)
        })
    }
}

pub(super) struct Checker<'a> {
    pub(super) path: &'a Path,
    pub(super) text: &'a str,
}

impl Checker<'_> {
    pub(super) fn err(&self, field: &str, message: impl Into<String>) -> InputError {
        let mut e = InputError::new(self.path, Some(field), message);
        e.line = locate(self.text, field);
        e
    }

    pub(super) fn finite(&self, field: &str, v: f64) -> Result<f64, InputError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(field, format!("must be a finite number, got {v}")))
        }
    }

    pub(super) fn positive(&self, field: &str, v: f64) -> Result<f64, InputError> {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, format!("must be > 0, got {v}")))
        }
    }

    /// A material or gauge name: it becomes a CSV value or column header, so it is kept
    /// to characters that need no quoting in any CSV reader.
    pub(super) fn name(&self, field: &str, what: &str, name: &str) -> Result<(), InputError> {
        let ok = !name.trim().is_empty()
            && name.chars().count() <= MAX_NAME_CHARS
            && name.trim() == name
            && !name.chars().any(|c| c.is_control() || c == ',' || c == '"');
        if ok {
            Ok(())
        } else {
            Err(self.err(
                field,
                format!(
                    "{what} \"{}\" must be 1 to {MAX_NAME_CHARS} characters without commas, quotes, control characters (newlines, tabs) or spaces at either end: it is written into CSV files",
                    name.escape_default()
                ),
            ))
        }
    }

    /// A position or vector of exactly D finite components.
    pub(super) fn point<const D: usize>(&self, field: &str, c: &Coordinates) -> Result<[f64; D], InputError> {
        self.vector::<D>(field, c.components())
    }

    /// An array of exactly D finite numbers.
    pub(super) fn vector<const D: usize>(&self, field: &str, v: &[f64]) -> Result<[f64; D], InputError> {
        if v.len() != D {
            let what = if D == 1 { "a number".to_string() } else { format!("an array of {D} numbers") };
            return Err(self.err(field, format!("must be {what} in a {D}D case, got {} value(s)", v.len())));
        }
        for &x in v {
            self.finite(field, x)?;
        }
        Ok(std::array::from_fn(|k| v[k]))
    }

    pub(super) fn non_negative(&self, field: &str, v: f64) -> Result<f64, InputError> {
        self.finite(field, v)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, format!("must be >= 0, got {v}")))
        }
    }
}

fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Relative difference between the programmed detonation velocity and the CJ speed of
/// the explosive's JWL set beyond which `check` warns.
pub const CJ_VELOCITY_TOLERANCE: f64 = 0.005;

/// The warning for a programmed detonation velocity D [m/s] that differs from the JWL
/// set's own CJ speed by more than `CJ_VELOCITY_TOLERANCE`, if it does.
fn velocity_warning(material: &str, d: f64, d_cj: f64) -> Option<String> {
    let rel = (d - d_cj) / d_cj;
    if rel.abs() <= CJ_VELOCITY_TOLERANCE {
        return None;
    }
    let what = if rel > 0.0 {
        "the burn runs ahead of any steady detonation of these products: a weak detonation, its front below p_CJ"
    } else {
        "the products' CJ detonation would outrun the burn: the front is held back and piles up above p_CJ"
    };
    Some(format!(
        "material \"{material}\": the programmed detonation velocity {d} m/s is {:+.2} % from the CJ speed of its JWL set and E0, {d_cj:.1} m/s; {what}. Set detonation.use_cj_velocity = true to program the CJ speed",
        100.0 * rel
    ))
}

/// Refuse a case whose `estimated` particles in `dimension` D would not fit in memory;
/// `field` names the spacing rule of the region with the most.
pub(super) fn check_memory(ck: &Checker, estimated: f64, dimension: usize, field: &str) -> Result<(), InputError> {
    let per_particle = bytes_per_particle(dimension) as f64;
    let bytes = estimated * per_particle;
    let limit = available_memory_bytes().unwrap_or(8 << 30) as f64 * 0.8;
    if estimated > u32::MAX as f64 || bytes > limit {
        return Err(ck.err(
            field,
            format!(
                "the regions need about {estimated:.3e} particles (~{:.1} GiB), most of them here; this machine can hold about {:.3e}",
                bytes / (1u64 << 30) as f64,
                limit / per_particle
            ),
        ));
    }
    Ok(())
}

/// The numbers of region `i`'s initial state, each checked on its own.
fn check_region_state_fields(ck: &Checker, i: usize, r: &RegionSpec) -> Result<(), InputError> {
    let f = |k: &str| format!("region[{i}].{k}");
    if let Some(d) = r.density_kg_m3 {
        ck.positive(&f("density_kg_m3"), d)?;
    }
    if let Some(p) = r.pressure_pa {
        ck.finite(&f("pressure_pa"), p)?;
    }
    if let Some(u) = r.specific_energy_j_kg {
        ck.finite(&f("specific_energy_j_kg"), u)?;
    }
    if r.pressure_pa.is_some() && r.specific_energy_j_kg.is_some() {
        return Err(ck.err(&f("pressure_pa"), "give pressure_pa or specific_energy_j_kg, not both"));
    }
    if let Some(v) = &r.velocity_m_s {
        for &x in v.components() {
            ck.finite(&f("velocity_m_s"), x)?;
        }
    }
    Ok(())
}

/// Region `i`'s initial density [kg/m³] and specific internal energy [J/kg] in material
/// `mat`, checked to have a real sound speed.
/// Whether region `r` of material `mat` takes the ambient state: it gives no state of
/// its own and its material's default state is the zero-pressure reference (water).
pub(super) fn takes_ambient(r: &RegionSpec, mat: &Material) -> bool {
    r.density_kg_m3.is_none()
        && r.pressure_pa.is_none()
        && r.specific_energy_j_kg.is_none()
        && mat.explosive.is_none()
        && mat.eos.liquid_reference_density().is_some()
}

/// p∞ \[Pa\] of the `[ambient]` section (0 without one): given, or p_atm + ρ g Z with ρ
/// the reference density of the regions that take it.
fn ambient_pressure(
    ck: &Checker,
    spec: &CaseFile,
    materials: &[Material],
    region_material: &[usize],
) -> Result<f64, InputError> {
    let Some(a) = &spec.ambient else {
        return Ok(0.0);
    };
    let takers: Vec<usize> =
        (0..spec.regions.len()).filter(|&i| takes_ambient(&spec.regions[i], &materials[region_material[i]])).collect();
    if takers.is_empty() {
        return Err(ck.err(
            "ambient",
            "no region takes the ambient state: it applies to water regions that give no density_kg_m3, \
             pressure_pa or specific_energy_j_kg",
        ));
    }
    match (a.pressure_pa, a.depth_m) {
        (Some(p), None) => {
            if a.atmosphere_pa.is_some() {
                return Err(ck.err("ambient.atmosphere_pa", "is used with depth_m only (pressure_pa is the whole p∞)"));
            }
            ck.non_negative("ambient.pressure_pa", p)
        }
        (None, Some(z)) => {
            let z = ck.non_negative("ambient.depth_m", z)?;
            let p_atm = ck.non_negative("ambient.atmosphere_pa", a.atmosphere_pa.unwrap_or(ATMOSPHERIC_PRESSURE))?;
            let rho: Vec<f64> =
                takers.iter().filter_map(|&i| reference_density(&materials[region_material[i]])).collect();
            if rho.len() != takers.len() || rho.iter().any(|&r| r != rho[0]) {
                return Err(ck.err(
                    "ambient.depth_m",
                    "the water regions have different reference densities, so ρ g Z is ambiguous; give \
                     ambient.pressure_pa instead",
                ));
            }
            Ok(p_atm + rho[0] * STANDARD_GRAVITY * z)
        }
        _ => Err(ck.err("ambient", "give one of pressure_pa (p∞ in Pa) or depth_m (the depth below the surface in m)")),
    }
}

/// The initial (density [kg/m³], specific energy [J/kg]) of region `i`: its own state,
/// the ambient state p∞ = `ambient_pa` \[Pa\] (> 0) on its isentrope through the
/// reference state (`takes_ambient`), or its material's default.
pub(super) fn region_state(
    ck: &Checker,
    i: usize,
    r: &RegionSpec,
    mat: &Material,
    ambient_pa: f64,
) -> Result<(f64, f64), InputError> {
    let f = |k: &str| format!("region[{i}].{k}");
    if ambient_pa > 0.0 && takes_ambient(r, mat) {
        let rho0 = reference_density(mat).expect("water has a reference density");
        let u0 = mat.eos.specific_energy(rho0, 0.0);
        return undex_core::eos::isentrope::state_at_pressure(&mat.eos, rho0, u0, ambient_pa)
            .map_err(|e| ck.err("ambient", format!("region[{i}] (material \"{}\"): {}", mat.name, e.message)));
    }
    let density = match r.density_kg_m3.or_else(|| reference_density(mat)) {
        Some(d) => d,
        None => {
            return Err(
                ck.err(&f("density_kg_m3"), format!("is required: material \"{}\" has no reference density", mat.name))
            )
        }
    };
    if r.pressure_pa.is_some() && mat.eos.is_barotropic() {
        return Err(ck.err(
            &f("pressure_pa"),
            format!(
                "material \"{}\" ({}) is barotropic: its pressure follows from its density alone; \
                 give density_kg_m3, or use [ambient] for water at a pressure",
                mat.name,
                mat.eos.name()
            ),
        ));
    }
    let specific_energy = match (r.specific_energy_j_kg, r.pressure_pa, &mat.explosive) {
        (Some(u), _, _) => u,
        (None, Some(p), _) => mat.eos.specific_energy(density, p),
        (None, None, Some(ex)) => ex.specific_energy,
        (None, None, None) => match &mat.eos {
            eos if eos.liquid_reference_density().is_some() => mat.eos.specific_energy(density, 0.0),
            _ => {
                return Err(ck.err(
                    &format!("region[{i}]"),
                    "give pressure_pa or specific_energy_j_kg (the material has no default state)",
                ))
            }
        },
    };
    let state_field = if r.pressure_pa.is_some() { f("pressure_pa") } else { f("specific_energy_j_kg") };
    let c2 = mat.eos.sound_speed_squared(density, specific_energy);
    if !specific_energy.is_finite() {
        return Err(ck.err(
            &format!("region[{i}]"),
            format!("the initial specific energy is not finite ({specific_energy} J/kg)"),
        ));
    }
    if !(c2 > 0.0 && c2.is_finite()) {
        let given = r
            .pressure_pa
            .map(|p| format!("pressure_pa = {p} Pa"))
            .unwrap_or_else(|| format!("specific_energy_j_kg = {specific_energy} J/kg"));
        return Err(ck.err(
            &state_field,
            format!("{given} (specific energy {specific_energy} J/kg at {density} kg/m³) has no real sound speed (c² = {c2:e}) in material \"{}\"", mat.name),
        ));
    }
    Ok((density, specific_energy))
}

/// Check the `[detonation]` section against the regions and set each explosive's
/// programmed velocity (warning where it is not its JWL set's CJ speed). Returns the
/// section when a detonation is to be built.
fn check_detonation<'a>(
    ck: &Checker,
    spec: &'a CaseFile,
    region_material: &[usize],
    materials: &mut [Material],
    warnings: &mut Vec<String>,
) -> Result<Option<&'a DetonationSpec>, InputError> {
    let explosive_region = region_material.iter().position(|&m| materials[m].explosive.is_some());
    match (&spec.detonation, explosive_region) {
        (None, Some(i)) => Err(ck.err(
            "detonation",
            format!(
                "a [detonation] section is required: region[{i}] is an explosive (model = \"real\" or \"artificial\")"
            ),
        )),
        (Some(_), None) => Err(ck.err("detonation", "the case has no explosive region to detonate")),
        (None, None) => Ok(None),
        (Some(d), Some(_)) => {
            if d.velocity_m_s.is_some() && d.use_cj_velocity {
                return Err(
                    ck.err("detonation.use_cj_velocity", "give velocity_m_s or use_cj_velocity = true, not both")
                );
            }
            if let Some(v) = d.velocity_m_s {
                ck.positive("detonation.velocity_m_s", v)?;
            }
            for m in materials.iter_mut() {
                let (Some(ex), undex_core::eos::Eos::Jwl(jwl)) = (&mut m.explosive, &m.eos) else {
                    continue;
                };
                let d_cj = undex_core::detonation::chapman_jouguet(jwl, ex.specific_energy).detonation_velocity;
                if d.use_cj_velocity {
                    ex.detonation_velocity = d_cj;
                } else if let Some(v) = d.velocity_m_s {
                    ex.detonation_velocity = v;
                }
                if d.model == DetonationKind::Real {
                    if let Some(w) = velocity_warning(&m.name, ex.detonation_velocity, d_cj) {
                        warnings.push(w);
                    }
                }
            }
            ck.positive("detonation.ramp_width_h", d.ramp_width_h)?;
            if d.model == DetonationKind::Real && d.initiation.is_empty() {
                return Err(
                    ck.err("detonation.initiation", "the real model needs at least one [[detonation.initiation]]")
                );
            }
            Ok(Some(d))
        }
    }
}

/// The detonation of a D-dimensional case: each initiation point must lie in the
/// explosive (`in_charge`; `charges` describes it for the message). A plane's normal
/// is +x in 1D and the given `normal` (normalised) in 2D/3D.
pub(super) fn detonation<const D: usize>(
    ck: &Checker,
    d: &DetonationSpec,
    in_charge: impl Fn(&[f64; D]) -> bool,
    charges: impl Fn() -> String,
) -> Result<Detonation<D>, InputError> {
    if d.model == DetonationKind::Artificial {
        return Ok(Detonation::Artificial);
    }
    let mut initiation = Vec::new();
    for (i, g) in d.initiation.iter().enumerate() {
        let field = format!("detonation.initiation[{i}].position_m");
        let x = ck.point::<D>(&field, &g.position_m)?;
        if !in_charge(&x) {
            let at = if D == 1 { format!("{} m", x[0]) } else { format!("{x:?} m") };
            return Err(ck.err(&field, format!("{at} is outside the explosive ({}): nothing would light", charges())));
        }
        initiation.push(match g.kind {
            InitiationKind::Point => Initiation::Point { position: x },
            InitiationKind::Plane => {
                let nfield = format!("detonation.initiation[{i}].normal");
                let normal: [f64; D] = match (&g.normal, D) {
                    (None, 1) => [1.0; D],
                    (None, _) => {
                        return Err(
                            ck.err(&nfield, format!("a plane in {D}D needs its normal: an array of {D} numbers"))
                        )
                    }
                    (Some(n), _) => ck.vector::<D>(&nfield, n)?,
                };
                let length = normal.iter().map(|c| c * c).sum::<f64>().sqrt();
                if length.is_nan() || length <= 0.0 {
                    return Err(ck.err(&nfield, "must not be the zero vector"));
                }
                Initiation::Plane { point: x, normal: normal.map(|c| c / length) }
            }
        });
    }
    let rule = match d.burn {
        BurnKind::Instant => BurnRule::Instant,
        BurnKind::Ramp => BurnRule::Ramp { width: d.ramp_width_h },
        BurnKind::RampBeta => BurnRule::RampBeta { width: d.ramp_width_h },
    };
    Ok(Detonation::Real { initiation, rule })
}

/// Gauge `i`'s name: non-empty, CSV-safe and not already taken by one of `gauges`.
pub(super) fn check_gauge_name(ck: &Checker, i: usize, name: &str, gauges: &[Gauge]) -> Result<(), InputError> {
    if name.trim().is_empty() {
        return Err(ck.err(&format!("gauge[{i}].name"), "must not be empty"));
    }
    ck.name(&format!("gauge[{i}].name"), "the gauge name", name)?;
    if let Some(k) = gauges.iter().position(|o| o.name == name) {
        return Err(ck.err(
            &format!("gauge[{i}].name"),
            format!("\"{name}\" is already the name of gauge[{k}]; gauge names must be unique"),
        ));
    }
    Ok(())
}

/// Check `file` (the parsed `text` of `path`) and build the case.
/// Check `file` (the parsed `text` of `path`) and build the case. The checks run in a
/// fixed order (case, time, scheme, materials, regions, detonation, particles, outputs,
/// analysis), so a file with several faults is refused for the first of them.
pub fn build_case(path: &Path, text: String, file: CaseFile) -> Result<Case, InputError> {
    let ck = Checker { path, text: &text };
    let spec = &file;
    check_case_section(&ck, &spec.case)?;
    let output_times = output_times(&ck, &spec.time)?;
    let mut scheme = scheme::scheme_config(&ck, &spec.scheme)?;
    let (mut materials, region_material) = region_materials(&ck, spec)?;
    if let Some(names) = &spec.scheme.viscosity.riemann_materials {
        scheme.riemann_materials = scheme::riemann_materials(&ck, names, &materials)?;
    }
    for (i, r) in spec.regions.iter().enumerate() {
        check_region_state_fields(&ck, i, r)?;
    }
    // the detonation data; the initiation is placed with the particles
    let mut warnings = Vec::new();
    let detonation_spec = check_detonation(&ck, spec, &region_material, &mut materials, &mut warnings)?;
    let ambient_pa = ambient_pressure(&ck, spec, &materials, &region_material)?;
    super::hydrostatic::free_surface(&ck, spec, spec.case.dimension as usize)?;
    let (layout, gauges) = layout(&ck, spec, &materials, &region_material, detonation_spec, ambient_pa)?;
    if let Some(dt) = spec.output.gauge_interval_s {
        ck.non_negative("output.gauge_interval_s", dt)?;
    }
    outputs::check_figures(&ck, spec)?;
    let lines = outputs::probe_lines(&ck, spec)?;
    if let Some(a) = &spec.analysis {
        outputs::check_analysis(&ck, spec, a, &gauges, ambient_pa)?;
    }
    warnings.extend(scheme::riemann_warnings(spec, &scheme, &materials));
    Ok(Case {
        path: path.to_path_buf(),
        spec: file.clone(),
        text: text.clone(),
        materials,
        scheme,
        layout,
        gauges,
        lines,
        output_times,
        warnings,
        ambient_pressure_pa: ambient_pa,
    })
}

/// The `[case]` section: a name that can name a directory, a dimension undex runs, and
/// a geometry of that dimension.
fn check_case_section(ck: &Checker, case: &CaseInfo) -> Result<(), InputError> {
    if case.name.trim().is_empty() {
        return Err(ck.err("case.name", "must not be empty"));
    }
    if case.name.len() > MAX_NAME_CHARS {
        return Err(ck.err(
            "case.name",
            format!(
                "has {} characters; at most {MAX_NAME_CHARS} are allowed (it names the output directory runs/<name>)",
                case.name.len()
            ),
        ));
    }
    if case.name.starts_with('.') || !case.name.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c)) {
        return Err(ck.err(
            "case.name",
            format!("\"{}\" may contain only letters, digits, '_', '-' and '.' (no '/' or spaces), and not start with '.': it names the default output directory runs/<name>", case.name),
        ));
    }
    if !(1..=3).contains(&case.dimension) {
        return Err(
            ck.err("case.dimension", format!("{} is not a dimension undex runs; allowed: 1, 2, 3", case.dimension))
        );
    }
    if case.dimension != 2 && case.geometry == GeometryKind::Axisymmetric {
        return Err(ck.err(
            "case.geometry",
            format!(
                "\"axisymmetric\" is the 2D (r, z) geometry and requires case.dimension = 2, not {}",
                case.dimension
            ),
        ));
    }
    if case.dimension > 1 && case.geometry == GeometryKind::Spherical {
        return Err(ck.err(
            "case.geometry",
            format!(
                "\"spherical\" is the 1D spherically symmetric geometry; a {}D case is Cartesian (\"planar\"): give a ball-shaped region instead",
                case.dimension
            ),
        ));
    }
    Ok(())
}

/// The sorted output times \[s\] of the `[time]` section, from 0 to the end time.
fn output_times(ck: &Checker, time: &TimeControl) -> Result<Vec<f64>, InputError> {
    let end = ck.positive("time.end_s", time.end_s)?;
    if time.output_times_s.len() > MAX_OUTPUT_TIMES {
        return Err(ck.err(
            "time.output_times_s",
            format!("lists {} times; at most {MAX_OUTPUT_TIMES} are allowed", time.output_times_s.len()),
        ));
    }
    let mut output_times = vec![0.0];
    for (i, &t) in time.output_times_s.iter().enumerate() {
        let field = format!("time.output_times_s[{i}]");
        ck.non_negative(&field, t)?;
        if t > end * (1.0 + 1e-12) {
            return Err(ck.err(&field, format!("{t} s is after the end time time.end_s = {end} s")));
        }
        output_times.push(t.min(end));
    }
    if let Some(dt) = time.output_interval_s {
        ck.positive("time.output_interval_s", dt)?;
        if end / dt + time.output_times_s.len() as f64 > MAX_OUTPUT_TIMES as f64 {
            return Err(ck.err(
                "time.output_interval_s",
                format!(
                    "{dt} s gives {:.0} outputs (with time.output_times_s); at most {MAX_OUTPUT_TIMES} are allowed",
                    end / dt + time.output_times_s.len() as f64
                ),
            ));
        }
        let mut k = 1.0;
        while k * dt <= end * (1.0 + 1e-9) {
            output_times.push((k * dt).min(end));
            k += 1.0;
        }
    }
    // The final state is always written.
    output_times.push(end);
    output_times.sort_by(f64::total_cmp);
    output_times.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * end);
    if time.max_steps == 0 {
        return Err(ck.err("time.max_steps", "must be at least 1"));
    }
    Ok(output_times)
}

/// The case's materials, each built once, and the index in them of each region's
/// material.
fn region_materials(ck: &Checker, spec: &CaseFile) -> Result<(Vec<Material>, Vec<usize>), InputError> {
    if spec.regions.is_empty() {
        return Err(ck.err("region", "the case has no [[region]]: at least one is needed"));
    }
    // Every material the case defines is checked, used or not, so that a broken
    // definition is found before it is needed.
    for (name, mspec) in &spec.materials {
        let prefix = format!("materials.{name}");
        ck.name(&prefix, "the material name", name)?;
        build_material(name, mspec).map_err(|e| ck.err(&format!("{prefix}.{}", e.field), e.message))?;
    }
    let mut materials: Vec<Material> = Vec::new();
    let mut region_material = Vec::new();
    for (i, r) in spec.regions.iter().enumerate() {
        let field = format!("region[{i}].material");
        let idx = match materials.iter().position(|m| m.name == r.material) {
            Some(k) => k,
            None => {
                let (mspec, prefix) = match spec.materials.get(&r.material) {
                    Some(m) => (m.clone(), format!("materials.{}", r.material)),
                    None => match library_material(&r.material) {
                        Some(Ok(m)) => (m, format!("built-in material {}", r.material)),
                        Some(Err(e)) => return Err(ck.err(&field, e)),
                        None => {
                            let mut known: Vec<String> = spec.materials.keys().cloned().collect();
                            known.extend(crate::materials::library_names().iter().map(|s| s.to_string()));
                            return Err(ck.err(
                                &field,
                                format!("unknown material \"{}\"; known materials: {}", r.material, known.join(", ")),
                            ));
                        }
                    },
                };
                let m = build_material(&r.material, &mspec).map_err(|e| {
                    let f = format!("{prefix}.{}", e.field);
                    if prefix.starts_with("materials.") {
                        ck.err(&f, e.message)
                    } else {
                        ck.err(&field, format!("{f}: {}", e.message))
                    }
                })?;
                materials.push(m);
                materials.len() - 1
            }
        };
        region_material.push(idx);
    }
    if materials.len() > u16::MAX as usize {
        return Err(ck.err("region", "too many materials"));
    }
    Ok((materials, region_material))
}

/// The particles, boundaries and gauges in the case's dimension.
fn layout(
    ck: &Checker,
    spec: &CaseFile,
    materials: &[Material],
    region_material: &[usize],
    detonation_spec: Option<&DetonationSpec>,
    ambient_pa: f64,
) -> Result<(Layout, Vec<Gauge>), InputError> {
    Ok(match spec.case.dimension {
        1 => {
            let (s, g) = super::line::build(ck, spec, materials, region_material, detonation_spec, ambient_pa)?;
            (Layout::Line(s), g)
        }
        2 => {
            let (s, g) = super::space::build::<2>(ck, spec, materials, region_material, detonation_spec)?;
            (Layout::Plane(s), g)
        }
        _ => {
            let (s, g) = super::space::build::<3>(ck, spec, materials, region_material, detonation_spec)?;
            (Layout::Space(s), g)
        }
    })
}
