//! The case file: a TOML document, SI units throughout (the unit is in every key name:
//! `_m`, `_s`, `_kg_m3`, `_pa`, `_j_kg`, `_m_s`). Unknown keys are rejected so that a
//! typo cannot silently fall back to a default. Enumerations are strings.
//!
//! See `cases/*/*/case.toml` for commented examples and `docs/case-files.md` for every key.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub case: CaseInfo,
    pub time: TimeControl,
    #[serde(default)]
    pub scheme: SchemeSection,
    /// Materials defined in the case itself, by name (they take precedence over the
    /// built-in library in `data/materials/`).
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialSpec>,
    #[serde(default, rename = "region")]
    pub regions: Vec<RegionSpec>,
    #[serde(default, rename = "boundary")]
    pub boundaries: Vec<BoundarySpec>,
    #[serde(default, rename = "gauge")]
    pub gauges: Vec<GaugeSpec>,
    pub detonation: Option<DetonationSpec>,
    #[serde(default)]
    pub domain: DomainSpec,
    /// The ambient pressure of the water (a charge at depth).
    pub ambient: Option<AmbientSpec>,
    /// 2D/3D: water at rest under gravity below a free surface (a charge at depth).
    pub free_surface: Option<FreeSurfaceSpec>,
    #[serde(default)]
    pub output: OutputSpec,
    pub analysis: Option<AnalysisSpec>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseInfo {
    /// Short identifier, used for the default output directory.
    pub name: String,
    /// One-line human title (figures, report).
    pub title: Option<String>,
    pub description: Option<String>,
    /// Spatial dimension of the particle set: 1, 2 or 3.
    pub dimension: u32,
    /// "planar" (Cartesian; a 2D run is a slice of unit depth), "spherical" (1D
    /// spherical symmetry only) or "axisymmetric" (2D only: x = r ≥ 0 the cylindrical
    /// radius, y = z the axis, each particle a ring of mass 2π r ρ Δr Δz; the case needs
    /// a symmetry boundary at x = 0, the axis).
    #[serde(default = "default_geometry")]
    pub geometry: GeometryKind,
}

fn default_geometry() -> GeometryKind {
    GeometryKind::Planar
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GeometryKind {
    Planar,
    Spherical,
    Axisymmetric,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeControl {
    /// End of the simulation \[s\].
    pub end_s: f64,
    /// Times at which profiles and snapshots are written \[s\] (t = 0 is always written).
    #[serde(default)]
    pub output_times_s: Vec<f64>,
    /// Alternatively, a fixed interval between outputs \[s\].
    pub output_interval_s: Option<f64>,
    /// Safety limit on the number of steps.
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
}

fn default_max_steps() -> u64 {
    100_000_000
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SchemeSection {
    /// η in h = η (m/ρ)^(1/D); the seed's 1.5.
    #[serde(default = "default_h_factor")]
    pub h_factor: f64,
    /// Courant number ξ; the seed's 0.3.
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// A time step below this stops the run as failed \[s\].
    #[serde(default = "default_min_dt")]
    pub min_time_step_s: f64,
    /// "continuity" (the seed's) or "summation".
    #[serde(default = "default_density")]
    pub density: DensityKind,
    /// "standard" (the paper's equations: standard SPH, Monaghan's symmetric
    /// p/ρ² form; "seed" is accepted for it, its former name) or "density_weighted"
    /// (Colagrossi & Landrini 2003, for large density ratios at material interfaces).
    #[serde(default = "default_formulation")]
    pub formulation: FormulationKind,
    /// "variable" (h = h_factor · (m/ρ)^(1/D), the default), "constant" (h fixed at
    /// its initial value) or "variable_not_below_initial" (variable, but never smaller
    /// than at t = 0).
    #[serde(default = "default_h_law")]
    pub smoothing_length: SmoothingLengthKind,
    /// Initial smoothing length of every particle \[m\] (default: h_factor × spacing).
    pub initial_smoothing_length_m: Option<f64>,
    /// Largest h as a multiple of a particle's initial h (default: no bound, as in the
    /// seed).
    pub max_h_factor: Option<f64>,
    #[serde(default)]
    pub viscosity: ViscositySpec,
    #[serde(default)]
    pub conduction: ConductionSpec,
}

impl Default for SchemeSection {
    fn default() -> Self {
        SchemeSection {
            h_factor: default_h_factor(),
            cfl: default_cfl(),
            min_time_step_s: default_min_dt(),
            density: default_density(),
            formulation: default_formulation(),
            smoothing_length: default_h_law(),
            initial_smoothing_length_m: None,
            max_h_factor: None,
            viscosity: ViscositySpec::default(),
            conduction: ConductionSpec::default(),
        }
    }
}

// The scheme's numerical defaults are the core's (`SchemeConfig::default`), defined once.
fn default_h_factor() -> f64 {
    undex_core::SchemeConfig::default().h_factor
}
fn default_cfl() -> f64 {
    undex_core::SchemeConfig::default().cfl
}
fn default_min_dt() -> f64 {
    undex_core::SchemeConfig::default().min_time_step
}
fn default_density() -> DensityKind {
    DensityKind::Continuity
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityKind {
    Continuity,
    Summation,
}

fn default_formulation() -> FormulationKind {
    FormulationKind::Standard
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FormulationKind {
    #[serde(alias = "seed")]
    Standard,
    DensityWeighted,
}

fn default_h_law() -> SmoothingLengthKind {
    SmoothingLengthKind::Variable
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingLengthKind {
    Variable,
    Constant,
    VariableNotBelowInitial,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscositySpec {
    /// "monaghan" (the seed's) or "riemann" (a pairwise acoustic Riemann solver in the
    /// place of Π_ij, Parshikov & Medin 2002, with MUSCL reconstruction to the pair
    /// midpoint: `undex_core::viscosity::riemann`). With "riemann", alpha only sets the
    /// time-step rule (the seed's, with the solver's s w in the place of β|μ|); beta and
    /// eta_factor are not used.
    #[serde(default = "default_viscosity_model")]
    pub model: ViscosityModel,
    #[serde(default = "default_alpha")]
    pub alpha: f64,
    #[serde(default = "default_beta")]
    pub beta: f64,
    #[serde(default = "default_eta")]
    pub eta_factor: f64,
    /// "riemann" only: the reconstruction's limiter, "minmod" (default), "van_leer" or
    /// "first_order" (no reconstruction). Reconstruction is 1D only (2D/3D: first order).
    pub limiter: Option<LimiterKind>,
    /// "riemann" only: s of the impedance Z = ρ (c + s w) (w: half the approach speed;
    /// 0: the acoustic solver), the solver's quadratic term; default 20, must be >= 0.
    pub shock_slope: Option<f64>,
    /// "riemann" only: η of the shock switch, θ = min(1, η (u_L − u_R)⁺/c̄), which
    /// blends the reconstructed states towards the first-order ones on strong jumps
    /// (default 20, must be >= 0; 0: off).
    pub shock_switch: Option<f64>,
    /// "riemann" only: the materials (names, as in `[[region]] material`) whose pairs
    /// use the solver; a pair uses it when either particle is of one of them, and a pair
    /// of two others keeps the Monaghan viscosity (alpha, beta, eta_factor). Default:
    /// every material.
    pub riemann_materials: Option<Vec<String>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimiterKind {
    FirstOrder,
    Minmod,
    VanLeer,
}

impl Default for ViscositySpec {
    fn default() -> Self {
        ViscositySpec {
            model: default_viscosity_model(),
            alpha: default_alpha(),
            beta: default_beta(),
            eta_factor: default_eta(),
            limiter: None,
            shock_slope: None,
            shock_switch: None,
            riemann_materials: None,
        }
    }
}

fn default_viscosity_model() -> ViscosityModel {
    ViscosityModel::Monaghan
}
fn default_alpha() -> f64 {
    1.0
}
fn default_beta() -> f64 {
    10.0
}
fn default_eta() -> f64 {
    0.1
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViscosityModel {
    Monaghan,
    Riemann,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConductionSpec {
    /// "none" (the seed's) or "price2008".
    #[serde(default = "default_conduction_model")]
    pub model: ConductionModel,
    #[serde(default = "default_alpha_u")]
    pub alpha_u: f64,
}

impl Default for ConductionSpec {
    fn default() -> Self {
        ConductionSpec { model: default_conduction_model(), alpha_u: default_alpha_u() }
    }
}

fn default_conduction_model() -> ConductionModel {
    ConductionModel::None
}
fn default_alpha_u() -> f64 {
    1.0
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConductionModel {
    None,
    Price2008,
}

/// A material: an EOS and its parameters, plus detonation data for explosives. The same
/// format as the files in `data/materials/`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub name: Option<String>,
    pub description: Option<String>,
    /// Where the numbers come from.
    pub source: Option<String>,
    /// "ideal_gas", "jwl", "water_polynomial", "tait" or "mie_gruneisen".
    pub eos: EosKind,
    pub parameters: BTreeMap<String, f64>,
    pub explosive: Option<ExplosiveSpec>,
    pub notes: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EosKind {
    IdealGas,
    Jwl,
    WaterPolynomial,
    Tait,
    MieGruneisen,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExplosiveSpec {
    pub detonation_velocity_m_s: f64,
    pub specific_energy_j_kg: f64,
    /// The CJ pressure published with the set \[Pa\], for comparison only (`materials --cj`).
    pub published_cj_pressure_pa: Option<f64>,
}

/// A region filled with one material in one state: in 1D the interval
/// [x_min_m, x_max_m], in 2D and 3D a `shape`. Where regions overlap, the later one in
/// the file wins: a particle of an earlier region is not placed inside a later region's
/// shape (so water first, then the charge inside it).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    pub name: Option<String>,
    /// A material name: a `[materials.NAME]` table of this case, or a built-in one.
    pub material: String,
    /// 1D: the interval \[m\] (a radius in spherical geometry).
    pub x_min_m: Option<f64>,
    pub x_max_m: Option<f64>,
    /// 2D/3D: the shape the region fills.
    pub shape: Option<ShapeSpec>,
    /// Initial density [kg/m³]; defaults to the material's reference density.
    pub density_kg_m3: Option<f64>,
    /// Initial pressure \[Pa\] (converted to specific energy by the EOS) …
    pub pressure_pa: Option<f64>,
    /// … or initial specific internal energy [J/kg]. Explosives default to E0,
    /// water to zero pressure.
    pub specific_energy_j_kg: Option<f64>,
    /// Initial velocity \[m/s\]: a number in 1D, D components in 2D/3D (default 0).
    pub velocity_m_s: Option<Coordinates>,
    /// 2D/3D: a velocity field instead, `{ kind = "radial", speed_m_s, centre_m }`
    /// (`case/velocity.rs`).
    pub velocity: Option<super::velocity::VelocityFieldSpec>,
    /// 1D: uniform spacing with this many particles …
    pub particles: Option<u64>,
    /// … or uniform spacing of about this size \[m\] (in 2D/3D the lattice spacing) …
    pub spacing_m: Option<f64>,
    /// … or (1D, and 2D/3D with `lattice = "shells"`: the shells' radial widths)
    /// spacing growing geometrically away from one end.
    pub grading: Option<GradingSpec>,
    /// 2D/3D: the lattice that fills the shape (default square in 2D, cubic in 3D).
    pub lattice: Option<LatticeKind>,
}

impl RegionSpec {
    /// Lower end of a 1D region \[m\] (checked to be given when the case is built).
    pub fn x_min(&self) -> f64 {
        self.x_min_m.unwrap_or(f64::NAN)
    }
    /// Upper end of a 1D region \[m\].
    pub fn x_max(&self) -> f64 {
        self.x_max_m.unwrap_or(f64::NAN)
    }
    /// First velocity component \[m/s\] (the velocity of a 1D region).
    pub fn velocity_x(&self) -> f64 {
        self.velocity_m_s.as_ref().map_or(0.0, |v| v.components().first().copied().unwrap_or(f64::NAN))
    }
}

/// A position or vector: a number (1D) or an array of D numbers (2D/3D).
#[derive(Debug, Clone, PartialEq)]
pub struct Coordinates(pub Vec<f64>);

impl Coordinates {
    pub fn components(&self) -> &[f64] {
        &self.0
    }
}

impl<'de> Deserialize<'de> for Coordinates {
    fn deserialize<De: serde::Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Coordinates;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number (1D) or an array of 2 or 3 numbers (2D/3D)")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Coordinates, E> {
                Ok(Coordinates(vec![v]))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Coordinates, E> {
                Ok(Coordinates(vec![v as f64]))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Coordinates, E> {
                Ok(Coordinates(vec![v as f64]))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Coordinates, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(Coordinates(v))
            }
        }
        d.deserialize_any(Visit)
    }
}

/// The shape of a 2D/3D region. Which keys a kind needs:
/// - "box": `min_m`, `max_m` (opposite corners);
/// - "ball" (a disc in 2D): `centre_m`, `radius_m`, and `inner_radius_m` for a shell;
/// - "cylinder" (3D): `centre_m` (the middle of its axis), `axis` ("x", "y" or "z"),
///   `radius_m`, `length_m`, and `inner_radius_m` for a cylindrical shell.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeSpec {
    pub kind: ShapeKind,
    pub min_m: Option<Vec<f64>>,
    pub max_m: Option<Vec<f64>>,
    pub centre_m: Option<Vec<f64>>,
    pub radius_m: Option<f64>,
    pub inner_radius_m: Option<f64>,
    pub axis: Option<Axis>,
    pub length_m: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    Box,
    Ball,
    Cylinder,
}

/// The lattice of a 2D or 3D region: "square" (2D) or "cubic" (3D), one site per cell
/// (`case/shape.rs`); "hexagonal" (2D) or "fcc" (3D, face-centred cubic), close-packed
/// (`case/lattice.rs`). The same `spacing_m` gives every lattice the volume per site
/// `spacing_m`^D. "shells" (2D and 3D, a ball or disc region only): concentric shells
/// around the shape's centre, radial widths by `spacing_m` or `[region.grading]` (the 1D
/// rule, from the inner radius outwards), cells of about the shell's width along it
/// (`case/shells.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LatticeKind {
    Square,
    Hexagonal,
    Cubic,
    Fcc,
    Shells,
}

impl LatticeKind {
    /// The name as the case file spells it.
    pub fn name(self) -> &'static str {
        match self {
            LatticeKind::Square => "square",
            LatticeKind::Hexagonal => "hexagonal",
            LatticeKind::Cubic => "cubic",
            LatticeKind::Fcc => "fcc",
            LatticeKind::Shells => "shells",
        }
    }
}

/// A coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        self as usize
    }
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self as usize]
    }
}

/// Geometric grading: Δx_k = min(first_spacing_m · growth^k, max_spacing_m), k = 0, 1, …
/// from the `from` end of the region; the widths are then scaled by a common factor
/// (≤ one spacing in total) so they tile the region exactly.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradingSpec {
    pub first_spacing_m: f64,
    pub growth: f64,
    pub max_spacing_m: f64,
    /// "min" (grow towards x_max) or "max".
    #[serde(default = "default_from")]
    pub from: Side,
}

fn default_from() -> Side {
    Side::Min
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    Min,
    Max,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// "symmetry" (mirror particles: the seed's symmetric condition, a rigid
    /// frictionless wall), "free", or (1D, the outer end, side "max") "pressure" (the
    /// material's end has the ambient pressure p∞ of `[ambient]` outside, 0 without it)
    /// or "non_reflecting" (that, plus the first-order absorbing condition
    /// p_b = p∞ + ρ∞ c∞ u_n: `undex_core::boundary::OuterPressure`).
    pub kind: BoundaryKind,
    /// Which end of the particle set: "min" or "max" (along `axis`).
    pub side: Side,
    /// The axis the plane is normal to (2D/3D; in 1D only "x", the default).
    pub axis: Option<Axis>,
    /// Position of the plane along its axis \[m\]; defaults to that end of the regions.
    pub position_m: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryKind {
    Symmetry,
    Free,
    Pressure,
    NonReflecting,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeSpec {
    pub name: String,
    /// Position of the gauge \[m\] (a number in 1D, D numbers in 2D/3D): fixed, or
    /// (Lagrangian) the initial position of the material point it follows.
    pub position_m: Coordinates,
    /// "fixed" (the pressure interpolated at position_m) or "lagrangian" (the pressure of
    /// the particle initially nearest to position_m, wherever it moves).
    #[serde(default = "default_gauge_kind")]
    pub kind: GaugeKind,
}

fn default_gauge_kind() -> GaugeKind {
    GaugeKind::Fixed
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GaugeKind {
    Fixed,
    Lagrangian,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetonationSpec {
    /// "real" (programmed burn) or "artificial" (constant volume).
    pub model: DetonationKind,
    /// Burn rule of the real model: "instant", "ramp" or "ramp_beta".
    #[serde(default = "default_burn")]
    pub burn: BurnKind,
    /// k of the ramp, in smoothing lengths [-]: the front spreads over k h
    /// (`ramp_width`, its former name, is accepted).
    #[serde(default = "default_ramp_width", alias = "ramp_width")]
    pub ramp_width_h: f64,
    /// Initiation points/planes of the real model.
    #[serde(default)]
    pub initiation: Vec<InitiationSpec>,
    /// Overrides the explosive's detonation velocity [m/s].
    pub velocity_m_s: Option<f64>,
    /// Program the burn at the CJ speed of each explosive's own JWL set and E0 instead
    /// of its data file's detonation velocity.
    #[serde(default)]
    pub use_cj_velocity: bool,
}

fn default_burn() -> BurnKind {
    BurnKind::Instant
}
fn default_ramp_width() -> f64 {
    1.5
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DetonationKind {
    Real,
    Artificial,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BurnKind {
    Instant,
    Ramp,
    RampBeta,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitiationSpec {
    /// "point" or "plane" (in 1D they coincide).
    pub kind: InitiationKind,
    /// The point, or a point of the plane \[m\] (a number in 1D, D numbers in 2D/3D).
    pub position_m: Coordinates,
    /// The plane's normal, the direction the front runs (2D/3D planes; need not be a
    /// unit vector).
    pub normal: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitiationKind {
    Point,
    Plane,
}

/// `[ambient]`: the pressure p∞ the water starts at, given directly or as a depth
/// (p∞ = p_atm + ρ g Z). Regions that give no state of their own (no density, pressure
/// or energy) of a material with a zero-pressure reference state (water) start at p∞ on
/// their isentrope through that state; explosives keep theirs.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AmbientSpec {
    /// p∞ \[Pa\] …
    pub pressure_pa: Option<f64>,
    /// … or the charge's depth below the free surface Z \[m\].
    pub depth_m: Option<f64>,
    /// p_atm \[Pa\] at the surface, with `depth_m` (default 101 325 Pa).
    pub atmosphere_pa: Option<f64>,
}

/// `[free_surface]` (2D/3D): the water lies at rest below the plane y = `height_m` (2D;
/// z in 3D: the last axis is up), the free surface, under gravity g along −y. The water's
/// pressures are gauge pressures, above the atmosphere: its EOS's zero-pressure reference
/// state (ρ0) is the water at the surface, p_atm, and the free SPH surface, with nothing
/// above it, is at p = 0, i.e. at p_atm (`case/hydrostatic.rs`). Regions that give no
/// state of their own (no density, pressure or energy) of a material with a zero-pressure
/// reference state (water) start hydrostatic, p = ∫ ρ(p) g dd at depth d below the
/// surface, ρ on the EOS isentrope through the reference state; explosives keep theirs.
/// Every particle carries the body force −g.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeSurfaceSpec {
    /// The height of the free surface along the last axis \[m\]: no water above it.
    pub height_m: f64,
    /// g \[m/s²\] (default 9.80665, the standard gravity; 0 leaves the water uniform at
    /// p = 0 and without a body force).
    pub gravity_m_s2: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// 1D: bounds a particle may not leave \[m\] (default: the regions, plus their length
    /// on free ends).
    pub x_min_m: Option<f64>,
    pub x_max_m: Option<f64>,
    /// 2D/3D: the box a particle may not leave \[m\] (default: the particles' bounding
    /// box, grown by its size on every side that is not a symmetry plane).
    pub min_m: Option<Vec<f64>>,
    pub max_m: Option<Vec<f64>>,
    /// Allow vacuum gaps between regions (default false: regions must touch, so that a
    /// typo in a bound cannot open a gap unnoticed).
    #[serde(default)]
    pub allow_gaps: bool,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Write profile CSVs at the output times.
    #[serde(default = "yes")]
    pub profiles: bool,
    /// Write ParaView snapshots at the output times.
    #[serde(default = "yes")]
    pub snapshots: bool,
    /// Interval between rows of gauges.csv \[s\] (0: every step). Peak analysis always
    /// uses every step.
    pub gauge_interval_s: Option<f64>,
    /// Named figure sets to draw: "profiles", "gauges", "exact" (case-specific exact
    /// solution overlay), "peak_pressure", "field_maps" (2D: pressure and density maps),
    /// "directivity" (peaks against polar angle; with the directivity analysis).
    #[serde(default)]
    pub figures: Vec<String>,
    /// Probe lines: fields interpolated at evenly spaced points at every output time.
    #[serde(default, rename = "line")]
    pub lines: Vec<LineSpec>,
}

/// A probe line from `from_m` to `to_m` \[m\] (numbers in 1D, D components in 2D/3D)
/// with `points` evenly spaced points, ends included; written as
/// `lines/<name>_NNNN.csv` at every output time.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineSpec {
    pub name: String,
    pub from_m: Coordinates,
    pub to_m: Coordinates,
    pub points: u32,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec { profiles: true, snapshots: true, gauge_interval_s: None, figures: Vec::new(), lines: Vec::new() }
    }
}

fn yes() -> bool {
    true
}

/// Case-specific post-processing against its reference.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSpec {
    /// "sod", "slab_detonation", "underwater", "noh", "sedov", "shock_wall", "bubble",
    /// "wall_reflection", "directivity", "surface_cutoff".
    pub kind: AnalysisKind,
    /// Charge size a \[m\] (slab length or sphere radius) for R/a, when not implied.
    pub charge_size_m: Option<f64>,
    /// Charge mass W \[kg\] for the empirical laws (sphere).
    pub charge_mass_kg: Option<f64>,
    /// Sedov: blast energy \[J\].
    pub blast_energy_j: Option<f64>,
    /// Wall reflection: the gauge in the free field (the incident pulse) and the gauge on
    /// the wall, at the same distance from the charge (gauge names).
    pub incident_gauge: Option<String>,
    pub wall_gauge: Option<String>,
    /// Directivity: the charge centre the gauges' distances and polar angles are taken
    /// from \[m\] (D numbers; default the origin); surface cut-off: the charge centre.
    pub centre_m: Option<Vec<f64>>,
}

/// Serialised by the name the case file gives it, as summary.json's `"analysis"` does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnalysisKind {
    Sod,
    SlabDetonation,
    Underwater,
    Noh,
    Sedov,
    ShockWall,
    /// The underwater analysis and the gas bubble's first period (needs `[ambient]`).
    Bubble,
    /// A shock's peak on a rigid wall against the normal reflection of the free-field peak.
    WallReflection,
    /// 2D/3D: peaks against the polar angle at fixed distances from the charge centre.
    Directivity,
    /// 2D/3D with `[free_surface]`: each gauge's surface cut-off time against image-source
    /// theory, and the cavitated water (`analysis/surface_cutoff.rs`).
    SurfaceCutoff,
}
