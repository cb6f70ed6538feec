//! Reading back the `.vtu` files that [`super::vtu`] writes — appended raw
//! data, zlib-compressed, `UInt64` headers, little endian — to redraw
//! figures from a run folder and to test the writer. This is not a general
//! VTK reader: other encodings are reported as a parse error.

use std::io::Read;
use std::path::Path;

use flate2::read::ZlibDecoder;
use mpm_constitutive::Sym3;
use mpm_mesh::Vec2;

use super::{OutputError, ParticleFrame};

/// Values of one `DataArray`, in the file's element type.
#[derive(Clone, Debug, PartialEq)]
pub enum VtuValues {
    Float64(Vec<f64>),
    Int64(Vec<i64>),
    UInt32(Vec<u32>),
    UInt8(Vec<u8>),
}

impl VtuValues {
    pub fn len(&self) -> usize {
        match self {
            VtuValues::Float64(v) => v.len(),
            VtuValues::Int64(v) => v.len(),
            VtuValues::UInt32(v) => v.len(),
            VtuValues::UInt8(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values converted to `f64` (exact for every type written here
    /// except `Int64` beyond 2⁵³).
    pub fn to_f64(&self) -> Vec<f64> {
        match self {
            VtuValues::Float64(v) => v.clone(),
            VtuValues::Int64(v) => v.iter().map(|&x| x as f64).collect(),
            VtuValues::UInt32(v) => v.iter().map(|&x| f64::from(x)).collect(),
            VtuValues::UInt8(v) => v.iter().map(|&x| f64::from(x)).collect(),
        }
    }
}

/// One `DataArray` and the element it sits in (`PointData`, `CellData`,
/// `Points` or `Cells`).
#[derive(Clone, Debug)]
pub struct VtuArray {
    pub section: String,
    pub name: String,
    pub components: usize,
    pub values: VtuValues,
}

/// The contents of a single-piece `.vtu` file.
#[derive(Clone, Debug)]
pub struct VtuData {
    pub number_of_points: usize,
    pub number_of_cells: usize,
    pub arrays: Vec<VtuArray>,
}

impl VtuData {
    /// The first array called `name` in `section`.
    pub fn array(&self, section: &str, name: &str) -> Option<&VtuArray> {
        self.arrays
            .iter()
            .find(|a| a.section == section && a.name == name)
    }
}

/// A particle frame read back from a file [`super::write_particles_vtu`]
/// wrote.
#[derive(Clone, Debug, Default)]
pub struct OwnedParticleFrame {
    pub positions: Vec<Vec2>,
    pub velocities: Vec<Vec2>,
    pub stress: Vec<Sym3>,
    pub material_id: Vec<u32>,
    pub layer_id: Vec<u32>,
    /// `id`, `mass` and `volume` are empty when read from a file written
    /// before they were saved (ParaView pictures need none of them).
    pub id: Vec<u32>,
    pub mass: Vec<f64>,
    pub volume: Vec<f64>,
}

impl OwnedParticleFrame {
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The frame borrowed, as [`super::write_particles_vtu`] takes it.
    pub fn frame(&self) -> ParticleFrame<'_> {
        ParticleFrame {
            positions: &self.positions,
            velocities: &self.velocities,
            stress: &self.stress,
            material_id: &self.material_id,
            layer_id: &self.layer_id,
            id: &self.id,
            mass: &self.mass,
            volume: &self.volume,
        }
    }
}

/// Value of attribute `key` in the text of one XML start tag.
fn attr<'t>(tag: &'t str, key: &str) -> Option<&'t str> {
    let pat = format!(" {key}=\"");
    let start = tag.find(&pat)? + pat.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

fn le_u64(bytes: &[u8], at: usize) -> Option<u64> {
    let b = bytes.get(at..at + 8)?;
    Some(u64::from_le_bytes(b.try_into().ok()?))
}

/// Decompress the array whose header starts at `data[0]`.
fn decompress(data: &[u8]) -> Result<Vec<u8>, String> {
    let short = || "appended data end inside an array".to_string();
    let nblocks = le_u64(data, 0).ok_or_else(short)? as usize;
    let block = le_u64(data, 8).ok_or_else(short)? as usize;
    let partial = le_u64(data, 16).ok_or_else(short)? as usize;
    let mut at = 24 + 8 * nblocks;
    let mut out = Vec::new();
    for i in 0..nblocks {
        let csize = le_u64(data, 24 + 8 * i).ok_or_else(short)? as usize;
        let chunk = data.get(at..at + csize).ok_or_else(short)?;
        let before = out.len();
        ZlibDecoder::new(chunk)
            .read_to_end(&mut out)
            .map_err(|e| format!("zlib block {i}: {e}"))?;
        let expect = if i + 1 == nblocks && partial != 0 {
            partial
        } else {
            block
        };
        if out.len() - before != expect {
            return Err(format!(
                "zlib block {i} holds {} bytes, header says {expect}",
                out.len() - before
            ));
        }
        at += csize;
    }
    Ok(out)
}

fn values(ty: &str, raw: &[u8]) -> Result<VtuValues, String> {
    fn words<const N: usize, T>(raw: &[u8], f: fn([u8; N]) -> T) -> Result<Vec<T>, String> {
        let chunks = raw.chunks_exact(N);
        if !chunks.remainder().is_empty() {
            return Err(format!(
                "{} bytes is not a whole number of {N}-byte values",
                raw.len()
            ));
        }
        Ok(chunks
            .map(|c| f(c.try_into().expect("chunk of N bytes")))
            .collect())
    }
    Ok(match ty {
        "Float64" => VtuValues::Float64(words(raw, f64::from_le_bytes)?),
        "Int64" => VtuValues::Int64(words(raw, i64::from_le_bytes)?),
        "UInt32" => VtuValues::UInt32(words(raw, u32::from_le_bytes)?),
        "UInt8" => VtuValues::UInt8(raw.to_vec()),
        other => return Err(format!("unsupported DataArray type {other:?}")),
    })
}

/// Read every `DataArray` of a `.vtu` file written by this module.
pub fn read_vtu(path: &Path) -> Result<VtuData, OutputError> {
    let bytes = std::fs::read(path).map_err(|e| OutputError::read(path, e))?;
    let bad = |message: String| OutputError::parse(path, 0, message);

    const APPENDED: &[u8] = b"<AppendedData encoding=\"raw\">";
    let app = bytes
        .windows(APPENDED.len())
        .position(|w| w == APPENDED)
        .ok_or_else(|| bad("no <AppendedData encoding=\"raw\"> block".into()))?;
    let underscore = bytes[app..]
        .iter()
        .position(|&b| b == b'_')
        .ok_or_else(|| bad("AppendedData has no '_' marker".into()))?;
    let data = &bytes[app + underscore + 1..];
    let xml = std::str::from_utf8(&bytes[..app]).map_err(|e| bad(format!("XML header: {e}")))?;

    let vtk_tag = xml
        .find("<VTKFile")
        .map(|i| &xml[i..i + xml[i..].find('>').unwrap_or(0)])
        .ok_or_else(|| bad("no <VTKFile> element".into()))?;
    for (key, want) in [
        ("type", "UnstructuredGrid"),
        ("byte_order", "LittleEndian"),
        ("header_type", "UInt64"),
        ("compressor", "vtkZLibDataCompressor"),
    ] {
        if attr(vtk_tag, key) != Some(want) {
            return Err(bad(format!(
                "VTKFile {key} is {:?}, expected {want:?}",
                attr(vtk_tag, key)
            )));
        }
    }

    let mut number_of_points = None;
    let mut number_of_cells = None;
    let mut section = String::new();
    let mut arrays = Vec::new();
    for piece in xml.split('<').skip(1) {
        let tag = &piece[..piece.find('>').unwrap_or(piece.len())];
        let elem = tag.split_whitespace().next().unwrap_or("");
        match elem {
            "Piece" => {
                if number_of_points.is_some() {
                    return Err(bad("more than one Piece".into()));
                }
                let num = |key| {
                    attr(tag, key)
                        .and_then(|s| s.parse::<usize>().ok())
                        .ok_or_else(|| bad(format!("Piece lacks a numeric {key}")))
                };
                number_of_points = Some(num("NumberOfPoints")?);
                number_of_cells = Some(num("NumberOfCells")?);
            }
            "PointData" | "CellData" | "Points" | "Cells" => section = elem.to_string(),
            "DataArray" => {
                let name = attr(tag, "Name").unwrap_or("").to_string();
                let ctx = |m: String| bad(format!("DataArray {name:?}: {m}"));
                if attr(tag, "format") != Some("appended") {
                    return Err(ctx("format is not \"appended\"".into()));
                }
                let offset: usize = attr(tag, "offset")
                    .and_then(|s| s.parse().ok())
                    .ok_or_else(|| ctx("no numeric offset".into()))?;
                let components = match attr(tag, "NumberOfComponents") {
                    None => 1,
                    Some(s) => s
                        .parse()
                        .map_err(|_| ctx(format!("NumberOfComponents {s:?}")))?,
                };
                let ty = attr(tag, "type").ok_or_else(|| ctx("no type".into()))?;
                let block = data
                    .get(offset..)
                    .ok_or_else(|| ctx("offset beyond the data".into()))?;
                let raw = decompress(block).map_err(ctx)?;
                let values = values(ty, &raw).map_err(ctx)?;
                arrays.push(VtuArray {
                    section: section.clone(),
                    name,
                    components,
                    values,
                });
            }
            _ => {}
        }
    }
    Ok(VtuData {
        number_of_points: number_of_points.ok_or_else(|| bad("no Piece".into()))?,
        number_of_cells: number_of_cells.unwrap_or(0),
        arrays,
    })
}

/// Read a particle frame back from a file [`super::write_particles_vtu`]
/// wrote (positions, velocity, stress, ids, mass and volume; `p` and `q`
/// follow from the stress). A file written before `id`, `mass` and
/// `volume` were saved reads with those empty.
pub fn read_particles_vtu(path: &Path) -> Result<OwnedParticleFrame, OutputError> {
    let data = read_vtu(path)?;
    let n = data.number_of_points;
    let get = |section: &str, name: &str, comps: usize| -> Result<&VtuValues, OutputError> {
        let a = data
            .array(section, name)
            .ok_or_else(|| OutputError::parse(path, 0, format!("no {section} array {name:?}")))?;
        if a.components != comps || a.values.len() != n * comps {
            return Err(OutputError::parse(
                path,
                0,
                format!(
                    "{name:?} has {} values in {} components, expected {n} × {comps}",
                    a.values.len(),
                    a.components
                ),
            ));
        }
        Ok(&a.values)
    };
    let vec2s = |v: &VtuValues| -> Vec<Vec2> {
        v.to_f64()
            .chunks_exact(3)
            .map(|c| Vec2::new(c[0], c[1]))
            .collect()
    };
    let optional = |name: &str| -> Result<Vec<f64>, OutputError> {
        match data.array("PointData", name) {
            Some(_) => Ok(get("PointData", name, 1)?.to_f64()),
            None => Ok(Vec::new()),
        }
    };
    let ids = |v: &VtuValues| -> Vec<u32> {
        match v {
            VtuValues::UInt32(x) => x.clone(),
            other => other.to_f64().iter().map(|&x| x as u32).collect(),
        }
    };
    Ok(OwnedParticleFrame {
        positions: vec2s(get("Points", "Points", 3)?),
        velocities: vec2s(get("PointData", "velocity", 3)?),
        stress: get("PointData", "stress", 9)?
            .to_f64()
            .chunks_exact(9)
            .map(|t| Sym3::new(t[0], t[4], t[8], t[1]))
            .collect(),
        material_id: ids(get("PointData", "material_id", 1)?),
        layer_id: ids(get("PointData", "layer_id", 1)?),
        id: match data.array("PointData", "id") {
            Some(_) => ids(get("PointData", "id", 1)?),
            None => Vec::new(),
        },
        mass: optional("mass")?,
        volume: optional("volume")?,
    })
}

/// The triangles of a mesh file [`super::write_mesh_vtu`] wrote, as the
/// `(x, y)` of their corners; a grid's quads come cut in two (a fan from
/// their first corner), so that a reader sees the same cover either way.
pub fn read_mesh_vtu(path: &Path) -> Result<Vec<[(f64, f64); 3]>, OutputError> {
    let data = read_vtu(path)?;
    let bad = |m: &str| OutputError::parse(path, 0, m);
    let points: Vec<(f64, f64)> = data
        .array("Points", "Points")
        .ok_or_else(|| bad("no Points"))?
        .values
        .to_f64()
        .chunks_exact(3)
        .map(|c| (c[0], c[1]))
        .collect();
    let conn = data
        .array("Cells", "connectivity")
        .ok_or_else(|| bad("no Cells connectivity"))?
        .values
        .to_f64();
    let offsets = data
        .array("Cells", "offsets")
        .ok_or_else(|| bad("no Cells offsets"))?
        .values
        .to_f64();
    let corner = |v: f64| {
        points
            .get(v as usize)
            .copied()
            .ok_or_else(|| bad("a cell names a point that does not exist"))
    };
    let mut out = Vec::with_capacity(offsets.len());
    let mut start = 0usize;
    for &end in &offsets {
        let cell = conn
            .get(start..end as usize)
            .filter(|c| c.len() >= 3)
            .ok_or_else(|| bad("a cell's offsets do not fit its connectivity"))?;
        for k in 1..cell.len() - 1 {
            out.push([corner(cell[0])?, corner(cell[k])?, corner(cell[k + 1])?]);
        }
        start = end as usize;
    }
    Ok(out)
}
