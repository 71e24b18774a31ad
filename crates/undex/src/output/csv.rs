//! CSV files: profiles along the particle set and gauge histories. SI units, given in
//! every column name. Numbers are written in Rust's shortest round-trip notation, so a
//! value read back is bit-identical to the one computed.

use super::fields::{Field, Particles, Value};
use std::io::{self, Write};

/// Write a profile at time `time` \[s\]: a column per field of `fields` (one per axis
/// for a vector in 2D/3D, see `fields::Field::columns`), then `time_s`, the same on every
/// row; a row per particle of `particles`, in `order` (1D callers pass them sorted by
/// position).
pub fn write_profile<const D: usize>(
    w: &mut dyn Write,
    time: f64,
    fields: &[Field<D>],
    particles: &Particles<'_, D>,
    order: &[usize],
) -> io::Result<()> {
    for f in fields {
        for c in f.columns() {
            write!(w, "{c},")?;
        }
    }
    writeln!(w, "time_s")?;
    for &i in order {
        for f in fields {
            match f.value {
                Value::Position(_, get) | Value::Vector(_, get) => {
                    for x in get(particles, i) {
                        write!(w, "{x:e},")?;
                    }
                }
                Value::Scalar(get) => write!(w, "{:e},", get(particles, i))?,
                Value::Integer(get) => write!(w, "{},", get(particles, i))?,
                Value::Material(get) => write!(w, "{},", particles.material_names[get(particles, i) as usize])?,
            }
        }
        writeln!(w, "{time:e}")?;
    }
    Ok(())
}

/// Write gauge histories: `time_s` then one `<name>_pa` column per gauge, keeping rows
/// at least `interval` apart (0 keeps every sample). The last sample and the sample of
/// each gauge's peak are always kept, so the column maxima are the peaks summary.json
/// reports (its maxima over every step).
pub fn write_gauges(
    w: &mut dyn Write,
    names: &[String],
    time: &[f64],
    pressure: &[Vec<f64>],
    interval: f64,
) -> io::Result<()> {
    write!(w, "time_s")?;
    for n in names {
        // names are checked to need no CSV quoting (case::build)
        write!(w, ",{n}_pa")?;
    }
    writeln!(w)?;
    // the first sample of each gauge's largest value
    let peaks: Vec<usize> = pressure
        .iter()
        .filter_map(|p| {
            (0..p.len()).fold(None, |best: Option<usize>, k| match best {
                Some(b) if p[k].is_nan() || p[k] <= p[b] => Some(b),
                _ if p[k].is_nan() => best,
                _ => Some(k),
            })
        })
        .collect();
    let mut next = f64::NEG_INFINITY;
    for (k, &t) in time.iter().enumerate() {
        let peak = peaks.contains(&k);
        if t < next && k + 1 != time.len() && !peak {
            continue;
        }
        if t >= next {
            next = t + interval;
        }
        write!(w, "{t:e}")?;
        for p in pressure {
            write!(w, ",{:e}", p[k])?;
        }
        writeln!(w)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::schema::GeometryKind;
    use crate::output::fields::{mass, particle_fields, two_particles};

    /// The exact bytes of a 2D profile: a column per axis for the vectors, the material
    /// by name, the id in decimal, the rows in the order given.
    #[test]
    fn a_profile_writes_the_field_table_in_order() {
        let (positions, fields, state) = two_particles();
        let particles =
            Particles { positions: &positions, fields: &fields, state: &state, material_names: &["a", "b"] };
        let mut out = Vec::new();
        let table = particle_fields(mass(2, GeometryKind::Planar));
        write_profile(&mut out, 2e-6, &table, &particles, &[1, 0]).unwrap();
        let expected = "x_m,y_m,density_kg_m3,velocity_x_m_s,velocity_y_m_s,pressure_pa,specific_energy_j_kg,\
                        smoothing_length_m,sound_speed_m_s,burn_fraction,material,id,mass_kg_m,time_s\n\
                        5e-1,-5e-1,1.0005e3,1e0,0e0,1e5,1e0,1e-1,1.5e3,1e0,a,3,5e-1,2e-6\n\
                        2.5e-1,-2.5e-1,1.00025e3,5e-1,0e0,1e5,1e0,1e-1,1.5e3,1e0,b,7,5e-1,2e-6\n";
        assert_eq!(String::from_utf8(out).unwrap(), expected);
    }

    #[test]
    fn numbers_round_trip_exactly() {
        let mut out = Vec::new();
        let v = 0.1 + 0.2;
        write_gauges(&mut out, &["g".into()], &[0.0, 1e-7], &[vec![v, -3.5e9]], 0.0).unwrap();
        let text = String::from_utf8(out).unwrap();
        let line = text.lines().nth(1).unwrap();
        let parsed: f64 = line.split(',').nth(1).unwrap().parse().unwrap();
        assert_eq!(parsed.to_bits(), v.to_bits());
        assert!(text.starts_with("time_s,g_pa\n"));
    }

    #[test]
    fn gauge_rows_are_decimated_but_keep_the_last() {
        let mut out = Vec::new();
        let t: Vec<f64> = (0..10).map(|k| k as f64).collect();
        write_gauges(&mut out, &["a".into()], &t, std::slice::from_ref(&t), 4.0).unwrap();
        let rows: Vec<&str> = std::str::from_utf8(&out).unwrap().lines().skip(1).collect();
        let times: Vec<f64> = rows.iter().map(|r| r.split(',').next().unwrap().parse().unwrap()).collect();
        assert_eq!(times, vec![0.0, 4.0, 8.0, 9.0]);
    }

    /// The sample of a gauge's peak is kept between decimated rows, so the CSV's maximum
    /// is the peak over every sample.
    #[test]
    fn gauge_rows_keep_each_peak() {
        let mut out = Vec::new();
        let t: Vec<f64> = (0..10).map(|k| k as f64).collect();
        let a: Vec<f64> = t.iter().map(|&x| if x == 5.0 { 9.0 } else { 0.0 }).collect();
        let b: Vec<f64> = t.iter().map(|&x| if x == 2.0 { 7.0 } else { f64::NAN }).collect();
        write_gauges(&mut out, &["a".into(), "b".into()], &t, &[a, b], 4.0).unwrap();
        let rows: Vec<&str> = std::str::from_utf8(&out).unwrap().lines().skip(1).collect();
        let times: Vec<f64> = rows.iter().map(|r| r.split(',').next().unwrap().parse().unwrap()).collect();
        assert_eq!(times, vec![0.0, 2.0, 4.0, 5.0, 8.0, 9.0]);
    }
}
