//! The shipped scenarios of the paper's silos build with the seed's
//! discretisation (node, element and particle counts within 10 % of the
//! seed's, docs/scenarios.md) and its time step, and take their first steps.
//! (Their full runs take minutes; the closing notes give their figures.)

use std::path::PathBuf;

use mpm_io::MaterialRegistry;

fn check(file: &str, seed: Option<(usize, usize, usize)>, dt: f64) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(file);
    let (mut b, _) =
        mpm_io::load(&path, &MaterialRegistry::with_builtin()).unwrap_or_else(|e| panic!("{e}"));
    let i = &b.info;
    println!(
        "{file}: {} nodes, {} triangles, {} particles, dt {:e}",
        i.nodes, i.cells, i.particles, i.dt
    );
    if let Some((nodes, cells, particles)) = seed {
        let near = |a: usize, b: usize| (a as f64 / b as f64 - 1.0).abs() < 0.10;
        assert!(
            near(i.nodes, nodes),
            "{file}: {} nodes vs the seed's {nodes}",
            i.nodes
        );
        assert!(
            near(i.cells, cells),
            "{file}: {} triangles vs the seed's {cells}",
            i.cells
        );
        assert!(
            near(i.particles, particles),
            "{file}: {} particles vs the seed's {particles}",
            i.particles
        );
    }
    assert_eq!(i.dt, dt, "{file}: the seed's time step");
    for _ in 0..20 {
        b.solver.step().unwrap_or_else(|e| panic!("{file}: {e}"));
    }
}

#[test]
fn plane_silos_have_the_seed_discretisation() {
    for f in [
        "plane-discharge-dp.ron",
        "plane-discharge-viscoplastic.ron",
        "plane-discharge-kolymbas.ron",
        "plane-discharge-mu-i.ron",
    ] {
        check(f, Some((3011, 5768, 20736)), 1.25e-4);
    }
    // The hypoplastic silos: the seed's mesh and fill, a step below the
    // law's stable limit (docs/flow-laws.md §Hypoplastic silos).
    for f in [
        "plane-discharge-hypoplastic-loose.ron",
        "plane-discharge-hypoplastic-dense.ron",
    ] {
        check(f, Some((3011, 5768, 20736)), 7.5e-5);
    }
    // The tube's geometry is invented: no seed counts to match.
    check("silo-in-silo.ron", None, 1.25e-4);
    check("silo-in-silo-open-tube.ron", None, 1.25e-4);
}

#[test]
fn axisymmetric_silos_have_the_seed_discretisation() {
    check("axisym-discharge.ron", Some((5080, 9818, 31000)), 2.5e-5);
    check("axisym-insert.ron", Some((5125, 9876, 31232)), 2.5e-5);
    check(
        "axisym-discharge-mu-i.ron",
        Some((5080, 9818, 31000)),
        2.5e-5,
    );
}
