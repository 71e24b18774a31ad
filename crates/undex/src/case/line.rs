//! The particles of a 1D case (planar or spherical): regions as intervals, uniform or
//! graded spacing, the two ends as symmetry planes or free (the outer end also at an
//! external pressure, optionally absorbing), gauges on the line.

use super::build::{check_gauge_name, check_memory, detonation, region_state, Checker, Gauge, Setup};
use super::error::InputError;
use super::schema::*;
use undex_core::boundary::{Boundary, OuterPressure, SymmetryPlane};
use undex_core::material::Material;
use undex_core::particles::InitialParticle;
use undex_core::Bounds;

/// Number of cells the grading law gives over length L, computed without allocating.
/// The checks of a `[region.grading]` table of region `region` (`region[i]`), shared by
/// the 1D line and the graded shells: positive spacings, growth ≥ 1, max ≥ first.
pub(super) fn check_grading(ck: &Checker, region: &str, g: &GradingSpec) -> Result<(), InputError> {
    let f = |k: &str| format!("{region}.grading.{k}");
    ck.positive(&f("first_spacing_m"), g.first_spacing_m)?;
    ck.positive(&f("max_spacing_m"), g.max_spacing_m)?;
    ck.finite(&f("growth"), g.growth)?;
    if g.growth < 1.0 {
        return Err(
            ck.err(&f("growth"), format!("must be >= 1 (spacing grows away from the `from` end), got {}", g.growth))
        );
    }
    if g.max_spacing_m < g.first_spacing_m {
        return Err(ck.err(&f("max_spacing_m"), "must be >= first_spacing_m"));
    }
    Ok(())
}

fn graded_count(g: &GradingSpec, length: f64) -> f64 {
    let (first, growth, max) = (g.first_spacing_m, g.growth, g.max_spacing_m);
    if growth <= 1.0 {
        return (length / first).ceil();
    }
    // cells while growing: first·(g^k − 1)/(g − 1) covers the growth phase
    let k_grow = ((max / first).ln() / growth.ln()).floor().max(0.0);
    let grown = first * (growth.powf(k_grow) - 1.0) / (growth - 1.0);
    if grown >= length {
        ((length * (growth - 1.0) / first + 1.0).ln() / growth.ln()).ceil()
    } else {
        k_grow + ((length - grown) / max).ceil()
    }
}

/// Cell widths of a region (sum = its length exactly, up to rounding).
pub(crate) fn cell_widths(region: &RegionSpec, length: f64) -> Vec<f64> {
    if let Some(n) = region.particles {
        return vec![length / n as f64; n as usize];
    }
    if let Some(s) = region.spacing_m {
        let n = (length / s).round().max(1.0) as usize;
        return vec![length / n as f64; n];
    }
    let g = region.grading.as_ref().expect("checked: one spacing rule is given");
    let mut widths = Vec::new();
    let mut sum = 0.0;
    let mut w = g.first_spacing_m;
    while sum < length * (1.0 - 1e-12) {
        // a last cell that would stick out by more than half its width is dropped
        if sum + 0.5 * w > length && !widths.is_empty() {
            break;
        }
        widths.push(w);
        sum += w;
        w = (w * g.growth).min(g.max_spacing_m);
    }
    let scale = length / sum;
    for w in &mut widths {
        *w *= scale;
    }
    if g.from == Side::Max {
        widths.reverse();
    }
    widths
}

/// Build the 1D particle set of `spec`; `region_material[i]` is the index in
/// `materials` of region i's material.
pub(super) fn build(
    ck: &Checker,
    spec: &CaseFile,
    materials: &[Material],
    region_material: &[usize],
    detonation_spec: Option<&DetonationSpec>,
    ambient_pa: f64,
) -> Result<(Setup<1>, Vec<Gauge>), InputError> {
    let spherical = spec.case.geometry == GeometryKind::Spherical;
    let mut velocity = Vec::with_capacity(spec.regions.len());
    for (i, r) in spec.regions.iter().enumerate() {
        super::velocity::refuse_in_one_dimension(ck, i, r.velocity.as_ref())?;
        let v = match &r.velocity_m_s {
            Some(v) => ck.point::<1>(&format!("region[{i}].velocity_m_s"), v)?[0],
            None => 0.0,
        };
        velocity.push(v);
    }
    // geometry of regions, spacing rules, particle count estimate
    let mut estimated = 0.0f64;
    // (count, field of its spacing rule) of the region with the most particles
    let mut largest = (0.0f64, String::new());
    for (i, r) in spec.regions.iter().enumerate() {
        let f = |k: &str| format!("region[{i}].{k}");
        for (key, v) in [("x_min_m", r.x_min_m), ("x_max_m", r.x_max_m)] {
            match v {
                Some(x) => ck.finite(&f(key), x)?,
                None => return Err(ck.err(&f(key), "is required in 1D (the region is [x_min_m, x_max_m])")),
            };
        }
        if r.shape.is_some() {
            return Err(ck.err(&f("shape"), "is for 2D and 3D regions; a 1D region is [x_min_m, x_max_m]"));
        }
        if r.lattice.is_some() {
            return Err(ck.err(&f("lattice"), "is for 2D and 3D regions; a 1D region is spaced by its spacing rule"));
        }
        if r.x_max() <= r.x_min() {
            return Err(ck.err(
                &f("x_max_m"),
                format!("must be greater than x_min_m ({} <= {}): the region is empty", r.x_max(), r.x_min()),
            ));
        }
        if spherical && r.x_min() < 0.0 {
            return Err(
                ck.err(&f("x_min_m"), format!("is a radius in spherical geometry and must be >= 0, got {}", r.x_min()))
            );
        }
        let rules = r.particles.is_some() as u8 + r.spacing_m.is_some() as u8 + r.grading.is_some() as u8;
        if rules != 1 {
            return Err(ck.err(
                &format!("region[{i}]"),
                "give exactly one of `particles`, `spacing_m` or a `[region.grading]` table",
            ));
        }
        let length = r.x_max() - r.x_min();
        if !length.is_finite() {
            return Err(
                ck.err(&format!("region[{i}]"), format!("its length x_max_m − x_min_m is not finite ({length})"))
            );
        }
        let n = if let Some(n) = r.particles {
            if n == 0 {
                return Err(ck.err(&f("particles"), "must be at least 1"));
            }
            n as f64
        } else if let Some(sp) = r.spacing_m {
            ck.positive(&f("spacing_m"), sp)?;
            (length / sp).round().max(1.0)
        } else {
            let g = r.grading.as_ref().unwrap();
            check_grading(ck, &format!("region[{i}]"), g)?;
            graded_count(g, length)
        };
        estimated += n;
        if n > largest.0 {
            let rule = if r.particles.is_some() {
                "particles"
            } else if r.spacing_m.is_some() {
                "spacing_m"
            } else {
                "grading.first_spacing_m"
            };
            largest = (n, f(rule));
        }
    }
    check_memory(ck, estimated, 1, &largest.1)?;
    // overlap
    let mut order: Vec<usize> = (0..spec.regions.len()).collect();
    order.sort_by(|&a, &b| spec.regions[a].x_min().total_cmp(&spec.regions[b].x_min()));
    for w in order.windows(2) {
        let (a, b) = (&spec.regions[w[0]], &spec.regions[w[1]]);
        if b.x_min() < a.x_max() - 1e-12 * (a.x_max() - a.x_min()) {
            return Err(ck.err(
                &format!("region[{}].x_min_m", w[1]),
                format!(
                    "region[{}] [{}, {}] m overlaps region[{}] [{}, {}] m",
                    w[1],
                    b.x_min(),
                    b.x_max(),
                    w[0],
                    a.x_min(),
                    a.x_max()
                ),
            ));
        }
    }
    if !spec.domain.allow_gaps {
        for w in order.windows(2) {
            let (a, b) = (&spec.regions[w[0]], &spec.regions[w[1]]);
            let gap = b.x_min() - a.x_max();
            if gap > 1e-12 * (b.x_max() - a.x_min()) {
                return Err(ck.err(
                    &format!("region[{}].x_min_m", w[1]),
                    format!(
                        "region[{}] starts at {} m, {gap:e} m after region[{}] ends at {} m: regions must touch \
                         (set domain.allow_gaps = true if a vacuum gap is meant)",
                        w[1],
                        b.x_min(),
                        w[0],
                        a.x_max()
                    ),
                ));
            }
        }
    }
    let extent = (
        spec.regions.iter().map(|r| r.x_min()).fold(f64::INFINITY, f64::min),
        spec.regions.iter().map(|r| r.x_max()).fold(f64::NEG_INFINITY, f64::max),
    );

    // --- particles
    let mut particles = Vec::with_capacity(estimated as usize);
    for (i, r) in spec.regions.iter().enumerate() {
        let m_idx = region_material[i];
        let mat = &materials[m_idx];
        let (density, specific_energy) = region_state(ck, i, r, mat, ambient_pa)?;
        let length = r.x_max() - r.x_min();
        let mut x0 = r.x_min();
        for w in cell_widths(r, length) {
            let x1 = x0 + w;
            let centre = 0.5 * (x0 + x1);
            // Spherical shells get the mass 4π r² ρ Δr of their mid-radius (the shell
            // the SPH particle stands for): with it the shell-kernel summation density of
            // a uniform set is within 0.1 % of ρ down to the centre, while the exact
            // volume (4π/3)(r₁³ − r₀³) makes the innermost particle 10 % too heavy. The
            // total differs from the exact mass by 1/(4 N²) relative.
            let mass = if spherical { density * 4.0 * std::f64::consts::PI * centre * centre * w } else { density * w };
            if !(mass.is_finite() && mass > 0.0 && centre.is_finite()) {
                return Err(ck.err(&format!("region[{i}]"), format!("a particle at x = {centre} m gets mass {mass}: not a positive finite number (region too large or density too small)")));
            }
            particles.push(InitialParticle {
                position: [centre],
                velocity: [velocity[i]],
                density,
                specific_energy,
                mass,
                material: m_idx as u16,
            });
            x0 = x1;
        }
    }
    particles.sort_by(|a, b| a.position[0].total_cmp(&b.position[0]));

    // --- boundaries and bounds
    let span = extent.1 - extent.0;
    let mut lo = if spherical { 0.0 } else { extent.0 - span };
    let mut hi = extent.1 + span;
    let mut boundaries = Vec::new();
    let mut seen = [false, false];
    // A wall (symmetry plane) or a pressure boundary closes the outer end: an ambient
    // pressure needs one.
    let mut outer_wall = false;
    let mut outer_pressure = None;
    let mut min_symmetry = false;
    for (i, b) in spec.boundaries.iter().enumerate() {
        let f = |k: &str| format!("boundary[{i}].{k}");
        if b.axis.is_some_and(|a| a != Axis::X) {
            return Err(ck.err(&f("axis"), "a 1D boundary is normal to x; give axis = \"x\" or leave it out"));
        }
        let side = b.side as usize;
        if seen[side] {
            return Err(ck.err(&f("side"), "two boundaries on the same side"));
        }
        seen[side] = true;
        let end = if b.side == Side::Min { extent.0 } else { extent.1 };
        let name = match b.kind {
            BoundaryKind::Pressure => Some("pressure"),
            BoundaryKind::NonReflecting => Some("non_reflecting"),
            _ => None,
        };
        if let Some(name) = name {
            if b.side != Side::Max {
                return Err(ck.err(
                    &f("side"),
                    format!("a \"{name}\" boundary is the outer end of the material: give side = \"max\""),
                ));
            }
            if let Some(p) = b.position_m {
                if p != end {
                    return Err(ck.err(
                        &f("position_m"),
                        format!(
                            "a \"{name}\" boundary acts on the material's outer end ({end} m) and has no position \
                             of its own; leave position_m out (got {p} m)"
                        ),
                    ));
                }
            }
        }
        let pos = ck.finite(&f("position_m"), b.position_m.unwrap_or(end))?;
        let inside = match b.side {
            Side::Min => pos > extent.0 + 1e-12 * span,
            Side::Max => pos < extent.1 - 1e-12 * span,
        };
        if inside {
            return Err(
                ck.err(&f("position_m"), format!("{pos} m is inside the particle set [{}, {}] m", extent.0, extent.1))
            );
        }
        match b.kind {
            BoundaryKind::Symmetry | BoundaryKind::Free if spherical && b.side == Side::Min => {
                return Err(ck.err(&f("side"), "in spherical geometry the centre r = 0 is a symmetry point handled by undex; give no boundary on side \"min\""));
            }
            BoundaryKind::Symmetry => {
                let normal = if b.side == Side::Min { [1.0] } else { [-1.0] };
                boundaries.push(Boundary::Symmetry(SymmetryPlane::new([pos], normal)));
                if b.side == Side::Min {
                    lo = pos;
                } else {
                    hi = pos;
                    outer_wall = true;
                }
            }
            BoundaryKind::Free => {}
            BoundaryKind::Pressure => outer_pressure = Some(OuterPressure::pressure(ambient_pa)),
            BoundaryKind::NonReflecting => {
                // Z = ρ∞ c∞ of the outermost particle's initial state (the far water).
                let last = particles.last().expect("a 1D case has particles");
                let mat = &materials[last.material as usize];
                let (_, c) = mat.eos.pressure_and_sound_speed(last.density, last.specific_energy);
                let z = last.density * c;
                if !(z.is_finite() && z > 0.0) {
                    return Err(ck.err(
                        &f("kind"),
                        format!(
                            "the absorbing condition needs the impedance ρ c of the outermost material \
                             (\"{}\"), which is {z} kg/(m² s) there: not a positive number",
                            mat.name
                        ),
                    ));
                }
                let condition = OuterPressure::non_reflecting(ambient_pa, z);
                outer_pressure = Some(if spherical { condition.spherical(c) } else { condition });
            }
        }
        if b.kind == BoundaryKind::Symmetry && b.side == Side::Min {
            min_symmetry = true;
        }
    }
    if outer_pressure.is_some() {
        outer_wall = true;
        if !spherical && !min_symmetry {
            return Err(ck.err(
                "boundary",
                "with a \"pressure\" or \"non_reflecting\" outer end the inner end must be a symmetry plane \
                 ([[boundary]] kind = \"symmetry\", side = \"min\"): the pressure outside is taken off every \
                 pressure of the sums, so a free inner end would also sit at p∞",
            ));
        }
        if spec.domain.allow_gaps {
            return Err(ck.err(
                "domain.allow_gaps",
                "a \"pressure\" or \"non_reflecting\" outer end takes p∞ off every pressure, so a vacuum gap \
                 would hold p∞: leave gaps out with it",
            ));
        }
    }
    if ambient_pa > 0.0 && !outer_wall {
        return Err(ck.err(
            "ambient",
            format!(
                "the outer end is free (p = 0), which would send a rarefaction into water at p∞ = {ambient_pa} Pa; \
                 close it with a wall far away ([[boundary]] kind = \"symmetry\", side = \"max\", in a coarse \
                 graded region) or hold it at p∞ (kind = \"pressure\" or \"non_reflecting\", side = \"max\"): \
                 docs/case-files.md, section [ambient]"
            ),
        ));
    }
    if spherical {
        // The centre: mirror particles at −r (see undex_core::geometry::spherical).
        boundaries.push(Boundary::Symmetry(SymmetryPlane::new([0.0], [1.0])));
    }
    if let Some(x) = spec.domain.x_min_m {
        lo = ck.finite("domain.x_min_m", x)?;
    }
    if let Some(x) = spec.domain.x_max_m {
        hi = ck.finite("domain.x_max_m", x)?;
    }
    if lo > extent.0 || hi < extent.1 {
        return Err(ck.err(
            "domain",
            format!("the domain [{lo}, {hi}] m does not contain the particles [{}, {}] m", extent.0, extent.1),
        ));
    }
    let bounds = Bounds { min: [lo], max: [hi] };
    for key in ["min_m", "max_m"] {
        if (key == "min_m" && spec.domain.min_m.is_some()) || (key == "max_m" && spec.domain.max_m.is_some()) {
            return Err(
                ck.err(&format!("domain.{key}"), "is for 2D and 3D cases; in 1D give domain.x_min_m and x_max_m")
            );
        }
    }

    // --- gauges
    let mut gauges = Vec::new();
    for (i, g) in spec.gauges.iter().enumerate() {
        let f = format!("gauge[{i}].position_m");
        let [x] = ck.point::<1>(&f, &g.position_m)?;
        if x < extent.0 || x > extent.1 {
            return Err(ck.err(&f, format!("{x} m is outside the material [{}, {}] m", extent.0, extent.1)));
        }
        if !spec.regions.iter().any(|r| (r.x_min()..=r.x_max()).contains(&x)) {
            return Err(ck.err(&f, format!("{x} m is in a gap between regions, outside the material")));
        }
        check_gauge_name(ck, i, &g.name, &gauges)?;
        let particle = match g.kind {
            GaugeKind::Fixed => None,
            // the particle initially nearest (ids are the indices of the sorted set)
            GaugeKind::Lagrangian => {
                let k = particles.partition_point(|p| p.position[0] < x);
                let nearest = [k.saturating_sub(1), k.min(particles.len() - 1)]
                    .into_iter()
                    .min_by(|&a, &b| {
                        (particles[a].position[0] - x).abs().total_cmp(&(particles[b].position[0] - x).abs())
                    })
                    .unwrap_or(0);
                Some(nearest as u32)
            }
        };
        gauges.push(Gauge { name: g.name.clone(), position: vec![x], particle });
    }

    // --- detonation
    let charges: Vec<(f64, f64)> = spec
        .regions
        .iter()
        .zip(region_material)
        .filter(|(_, &m)| materials[m].explosive.is_some())
        .map(|(r, _)| (r.x_min(), r.x_max()))
        .collect();
    let detonation = match detonation_spec {
        None => None,
        Some(d) => Some(detonation::<1>(
            ck,
            d,
            |[x]| charges.iter().any(|(lo, hi)| (*lo..=*hi).contains(x)),
            || charges.iter().map(|(lo, hi)| format!("[{lo}, {hi}] m")).collect::<Vec<_>>().join(", "),
        )?),
    };
    let extent = Bounds { min: [extent.0], max: [extent.1] };
    Ok((Setup { particles, detonation, boundaries, bounds, extent, outer_pressure }, gauges))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grading_tiles_the_region_and_grows() {
        let r = RegionSpec {
            name: None,
            material: "w".into(),
            x_min_m: Some(0.1),
            x_max_m: Some(10.1),
            shape: None,
            density_kg_m3: None,
            pressure_pa: None,
            specific_energy_j_kg: None,
            velocity_m_s: None,
            velocity: None,
            particles: None,
            spacing_m: None,
            grading: Some(GradingSpec { first_spacing_m: 1e-3, growth: 1.02, max_spacing_m: 0.05, from: Side::Min }),
            lattice: None,
        };
        let w = cell_widths(&r, 10.0);
        let sum: f64 = w.iter().sum();
        assert!((sum - 10.0).abs() < 1e-9);
        assert!(w.windows(2).all(|p| p[1] >= p[0] * (1.0 - 1e-12)));
        let est = graded_count(r.grading.as_ref().unwrap(), 10.0);
        assert!((est - w.len() as f64).abs() <= 2.0, "estimate {est} vs {}", w.len());
    }
}
