//! `geometry.json` carries the kinematics' axis titles, so that the figures
//! need not know which kinematics ran; one written before the titles were
//! added still reads.

use std::path::PathBuf;

use mpm_io::output::{read_geometry, write_json, RunLayout};
use mpm_io::MaterialRegistry;

fn geometry_of(file: &str) -> mpm_io::build::Geometry {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fingerprints")
        .join(file);
    let (built, _) =
        mpm_io::load(&path, &MaterialRegistry::with_builtin()).unwrap_or_else(|e| panic!("{e}"));
    built.geometry
}

#[test]
fn geometry_json_carries_the_axis_labels_of_the_kinematics() {
    let dir = tempfile::tempdir().unwrap();
    let layout = RunLayout::new(dir.path());
    for (file, labels) in [
        ("tiny-axisym-silo.ron", ("r (m)", "y (m)")),
        ("tiny-half-silo-gate.ron", ("x (m)", "y (m)")),
    ] {
        let g = geometry_of(file);
        assert_eq!(
            (g.axis_labels.0.as_str(), g.axis_labels.1.as_str()),
            labels,
            "{file}"
        );
        write_json(&layout.geometry_json(), &g).unwrap();
        let back = read_geometry(&layout.geometry_json()).unwrap();
        assert_eq!(
            back.axis_labels,
            Some((labels.0.to_string(), labels.1.to_string())),
            "{file}"
        );
        assert_eq!(back.walls.len(), g.walls.len(), "{file}");
    }
}

#[test]
fn a_geometry_json_without_axis_labels_still_reads() {
    let dir = tempfile::tempdir().unwrap();
    let path = RunLayout::new(dir.path()).geometry_json();
    std::fs::write(
        &path,
        r#"{"kinematics":"axisymmetric","walls":[{"name":"right","path":[[1.5,0.0],[1.5,2.0]],"open_at":null}],"outlet":null,"bounding_box":[[0.0,-0.5],[1.5,2.0]]}"#,
    )
    .unwrap();
    let g = read_geometry(&path).unwrap();
    assert_eq!(g.axis_labels, None);
    assert_eq!(g.walls[0].name, "right");
}
