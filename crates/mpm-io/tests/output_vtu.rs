//! The `.vtu` writers: structure as the VTK XML file-format spec requires,
//! and every value read back bit for bit through the zlib-compressed
//! appended block.

use std::path::Path;

use mpm_constitutive::Sym3;
use mpm_io::output::{
    read_particles_vtu, read_vtu, write_mesh_vtu, write_particles_vtu, OwnedParticleFrame,
    ParticleFrame, RunLayout, VtuValues,
};
use mpm_mesh::Vec2;

type Owned = OwnedParticleFrame;

/// Deterministic particles in a 2 m × 6 m silo: jittered positions,
/// velocities and a lithostatic stress with noise, so that the data do not
/// compress better than a real frame would.
fn particles(n: usize) -> Owned {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rand = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut o = Owned::default();
    for i in 0..n {
        let x = 2.0 * rand();
        let y = 6.0 * rand();
        o.positions.push(Vec2::new(x, y));
        o.velocities
            .push(Vec2::new(0.01 * (rand() - 0.5), -0.3 * rand()));
        let sv = -1500.0 * 9.81 * (6.0 - y) * (1.0 + 0.1 * rand());
        o.stress
            .push(Sym3::new(0.5 * sv, sv, 0.45 * sv, 100.0 * (rand() - 0.5)));
        o.material_id.push((i % 2) as u32);
        o.layer_id.push((y / 0.5) as u32);
        o.id.push(i as u32);
        o.mass.push(1500.0 * 0.01 * (1.0 + 0.1 * rand()));
        o.volume.push(0.01 * (1.0 + 0.1 * rand()));
    }
    o
}

fn text_header(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap();
    let end = bytes
        .windows(4)
        .position(|w| w == b"   _")
        .map(|i| i + 4)
        .unwrap_or(bytes.len());
    String::from_utf8(bytes[..end].to_vec()).unwrap()
}

fn assert_frames_equal(a: &Owned, path: &Path) {
    let b = read_particles_vtu(path).unwrap();
    assert_eq!(b.positions, a.positions);
    assert_eq!(b.velocities, a.velocities);
    assert_eq!(b.stress, a.stress);
    assert_eq!(b.material_id, a.material_id);
    assert_eq!(b.layer_id, a.layer_id);
    assert_eq!(b.id, a.id);
    assert_eq!(b.mass, a.mass);
    assert_eq!(b.volume, a.volume);
}

#[test]
fn particle_vtu_round_trips_every_value_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let path = RunLayout::new(dir.path()).particles_vtu(0);
    let o = Owned {
        positions: vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.5, -2.25),
            Vec2::new(1e-9, 3.0),
        ],
        velocities: vec![
            Vec2::new(0.1, 0.2),
            Vec2::new(-0.3, 0.0),
            Vec2::new(5.0, -7.0),
        ],
        stress: vec![
            Sym3::new(-1.0, -2.0, -3.0, 0.5),
            Sym3::new(-100.0, -50.0, -75.0, -12.5),
            Sym3::new(0.1 + 0.2, 0.0, 1e-300, -0.0),
        ],
        material_id: vec![0, 1, 7],
        layer_id: vec![3, 2, u32::MAX],
        id: vec![0, 41, u32::MAX],
        mass: vec![1.0, 1e-12, 2.5e3],
        volume: vec![1e-3, 1e-300, 0.1 + 0.2],
    };
    write_particles_vtu(&path, &o.frame()).unwrap();
    assert_frames_equal(&o, &path);

    let data = read_vtu(&path).unwrap();
    assert_eq!(data.number_of_points, 3);
    assert_eq!(data.number_of_cells, 3);
    // p and q are the constitutive crate's, not recomputed here.
    let p = data.array("PointData", "p").unwrap().values.to_f64();
    let q = data.array("PointData", "q").unwrap().values.to_f64();
    for (i, s) in o.stress.iter().enumerate() {
        assert_eq!(p[i], s.pressure());
        assert_eq!(q[i], s.q());
    }
    assert_eq!(p[1], 75.0, "p = -tr σ / 3, compression positive");
    // Full tensor, row-major, symmetric, xz = yz = 0.
    let t = data.array("PointData", "stress").unwrap();
    assert_eq!(t.components, 9);
    assert_eq!(
        t.values.to_f64()[9..18],
        [-100.0, -12.5, 0.0, -12.5, -50.0, 0.0, 0.0, 0.0, -75.0]
    );
    let pts = data.array("Points", "Points").unwrap();
    assert_eq!(pts.components, 3);
    assert_eq!(pts.values.to_f64()[3..6], [1.5, -2.25, 0.0]);
    assert_eq!(
        data.array("Cells", "connectivity").unwrap().values,
        VtuValues::Int64(vec![0, 1, 2])
    );
    assert_eq!(
        data.array("Cells", "offsets").unwrap().values,
        VtuValues::Int64(vec![1, 2, 3])
    );
    assert_eq!(
        data.array("Cells", "types").unwrap().values,
        VtuValues::UInt8(vec![1, 1, 1]),
        "VTK_VERTEX = 1"
    );
    assert_eq!(
        data.array("PointData", "layer_id").unwrap().values,
        VtuValues::UInt32(vec![3, 2, u32::MAX])
    );
}

#[test]
fn particle_vtu_header_follows_the_vtk_xml_layout() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.vtu");
    let o = particles(10);
    write_particles_vtu(&path, &o.frame()).unwrap();
    let head = text_header(&path);
    assert!(head.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\""));
    for needle in [
        "byte_order=\"LittleEndian\"",
        "header_type=\"UInt64\"",
        "compressor=\"vtkZLibDataCompressor\"",
        "<Piece NumberOfPoints=\"10\" NumberOfCells=\"10\">",
        "<PointData Scalars=\"p\" Vectors=\"velocity\" Tensors=\"stress\">",
        "Name=\"velocity\" NumberOfComponents=\"3\"",
        "Name=\"stress\" NumberOfComponents=\"9\"",
        "type=\"Float64\" Name=\"p\" format=\"appended\"",
        "type=\"Float64\" Name=\"q\" format=\"appended\"",
        "type=\"UInt32\" Name=\"material_id\"",
        "type=\"UInt32\" Name=\"layer_id\"",
        "type=\"UInt32\" Name=\"id\"",
        "type=\"Float64\" Name=\"mass\"",
        "type=\"Float64\" Name=\"volume\"",
        "<Points>",
        "type=\"Int64\" Name=\"connectivity\"",
        "type=\"Int64\" Name=\"offsets\"",
        "type=\"UInt8\" Name=\"types\"",
        "offset=\"0\"",
        "</Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _",
    ] {
        assert!(head.contains(needle), "header lacks {needle:?}:\n{head}");
    }
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.ends_with(b"\n  </AppendedData>\n</VTKFile>\n"));
    // No temporary file left beside it.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

#[test]
fn particle_vtu_round_trips_across_many_compression_blocks() {
    // 32 768 particles: `types` fills exactly one 32 KiB block (partial
    // size 0), the other arrays span many blocks ending in a partial one.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.vtu");
    let o = particles(32_768);
    write_particles_vtu(&path, &o.frame()).unwrap();
    assert_frames_equal(&o, &path);
    let data = read_vtu(&path).unwrap();
    assert_eq!(data.array("Cells", "types").unwrap().values.len(), 32_768);
}

#[test]
fn empty_particle_frame_writes_a_valid_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.vtu");
    let o = particles(0);
    write_particles_vtu(&path, &o.frame()).unwrap();
    let data = read_vtu(&path).unwrap();
    assert_eq!((data.number_of_points, data.number_of_cells), (0, 0));
    assert!(data.arrays.iter().all(|a| a.values.is_empty()));
}

#[test]
fn twenty_thousand_particle_frame_stays_under_two_and_a_half_megabytes() {
    // Budget: 100 such frames per run should stay near 200 MB; raw
    // Float64 without compression would be 3.1 MB per frame.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.vtu");
    let o = particles(20_000);
    write_particles_vtu(&path, &o.frame()).unwrap();
    let size = std::fs::metadata(&path).unwrap().len();
    println!("20 000-particle frame: {size} bytes");
    assert!(size < 2_500_000, "{size} bytes");
}

#[test]
#[should_panic(expected = "stress has 1 entries, positions 2")]
fn particle_frame_of_unequal_lengths_is_a_caller_bug() {
    let dir = tempfile::tempdir().unwrap();
    let v = [Vec2::zeros(), Vec2::zeros()];
    let frame = ParticleFrame {
        positions: &v,
        velocities: &v,
        stress: &[Sym3::ZERO],
        material_id: &[0, 0],
        layer_id: &[0, 0],
        id: &[0, 1],
        mass: &[1.0, 1.0],
        volume: &[1.0, 1.0],
    };
    let _ = write_particles_vtu(&dir.path().join("p.vtu"), &frame);
}

#[test]
fn mesh_vtu_round_trips_nodes_and_triangles() {
    let dir = tempfile::tempdir().unwrap();
    let path = RunLayout::new(dir.path()).mesh_vtu();
    let nodes = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ];
    let tris = [[0, 1, 2], [0, 2, 3]];
    write_mesh_vtu(&path, &nodes, &tris).unwrap();
    let head = text_header(&path);
    assert!(head.contains("<Piece NumberOfPoints=\"4\" NumberOfCells=\"2\">"));
    let data = read_vtu(&path).unwrap();
    assert_eq!(
        data.array("Points", "Points").unwrap().values.to_f64(),
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0]
    );
    assert_eq!(
        data.array("Cells", "connectivity").unwrap().values,
        VtuValues::Int64(vec![0, 1, 2, 0, 2, 3])
    );
    assert_eq!(
        data.array("Cells", "offsets").unwrap().values,
        VtuValues::Int64(vec![3, 6])
    );
    assert_eq!(
        data.array("Cells", "types").unwrap().values,
        VtuValues::UInt8(vec![5, 5]),
        "VTK_TRIANGLE = 5"
    );
}

#[test]
#[should_panic(expected = "names a node beyond the 3 nodes")]
fn mesh_triangle_naming_a_missing_node_is_a_caller_bug() {
    let dir = tempfile::tempdir().unwrap();
    let nodes = [Vec2::zeros(); 3];
    let _ = write_mesh_vtu(&dir.path().join("m.vtu"), &nodes, &[[0, 1, 3]]);
}

#[test]
fn write_into_a_missing_folder_is_an_error_naming_the_file() {
    let o = particles(2);
    let path = Path::new("/nonexistent-folder-for-mpm-io-test/p.vtu");
    let err = write_particles_vtu(path, &o.frame()).unwrap_err();
    assert!(
        err.to_string()
            .contains("/nonexistent-folder-for-mpm-io-test/p.vtu"),
        "{err}"
    );
}
