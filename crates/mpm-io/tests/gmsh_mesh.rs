//! A scenario on a mesh read from Gmsh (the mesh crate's fixtures).

use std::path::PathBuf;

use mpm_io::MaterialRegistry;

#[test]
fn a_scenario_runs_on_a_gmsh_mesh_and_a_missing_file_is_named() {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/scenario.ron");
    let text = |file: &str| {
        format!(
            r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Gmsh("../../mpm-mesh/tests/data/{file}"),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 0.5)), fill: PerElement(2))],
    boundaries: [(at: Y(0.0), condition: Fixed)],
    solver: (scheme: Usl, volumetric: Element, density_floor: 0.0),
    time: (t_end: 0.01, dt: Courant(0.5)),
)"#
        )
    };
    for file in ["square_v22.msh", "square_v41.msh"] {
        let mut b = mpm_io::load_str(&text(file), &here, &MaterialRegistry::with_builtin())
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((b.info.nodes, b.info.cells), (5, 4));
        assert!(b.info.particles > 0);
        for _ in 0..b.info.steps {
            b.solver.step().unwrap();
        }
    }
    let e = mpm_io::load_str(&text("nope.msh"), &here, &MaterialRegistry::with_builtin())
        .err()
        .expect("a missing mesh file is an error");
    assert!(e.message.contains("nope.msh"), "{e}");
}
