//! Bodies brought to rest (issue 14, item 4; docs/extremes.md): the
//! reactions of a bin at rest against its weight, and the particle
//! velocities a collapsed heap keeps under FLIP.

use crate::common;

use common::load;
use mpm_io::Built;

const G: f64 = 9.81;

fn run_to_end(text: &str) -> Built {
    let mut b = load(text).unwrap_or_else(|e| panic!("{e}"));
    for _ in 0..b.info.steps {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
    }
    b
}

/// A plane bin 1 m wide with frictional walls, filled 4 m deep with an
/// elastic fill from zero stress, gravity ramped in over 1 s and local
/// damping until `damping_until`; run to 1.8 s.
fn bin(damping_until: f64) -> String {
    format!(
        r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (0.0, 4.2), cells: (10, 42), diagonal: Alternating),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 4.0)), fill: PerElement(2))],
    walls: [
        (name: "left", path: [(0.0, 4.2), (0.0, 0.0)], law: MomentumCoulomb(friction_angle: 20.0)),
        (name: "floor", path: [(0.0, 0.0), (1.0, 0.0)], law: Rough),
        (name: "right", path: [(1.0, 0.0), (1.0, 4.2)], law: MomentumCoulomb(friction_angle: 20.0)),
    ],
    solver: (scheme: Musl, flip: 0.0, damping: Local(0.15), damping_until: {damping_until},
             gravity_ramp: 1.0, volumetric: Element, density_floor: 0.0),
    time: (t_end: 1.8, dt: Courant(0.5)),
)"#
    )
}

/// The vertical and horizontal resultants of every wall over the weight.
fn reactions(b: &Built) -> (f64, f64) {
    let weight = b.solver.observe().mass * G;
    let r: mpm_core::Vec2 = b.solver.walls().iter().map(|w| w.resultant()).sum();
    (r.y / weight, r.x / weight)
}

/// Global equilibrium at rest: the floor's and the walls' reactions,
/// normal and shear, add up to the weight within 1 % (the issue's
/// tolerance; measured 0.9994) and to no horizontal force (within 1 % of
/// the weight) once the damping has stopped (at 1.5 s, then 0.3 s
/// undamped).
/// While Cundall's local damping acts, the damping force `α |f|` at the
/// wall nodes, whose velocity's sign is noise, carries part of the weight
/// the wall would: the reactions read then add up to 0.86–1.03 of it
/// (measured 0.855 at 1.8 s with damping to the end; 0.887 at 3 s in a
/// 3 m bin), which is the 88–94 % the issue reports: it is neither the
/// state nor the traction output that is short, but the damping that
/// still acts. The test checks that too (below 0.97), as the cause.
#[test]
fn a_bin_at_rest_is_held_by_reactions_equal_to_its_weight() {
    let (vertical, horizontal) = reactions(&run_to_end(&bin(1.5)));
    println!("undamped at rest: Σ R_y / W = {vertical:.5}, Σ R_x / W = {horizontal:+.2e}");
    assert!((vertical - 1.0).abs() < 0.01, "{vertical}");
    assert!(horizontal.abs() < 0.01, "{horizontal}");
    let (damped, _) = reactions(&run_to_end(&bin(10.0)));
    println!("damped to the end: Σ R_y / W = {damped:.5}");
    assert!(damped < 0.97, "{damped}");
}

/// The bin of [`a_bin_at_rest_is_held_by_reactions_equal_to_its_weight`]
/// on the grid of its quads: its walls lie on the grid's boundary, and
/// hold it as they do on triangles (bilinear, uGIMP: within the same 1 %).
#[test]
fn a_bin_on_a_grid_of_quads_is_held_by_its_walls() {
    for elements in ["Bilinear", "Gimp(2)"] {
        let text = bin(1.5).replace("diagonal: Alternating)", &format!("elements: {elements})"));
        let b = run_to_end(&text);
        assert_eq!(b.info.cells, 420, "{elements}: the run is on quads");
        let (vertical, horizontal) = reactions(&b);
        println!("{elements}: Σ R_y / W = {vertical:.5}, Σ R_x / W = {horizontal:+.2e}");
        assert!((vertical - 1.0).abs() < 0.01, "{elements}: {vertical}");
        assert!(horizontal.abs() < 0.01, "{elements}: {horizontal}");
    }
}

/// A Drucker–Prager column 0.2 m wide and 0.4 m high against a smooth
/// symmetry wall, released onto a rough floor 1.2 m long that ends at a
/// rough wall, with `transfer` settings,
/// run for 1.5 s (it collapses into a heap; under pure FLIP single
/// particles still slide on to the end wall, 1.2 m away, at 0.95 s).
fn heap(transfer: &str) -> String {
    format!(
        r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.2), y: (0.0, 0.45), cells: (48, 18), diagonal: Alternating),
    materials: [(name: "sand", density: 1500.0,
                 law: DruckerPrager(young: 1.0e6, poisson: 0.3, friction_angle: 30.0))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 0.2), y: (0.0, 0.4)), fill: PerElement(2))],
    walls: [
        (name: "axis", path: [(0.0, 0.45), (0.0, 0.0)], law: Smooth),
        (name: "floor", path: [(0.0, 0.0), (1.2, 0.0)], law: Rough),
        (name: "end", path: [(1.2, 0.0), (1.2, 0.45)], law: Rough),
    ],
    solver: ({transfer}),
    time: (t_end: 1.5, dt: Courant(0.5)),
)"#
    )
}

/// The heap's particle kinetic energy over its potential-energy drop, and
/// its fastest particle (m/s); the run fails if a particle leaves the mesh.
fn settled(transfer: &str) -> (f64, f64) {
    let mut b = load(&heap(transfer)).unwrap_or_else(|e| panic!("{e}"));
    let pe0 = b.solver.observe().potential_energy;
    for _ in 0..b.info.steps {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
    }
    let o = b.solver.observe();
    let fastest = b.solver.groups()[0]
        .particles()
        .velocity
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    (o.kinetic_energy / (pe0 - o.potential_energy), fastest)
}

/// A heap brought to rest under pure FLIP keeps particle velocities the
/// grid never sees: 1.5 s after release
/// the particles' kinetic energy is 9.6e-3 of the potential energy the
/// collapse released, and single particles still move at 2.0 m/s (they
/// carry velocity fields that map to no nodal momentum, so no nodal
/// force ever acts on them). A PIC share of 1 % (`flip: 0.99`) takes 1 %
/// of that field away each step: 1.1e-7 and 4 mm/s (`flip: 0.95`: 3.0e-7,
/// 1.2 cm/s). The test asks for the issue's bound, below 1e-6, with the
/// cure, and for the uncured figure above 1e-3 (what is cured).
/// (APIC, the other remedy: [`a_settled_heap_comes_to_rest_under_apic`].)
#[test]
fn a_settled_heap_keeps_no_particle_velocity_with_a_pic_share() {
    let (flip, fastest) = settled("flip: 1.0");
    println!("FLIP: KE/ΔPE = {flip:.3e}, fastest particle {fastest:.3} m/s");
    let (cured, fastest) = settled("flip: 0.99");
    println!("flip 0.99: KE/ΔPE = {cured:.3e}, fastest particle {fastest:.3e} m/s");
    assert!(cured < 1e-6, "{cured}");
    assert!(flip > 1e-3, "{flip}");
}

/// The heap under APIC (its default low-mass fraction, 0.3 of the largest
/// nodal mass) settles with every particle in the box: measured at 1.5 s
/// KE/ΔPE = 7.5e-5 and the fastest particle at 0.115 m/s on 2 threads
/// (5.4e-6 and 0.037 m/s on 1; between 1.0 and 1.5 s it wanders from
/// 8e-6 to 2e-4: single particles at the heap's toe are still kicked
/// now and then, where `flip: 0.99` gives 1.1e-7). With the fraction at
/// 0.01 (the default until issue 33) the nodes at the free surface kept
/// the velocity their small mass took from the forces, particles were
/// flung off the surface (the first left the top of the box at 0.85 s;
/// 28 of 1024 had left by 1.5 s when removed) and the heap kept 6.8e-2 of
/// the released energy as kinetic energy, its fastest particle at 4.1 m/s
/// (crates/mpm-core/src/transfer/apic.rs, docs/extremes.md §Bodies at
/// rest). Bounds: 1e-3 and 0.5 m/s (0.01 fails them 68 and 8 times over).
#[test]
fn a_settled_heap_comes_to_rest_under_apic() {
    let (ratio, fastest) = settled("scheme: Musl, transfer: Apic");
    println!("APIC: KE/ΔPE = {ratio:.3e}, fastest particle {fastest:.3e} m/s");
    assert!(ratio < 1e-3, "{ratio}");
    assert!(fastest < 0.5, "{fastest}");
}
