//! VTK XML UnstructuredGrid (`.vtu`) writers for particle frames and the
//! mesh, readable by ParaView and VTK ≥ 6.
//!
//! # Encoding
//!
//! The heavy data sit in one `<AppendedData encoding="raw">` block after the
//! XML header, each array zlib-compressed (`compressor=
//! "vtkZLibDataCompressor"`, `header_type="UInt64"`, little endian), as
//! VTK's own writer does by default. Raw (not base64) saves a third, zlib
//! saves more: the 9-component stress tensor carries five zeros or copies,
//! and connectivity/offsets/types are regular. Floats are `Float64` so that
//! a frame can be post-processed without loss.
//!
//! Layout of one compressed array in the appended block (VTK file-format
//! spec, "Compressed data"), all words `UInt64`:
//!
//! ```text
//! [#blocks][#u-size][#p-size][#c-size-1]...[#c-size-#blocks][zlib block 1]...
//! ```
//!
//! `#u-size` is the uncompressed block size, `#p-size` the uncompressed
//! size of the last block if it is partial (0 if it is full), `#c-size-i`
//! the compressed size of block i. A `DataArray`'s `offset` is the position
//! of its header counted from the byte after the `_` that opens the block.

use std::io::{self, Write};
use std::path::Path;

use flate2::write::ZlibEncoder;
use mpm_constitutive::Sym3;
use mpm_mesh::Vec2;

use super::atomic::write_atomic;
use super::OutputError;

/// Uncompressed size of one zlib block (VTK's default).
pub(crate) const BLOCK_SIZE: usize = 1 << 15;

/// VTK cell type ids (`vtkCellType.h`).
pub const VTK_VERTEX: u8 = 1;
pub const VTK_TRIANGLE: u8 = 5;
/// VTK's cell type of a four-node quadrilateral.
pub const VTK_QUAD: u8 = 9;

/// One output frame of the particles, borrowed from the particle storage
/// (structure of arrays: all slices have one entry per particle).
#[derive(Clone, Copy, Debug)]
pub struct ParticleFrame<'a> {
    pub positions: &'a [Vec2],
    pub velocities: &'a [Vec2],
    /// Cauchy stress, tension positive; `zz` is the out-of-plane component.
    pub stress: &'a [Sym3],
    pub material_id: &'a [u32],
    /// Initial layer of each particle (flow-pattern colouring).
    pub layer_id: &'a [u32],
    /// The particle's id, stable over the run.
    pub id: &'a [u32],
    /// Mass and volume (per metre of depth in plane strain, of the whole
    /// ring in axisymmetry): with the rest, what a quasi-static solve of
    /// the saved state needs (`mpm init --from`).
    pub mass: &'a [f64],
    pub volume: &'a [f64],
}

impl ParticleFrame<'_> {
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    #[track_caller]
    fn assert_consistent(&self) {
        let n = self.positions.len();
        for (name, len) in [
            ("velocities", self.velocities.len()),
            ("stress", self.stress.len()),
            ("material_id", self.material_id.len()),
            ("layer_id", self.layer_id.len()),
            ("id", self.id.len()),
            ("mass", self.mass.len()),
            ("volume", self.volume.len()),
        ] {
            assert_eq!(
                len, n,
                "ParticleFrame: {name} has {len} entries, positions {n}"
            );
        }
    }
}

/// Element type of a `DataArray`.
#[derive(Clone, Copy)]
enum Ty {
    Float64,
    Int64,
    UInt32,
    UInt8,
}

impl Ty {
    fn name(self) -> &'static str {
        match self {
            Ty::Float64 => "Float64",
            Ty::Int64 => "Int64",
            Ty::UInt32 => "UInt32",
            Ty::UInt8 => "UInt8",
        }
    }
}

/// The XML header and the appended block under construction.
struct VtuBuilder {
    xml: String,
    appended: Vec<u8>,
}

impl VtuBuilder {
    fn new(points: usize, cells: usize) -> Self {
        let mut xml = String::new();
        xml.push_str("<?xml version=\"1.0\"?>\n");
        xml.push_str(
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
             header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n",
        );
        xml.push_str("  <UnstructuredGrid>\n");
        xml.push_str(&format!(
            "    <Piece NumberOfPoints=\"{points}\" NumberOfCells=\"{cells}\">\n"
        ));
        VtuBuilder {
            xml,
            appended: Vec::new(),
        }
    }

    fn line(&mut self, s: &str) {
        self.xml.push_str(s);
        self.xml.push('\n');
    }

    /// Compress `raw` into the appended block and declare it.
    fn array(
        &mut self,
        indent: &str,
        ty: Ty,
        name: &str,
        comps: usize,
        raw: &[u8],
    ) -> io::Result<()> {
        let offset = self.appended.len();
        compress_into(&mut self.appended, raw)?;
        let comps_attr = if comps > 1 {
            format!(" NumberOfComponents=\"{comps}\"")
        } else {
            String::new()
        };
        self.xml.push_str(&format!(
            "{indent}<DataArray type=\"{}\" Name=\"{name}\"{comps_attr} format=\"appended\" offset=\"{offset}\"/>\n",
            ty.name()
        ));
        Ok(())
    }

    fn points(&mut self, positions: &[Vec2]) -> io::Result<()> {
        self.line("      <Points>");
        let raw = f64_bytes(positions.iter().flat_map(|p| [p.x, p.y, 0.0]));
        self.array("        ", Ty::Float64, "Points", 3, &raw)?;
        self.line("      </Points>");
        Ok(())
    }

    /// Cells of one type with `nodes_per_cell` nodes each, listed flat.
    fn cells(
        &mut self,
        connectivity: &[i64],
        nodes_per_cell: usize,
        cell_type: u8,
    ) -> io::Result<()> {
        let cells = connectivity.len() / nodes_per_cell;
        self.line("      <Cells>");
        let conn = i64_bytes(connectivity.iter().copied());
        self.array("        ", Ty::Int64, "connectivity", 1, &conn)?;
        let offsets = i64_bytes((1..=cells).map(|c| (c * nodes_per_cell) as i64));
        self.array("        ", Ty::Int64, "offsets", 1, &offsets)?;
        self.array("        ", Ty::UInt8, "types", 1, &vec![cell_type; cells])?;
        self.line("      </Cells>");
        Ok(())
    }

    fn write(self, path: &Path) -> Result<(), OutputError> {
        write_atomic(path, |w| {
            w.write_all(self.xml.as_bytes())?;
            w.write_all(
                b"    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _",
            )?;
            w.write_all(&self.appended)?;
            w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
        })
        .map_err(|e| OutputError::write(path, e))
    }
}

/// Append `raw` to `out` as one VTK zlib-compressed array (header + blocks).
pub(crate) fn compress_into(out: &mut Vec<u8>, raw: &[u8]) -> io::Result<()> {
    let blocks: Vec<&[u8]> = raw.chunks(BLOCK_SIZE).collect();
    let partial = raw.len() % BLOCK_SIZE;
    let header_at = out.len();
    for word in [blocks.len(), BLOCK_SIZE, partial] {
        out.extend_from_slice(&(word as u64).to_le_bytes());
    }
    // Placeholders for the compressed sizes, filled in below.
    out.resize(out.len() + 8 * blocks.len(), 0);
    for (i, block) in blocks.iter().enumerate() {
        let start = out.len();
        // Level 1: a frame is written every few hundred steps and the
        // higher levels gain little on floating-point data.
        let mut enc = ZlibEncoder::new(std::mem::take(out), flate2::Compression::fast());
        enc.write_all(block)?;
        *out = enc.finish()?;
        let csize = (out.len() - start) as u64;
        let at = header_at + 24 + 8 * i;
        out[at..at + 8].copy_from_slice(&csize.to_le_bytes());
    }
    Ok(())
}

fn f64_bytes(values: impl Iterator<Item = f64>) -> Vec<u8> {
    values.flat_map(f64::to_le_bytes).collect()
}

fn i64_bytes(values: impl Iterator<Item = i64>) -> Vec<u8> {
    values.flat_map(i64::to_le_bytes).collect()
}

fn u32_bytes(values: &[u32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// Full 3×3 tensor, row-major (xx xy xz yx yy yz zx zy zz), as ParaView
/// reads a 9-component array; `xz = yz = 0` in 2D.
fn tensor9(s: &Sym3) -> [f64; 9] {
    [s.xx, s.xy, 0.0, s.xy, s.yy, 0.0, 0.0, 0.0, s.zz]
}

/// Write one particle frame: one `VTK_VERTEX` cell per particle, points at
/// `z = 0`, point data `velocity` (3 components, `v_z = 0`), `stress` (9,
/// full symmetric tensor), `p` (pressure, compression positive), `q` (von
/// Mises equivalent deviatoric stress), `material_id`, `layer_id`, `id`,
/// `mass`, `volume`.
///
/// Panics if the frame's slices differ in length (a caller bug).
#[track_caller]
pub fn write_particles_vtu(path: &Path, frame: &ParticleFrame<'_>) -> Result<(), OutputError> {
    frame.assert_consistent();
    let n = frame.len();
    let build = || -> io::Result<VtuBuilder> {
        let mut b = VtuBuilder::new(n, n);
        b.line("      <PointData Scalars=\"p\" Vectors=\"velocity\" Tensors=\"stress\">");
        let ind = "        ";
        let vel = f64_bytes(frame.velocities.iter().flat_map(|v| [v.x, v.y, 0.0]));
        b.array(ind, Ty::Float64, "velocity", 3, &vel)?;
        let stress = f64_bytes(frame.stress.iter().flat_map(tensor9));
        b.array(ind, Ty::Float64, "stress", 9, &stress)?;
        let p = f64_bytes(frame.stress.iter().map(Sym3::pressure));
        b.array(ind, Ty::Float64, "p", 1, &p)?;
        let q = f64_bytes(frame.stress.iter().map(Sym3::q));
        b.array(ind, Ty::Float64, "q", 1, &q)?;
        b.array(
            ind,
            Ty::UInt32,
            "material_id",
            1,
            &u32_bytes(frame.material_id),
        )?;
        b.array(ind, Ty::UInt32, "layer_id", 1, &u32_bytes(frame.layer_id))?;
        b.array(ind, Ty::UInt32, "id", 1, &u32_bytes(frame.id))?;
        let mass = f64_bytes(frame.mass.iter().copied());
        b.array(ind, Ty::Float64, "mass", 1, &mass)?;
        let volume = f64_bytes(frame.volume.iter().copied());
        b.array(ind, Ty::Float64, "volume", 1, &volume)?;
        b.line("      </PointData>");
        b.points(frame.positions)?;
        let conn: Vec<i64> = (0..n as i64).collect();
        b.cells(&conn, 1, VTK_VERTEX)?;
        Ok(b)
    };
    build()
        .map_err(|e| OutputError::write(path, e))?
        .write(path)
}

/// Write the mesh: `nodes` at `z = 0` and one cell per entry of `cells`
/// (node indices): a `VTK_TRIANGLE` of three, a `VTK_QUAD` of four (in
/// order round the quad).
///
/// Panics if a cell names a node that does not exist (a caller bug).
#[track_caller]
pub fn write_mesh_vtu<const N: usize>(
    path: &Path,
    nodes: &[Vec2],
    cells: &[[u32; N]],
) -> Result<(), OutputError> {
    let kind = match N {
        3 => VTK_TRIANGLE,
        4 => VTK_QUAD,
        _ => panic!("write_mesh_vtu: cells of {N} nodes are neither triangles nor quads"),
    };
    if let Some(t) = cells
        .iter()
        .find(|t| t.iter().any(|&i| i as usize >= nodes.len()))
    {
        panic!(
            "write_mesh_vtu: cell {t:?} names a node beyond the {} nodes",
            nodes.len()
        );
    }
    let build = || -> io::Result<VtuBuilder> {
        let mut b = VtuBuilder::new(nodes.len(), cells.len());
        b.points(nodes)?;
        let conn: Vec<i64> = cells.iter().flatten().map(|&i| i64::from(i)).collect();
        b.cells(&conn, N, kind)?;
        Ok(b)
    };
    build()
        .map_err(|e| OutputError::write(path, e))?
        .write(path)
}
