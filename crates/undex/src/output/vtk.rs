//! ParaView output: VTK XML PolyData particle snapshots (`.vtp`) and
//! ParaView collection files (`.pvd`) that bind snapshots into a time series.
//!
//! # Format
//!
//! * `.vtp`: `<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian"
//!   header_type="UInt64">` with one `Piece`. Particle positions go in `Points`
//!   (Float64, 3 components); a `Verts` cell array (one vertex cell per
//!   particle: connectivity `0..n-1`, offsets `1..=n`, both Int64) makes
//!   ParaView draw the particles as points without a Glyph filter; every
//!   [`PointData`] becomes a `PointData` `DataArray` (Float64 scalar,
//!   Float64 3-vector or Int32).
//! * Every `DataArray` is `format="binary"`: inline base64 of
//!   `[UInt64 little-endian byte count][raw little-endian values]`, encoded as
//!   one base64 stream (the layout VTK itself writes for uncompressed data).
//!   Values are therefore stored bit for bit, NaN and infinities included
//!   (the writer does not judge the physics; `scripts/check_vtk.py` flags
//!   non-finite values).
//! * `.pvd`: `<VTKFile type="Collection">` with one `<DataSet timestep=".."
//!   group="" part="0" file=".."/>` per entry; times are written in Rust's
//!   shortest round-trip notation, so they parse back to the same `f64`.
//!
//! Output is deterministic byte for byte: the same input gives the same bytes
//! on any platform (values are written little-endian explicitly).
//!
//! [`write_snapshot`] writes the per-particle fields of `fields.rs` through [`write_vtp`].
//!
//! The writers take any [`Write`]; opening files, buffering and atomic
//! renames are the caller's business. The `.vtp` writer already hands data to
//! `out` in large chunks, so wrapping a `File` in a `BufWriter` is optional.
//!
//! Input errors (array length mismatches, empty, duplicate or control-character
//! names, non-finite times, empty paths) are reported as
//! [`io::ErrorKind::InvalidInput`] *before* anything is written to `out`.

use super::fields::{Field, Particles, Value};
use std::fmt::Write as _;
use std::io::{self, Write};

/// One named per-particle array of a snapshot.
#[derive(Clone, Copy, Debug)]
pub struct PointData<'a> {
    /// Array name shown in ParaView (XML-escaped on output; must be non-empty,
    /// unique within a snapshot and free of control characters).
    pub name: &'a str,
    /// The values, one per particle.
    pub values: Values<'a>,
}

/// Per-particle values of a [`PointData`] array.
#[derive(Clone, Copy, Debug)]
pub enum Values<'a> {
    /// One `f64` per particle (written as Float64, 1 component).
    Scalar(&'a [f64]),
    /// One 3-vector per particle (written as Float64, 3 components).
    Vector3(&'a [[f64; 3]]),
    /// One `i32` per particle (written as Int32, 1 component).
    Int(&'a [i32]),
}

impl Values<'_> {
    /// Number of tuples (particles) in the array.
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        match self {
            Values::Scalar(v) => v.len(),
            Values::Vector3(v) => v.len(),
            Values::Int(v) => v.len(),
        }
    }
}

/// Dataset-wide values of a snapshot (VTK `FieldData`): its time \[s\] as `TimeValue`, the
/// name ParaView shows as the time of a dataset, and string arrays (e.g. the material names
/// that the per-particle `material` index refers to). The default writes none.
#[derive(Clone, Copy, Debug, Default)]
pub struct FieldData<'a> {
    pub time: Option<f64>,
    pub strings: &'a [(&'a str, &'a [&'a str])],
}

/// Write one particle snapshot as a VTK XML PolyData (`.vtp`) document.
///
/// `points[i]` is the position of particle `i`; every array in `data` must
/// hold exactly `points.len()` values. An empty point set gives a valid file
/// with zero points. On invalid input an error of kind
/// [`io::ErrorKind::InvalidInput`] is returned and nothing is written.
pub fn write_vtp<W: Write>(
    mut out: W,
    points: &[[f64; 3]],
    data: &[PointData<'_>],
    fields: &FieldData<'_>,
) -> io::Result<()> {
    let FieldData { time, strings } = *fields;
    let n = points.len();
    for &(name, values) in strings {
        check_name(name, "field data array name")?;
        if let Some(v) = values.iter().find(|v| v.contains('\0')) {
            return Err(invalid(format!("field data string {v:?} contains a NUL character")));
        }
    }
    if time.is_some_and(|t| !t.is_finite()) {
        return Err(invalid("the snapshot's time is not finite".to_string()));
    }
    for (i, pd) in data.iter().enumerate() {
        check_name(pd.name, "point data array name")?;
        if data[..i].iter().any(|other| other.name == pd.name) {
            return Err(invalid(format!("duplicate point data array name {:?}", pd.name)));
        }
        if pd.values.len() != n {
            return Err(invalid(format!(
                "point data array {:?} has {} values but there are {} points",
                pd.name,
                pd.values.len(),
                n
            )));
        }
    }

    let mut head = String::with_capacity(512);
    head.push_str("<?xml version=\"1.0\"?>\n");
    head.push_str("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
    head.push_str("  <PolyData>\n");
    if time.is_some() || !strings.is_empty() {
        head.push_str("    <FieldData>\n");
        if let Some(t) = time {
            let _ = writeln!(
                head,
                "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{t:e}</DataArray>"
            );
        }
        for &(name, values) in strings {
            // ASCII string arrays: the bytes of each string as numbers, each string ended by 0.
            let codes: Vec<String> =
                values.iter().flat_map(|v| v.bytes().map(|b| b.to_string()).chain(["0".to_string()])).collect();
            let _ = writeln!(
                head,
                "      <DataArray type=\"String\" Name=\"{}\" NumberOfTuples=\"{}\" format=\"ascii\">{}</DataArray>",
                escape_xml(name),
                values.len(),
                codes.join(" ")
            );
        }
        head.push_str("    </FieldData>\n");
    }
    let _ = writeln!(
        head,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    out.write_all(head.as_bytes())?;

    out.write_all(b"      <PointData>\n")?;
    for pd in data {
        let (ty, ncomp) = match pd.values {
            Values::Scalar(_) => ("Float64", 1),
            Values::Vector3(_) => ("Float64", 3),
            Values::Int(_) => ("Int32", 1),
        };
        let mut enc = open_array(&mut out, ty, &escape_xml(pd.name), ncomp, pd.values.len())?;
        match pd.values {
            Values::Scalar(v) => v.iter().for_each(|x| enc.push(&x.to_le_bytes())),
            Values::Vector3(v) => v.iter().flatten().for_each(|x| enc.push(&x.to_le_bytes())),
            Values::Int(v) => v.iter().for_each(|x| enc.push(&x.to_le_bytes())),
        }
        enc.finish()?;
        out.write_all(b"\n        </DataArray>\n")?;
    }
    out.write_all(b"      </PointData>\n")?;
    out.write_all(b"      <CellData>\n      </CellData>\n")?;

    out.write_all(b"      <Points>\n")?;
    let mut enc = open_array(&mut out, "Float64", "Points", 3, n)?;
    points.iter().flatten().for_each(|x| enc.push(&x.to_le_bytes()));
    enc.finish()?;
    out.write_all(b"\n        </DataArray>\n      </Points>\n")?;

    out.write_all(b"      <Verts>\n")?;
    let mut enc = open_array(&mut out, "Int64", "connectivity", 1, n)?;
    (0..n as u64).for_each(|i| enc.push(&i.to_le_bytes()));
    enc.finish()?;
    out.write_all(b"\n        </DataArray>\n")?;
    let mut enc = open_array(&mut out, "Int64", "offsets", 1, n)?;
    (1..=n as u64).for_each(|i| enc.push(&i.to_le_bytes()));
    enc.finish()?;
    out.write_all(b"\n        </DataArray>\n      </Verts>\n")?;

    out.write_all(b"    </Piece>\n  </PolyData>\n</VTKFile>\n")?;
    out.flush()
}

/// Write a particle snapshot of `particles`, listed in `order`: the position field of
/// `fields` as the points, every other field as a [`PointData`] array in the order of
/// `fields` (a vector as a 3-vector, zero-padded; ids and material indices as Int32), and
/// as field data the time `time` \[s\] and the `material_names` that the indices refer to.
pub fn write_snapshot<W: Write, const D: usize>(
    out: W,
    fields: &[Field<D>],
    particles: &Particles<'_, D>,
    order: &[usize],
    time: f64,
) -> io::Result<()> {
    let mut points = Vec::new();
    let mut columns = Vec::new();
    for f in fields {
        match f.value {
            Value::Position(_, get) => points = order.iter().map(|&i| padded(get(particles, i))).collect(),
            Value::Scalar(get) => {
                columns.push((f.name, Column::Scalar(order.iter().map(|&i| get(particles, i)).collect())))
            }
            Value::Vector(_, get) => {
                columns.push((f.name, Column::Vector3(order.iter().map(|&i| padded(get(particles, i))).collect())))
            }
            Value::Integer(get) => {
                columns.push((f.name, Column::Int(order.iter().map(|&i| get(particles, i) as i32).collect())))
            }
            Value::Material(get) => {
                columns.push((f.name, Column::Int(order.iter().map(|&i| get(particles, i) as i32).collect())))
            }
        }
    }
    let data: Vec<PointData<'_>> = columns.iter().map(|(name, c)| PointData { name, values: c.values() }).collect();
    let strings = [("material_names", particles.material_names)];
    write_vtp(out, &points, &data, &FieldData { time: Some(time), strings: &strings })
}

/// The values of one point-data array of a snapshot, owned.
enum Column {
    Scalar(Vec<f64>),
    Vector3(Vec<[f64; 3]>),
    Int(Vec<i32>),
}

impl Column {
    fn values(&self) -> Values<'_> {
        match self {
            Column::Scalar(v) => Values::Scalar(v),
            Column::Vector3(v) => Values::Vector3(v),
            Column::Int(v) => Values::Int(v),
        }
    }
}

/// A point or vector of a D-dimensional run in three components (VTK's).
fn padded<const D: usize>(x: [f64; D]) -> [f64; 3] {
    std::array::from_fn(|k| if k < D { x[k] } else { 0.0 })
}

/// Write a ParaView collection (`.pvd`) listing snapshots as a time series.
///
/// Each entry is `(time in seconds, path of a .vtp)`; the path is written as
/// given (XML-escaped) and ParaView resolves a relative path against the
/// directory of the `.pvd` file, so pass paths relative to it. Entries are
/// written in the order given. Non-finite times, empty paths and paths with
/// control characters give an [`io::ErrorKind::InvalidInput`] error before
/// anything is written.
pub fn write_pvd<W: Write>(mut out: W, entries: &[(f64, &str)]) -> io::Result<()> {
    for &(t, path) in entries {
        if !t.is_finite() {
            return Err(invalid(format!("time {t} of {path:?} is not finite")));
        }
        check_name(path, "snapshot path")?;
    }
    let mut s = String::with_capacity(160 + 80 * entries.len());
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    s.push_str("  <Collection>\n");
    for &(t, path) in entries {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>",
            fmt_f64(t),
            escape_xml(path)
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    out.write_all(s.as_bytes())?;
    out.flush()
}

/// Shortest round-trip text of a finite `f64`: plain decimal for moderate
/// magnitudes, `1.5e-9` style otherwise (both parse back to the same bits).
fn fmt_f64(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg)
}

fn check_name(name: &str, what: &str) -> io::Result<()> {
    if name.is_empty() {
        return Err(invalid(format!("{what} is empty")));
    }
    if name.chars().any(char::is_control) {
        return Err(invalid(format!("{what} {name:?} contains control characters")));
    }
    Ok(())
}

/// Escape text for use inside a double-quoted XML attribute.
fn escape_xml(s: &str) -> String {
    let mut r = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => r.push_str("&amp;"),
            '<' => r.push_str("&lt;"),
            '>' => r.push_str("&gt;"),
            '"' => r.push_str("&quot;"),
            '\'' => r.push_str("&apos;"),
            _ => r.push(c),
        }
    }
    r
}

/// Write a `<DataArray ...>` start tag and return a base64 encoder already
/// holding the UInt64 byte-count header of `ntuples * ncomp` values of `ty`.
fn open_array<'w, W: Write>(
    out: &'w mut W,
    ty: &str,
    escaped_name: &str,
    ncomp: usize,
    ntuples: usize,
) -> io::Result<B64<'w, W>> {
    let size = match ty {
        "Int32" => 4u64,
        _ => 8u64,
    };
    let nbytes = (ntuples as u64)
        .checked_mul(ncomp as u64)
        .and_then(|v| v.checked_mul(size))
        .ok_or_else(|| invalid(format!("array {escaped_name} is too large")))?;
    let comps = if ncomp == 1 { String::new() } else { format!(" NumberOfComponents=\"{ncomp}\"") };
    let tag = format!("        <DataArray type=\"{ty}\" Name=\"{escaped_name}\"{comps} format=\"binary\">\n          ");
    out.write_all(tag.as_bytes())?;
    let mut enc = B64::new(out);
    enc.push(&nbytes.to_le_bytes());
    Ok(enc)
}

const B64_ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
/// Raw bytes collected before encoding; a multiple of 3 so chunks join
/// without padding.
const RAW_CHUNK: usize = 3 * 16 * 1024;

/// Streaming standard base64 (RFC 4648, with padding) encoder that writes to
/// `out` in chunks of about 64 KiB. The first write error is kept and
/// reported by [`B64::finish`].
struct B64<'w, W: Write> {
    out: &'w mut W,
    raw: Vec<u8>,
    enc: Vec<u8>,
    err: Option<io::Error>,
}

impl<'w, W: Write> B64<'w, W> {
    fn new(out: &'w mut W) -> Self {
        B64 { out, raw: Vec::with_capacity(RAW_CHUNK + 8), enc: Vec::with_capacity(RAW_CHUNK / 3 * 4 + 4), err: None }
    }

    fn push(&mut self, bytes: &[u8]) {
        self.raw.extend_from_slice(bytes);
        if self.raw.len() >= RAW_CHUNK {
            self.flush_whole_groups();
        }
    }

    fn flush_whole_groups(&mut self) {
        let whole = self.raw.len() / 3 * 3;
        encode_into(&self.raw[..whole], &mut self.enc);
        self.raw.drain(..whole);
        self.write_enc();
    }

    fn write_enc(&mut self) {
        if self.err.is_none() {
            if let Err(e) = self.out.write_all(&self.enc) {
                self.err = Some(e);
            }
        }
        self.enc.clear();
    }

    fn finish(mut self) -> io::Result<()> {
        encode_into(&self.raw, &mut self.enc);
        self.raw.clear();
        self.write_enc();
        match self.err.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// The padded standard base64 encoding of `raw` (also used to embed images in SVG figures).
pub(crate) fn base64(raw: &[u8]) -> String {
    let mut enc = Vec::with_capacity(raw.len().div_ceil(3) * 4);
    encode_into(raw, &mut enc);
    String::from_utf8(enc).expect("base64 is ASCII")
}

/// Append the padded base64 encoding of `raw` to `enc`.
fn encode_into(raw: &[u8], enc: &mut Vec<u8>) {
    let a = B64_ALPHABET;
    let mut chunks = raw.chunks_exact(3);
    for c in &mut chunks {
        let v = (u32::from(c[0]) << 16) | (u32::from(c[1]) << 8) | u32::from(c[2]);
        enc.extend_from_slice(&[
            a[(v >> 18) as usize & 63],
            a[(v >> 12) as usize & 63],
            a[(v >> 6) as usize & 63],
            a[v as usize & 63],
        ]);
    }
    match *chunks.remainder() {
        [b0] => {
            let v = u32::from(b0) << 16;
            enc.extend_from_slice(&[a[(v >> 18) as usize & 63], a[(v >> 12) as usize & 63], b'=', b'=']);
        }
        [b0, b1] => {
            let v = (u32::from(b0) << 16) | (u32::from(b1) << 8);
            enc.extend_from_slice(&[
                a[(v >> 18) as usize & 63],
                a[(v >> 12) as usize & 63],
                a[(v >> 6) as usize & 63],
                b'=',
            ]);
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // ---- minimal readers for the files written above -----------------------

    fn b64_decode(s: &str) -> Vec<u8> {
        let val = |c: u8| -> u32 {
            match c {
                b'A'..=b'Z' => u32::from(c - b'A'),
                b'a'..=b'z' => u32::from(c - b'a') + 26,
                b'0'..=b'9' => u32::from(c - b'0') + 52,
                b'+' => 62,
                b'/' => 63,
                _ => panic!("bad base64 char {:?}", c as char),
            }
        };
        let s = s.trim().as_bytes();
        assert_eq!(s.len() % 4, 0, "base64 length not a multiple of 4");
        let mut out = Vec::new();
        for q in s.chunks(4) {
            let pad = q.iter().filter(|&&c| c == b'=').count();
            let mut v = 0u32;
            for &c in &q[..4 - pad] {
                v = (v << 6) | val(c);
            }
            v <<= 6 * pad as u32;
            let bytes = [(v >> 16) as u8, (v >> 8) as u8, v as u8];
            out.extend_from_slice(&bytes[..3 - pad]);
        }
        out
    }

    /// Attribute `key` of the start tag `tag` (no unescaping).
    fn attr<'a>(tag: &'a str, key: &str) -> Option<&'a str> {
        let pat = format!(" {key}=\"");
        let start = tag.find(&pat)? + pat.len();
        let len = tag[start..].find('"')?;
        Some(&tag[start..start + len])
    }

    struct Array {
        ty: String,
        name: String,
        ncomp: usize,
        bytes: Vec<u8>,
    }

    /// All DataArrays of a .vtp in document order, payload decoded and the
    /// UInt64 length header checked and stripped.
    fn arrays(doc: &str) -> Vec<Array> {
        let mut res = Vec::new();
        let mut rest = doc;
        while let Some(i) = rest.find("<DataArray ") {
            let tag_end = i + rest[i..].find('>').unwrap();
            let tag = &rest[i..tag_end];
            assert_eq!(attr(tag, "format"), Some("binary"));
            let body_end = tag_end + rest[tag_end..].find("</DataArray>").unwrap();
            let raw = b64_decode(&rest[tag_end + 1..body_end]);
            let header = u64::from_le_bytes(raw[..8].try_into().unwrap());
            assert_eq!(header as usize, raw.len() - 8, "byte count header");
            res.push(Array {
                ty: attr(tag, "type").unwrap().to_string(),
                name: attr(tag, "Name").unwrap().to_string(),
                ncomp: attr(tag, "NumberOfComponents").map_or(1, |c| c.parse().unwrap()),
                bytes: raw[8..].to_vec(),
            });
            rest = &rest[body_end..];
        }
        res
    }

    fn f64s(b: &[u8]) -> Vec<f64> {
        b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
    }
    fn i32s(b: &[u8]) -> Vec<i32> {
        b.chunks_exact(4).map(|c| i32::from_le_bytes(c.try_into().unwrap())).collect()
    }
    fn i64s(b: &[u8]) -> Vec<i64> {
        b.chunks_exact(8).map(|c| i64::from_le_bytes(c.try_into().unwrap())).collect()
    }

    fn vtp(points: &[[f64; 3]], data: &[PointData<'_>]) -> String {
        let mut buf = Vec::new();
        write_vtp(&mut buf, points, data, &FieldData::default()).unwrap();
        String::from_utf8(buf).unwrap()
    }

    // ---- tests --------------------------------------------------------------

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (raw, want) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            let mut enc = Vec::new();
            encode_into(raw.as_bytes(), &mut enc);
            assert_eq!(std::str::from_utf8(&enc).unwrap(), want);
            assert_eq!(b64_decode(want), raw.as_bytes());
        }
    }

    #[test]
    fn vtp_round_trips_values_exactly() {
        let points = [[0.0, -1.5, 2.25], [1e-300, f64::MAX, -0.0], [0.1, 0.2, 0.3]];
        let rho = [1000.0, 999.999_999_999, f64::MIN_POSITIVE];
        let vel = [[1.0, 2.0, 3.0], [-4.5, 5e-17, 6e22], [7.0, 8.0, std::f64::consts::PI]];
        let ids = [0, -7, i32::MAX];
        let doc = vtp(
            &points,
            &[
                PointData { name: "rho", values: Values::Scalar(&rho) },
                PointData { name: "velocity", values: Values::Vector3(&vel) },
                PointData { name: "material <id> & \"kind\"", values: Values::Int(&ids) },
            ],
        );
        assert!(doc.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"));
        assert!(doc.contains("<Piece NumberOfPoints=\"3\" NumberOfVerts=\"3\""));
        assert!(doc.ends_with("</VTKFile>\n"));

        let a = arrays(&doc);
        let names: Vec<&str> = a.iter().map(|x| x.name.as_str()).collect();
        assert_eq!(
            names,
            ["rho", "velocity", "material &lt;id&gt; &amp; &quot;kind&quot;", "Points", "connectivity", "offsets"]
        );
        assert_eq!((a[0].ty.as_str(), a[0].ncomp), ("Float64", 1));
        assert_eq!((a[1].ty.as_str(), a[1].ncomp), ("Float64", 3));
        assert_eq!((a[2].ty.as_str(), a[2].ncomp), ("Int32", 1));
        assert_eq!((a[3].ty.as_str(), a[3].ncomp), ("Float64", 3));
        assert_eq!((a[4].ty.as_str(), a[5].ty.as_str()), ("Int64", "Int64"));

        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&f64s(&a[0].bytes)), bits(&rho));
        assert_eq!(bits(&f64s(&a[1].bytes)), bits(vel.as_flattened()));
        assert_eq!(i32s(&a[2].bytes), ids);
        assert_eq!(bits(&f64s(&a[3].bytes)), bits(points.as_flattened()));
        assert_eq!(i64s(&a[4].bytes), [0, 1, 2]);
        assert_eq!(i64s(&a[5].bytes), [1, 2, 3]);
    }

    #[test]
    fn large_arrays_cross_encoder_chunks() {
        // Enough values to span several encoder chunks, with a length that is
        // not a multiple of 3 bytes once the 8-byte header is added.
        let n: usize = 20_001;
        let points: Vec<[f64; 3]> = (0..n).map(|i| [i as f64, (i as f64).sqrt(), -(i as f64) / 7.0]).collect();
        let ids: Vec<i32> = (0..n as i32).map(|i| i.wrapping_mul(2_654_435_761_u32 as i32)).collect();
        let doc = vtp(&points, &[PointData { name: "id", values: Values::Int(&ids) }]);
        let a = arrays(&doc);
        assert_eq!(i32s(&a[0].bytes), ids);
        let want: Vec<u64> = points.as_flattened().iter().map(|x| x.to_bits()).collect();
        let got: Vec<u64> = f64s(&a[1].bytes).iter().map(|x| x.to_bits()).collect();
        assert_eq!(got, want);
        assert_eq!(i64s(&a[3].bytes), (1..=n as i64).collect::<Vec<_>>());
    }

    #[test]
    fn non_finite_values_are_kept_bit_exact() {
        let nan = f64::from_bits(0x7ff8_0000_dead_beef);
        let doc = vtp(&[[nan, f64::INFINITY, f64::NEG_INFINITY]], &[]);
        let a = arrays(&doc);
        let got: Vec<u64> = f64s(&a[0].bytes).iter().map(|x| x.to_bits()).collect();
        assert_eq!(got, [nan.to_bits(), f64::INFINITY.to_bits(), f64::NEG_INFINITY.to_bits()]);
    }

    #[test]
    fn length_mismatch_is_invalid_input_and_writes_nothing() {
        let points = [[0.0; 3]; 3];
        for values in [Values::Scalar(&[1.0, 2.0]), Values::Vector3(&[[0.0; 3]; 4]), Values::Int(&[])] {
            let mut buf = Vec::new();
            let err = write_vtp(&mut buf, &points, &[PointData { name: "pressure", values }], &FieldData::default())
                .unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
            let msg = err.to_string();
            assert!(msg.contains("\"pressure\"") && msg.contains("3 points"), "{msg}");
            assert!(buf.is_empty());
        }
    }

    #[test]
    fn bad_names_are_invalid_input() {
        let p = [[0.0; 3]];
        let v = Values::Scalar(&[1.0]);
        for data in [
            vec![PointData { name: "", values: v }],
            vec![PointData { name: "a\nb", values: v }],
            vec![PointData { name: "rho", values: v }, PointData { name: "rho", values: v }],
        ] {
            let mut buf = Vec::new();
            let err = write_vtp(&mut buf, &p, &data, &FieldData::default()).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::InvalidInput, "{err}");
            assert!(buf.is_empty());
        }
    }

    #[test]
    fn output_is_deterministic() {
        let points = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let data = [
            PointData { name: "m", values: Values::Scalar(&[0.5, 0.25]) },
            PointData { name: "v", values: Values::Vector3(&[[1.0; 3], [2.0; 3]]) },
        ];
        assert_eq!(vtp(&points, &data), vtp(&points, &data));
        let entries = [(0.0, "a.vtp"), (1e-6, "b.vtp")];
        let (mut p1, mut p2) = (Vec::new(), Vec::new());
        write_pvd(&mut p1, &entries).unwrap();
        write_pvd(&mut p2, &entries).unwrap();
        assert_eq!(p1, p2);
    }

    #[test]
    fn empty_point_set_gives_valid_file() {
        let doc = vtp(
            &[],
            &[
                PointData { name: "rho", values: Values::Scalar(&[]) },
                PointData { name: "v", values: Values::Vector3(&[]) },
                PointData { name: "id", values: Values::Int(&[]) },
            ],
        );
        assert!(doc.contains("<Piece NumberOfPoints=\"0\" NumberOfVerts=\"0\""));
        let a = arrays(&doc);
        assert_eq!(a.len(), 6);
        assert!(a.iter().all(|x| x.bytes.is_empty()));
        // Balanced tags.
        for t in ["VTKFile", "PolyData", "Piece", "PointData", "Points", "Verts"] {
            assert_eq!(doc.matches(&format!("<{t}>")).count() + doc.matches(&format!("<{t} ")).count(), 1, "{t}");
            assert_eq!(doc.matches(&format!("</{t}>")).count(), 1, "{t}");
        }
    }

    #[test]
    fn pvd_lists_entries_with_round_trip_times() {
        let times = [0.0, 1e-7, 2.5e-6, 0.1, 1.0 / 3.0, 12345.678, 6.02e23, -1.5e-300];
        let names: Vec<String> = (0..times.len()).map(|i| format!("snap_{i:04}.vtp")).collect();
        let mut entries: Vec<(f64, &str)> = times.iter().zip(&names).map(|(&t, n)| (t, n.as_str())).collect();
        entries.push((2.0, "dir/a&b \"c\".vtp"));
        let mut buf = Vec::new();
        write_pvd(&mut buf, &entries).unwrap();
        let doc = String::from_utf8(buf).unwrap();
        assert!(doc.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\""));
        assert!(doc.contains("<Collection>") && doc.ends_with("</Collection>\n</VTKFile>\n"));
        let tags: Vec<&str> = doc.lines().filter(|l| l.trim_start().starts_with("<DataSet ")).collect();
        assert_eq!(tags.len(), entries.len());
        for (tag, (t, f)) in tags.iter().zip(&entries) {
            let ts = attr(tag, "timestep").unwrap();
            assert_eq!(ts.parse::<f64>().unwrap().to_bits(), t.to_bits(), "{ts}");
            assert_eq!(attr(tag, "group"), Some(""));
            assert_eq!(attr(tag, "part"), Some("0"));
            let want = f.replace('&', "&amp;").replace('"', "&quot;");
            assert_eq!(attr(tag, "file").unwrap(), want);
        }
        assert!(doc.contains("timestep=\"1e-7\"") && doc.contains("timestep=\"0.1\""));
    }

    #[test]
    fn pvd_rejects_bad_entries_and_accepts_empty() {
        for e in [(f64::NAN, "a.vtp"), (f64::INFINITY, "a.vtp"), (1.0, ""), (1.0, "a\tb.vtp")] {
            let mut buf = Vec::new();
            let err = write_pvd(&mut buf, &[(0.0, "ok.vtp"), e]).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
            assert!(buf.is_empty());
        }
        let mut buf = Vec::new();
        write_pvd(&mut buf, &[]).unwrap();
        let doc = String::from_utf8(buf).unwrap();
        assert!(doc.contains("<Collection>\n  </Collection>"));
    }

    #[test]
    fn field_data_carries_the_time_and_the_material_names() {
        let mut buf = Vec::new();
        let fields = FieldData { time: Some(2.5e-6), strings: &[("material_names", &["tnt", "wa"])] };
        write_vtp(&mut buf, &[[0.0; 3]], &[], &fields).unwrap();
        let doc = String::from_utf8(buf).unwrap();
        let field = &doc[doc.find("<FieldData>").unwrap()..doc.find("</FieldData>").unwrap()];
        assert!(field.contains("Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">2.5e-6<"));
        // "tnt" and "wa" as ASCII codes, each ended by 0.
        assert!(field.contains("Name=\"material_names\" NumberOfTuples=\"2\" format=\"ascii\">116 110 116 0 119 97 0<"));
        // Without field data there is no FieldData element.
        let plain = vtp(&[[0.0; 3]], &[]);
        assert!(!plain.contains("FieldData"));
        // A non-finite time and a NUL in a string are refused.
        for bad in
            [FieldData { time: Some(f64::NAN), strings: &[] }, FieldData { time: None, strings: &[("m", &["a\0b"])] }]
        {
            let err = write_vtp(Vec::new(), &[[0.0; 3]], &[], &bad).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        }
    }

    /// A snapshot from the field table: the position as the points, every other field
    /// as an array in the table's order (vectors padded, material and id as Int32), the
    /// particles in the order given.
    #[test]
    fn a_snapshot_writes_the_field_table_in_order() {
        use crate::case::schema::GeometryKind;
        use crate::output::fields::{mass, particle_fields, two_particles};
        let (positions, fields, state) = two_particles();
        let particles =
            Particles { positions: &positions, fields: &fields, state: &state, material_names: &["a", "b"] };
        let mut buf = Vec::new();
        write_snapshot(&mut buf, &particle_fields(mass(2, GeometryKind::Planar)), &particles, &[1, 0], 2e-6).unwrap();
        let doc = String::from_utf8(buf).unwrap();
        let (field_data, point_data) = doc.split_at(doc.find("</FieldData>").unwrap());
        assert!(field_data.contains(">2e-6<") && field_data.contains(">97 0 98 0<"), "{field_data}");
        let a = arrays(point_data);
        let names: Vec<&str> = a.iter().map(|x| x.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "density_kg_m3",
                "velocity_m_s",
                "pressure_pa",
                "specific_energy_j_kg",
                "smoothing_length_m",
                "sound_speed_m_s",
                "burn_fraction",
                "material",
                "id",
                "mass_kg_m",
                "Points",
                "connectivity",
                "offsets"
            ]
        );
        assert_eq!(f64s(&a[0].bytes), [1000.5, 1000.25]);
        assert_eq!((a[1].ncomp, f64s(&a[1].bytes)), (3, vec![1.0, 0.0, 0.0, 0.5, 0.0, 0.0]));
        assert_eq!((a[7].ty.as_str(), i32s(&a[7].bytes)), ("Int32", vec![0, 1]));
        assert_eq!((a[8].ty.as_str(), i32s(&a[8].bytes)), ("Int32", vec![3, 7]));
        assert_eq!(f64s(&a[10].bytes), [0.5, -0.5, 0.0, 0.25, -0.25, 0.0]);
    }

    #[test]
    fn write_errors_are_returned_not_panicked() {
        struct Fail;
        impl Write for Fail {
            fn write(&mut self, _: &[u8]) -> io::Result<usize> {
                Err(io::Error::other("disk full"))
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let err = write_vtp(Fail, &[[0.0; 3]], &[], &FieldData::default()).unwrap_err();
        assert_eq!(err.to_string(), "disk full");
        let err = write_pvd(Fail, &[(0.0, "a.vtp")]).unwrap_err();
        assert_eq!(err.to_string(), "disk full");
    }

    /// Writes sample output for `scripts/check_vtk.py` when
    /// `UNDEX_VTK_SAMPLE_DIR` is set; does nothing otherwise.
    #[test]
    fn write_samples_when_asked() {
        let Some(dir) = std::env::var_os("UNDEX_VTK_SAMPLE_DIR") else {
            return;
        };
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(dir.join("run")).unwrap();
        let mut entries = Vec::new();
        let names: Vec<String> = (0..3).map(|k| format!("particles_{k:04}.vtp")).collect();
        for (k, name) in names.iter().enumerate() {
            let t = k as f64 * 2.5e-6;
            let n = 1000 + 10 * k;
            let pts: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let (x, y) = ((i % 10) as f64 * 0.01, (i / 10 % 10) as f64 * 0.01);
                    [x, y, (i / 100) as f64 * 0.01 + t]
                })
                .collect();
            let rho: Vec<f64> = (0..n).map(|i| 1000.0 + i as f64 * 1e-3).collect();
            let vel: Vec<[f64; 3]> = pts.iter().map(|p| [p[1], -p[0], t * 1e3]).collect();
            let mat: Vec<i32> = (0..n).map(|i| (i % 2) as i32).collect();
            let data = [
                PointData { name: "density", values: Values::Scalar(&rho) },
                PointData { name: "velocity", values: Values::Vector3(&vel) },
                PointData { name: "material", values: Values::Int(&mat) },
            ];
            let fields = FieldData { time: Some(t), strings: &[("material_names", &["tnt", "water <&\"'>"])] };
            write_vtp(std::fs::File::create(dir.join("run").join(name)).unwrap(), &pts, &data, &fields).unwrap();
            entries.push((t, name.as_str()));
        }
        write_pvd(std::fs::File::create(dir.join("run").join("particles.pvd")).unwrap(), &entries).unwrap();
        // Empty snapshot and an escaped array name.
        let nm = "p <Pa> & \"q\"";
        write_vtp(
            std::fs::File::create(dir.join("empty.vtp")).unwrap(),
            &[],
            &[PointData { name: nm, values: Values::Scalar(&[]) }],
            &FieldData::default(),
        )
        .unwrap();
        // A snapshot with a NaN, which the checker must reject.
        write_vtp(
            std::fs::File::create(dir.join("nan.vtp")).unwrap(),
            &[[0.0; 3], [1.0; 3]],
            &[PointData { name: "pressure", values: Values::Scalar(&[1.0, f64::NAN]) }],
            &FieldData::default(),
        )
        .unwrap();
    }
}
