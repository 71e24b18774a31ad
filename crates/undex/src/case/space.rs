//! The particles of a 2D or 3D case (Cartesian; a 2D run is a slice of unit depth, or,
//! with `geometry = "axisymmetric"`, the r–z half-plane of rings, x = r ≥ 0, y = z):
//! regions as shapes filled with a square or cubic lattice (`shape.rs`), a close-packed
//! one (`lattice.rs`) or graded shells around a ball's centre (`shells.rs`), later regions
//! painted over earlier ones, symmetry planes on axis-aligned planes, gauges at points.
//! An axisymmetric lattice particle at radius r has the mass of its ring, 2π r ρ Δr Δz.

use super::build::{check_gauge_name, check_memory, detonation, region_state, Checker, Gauge, Setup};
use super::error::InputError;
use super::lattice::{self, Layers};
use super::schema::*;
use super::shape::Shape;
use undex_core::boundary::{Boundary, SymmetryPlane};
use undex_core::material::Material;
use undex_core::particles::InitialParticle;
use undex_core::Bounds;

/// The shape of region `i`, its keys checked for its kind and the dimension.
fn shape<const D: usize>(ck: &Checker, i: usize, r: &RegionSpec) -> Result<Shape<D>, InputError> {
    let f = |k: &str| format!("region[{i}].shape.{k}");
    let Some(s) = &r.shape else {
        return Err(ck.err(
            &format!("region[{i}]"),
            format!("a {D}D region needs a shape, e.g. shape = {{ kind = \"box\", min_m = [..], max_m = [..] }}"),
        ));
    };
    let need = |key: &str, v: &Option<f64>| -> Result<f64, InputError> {
        match v {
            Some(x) => ck.positive(&f(key), *x),
            None => Err(ck.err(&f(key), format!("is required for a shape of kind \"{:?}\"", s.kind).to_lowercase())),
        }
    };
    let need_vec = |key: &str, v: &Option<Vec<f64>>| -> Result<[f64; D], InputError> {
        match v {
            Some(x) => ck.vector::<D>(&f(key), x),
            None => Err(ck.err(&f(key), format!("is required for a shape of kind \"{:?}\"", s.kind).to_lowercase())),
        }
    };
    let unused = |keys: &[(&str, bool)]| -> Result<(), InputError> {
        match keys.iter().find(|(_, given)| *given) {
            Some((key, _)) => {
                Err(ck.err(&f(key), format!("is not a key of a shape of kind \"{:?}\"", s.kind).to_lowercase()))
            }
            None => Ok(()),
        }
    };
    let inner = |radius: f64| -> Result<f64, InputError> {
        match s.inner_radius_m {
            None => Ok(0.0),
            Some(q) => {
                ck.non_negative(&f("inner_radius_m"), q)?;
                if q >= radius {
                    return Err(ck.err(&f("inner_radius_m"), format!("{q} m must be below radius_m = {radius} m")));
                }
                Ok(q)
            }
        }
    };
    match s.kind {
        ShapeKind::Box => {
            unused(&[
                ("centre_m", s.centre_m.is_some()),
                ("radius_m", s.radius_m.is_some()),
                ("inner_radius_m", s.inner_radius_m.is_some()),
                ("axis", s.axis.is_some()),
                ("length_m", s.length_m.is_some()),
            ])?;
            let (min, max) = (need_vec("min_m", &s.min_m)?, need_vec("max_m", &s.max_m)?);
            if let Some(k) = (0..D).find(|&k| max[k] <= min[k]) {
                return Err(ck.err(
                    &f("max_m"),
                    format!(
                        "must exceed min_m along every axis; along {} {} <= {}",
                        ["x", "y", "z"][k],
                        max[k],
                        min[k]
                    ),
                ));
            }
            Ok(Shape::Box { min, max })
        }
        ShapeKind::Ball => {
            unused(&[
                ("min_m", s.min_m.is_some()),
                ("max_m", s.max_m.is_some()),
                ("axis", s.axis.is_some()),
                ("length_m", s.length_m.is_some()),
            ])?;
            let (centre, radius) = (need_vec("centre_m", &s.centre_m)?, need("radius_m", &s.radius_m)?);
            Ok(Shape::Ball { centre, radius, inner_radius: inner(radius)? })
        }
        ShapeKind::Cylinder => {
            if D != 3 {
                return Err(ck.err(
                    &f("kind"),
                    "a cylinder is a 3D shape; in 2D its section is a box (along its axis) or a ball (across it)",
                ));
            }
            unused(&[("min_m", s.min_m.is_some()), ("max_m", s.max_m.is_some())])?;
            let (centre, radius) = (need_vec("centre_m", &s.centre_m)?, need("radius_m", &s.radius_m)?);
            let axis = s.axis.ok_or_else(|| ck.err(&f("axis"), "is required for a cylinder: \"x\", \"y\" or \"z\""))?;
            let half_length = 0.5 * need("length_m", &s.length_m)?;
            Ok(Shape::Cylinder { centre, axis: axis.index(), radius, inner_radius: inner(radius)?, half_length })
        }
    }
}

/// Whether region `i` is close-packed (hexagonal, fcc) rather than square or cubic, its
/// `lattice` checked against the dimension and the geometry.
fn close_packed<const D: usize>(
    ck: &Checker,
    i: usize,
    r: &RegionSpec,
    geometry: GeometryKind,
) -> Result<bool, InputError> {
    let field = format!("region[{i}].lattice");
    let (cartesian, packed) =
        if D == 2 { (LatticeKind::Square, LatticeKind::Hexagonal) } else { (LatticeKind::Cubic, LatticeKind::Fcc) };
    match r.lattice {
        None => Ok(false),
        Some(k) if k == cartesian => Ok(false),
        Some(k) if k == packed => {
            if geometry == GeometryKind::Axisymmetric {
                // Every mirror line of the hexagonal lattice passes through sites, so the axis
                // would carry sites, whose rings 2π r ρ ΔA have no mass.
                return Err(ck.err(
                    &field,
                    "\"hexagonal\" would put sites on the axis r = 0, whose rings have no mass; an axisymmetric run is \"square\"",
                ));
            }
            Ok(true)
        }
        Some(k) => Err(ck.err(
            &field,
            format!(
                "\"{}\" is not a lattice of a {D}D region: \"{}\" (the default) or \"{}\"",
                k.name(),
                cartesian.name(),
                packed.name()
            ),
        )),
    }
}

/// The symmetry plane at `pos` along `axis` must lie on a layer of each close-packed
/// region whose sites come within a layer of it, or it would not mirror that lattice onto
/// itself.
fn check_plane_on_layers<const D: usize>(
    ck: &Checker,
    field: &str,
    axis: usize,
    pos: f64,
    particles: &[InitialParticle<D>],
    region_of: &[usize],
    layers: &[Option<Layers<D>>],
) -> Result<(), InputError> {
    for (i, l) in layers.iter().enumerate() {
        let Some(l) = l else { continue };
        let near = particles
            .iter()
            .zip(region_of)
            .any(|(p, &r)| r == i && (p.position[axis] - pos).abs() < l.step[axis] * (1.0 - Layers::<D>::TOLERANCE));
        if near && !l.on_layer(axis, pos) {
            let n = ((pos - l.origin[axis]) / l.step[axis]).floor();
            let (below, above) = (l.origin[axis] + n * l.step[axis], l.origin[axis] + (n + 1.0) * l.step[axis]);
            return Err(ck.err(
                field,
                format!(
                    "{pos} m is not on a layer of region[{i}]'s close-packed lattice (layers along {} at {} m + n × {} m), so the plane would not mirror it onto itself; put the plane on a layer, e.g. {below} m or {above} m",
                    ["x", "y", "z"][axis],
                    l.origin[axis],
                    l.step[axis]
                ),
            ));
        }
    }
    Ok(())
}

/// The spacing rule of shells region `i` (`case/shells.rs`), checked: a ball or disc,
/// exactly one of `spacing_m` or `[region.grading]` (the 1D rule's checks), no
/// `particles`. Returns the spacing for messages (`spacing_m` or the grading's first),
/// the particle count bound and the field it comes from.
fn shells_rule<const D: usize>(
    ck: &Checker,
    i: usize,
    r: &RegionSpec,
    sh: &Shape<D>,
) -> Result<(f64, f64, String), InputError> {
    let f = |k: &str| format!("region[{i}].{k}");
    let Shape::Ball { radius, inner_radius, .. } = sh else {
        return Err(ck.err(
            &f("lattice"),
            "\"shells\" are placed around a centre: the region's shape must be a ball (a disc in 2D)",
        ));
    };
    if r.particles.is_some() {
        return Err(ck.err(&f("particles"), "is a 1D rule; shells are spaced by spacing_m or [region.grading]"));
    }
    let (s, field) = match (r.spacing_m, &r.grading) {
        (Some(s), None) => (ck.positive(&f("spacing_m"), s)?, f("spacing_m")),
        (None, Some(g)) => {
            super::line::check_grading(ck, &format!("region[{i}]"), g)?;
            (g.first_spacing_m, f("grading.first_spacing_m"))
        }
        _ => return Err(ck.err(
            &format!("region[{i}]"),
            "\"shells\" need exactly one of `spacing_m` (uniform shells) or a `[region.grading]` table (graded shells)",
        )),
    };
    if s > radius - inner_radius {
        return Err(ck.err(
            &field,
            format!(
                "{s} m is wider than the region's radial extent radius_m − inner_radius_m = {radius} − {inner_radius} m: it would hold no whole shell"
            ),
        ));
    }
    Ok((s, super::shells::site_count_bound::<D>(r, *inner_radius, *radius), field))
}

/// A symmetry plane that cuts a shells region must pass through its centre: the shells
/// are mirror-symmetric about those planes only, so anywhere else particles would sit on
/// or next to their mirror images.
fn check_plane_through_shells<const D: usize>(
    ck: &Checker,
    field: &str,
    axis: usize,
    pos: f64,
    spec: &CaseFile,
    shapes: &[Shape<D>],
) -> Result<(), InputError> {
    for (i, (r, sh)) in spec.regions.iter().zip(shapes).enumerate() {
        let (Some(LatticeKind::Shells), Shape::Ball { centre, radius, .. }) = (r.lattice, sh) else { continue };
        let offset = (pos - centre[axis]).abs();
        if offset < *radius && offset > 1e-12 * radius {
            return Err(ck.err(
                field,
                format!(
                    "{pos} m cuts region[{i}]'s shells off their centre ({} m along {}); a symmetry plane through shells must pass through their centre",
                    centre[axis],
                    ["x", "y", "z"][axis]
                ),
            ));
        }
    }
    Ok(())
}

/// Build the particle set of a D = 2 or 3 case; `region_material[i]` is the index in
/// `materials` of region i's material.
pub(super) fn build<const D: usize>(
    ck: &Checker,
    spec: &CaseFile,
    materials: &[Material],
    region_material: &[usize],
    detonation_spec: Option<&DetonationSpec>,
) -> Result<(Setup<D>, Vec<Gauge>), InputError> {
    if spec.ambient.is_some() {
        return Err(ck.err(
            "ambient",
            format!("an ambient pressure is for 1D cases so far; a {D}D run has free outer faces at p = 0"),
        ));
    }
    // --- shapes, spacing, particle count estimate
    let mut shapes = Vec::with_capacity(spec.regions.len());
    let mut spacing = Vec::with_capacity(spec.regions.len());
    let mut velocity = Vec::with_capacity(spec.regions.len());
    let mut packed = Vec::with_capacity(spec.regions.len());
    let (mut estimated, mut largest) = (0.0f64, (0.0f64, String::new()));
    for (i, r) in spec.regions.iter().enumerate() {
        let f = |k: &str| format!("region[{i}].{k}");
        for (key, given) in [("x_min_m", r.x_min_m.is_some()), ("x_max_m", r.x_max_m.is_some())] {
            if given {
                return Err(ck.err(&f(key), format!("is for 1D regions; a {D}D region is a shape")));
            }
        }
        if r.lattice == Some(LatticeKind::Shells) {
            let sh = shape::<D>(ck, i, r)?;
            let (s, n, field) = shells_rule::<D>(ck, i, r, &sh)?;
            estimated += n;
            if n > largest.0 {
                largest = (n, field);
            }
            velocity.push(super::velocity::region_velocity::<D>(ck, i, r.velocity_m_s.as_ref(), r.velocity.as_ref())?);
            shapes.push(sh);
            spacing.push(s);
            packed.push(false);
            continue;
        }
        for (key, given) in [("particles", r.particles.is_some()), ("grading", r.grading.is_some())] {
            if given {
                return Err(ck.err(&f(key), format!("is a 1D spacing rule; a {D}D region is a lattice of spacing_m")));
            }
        }
        let s = match r.spacing_m {
            Some(s) => ck.positive(&f("spacing_m"), s)?,
            None => return Err(ck.err(&f("spacing_m"), format!("is required: the lattice spacing of a {D}D region"))),
        };
        let sh = shape::<D>(ck, i, r)?;
        let is_packed = close_packed::<D>(ck, i, r, spec.case.geometry)?;
        let n = if is_packed { lattice::site_count_bound(&sh, s) } else { sh.site_count_bound(s) };
        estimated += n;
        if n > largest.0 {
            largest = (n, f("spacing_m"));
        }
        velocity.push(super::velocity::region_velocity::<D>(ck, i, r.velocity_m_s.as_ref(), r.velocity.as_ref())?);
        shapes.push(sh);
        spacing.push(s);
        packed.push(is_packed);
    }
    check_memory(ck, estimated, D, &largest.1)?;

    // --- particles: each region's lattice, less what a later region covers
    let mut particles = Vec::new();
    // the region of each particle, and the layers of each close-packed region
    let mut region_of = Vec::new();
    let mut layers: Vec<Option<Layers<D>>> = vec![None; spec.regions.len()];
    for (i, r) in spec.regions.iter().enumerate() {
        let m_idx = region_material[i];
        let (density, specific_energy) = region_state(ck, i, r, &materials[m_idx], 0.0)?;
        let (sites, volumes) = if let (Some(LatticeKind::Shells), Shape::Ball { centre, radius, inner_radius }) =
            (r.lattice, &shapes[i])
        {
            super::shells::sites(r, centre, *inner_radius, *radius)
        } else if packed[i] {
            let (sites, volume, l) = lattice::sites(&shapes[i], spacing[i]);
            layers[i] = Some(l);
            let n = sites.len();
            (sites, vec![volume; n])
        } else {
            let (sites, volume) = shapes[i].lattice(spacing[i]);
            let n = sites.len();
            (sites, vec![volume; n])
        };
        let before = particles.len();
        for (p, cell_volume) in sites.into_iter().zip(volumes) {
            let mass = density * cell_volume;
            if shapes[i + 1..].iter().any(|later| later.contains(&p)) {
                continue;
            }
            particles.push(InitialParticle {
                position: p,
                velocity: velocity[i].at(&p),
                density,
                specific_energy,
                mass,
                material: m_idx as u16,
            });
            region_of.push(i);
        }
        if particles.len() == before {
            return Err(ck.err(
                &format!("region[{i}].spacing_m"),
                format!(
                    "the region holds no particle: its shape is smaller than the spacing {} m, or later regions cover it",
                    spacing[i]
                ),
            ));
        }
    }
    if let Some(surface) = super::hydrostatic::free_surface(ck, spec, D)? {
        super::hydrostatic::apply(ck, &surface, spec, materials, region_material, &mut particles, &region_of)?;
    }
    // the regions' bounding box
    let mut extent = Bounds { min: [f64::INFINITY; D], max: [f64::NEG_INFINITY; D] };
    for sh in &shapes {
        let (lo, hi) = sh.bounding_box();
        for k in 0..D {
            extent.min[k] = extent.min[k].min(lo[k]);
            extent.max[k] = extent.max[k].max(hi[k]);
        }
    }

    // --- boundaries and bounds
    let span: [f64; D] = std::array::from_fn(|k| extent.max[k] - extent.min[k]);
    let mut bounds = Bounds {
        min: std::array::from_fn(|k| extent.min[k] - span[k]),
        max: std::array::from_fn(|k| extent.max[k] + span[k]),
    };
    let mut boundaries = Vec::new();
    let mut seen = [[false; 2]; 3];
    for (i, b) in spec.boundaries.iter().enumerate() {
        let f = |k: &str| format!("boundary[{i}].{k}");
        if matches!(b.kind, BoundaryKind::Pressure | BoundaryKind::NonReflecting) {
            return Err(ck.err(
                &f("kind"),
                format!("\"pressure\" and \"non_reflecting\" boundaries are for 1D cases (the outer end); a {D}D case has \"symmetry\" or \"free\""),
            ));
        }
        let axis = match b.axis {
            Some(a) if a.index() < D => a.index(),
            Some(a) => {
                return Err(ck.err(&f("axis"), format!("\"{}\" is not an axis of a {D}D case", a.name())));
            }
            None => {
                return Err(ck.err(
                    &f("axis"),
                    format!("is required in {D}D: \"x\", \"y\"{}", if D == 3 { " or \"z\"" } else { "" }),
                ))
            }
        };
        let side = b.side as usize;
        if seen[axis][side] {
            return Err(ck.err(&f("side"), "two boundaries on the same side of the same axis"));
        }
        seen[axis][side] = true;
        let end = if b.side == Side::Min { extent.min[axis] } else { extent.max[axis] };
        let pos = ck.finite(&f("position_m"), b.position_m.unwrap_or(end))?;
        if b.kind == BoundaryKind::Symmetry {
            check_plane_on_layers(ck, &f("position_m"), axis, pos, &particles, &region_of, &layers)?;
            check_plane_through_shells(ck, &f("position_m"), axis, pos, spec, &shapes)?;
        }
        // A close-packed site within round-off of the plane is on it (`lattice.rs`).
        let on_plane = |p: &InitialParticle<D>, r: usize| {
            layers[r].is_some_and(|l| (p.position[axis] - pos).abs() <= Layers::<D>::TOLERANCE * l.step[axis])
        };
        let beyond = |p: &InitialParticle<D>, r: usize| {
            !on_plane(p, r)
                && match b.side {
                    Side::Min => p.position[axis] <= pos,
                    Side::Max => p.position[axis] >= pos,
                }
        };
        if particles.iter().zip(&region_of).any(|(p, &r)| beyond(p, r)) {
            if b.kind == BoundaryKind::Free {
                return Err(ck.err(
                    &f("position_m"),
                    format!("{pos} m cuts the particle set along {} [{}, {}] m; a free boundary has no position inside the material", ["x", "y", "z"][axis], extent.min[axis], extent.max[axis]),
                ));
            }
            // A symmetry plane through the regions keeps the part on its inner side: a
            // full ball with three planes through its centre becomes an octant run.
            let keep: Vec<bool> = particles.iter().zip(&region_of).map(|(p, &r)| !beyond(p, r)).collect();
            let mut k = keep.iter();
            particles.retain(|_| *k.next().unwrap());
            let mut k = keep.iter();
            region_of.retain(|_| *k.next().unwrap());
            if particles.is_empty() {
                return Err(
                    ck.err(&f("position_m"), format!("{pos} m leaves no particle on the inner side of the plane"))
                );
            }
            match b.side {
                Side::Min => extent.min[axis] = extent.min[axis].max(pos),
                Side::Max => extent.max[axis] = extent.max[axis].min(pos),
            }
        }
        if b.kind == BoundaryKind::Symmetry {
            // A close-packed site on the plane keeps the half of its mass on the inner
            // side; its mirror image is the other half.
            for (p, &r) in particles.iter_mut().zip(&region_of) {
                if on_plane(p, r) {
                    p.position[axis] = pos;
                    p.mass *= 0.5;
                }
            }
            let sign = if b.side == Side::Min { 1.0 } else { -1.0 };
            let point: [f64; D] = std::array::from_fn(|k| if k == axis { pos } else { 0.0 });
            let normal: [f64; D] = std::array::from_fn(|k| if k == axis { sign } else { 0.0 });
            boundaries.push(Boundary::Symmetry(SymmetryPlane::new(point, normal)));
            if b.side == Side::Min {
                bounds.min[axis] = pos;
            } else {
                bounds.max[axis] = pos;
            }
        }
    }
    if spec.case.geometry == GeometryKind::Axisymmetric {
        // x = r: the axis is a mirror, and each particle is a ring of mass 2π r ρ Δr Δz.
        let on_axis = |b: &Boundary<D>| {
            let Boundary::Symmetry(plane) = b;
            plane.normal[0] == 1.0 && plane.point[0] == 0.0
        };
        if !boundaries.iter().any(on_axis) {
            return Err(ck.err(
                "case.geometry",
                "\"axisymmetric\" needs the axis r = 0 as a mirror: a [[boundary]] with kind = \"symmetry\", axis = \"x\", side = \"min\", position_m = 0.0 (x is the radius r ≥ 0, y the axis z)",
            ));
        }
        for p in particles.iter_mut() {
            p.mass *= 2.0 * std::f64::consts::PI * p.position[0];
        }
    }
    for (key, given) in [("x_min_m", spec.domain.x_min_m.is_some()), ("x_max_m", spec.domain.x_max_m.is_some())] {
        if given {
            return Err(
                ck.err(&format!("domain.{key}"), format!("is for 1D cases; in {D}D give domain.min_m and max_m"))
            );
        }
    }
    if let Some(v) = &spec.domain.min_m {
        bounds.min = ck.vector::<D>("domain.min_m", v)?;
    }
    if let Some(v) = &spec.domain.max_m {
        bounds.max = ck.vector::<D>("domain.max_m", v)?;
    }
    if particles.iter().any(|p| (0..D).any(|k| p.position[k] < bounds.min[k] || p.position[k] > bounds.max[k])) {
        return Err(ck.err(
            "domain",
            format!("the domain {:?} to {:?} m does not contain the particles", bounds.min, bounds.max),
        ));
    }

    // --- gauges
    let mut gauges = Vec::new();
    for (i, g) in spec.gauges.iter().enumerate() {
        let f = format!("gauge[{i}].position_m");
        let x = ck.point::<D>(&f, &g.position_m)?;
        if !shapes.iter().any(|s| s.contains(&x)) {
            return Err(ck.err(&f, format!("{x:?} m is in no region, outside the material")));
        }
        if (0..D).any(|k| x[k] < extent.min[k] || x[k] > extent.max[k]) {
            return Err(ck.err(&f, format!("{x:?} m is beyond a symmetry plane, outside the particles")));
        }
        check_gauge_name(ck, i, &g.name, &gauges)?;
        let particle = match g.kind {
            GaugeKind::Fixed => None,
            // the particle initially nearest (ids are the indices of the initial set)
            GaugeKind::Lagrangian => {
                let d2 = |p: &InitialParticle<D>| (0..D).map(|k| (p.position[k] - x[k]).powi(2)).sum::<f64>();
                let nearest = (0..particles.len()).min_by(|&a, &b| d2(&particles[a]).total_cmp(&d2(&particles[b])));
                nearest.map(|k| k as u32)
            }
        };
        gauges.push(Gauge { name: g.name.clone(), position: x.to_vec(), particle });
    }

    // --- detonation
    let charges: Vec<usize> =
        (0..spec.regions.len()).filter(|&i| materials[region_material[i]].explosive.is_some()).collect();
    let detonation = match detonation_spec {
        None => None,
        Some(d) => Some(detonation::<D>(
            ck,
            d,
            |x| charges.iter().any(|&i| shapes[i].contains(x)),
            || charges.iter().map(|i| format!("region[{i}]")).collect::<Vec<_>>().join(", "),
        )?),
    };
    Ok((Setup { particles, detonation, boundaries, bounds, extent, outer_pressure: None }, gauges))
}
