//! The wall pass: corner enforcement in turn, mass cutoff, gates, tractions.

use mpm_contact::{
    wall_nodes, ContactLaw, MomentumCoulomb, PenaltyCoulomb, PenaltyState, Rough, Smooth, Vec2,
    Wall, WallPass,
};
use mpm_mesh::{rectangle, Diagonal, Mesh, PlaneStrain, TriMesh};

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn bin() -> TriMesh {
    rectangle(0.0, 0.0, 1.0, 2.0, 4, 8, Diagonal::Alternating).unwrap()
}

const BIN_WALL: [Vec2; 4] = [
    Vec2::new(0.0, 2.0),
    Vec2::new(0.0, 0.0),
    Vec2::new(1.0, 0.0),
    Vec2::new(1.0, 2.0),
];

fn corner_node(m: &TriMesh, p: Vec2) -> usize {
    m.nodes().iter().position(|&x| x == p).unwrap()
}

/// Runs one pass with a single loaded node; returns its corrected momentum.
fn one_node<L: ContactLaw + 'static>(law: L, at: Vec2, p: Vec2) -> (Vec2, Wall<L>) {
    let m = bin();
    let mut wall = Wall::on_mesh::<PlaneStrain>("bin", law, &m, &BIN_WALL, 1e-9).unwrap();
    let n = m.node_count();
    let mut mass = vec![0.0; n];
    let mut mom = vec![Vec2::zeros(); n];
    let i = corner_node(&m, at);
    mass[i] = 2.0;
    mom[i] = p;
    wall.apply(&mass, &mut mom, 1e-9, 1e-3);
    (mom[i], wall)
}

#[test]
fn node_in_a_bin_corner_moving_down_and_out_stops_in_both_walls() {
    // Bottom-left corner, normals (−1, 0) and (0, −1); p* = (−0.3, −0.4)
    // moves into both walls: every law leaves p_x ≥ 0 and p_y ≥ 0 — here 0
    // (frictionless too, since the two walls are orthogonal).
    let p = v(-0.3, -0.4);
    let at = v(0.0, 0.0);
    let (q, _) = one_node(Smooth::default(), at, p);
    assert!(q.norm() < 1e-15, "smooth {q:?}");
    let (q, _) = one_node(Rough, at, p);
    assert!(q.norm() < 1e-15, "rough {q:?}");
    let (q, _) = one_node(MomentumCoulomb { mu: 0.3 }, at, p);
    assert!(q.norm() < 1e-15, "momentum {q:?}");
    let (q, w) = one_node(PenaltyCoulomb::new(0.3, 1e5).unwrap(), at, p);
    assert!(q.norm() < 1e-15, "penalty {q:?}");
    // The two entries of that node, in turn: the side (incoming edge of
    // the CCW boundary) first: F_cN = −0.3/1e-3 = −300 N, sticking trial
    // F_T = −c_T v_T Δt = −1e5 × 0.2 × 1e-3 = −20 N (t = (0, −1), within
    // μ × 300 = 90 N), leaving p_y = −0.4 + 0.02; then the floor: −380 N.
    let i = w.nodes().iter().position(|e| e.position == at).unwrap();
    let f = &w.forces()[i..i + 2];
    assert!(
        (f[0].normal + 300.0).abs() < 1e-9 && (f[0].tangential + 20.0).abs() < 1e-9,
        "{f:?}"
    );
    assert!(
        (f[1].normal + 380.0).abs() < 1e-9 && f[1].tangential.abs() < 1e-9,
        "{f:?}"
    );
    let (_, w) = one_node(Smooth::default(), at, p);
    let f = &w.forces()[i..i + 2];
    assert!(
        (f[0].normal + 300.0).abs() < 1e-9 && (f[1].normal + 400.0).abs() < 1e-9,
        "{f:?}"
    );
    // Bottom-right corner, moving down and right: same.
    let (q, _) = one_node(Smooth::default(), v(1.0, 0.0), v(0.3, -0.4));
    assert!(q.norm() < 1e-15);
    // Moving up and out of the left wall only: the floor lets go, the side
    // stops p_x; p_y = 0.4 is kept.
    let (q, _) = one_node(Smooth::default(), at, v(-0.3, 0.4));
    assert!((q - v(0.0, 0.4)).norm() < 1e-15);
}

#[test]
fn light_nodes_are_skipped_and_reset_and_gates_open() {
    let m = bin();
    let mut wall = Wall::on_mesh::<PlaneStrain>(
        "gate",
        PenaltyCoulomb::new(0.3, 1e5).unwrap(),
        &m,
        &BIN_WALL,
        1e-9,
    )
    .unwrap()
    .opening_at(0.5);
    assert!(wall.is_active(0.49) && !wall.is_active(0.5));
    let n = m.node_count();
    let mut mass = vec![1.0; n];
    let mut mom = vec![v(0.01, -0.1); n];
    wall.apply(&mass, &mut mom, 1e-9, 1e-3);
    assert!(wall.forces().iter().any(|f| f.normal < 0.0));
    assert!(wall.states().iter().any(|s| *s != PenaltyState::Separated));
    // All nodes below the cutoff: forces 0, states separated, momenta untouched.
    mass.fill(1e-12);
    let mut mom = vec![v(0.01, -0.1); n];
    wall.apply(&mass, &mut mom, 1e-9, 1e-3);
    assert!(wall
        .forces()
        .iter()
        .all(|f| f.normal == 0.0 && f.tangential == 0.0));
    assert!(wall.states().iter().all(|s| *s == PenaltyState::Separated));
    assert!(mom.iter().all(|&p| p == v(0.01, -0.1)));
    assert_eq!(wall.name(), "gate");
}

#[test]
fn tractions_recover_a_uniform_floor_pressure() {
    // Every floor node presses with p*_N = Δt × (nodal weight), weight =
    // σ × tributary length for σ = 1000 Pa: F_cN = −σ ℓ, so σ_N = −1000 Pa
    // at every entry, corners included; τ from μ = 0.5 with p*_T large:
    // τ = −μ |σ_N| = −500 Pa.
    let m = bin();
    let floor = [v(0.0, 0.0), v(1.0, 0.0)];
    let nodes = wall_nodes::<PlaneStrain>(&m, &floor, 1e-9).unwrap();
    let mut wall = Wall::new("floor", MomentumCoulomb { mu: 0.5 }, nodes.clone());
    let dt = 1e-3;
    let mut mass = vec![0.0; m.node_count()];
    let mut mom = vec![Vec2::zeros(); m.node_count()];
    for e in &nodes {
        mass[e.node as usize] = 1.0;
        mom[e.node as usize] = v(10.0, -1000.0 * e.length * dt);
    }
    wall.apply(&mass, &mut mom, 1e-9, dt);
    let tr = mpm_contact::tractions(&wall);
    assert_eq!(tr.len(), 5);
    for t in &tr {
        assert!((t.sigma_n + 1000.0).abs() < 1e-9, "{t:?}");
        assert!((t.tau + 500.0).abs() < 1e-9, "{t:?}");
        assert_eq!(t.y, 0.0);
    }
    assert!((tr[4].s - 1.0).abs() < 1e-12 && tr[4].x == 1.0);
    // Resultant: (−500, +1000) N per metre over the 1 m floor.
    let r = wall.resultant();
    assert!((r - v(-500.0, 1000.0)).norm() < 1e-9, "{r:?}");
    wall.reset();
    assert!(wall.forces().iter().all(|f| f.normal == 0.0));
}

#[test]
fn walls_are_object_safe_and_boxable() {
    let m = bin();
    let mut walls: Vec<Box<dyn WallPass>> = vec![
        Box::new(
            Wall::on_mesh::<PlaneStrain>(
                "left",
                Smooth { bilateral: true },
                &m,
                &[v(0.0, 0.0), v(0.0, 2.0)],
                1e-9,
            )
            .unwrap(),
        ),
        Box::new(
            Wall::on_mesh::<PlaneStrain>("floor", Rough, &m, &[v(0.0, 0.0), v(1.0, 0.0)], 1e-9)
                .unwrap(),
        ),
    ];
    let n = m.node_count();
    let mass = vec![1.0; n];
    let mut mom = vec![v(-0.1, -0.1); n];
    for w in walls.iter_mut() {
        w.apply(&mass, &mut mom, 1e-9, 1e-3);
    }
    assert_eq!(mom[corner_node(&m, v(0.0, 0.0))], Vec2::zeros());
    assert_eq!(mom[corner_node(&m, v(0.0, 1.0))], v(0.0, -0.1));
    assert_eq!(walls[0].nodes().len(), 9);
}
