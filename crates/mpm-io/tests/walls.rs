//! Walls with Coulomb friction, run from the shipped scenarios
//! (`scenarios/verification/`): the sliding and sticking block, the block
//! resting on a floor, Janssen's bin, a partition, the outlet bookkeeping.

use std::collections::HashMap;
use std::path::PathBuf;

use mpm_io::{Built, MaterialRegistry};

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/verification")
        .join(name)
}

fn text(name: &str) -> String {
    std::fs::read_to_string(scenario(name)).unwrap()
}

fn load_text(text: &str) -> Built {
    mpm_io::load_str(
        text,
        &PathBuf::from("test.ron"),
        &MaterialRegistry::with_builtin(),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// The block's acceleration along the incline from a least-squares fit of
/// the centre of mass `s(t) = s0 + v0 t + a t²/2` over the second half of
/// the run (the first half holds the settling transient).
fn incline_acceleration(text: &str) -> (f64, f64) {
    // Down the incline is +x here (gravity is turned).
    slide_acceleration(text, (1.0, 0.0))
}

/// Run and fit the centre of mass's distance along `dir`.
fn slide_acceleration(text: &str, dir: (f64, f64)) -> (f64, f64) {
    let mut b = load_text(text);
    let x0 = b.solver.observe().centre_of_mass;
    let mut samples = Vec::new();
    for _ in 0..b.info.steps {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        let d = b.solver.observe().centre_of_mass - x0;
        samples.push((b.solver.time(), d.x * dir.0 + d.y * dir.1));
    }
    let t_end = samples.last().unwrap().0;
    // Normal equations for s = c0 + c1 t + c2 t².
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for &(t, s) in samples.iter().filter(|s| s.0 > 0.5 * t_end) {
        let basis = [1.0, t, t * t];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += basis[i] * basis[j];
            }
            r[i] += basis[i] * s;
        }
    }
    (2.0 * solve3(m, r)[2], samples.last().unwrap().1)
}

fn solve3(m: [[f64; 3]; 3], r: [f64; 3]) -> [f64; 3] {
    let m = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    let x = m
        .lu()
        .solve(&nalgebra::Vector3::from(r))
        .expect("a regular fit");
    [x[0], x[1], x[2]]
}

const MOMENTUM_LAW: &str = "MomentumCoulomb(friction_angle: 16.69924423)";
const PENALTY_LAW: &str = "PenaltyCoulomb(friction_angle: 16.69924423)";

/// θ = 30°, μ_w = 0.3: a = g (sin θ − μ_w cos θ) = 2.3563 m/s² within 2 %,
/// for both Coulomb laws.
#[test]
fn block_slides_down_a_30_degree_incline() {
    let expected = 9.81 * (30f64.to_radians().sin() - 0.3 * 30f64.to_radians().cos());
    for law in [PENALTY_LAW, MOMENTUM_LAW] {
        let t = text("block-incline-30.ron").replace(PENALTY_LAW, law);
        let (a, _) = incline_acceleration(&t);
        println!(
            "30° incline, {law}: a = {a:.4} m/s² vs {expected:.4} ({:+.2} %)",
            100.0 * (a / expected - 1.0)
        );
        assert!((a / expected - 1.0).abs() < 0.02, "{law}: a = {a}");
    }
}

/// θ = 15°, μ_w = 0.3 > tan θ: the block sticks; its slip over the run is
/// under 1 % of the frictionless slip g sin θ t²/2.
#[test]
fn block_sticks_on_a_15_degree_incline() {
    for law in [PENALTY_LAW, MOMENTUM_LAW] {
        let t = text("block-incline-15.ron").replace(PENALTY_LAW, law);
        let mut b = load_text(&t);
        let x0 = b.solver.observe().centre_of_mass.x;
        for _ in 0..b.info.steps {
            b.solver.step().unwrap();
        }
        let time = b.solver.time();
        let slip = b.solver.observe().centre_of_mass.x - x0;
        let free = 9.81 * 15f64.to_radians().sin() * time * time / 2.0;
        println!(
            "15° incline, {law}: slip {slip:.3e} m = {:.4} % of the frictionless {free:.4} m",
            100.0 * slip / free
        );
        assert!(slip.abs() < 0.01 * free, "{law}: slipped {slip}");
    }
}

/// A floor that is not aligned with the axes: the incline is the mesh's
/// own inclined edge (a polygon mesh) with gravity vertical.
#[test]
fn block_slides_on_an_inclined_wall() {
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    // The scene of the 30° test turned by −30°: the incline runs down from
    // the origin and gravity is vertical.
    let p = |x: f64, y: f64| (x * c + y * s, -x * s + y * c);
    let fmt = |pts: &[(f64, f64)]| {
        pts.iter()
            .map(|(x, y)| format!("({x:.9}, {y:.9})"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let outline = fmt(&[p(0.0, 0.0), p(2.0, 0.0), p(2.0, 0.4), p(0.0, 0.4)]);
    let block = fmt(&[p(0.2, 0.0), p(0.6, 0.0), p(0.6, 0.2), p(0.2, 0.2)]);
    let wall = fmt(&[p(0.0, 0.0), p(2.0, 0.0)]);
    let expected = 9.81 * (s - 0.3 * c);
    for law in [PENALTY_LAW, MOMENTUM_LAW] {
        let t = format!(
            r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Polygon(outline: [{outline}], size: 0.05),
    materials: [(name: "block", density: 1000.0, law: LinearElastic(young: 1.0e7, poisson: 0.3))],
    bodies: [(material: "block", shape: Polygon([{block}]), fill: PerElement(2))],
    walls: [(name: "incline", path: [{wall}], law: {law})],
    solver: (scheme: Musl, flip: 1.0, volumetric: Element, density_floor: 0.0),
    time: (t_end: 0.5, dt: Courant(0.5)),
)"#
        );
        let (a, _) = slide_acceleration(&t, (c, -s));
        println!(
            "inclined wall, {law}: a = {a:.4} m/s² vs {expected:.4} ({:+.2} %)",
            100.0 * (a / expected - 1.0)
        );
        assert!((a / expected - 1.0).abs() < 0.02, "{law}: a = {a}");
    }
}

/// A block at rest on a floor: Σ σ_N A over the floor equals the weight
/// (784.8 N per metre) within 1 %.
#[test]
fn floor_reaction_equals_the_weight() {
    let mut b = load_text(&text("block-on-floor.ron"));
    for _ in 0..b.info.steps {
        b.solver.step().unwrap();
    }
    let wall = &b.solver.walls()[0];
    let reaction: f64 = mpm_contact::tractions(&**wall)
        .iter()
        .zip(wall.nodes())
        .map(|(t, n)| -t.sigma_n * n.length)
        .sum();
    let weight = 1000.0 * 9.81 * 0.4 * 0.2;
    println!(
        "floor reaction {reaction:.2} N/m vs weight {weight:.2} ({:+.3} %)",
        100.0 * (reaction / weight - 1.0)
    );
    assert!((reaction / weight - 1.0).abs() < 0.01);
}

/// The Janssen bin's mean wall pressure over the lower half of the fill,
/// relative to Janssen's σ_h(z) = ρ g b / μ_w (1 − exp(−K μ_w z / b)),
/// K = ν/(1−ν), and the mean |τ|/σ_h there, after running `text` to its end.
/// Bands of 0.5 m are printed.
fn janssen_wall_pressure(text: &str, label: &str) -> (f64, f64) {
    let mut b = load_text(text);
    for _ in 0..b.info.steps {
        b.solver.step().unwrap();
    }
    let (rho, g, half, mu, k) = (1500.0, 9.81, 0.5, 20f64.to_radians().tan(), 0.3 / 0.7);
    // The fill's top after settling.
    let top = b.solver.groups()[0]
        .particles()
        .position
        .iter()
        .map(|x| x.y)
        .fold(f64::NEG_INFINITY, f64::max);
    let janssen = |z: f64| rho * g * half / mu * (1.0 - (-k * mu * z / half).exp());
    let mut bands = [(0.0, 0.0); 3];
    let (mut sum, mut expect, mut ratio, mut n) = (0.0, 0.0, 0.0, 0.0);
    for w in b.solver.walls().iter().filter(|w| w.name() != "floor") {
        for (t, node) in mpm_contact::tractions(&**w).iter().zip(w.nodes()) {
            let y = node.position.y;
            if y > 0.01 && y <= top / 2.0 {
                let (s, j) = (-t.sigma_n, janssen(top - y));
                sum += s;
                expect += j;
                ratio += t.tau.abs() / s;
                n += 1.0;
                let band = &mut bands[((y / 0.5) as usize).min(2)];
                band.0 += s;
                band.1 += j;
            }
        }
    }
    for (i, (s, j)) in bands.iter().enumerate() {
        println!(
            "Janssen ({label}) band y ∈ [{:.1}, {:.1}): σ_h {:+.1} % from Janssen",
            0.5 * i as f64,
            0.5 * (i + 1) as f64,
            100.0 * (s / j - 1.0)
        );
    }
    let (err, ratio) = (sum / expect - 1.0, ratio / n);
    println!("Janssen ({label}), lower half: mean σ_h {:.0} Pa vs {:.0} ({:+.1} %), mean |τ|/σ_h = {ratio:.3} (μ_w = {mu:.3})", sum / n, expect / n, 100.0 * err);
    (err, ratio)
}

/// Janssen: an elastic fill brought to rest in a deep bin with frictional
/// walls (gravity ramped in over 2 s). Over the lower half of the fill the
/// mean wall pressure (both walls) is within 10 % of Janssen's, and the
/// friction there is mobilised (mean |τ|/σ_h between 0.6 μ_w and μ_w).
/// Single nodal values scatter by ±20–40 % from node to node (the lumped
/// nodal reactions of a structured mesh with alternating diagonals), so
/// bands of 0.5 m are only printed.
#[test]
fn janssen_bin_wall_pressure() {
    let mu = 20f64.to_radians().tan();
    let (err, ratio) = janssen_wall_pressure(&text("janssen-bin.ron"), "ramped");
    assert!(
        err.abs() < 0.10,
        "mean wall pressure off by {:.1} %",
        100.0 * err
    );
    assert!(
        ratio > 0.6 * mu && ratio <= mu * (1.0 + 1e-9),
        "friction not mobilised: {ratio}"
    );
}

/// The `Janssen` initial state puts the same bin at rest from the start:
/// without the ramp, after 0.3 s, the mean wall pressure over the lower
/// half is within 10 % of Janssen's and the friction is mobilised as above.
/// With the `Geostatic` state instead (no wall friction in it) the walls
/// carry K ρ g z, which is more than 10 % above Janssen there.
#[test]
fn janssen_initial_state_starts_at_rest_in_the_bin() {
    let mu = 20f64.to_radians().tan();
    let base = text("janssen-bin.ron")
        .replace("gravity_ramp: 2.0", "gravity_ramp: 0.0")
        .replace("t_end: 4.0", "t_end: 0.3");
    let with = |stress: &str| {
        base.replace(
            "fill: PerElement(2), layers: 10)",
            &format!("fill: PerElement(2), layers: 10, stress: {stress})"),
        )
    };
    let janssen = with(
        "Janssen(k0: 0.428571, wall_friction_angle: 20.0, hydraulic_radius: 0.5, centre: 0.5)",
    );
    assert_ne!(janssen, base);
    let (err, ratio) = janssen_wall_pressure(&janssen, "initial state");
    assert!(
        err.abs() < 0.10,
        "mean wall pressure off by {:.1} %",
        100.0 * err
    );
    assert!(
        ratio > 0.6 * mu && ratio <= mu * (1.0 + 1e-9),
        "friction not mobilised: {ratio}"
    );
    let (err, _) = janssen_wall_pressure(&with("Geostatic(k0: 0.428571)"), "geostatic");
    assert!(
        err > 0.10,
        "geostatic should overshoot Janssen, got {:.1} %",
        100.0 * err
    );
}

/// Outlet bookkeeping: at every step, the mass in the domain plus the
/// discharged mass equals the initial mass (to round-off of the sums).
#[test]
fn outlet_mass_bookkeeping_is_exact() {
    let t = r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (-0.5, 1.0), cells: (10, 15)),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.3, 0.7), y: (0.5, 0.9)), fill: PerElement(2))],
    outlet: (min: (0.0, -0.5), max: (1.0, 0.0)),
    solver: (scheme: Usl, volumetric: Element, density_floor: 0.0),
    time: (t_end: 0.6, dt: Courant(0.5)),
)"#;
    let mut b = load_text(t);
    let m0 = b.solver.observe().mass;
    let mut discharged_any = false;
    for _ in 0..b.info.steps {
        b.solver.step().unwrap();
        let total = b.solver.observe().mass + b.solver.mass_discharged();
        assert!((total - m0).abs() <= 1e-12 * m0, "{total} vs {m0}");
        discharged_any |= b.solver.mass_discharged() > 0.0;
    }
    assert!(
        discharged_any,
        "the block should have fallen into the outlet"
    );
    assert!(b.solver.particle_count() < 64);
}

/// A block thrown against a thin partition (the mesh is split along it):
/// no particle crosses it. And at every step the particles' momentum
/// changes by exactly Δt (M g + Σ wall forces), corner entries and the
/// partition's tip included (P2G and G2P conserve momentum; the walls'
/// recorded forces are the whole of what they did).
#[test]
fn nothing_crosses_a_partition_and_wall_forces_account_for_momentum() {
    let mut b = load_text(&text("partition.ron"));
    let side: HashMap<u32, bool> = b.solver.groups()[0]
        .particles()
        .id
        .iter()
        .zip(&b.solver.groups()[0].particles().position)
        .map(|(&id, x)| (id, x.x < 0.5))
        .collect();
    let dt = b.solver.dt();
    let mut worst: f64 = 0.0;
    let mut pushed = false;
    for _ in 0..b.info.steps {
        let before = b.solver.observe();
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        let after = b.solver.observe();
        let walls = b
            .solver
            .walls()
            .iter()
            .fold(mpm_core::Vec2::zeros(), |acc, w| acc + w.resultant());
        let expected = (mpm_core::Vec2::new(0.0, -9.81) * before.mass + walls) * dt;
        let change = after.momentum - before.momentum;
        worst = worst.max((change - expected).norm() / (before.mass * 9.81 * dt));
        pushed |= b.solver.walls()[1].resultant().x.abs() > 0.0;
        for g in b.solver.groups() {
            let p = g.particles();
            for i in 0..p.len() {
                if let Some(&left) = side.get(&p.id[i]) {
                    if p.position[i].y < 0.6 {
                        assert_eq!(
                            p.position[i].x < 0.5,
                            left,
                            "particle {} crossed the partition at {:?}",
                            p.id[i],
                            p.position[i]
                        );
                    }
                }
            }
        }
    }
    println!("partition: largest momentum residual {worst:.2e} of M g Δt");
    assert!(pushed, "the block should have hit the partition");
    assert!(worst < 1e-9, "momentum residual {worst}");
}

/// `mesh: Polygon(…, even_boundary: true)` gives every interior node of a
/// wall the same share of it: the filling silo's floor (1.2 m at 0.082 m,
/// 15 pieces of 0.08 m), which refinement otherwise splits in places
/// (README §Silos, walls and outlets).
#[test]
fn an_even_boundary_gives_the_floor_nodes_equal_lengths() {
    let lengths = |even: bool| {
        let b = load_text(&format!(
            r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Polygon(outline: [(0.0, 0.0), (1.2, 0.0), (1.2, 4.0), (0.0, 4.0)], size: 0.082, even_boundary: {even}),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e7, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.2), y: (0.0, 0.5)), fill: PerElement(2))],
    walls: [(name: "floor", path: [(0.0, 0.0), (1.2, 0.0)], law: PenaltyCoulomb(friction_angle: 20.0))],
    time: (t_end: 0.01, dt: Courant(0.5)),
)"#
        ));
        let floor = &b.solver.walls()[0];
        let mut nodes: Vec<(f64, f64)> = floor
            .nodes()
            .iter()
            .map(|n| (n.arc_length, n.length))
            .collect();
        nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
        nodes[1..nodes.len() - 1]
            .iter()
            .map(|n| n.1)
            .collect::<Vec<f64>>()
    };
    let split = lengths(false);
    assert!(
        split.iter().any(|l| (l - 0.08).abs() > 1e-9),
        "the default mesh left the floor even: {split:?}"
    );
    let even = lengths(true);
    assert_eq!(even.len(), 14, "{even:?}");
    assert!(even.iter().all(|l| (l - 0.08).abs() < 1e-12), "{even:?}");
}
