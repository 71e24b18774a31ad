//! Reading profile CSV files back (the analysis works on the written outputs, like a
//! user's script would, so it also checks that they are complete).

use std::path::Path;

/// One profile: columns by name.
#[derive(Clone, Debug, Default)]
pub struct Profile {
    pub time: f64,
    pub x: Vec<f64>,
    pub density: Vec<f64>,
    pub velocity: Vec<f64>,
    pub pressure: Vec<f64>,
    pub specific_energy: Vec<f64>,
    pub smoothing_length: Vec<f64>,
    pub burn_fraction: Vec<f64>,
    pub material: Vec<String>,
}

/// Read a profile CSV written by `output::csv::write_profile`.
pub fn read_profile(path: &Path, time: f64) -> Result<Profile, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or_else(|| format!("{}: empty file", path.display()))?.split(',').collect();
    let col = |name: &str| {
        header.iter().position(|h| *h == name).ok_or_else(|| format!("{}: no column {name}", path.display()))
    };
    let (ix, ir, iv, ip, iu, ih, ib, im) = (
        col("x_m")?,
        col("density_kg_m3")?,
        col("velocity_m_s")?,
        col("pressure_pa")?,
        col("specific_energy_j_kg")?,
        col("smoothing_length_m")?,
        col("burn_fraction")?,
        col("material")?,
    );
    let mut p = Profile { time, ..Default::default() };
    for (k, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| -> Result<f64, String> {
            f.get(i)
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| format!("{}: bad number on line {}", path.display(), k + 2))
        };
        p.x.push(num(ix)?);
        p.density.push(num(ir)?);
        p.velocity.push(num(iv)?);
        p.pressure.push(num(ip)?);
        p.specific_energy.push(num(iu)?);
        p.smoothing_length.push(num(ih)?);
        p.burn_fraction.push(num(ib)?);
        p.material.push(f.get(im).unwrap_or(&"").to_string());
    }
    Ok(p)
}
