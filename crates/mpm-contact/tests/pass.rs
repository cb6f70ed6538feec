//! The wall pass: corner enforcement in turn, mass cutoff, gates, tractions.

use mpm_contact::{
    enforce, wall_nodes, ContactLaw, MomentumCoulomb, PenaltyCoulomb, PenaltyState, Rough, Smooth,
    Vec2, Wall, WallPass,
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
    enforce(&mut [&mut wall], &mass, &mut mom, 1e-9, 1e-3);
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
    // The two entries of that node, normals first (shared_nodes): the side
    // takes p*_x, F_cN = −0.3/1e-3 = −300 N, the floor p*_y, −400 N; then
    // neither friction acts, as the node can slide along neither wall.
    // (Law by law, the side's sticking trial took the push into the floor
    // as friction, F_T = −c_T v_T Δt = −1e5 × 0.2 × 1e-3 = −20 N, and the
    // floor was left −380 N.)
    let i = w.nodes().iter().position(|e| e.position == at).unwrap();
    let f = &w.forces()[i..i + 2];
    assert!(
        (f[0].normal + 300.0).abs() < 1e-9 && f[0].tangential.abs() < 1e-9,
        "{f:?}"
    );
    assert!(
        (f[1].normal + 400.0).abs() < 1e-9 && f[1].tangential.abs() < 1e-9,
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
    enforce(&mut [&mut wall], &mass, &mut mom, 1e-9, 1e-3);
    assert!(wall.forces().iter().any(|f| f.normal < 0.0));
    assert!(wall.states().iter().any(|s| *s != PenaltyState::Separated));
    // All nodes below the cutoff: forces 0, states separated, momenta untouched.
    mass.fill(1e-12);
    let mut mom = vec![v(0.01, -0.1); n];
    enforce(&mut [&mut wall], &mass, &mut mom, 1e-9, 1e-3);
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
    enforce(&mut [&mut wall], &mass, &mut mom, 1e-9, dt);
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
    let mut active: Vec<&mut dyn WallPass> = walls.iter_mut().map(|w| &mut **w as _).collect();
    enforce(&mut active, &mass, &mut mom, 1e-9, 1e-3);
    assert_eq!(mom[corner_node(&m, v(0.0, 0.0))], Vec2::zeros());
    assert_eq!(mom[corner_node(&m, v(0.0, 1.0))], v(0.0, -0.1));
    assert_eq!(walls[0].nodes().len(), 9);
}

/// The floor and the side wall as two walls (as scenarios give them), with
/// the penalty law, one node at their shared corner (1, 0) and one in the
/// floor's middle; returns the two walls after one pass.
fn floor_and_side(
    p_corner: Vec2,
    side_history: PenaltyState,
) -> (Vec2, Wall<PenaltyCoulomb>, Wall<PenaltyCoulomb>) {
    let m = bin();
    let law = PenaltyCoulomb::new(0.3, 1e5).unwrap();
    let floor = [v(0.0, 0.0), v(1.0, 0.0)];
    let side = [v(1.0, 0.0), v(1.0, 2.0)];
    let mut floor = Wall::on_mesh::<PlaneStrain>("floor", law, &m, &floor, 1e-9).unwrap();
    let mut side = Wall::on_mesh::<PlaneStrain>("side", law, &m, &side, 1e-9).unwrap();
    let n = m.node_count();
    let mut mass = vec![0.0; n];
    let mut mom = vec![Vec2::zeros(); n];
    let (c, mid) = (corner_node(&m, v(1.0, 0.0)), corner_node(&m, v(0.5, 0.0)));
    mass[c] = 2.0;
    mom[c] = p_corner;
    mass[mid] = 2.0;
    mom[mid] = v(0.3, -0.4);
    // A sticking history on the side's corner entry (its first, s = 0).
    let mut buf = mpm_checkpoint::Writer::new();
    buf.str("side");
    let mut states = vec![PenaltyState::Separated; side.nodes().len()];
    states[0] = side_history;
    buf.put(&states);
    buf.put(&vec![
        mpm_contact::ContactForce::default();
        side.nodes().len()
    ]);
    let bytes = buf.into_bytes();
    side.load_state(&mut mpm_checkpoint::Reader::new(&bytes))
        .unwrap();
    enforce(&mut [&mut floor, &mut side], &mass, &mut mom, 1e-9, 1e-3);
    // The floor's middle node is alone: normal and friction at once, the
    // friction against its slide (t = (1, 0)), the sticking trial
    // −c_T v_T Δt = −1e5 × 0.15 × 1e-3 = −15 N within μ × 400 = 120 N.
    let f_mid = floor.forces()[2];
    assert!(
        (f_mid.normal + 400.0).abs() < 1e-9 && (f_mid.tangential + 15.0).abs() < 1e-9,
        "{f_mid:?}"
    );
    (mom[c], floor, side)
}

#[test]
fn a_node_two_walls_share_gives_each_wall_its_own_push_and_no_friction_against_the_other() {
    // p* = (0.3, −0.4) at (1, 0): into the floor (n = (0, −1)) and into the
    // side (n = (1, 0)). Each wall's normal force is its own push:
    // −400 N and −300 N, and neither friction acts. Enforced wall by wall,
    // the floor's friction took part of the push into the side (here its
    // sticking trial, −15 N; step after step, up to its limit μ × 400 =
    // 120 N) and the side was left the rest.
    let (q, floor, side) = floor_and_side(v(0.3, -0.4), PenaltyState::Separated);
    assert!(q.norm() < 1e-15, "{q:?}");
    let (ff, fs) = (*floor.forces().last().unwrap(), side.forces()[0]);
    assert!(
        (ff.normal + 400.0).abs() < 1e-9 && ff.tangential.abs() < 1e-9,
        "floor {ff:?}"
    );
    assert!(
        (fs.normal + 300.0).abs() < 1e-9 && fs.tangential.abs() < 1e-9,
        "side {fs:?}"
    );
    // Moving up and into the side only: the floor lets go, the side stops
    // p_x and its friction acts on p_y (t = (0, 1)): −c_T v_T Δt =
    // −1e5 × 0.2 × 1e-3 = −20 N, within μ × 300 = 90 N.
    let (q, floor, side) = floor_and_side(v(0.3, 0.4), PenaltyState::Separated);
    let (ff, fs) = (*floor.forces().last().unwrap(), side.forces()[0]);
    assert_eq!(ff, mpm_contact::ContactForce::default());
    assert!(
        (fs.normal + 300.0).abs() < 1e-9 && (fs.tangential + 20.0).abs() < 1e-9,
        "side {fs:?}"
    );
    assert!((q - v(0.0, 0.4 - 0.02)).norm() < 1e-12, "{q:?}");
}

#[test]
fn a_friction_pushing_into_the_other_wall_is_closed_by_that_wall() {
    // The side's sticking history F_T = −50 N (t = (0, 1): downward, into
    // the floor) at the corner: after both normals the node is at rest, the
    // side's friction keeps its history, pushing p_y by −50 N × Δt, and the
    // floor closes it: its normal force grows by 50 N.
    let (q, floor, side) = floor_and_side(v(0.3, -0.4), PenaltyState::Sticking { f_t: -50.0 });
    assert!(q.norm() < 1e-12, "{q:?}");
    let (ff, fs) = (*floor.forces().last().unwrap(), side.forces()[0]);
    assert!((fs.tangential + 50.0).abs() < 1e-9, "side {fs:?}");
    assert!((fs.normal + 300.0).abs() < 1e-9, "side {fs:?}");
    assert!((ff.normal + 450.0).abs() < 1e-9, "floor {ff:?}");
}
