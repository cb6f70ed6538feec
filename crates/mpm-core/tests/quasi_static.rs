//! The quasi-static initial state (`quasi_static.rs`) against closed
//! forms: an elastic column under its own weight, a Drucker–Prager bin
//! with frictional walls against Janssen.

use mpm_constitutive::{DruckerPragerParams, LinearElastic, Sym3};
use mpm_contact::{PenaltyCoulomb, Wall};
use mpm_core::{
    Axisymmetric, Group, Kinematics, NodeConstraints, ParticleInit, PlaneStrain, QuasiStatic,
    QuasiStaticError, QuasiStaticReport, Simulation, SolverParams, Vec2,
};
use mpm_mesh::{rectangle, Diagonal, Mesh, TriMesh};

const RHO: f64 = 1500.0;
const G: f64 = 9.81;

/// Three particles in each cell of `mesh` below `height`, at the cell's
/// three-point Gauss points (barycentric `(2/3, 1/6, 1/6)` and its
/// permutations), each a third of the cell.
fn fill<K: Kinematics>(mesh: &TriMesh, height: f64) -> Vec<ParticleInit> {
    let mut v = Vec::new();
    for c in 0..mesh.cell_count() as u32 {
        if mesh.centroid(c).y > height {
            continue;
        }
        let [a, b, d] = mesh.cell_nodes(c);
        for w in [[4.0, 1.0, 1.0], [1.0, 4.0, 1.0], [1.0, 1.0, 4.0]] {
            let x = (a * w[0] + b * w[1] + d * w[2]) / 6.0;
            let volume = K::volume_of_area(mesh.cell_area(c) / 3.0, x);
            v.push(ParticleInit {
                position: x,
                velocity: Vec2::zeros(),
                mass: RHO * volume,
                volume,
                stress: Sym3::ZERO,
                layer: 0,
            });
        }
    }
    v
}

fn params() -> SolverParams {
    SolverParams {
        gravity: Vec2::new(0.0, -G),
        ..SolverParams::default()
    }
}

/// A laterally confined elastic column (rollers on the sides, fixed
/// bottom) under its own weight: `σ_yy = −ρ g (H − y)` and
/// `σ_xx = σ_zz = ν/(1−ν) σ_yy` (no lateral strain). Each particle's
/// stress is its cell's, constant in a linear triangle, so the test reads
/// it at the cell's centroid: within 1 % of `ρ g H` (the solution is
/// linear and the triangles represent it to the mesh's resolution; their
/// centroids lie at the heights the cells average over).
fn column<K: Kinematics>() {
    let (w, height, nu) = (0.4, 2.0, 0.3);
    let mesh = rectangle(0.0, 0.0, w, height, 4, 20, Diagonal::Alternating).unwrap();
    let mut c = NodeConstraints::new(mesh.node_count());
    for (k, x) in mesh.nodes().iter().enumerate() {
        if x.y.abs() < 1e-9 {
            c.fix(k);
        }
        if x.x.abs() < 1e-9 || (x.x - w).abs() < 1e-9 {
            c.fix_x(k);
        }
    }
    let mut sim = Simulation::<K, TriMesh>::new(mesh.clone(), params(), c).unwrap();
    let g = sim.add_group(Box::new(Group::new(
        LinearElastic::new(1e7, nu).unwrap(),
        0,
    )));
    sim.add_particles(g, &fill::<K>(&mesh, height)).unwrap();
    let report = sim.settle(&QuasiStatic::default(), &[]).unwrap();
    assert_eq!(report.increments.len(), 5);
    for inc in &report.increments {
        assert!(*inc.residuals.last().unwrap() < 1e-8, "{inc:?}");
    }
    let p = sim.groups()[0].particles();
    let scale = RHO * G * height;
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..p.len() {
        let y = mesh.centroid(p.cell[i]).y;
        let s = p.stress[i];
        let want = -RHO * G * (height - y);
        worst.0 = worst.0.max((s.yy - want).abs() / scale);
        worst.1 = worst.1.max((s.xx - nu / (1.0 - nu) * s.yy).abs() / scale);
        worst.1 = worst.1.max((s.zz - s.xx).abs() / scale);
    }
    assert!(
        worst.0 < 0.01,
        "σ_yy off by {:.3} % of ρgH",
        100.0 * worst.0
    );
    assert!(
        worst.1 < 0.01,
        "σ_xx, σ_zz against ν/(1−ν) σ_yy off by {:.3} % of ρgH",
        100.0 * worst.1
    );
    println!(
        "worst: σ_yy {:.3} %, σ_xx and σ_zz {:.3} % of ρgH",
        100.0 * worst.0,
        100.0 * worst.1
    );
}

#[test]
fn elastic_column_under_self_weight_plane_strain() {
    column::<PlaneStrain>();
}

#[test]
fn elastic_column_under_self_weight_axisymmetric() {
    column::<Axisymmetric>();
}

/// A Drucker–Prager fill in a plane bin 1 m wide and 3 m high with rough
/// vertical walls (wall friction 20°) on a fixed floor: the mean wall
/// pressure over the lower half within 10 % of Janssen's
/// `σ_h = K ρ g R/(μK) (1 − e^{−μ K z/R})` with `R` the half-width and
/// `K` the ratio the solve itself gives in the bin's middle at mid-depth.
#[test]
fn plastic_bin_with_friction_walls_follows_janssen() {
    let (mut sim, w) = plastic_bin();
    let report = match sim.settle(&QuasiStatic::default(), &[]) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    check_janssen(&sim, &report, w);
}

/// An increment that cannot reach its tolerance is halved up to
/// `max_halvings` times, then the solve stops with the increment, its last
/// residuals and the advice; the particles keep no state from it.
#[test]
fn an_increment_that_does_not_converge_is_halved_then_reported() {
    let (mut sim, _) = plastic_bin();
    let qs = QuasiStatic {
        tolerance: 1e-30, // below round-off: never met
        max_iterations: 20,
        max_halvings: 2,
        ..QuasiStatic::default()
    };
    match sim.settle(&qs, &[]) {
        Err(e @ QuasiStaticError::NotConverged { load, halvings, .. }) => {
            println!("{e}");
            assert_eq!(halvings, 2);
            assert!(
                (load - 0.05).abs() < 1e-12,
                "the first increment halved twice: {load}"
            );
            let m = e.to_string();
            assert!(m.contains("last ones: ") && m.contains("tolerance"), "{m}");
            assert!(m.contains("at the node at ("), "names where: {m}");
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    let p = sim.groups()[0].particles();
    assert!(
        p.stress.iter().all(|s| *s == Sym3::ZERO),
        "a failed solve left stresses behind"
    );
}

/// A Drucker–Prager fill 3 m deep in a bin 1 m wide (no walls yet), its
/// floor's nodes fixed if `fix_floor`; the mesh.
fn dp_bin(fix_floor: bool) -> (Simulation<PlaneStrain, TriMesh>, TriMesh) {
    let mesh = rectangle(0.0, 0.0, 1.0, 3.3, 10, 33, Diagonal::Alternating).unwrap();
    let mut c = NodeConstraints::new(mesh.node_count());
    for (k, x) in mesh.nodes().iter().enumerate() {
        if fix_floor && x.y.abs() < 1e-9 {
            c.fix(k);
        }
    }
    let mut sim = Simulation::<PlaneStrain, TriMesh>::new(mesh.clone(), params(), c).unwrap();
    let dp = DruckerPragerParams {
        young: 1e6,
        poisson: 0.3,
        friction_angle: 30.0,
    }
    .build()
    .unwrap();
    let g = sim.add_group(Box::new(Group::new(dp, 0)));
    sim.add_particles(g, &fill::<PlaneStrain>(&mesh, 3.0))
        .unwrap();
    (sim, mesh)
}

/// The Drucker–Prager bin of `plastic_bin_with_friction_walls_follows_janssen`, and its width.
fn plastic_bin() -> (Simulation<PlaneStrain, TriMesh>, f64) {
    let (w, height) = (1.0, 3.0);
    let (mut sim, mesh) = dp_bin(true);
    let mu = 20f64.to_radians().tan();
    for (name, xw) in [("left", 0.0), ("right", w)] {
        let line = [Vec2::new(xw, 0.0), Vec2::new(xw, height + 0.3)];
        let wall = Wall::on_mesh::<PlaneStrain>(
            name,
            PenaltyCoulomb::new(mu, 1.0).unwrap(),
            &mesh,
            &line,
            1e-6,
        )
        .unwrap();
        sim.add_wall(Box::new(wall));
    }
    (sim, w)
}

fn check_janssen(sim: &Simulation<PlaneStrain, TriMesh>, report: &QuasiStaticReport, w: f64) {
    let (height, mu) = (3.0, 20f64.to_radians().tan());
    for inc in &report.increments {
        assert!(*inc.residuals.last().unwrap() < 1e-8, "{inc:?}");
    }
    println!(
        "iterations per increment: {:?}, {:.3} s",
        report
            .increments
            .iter()
            .map(|i| i.iterations)
            .collect::<Vec<_>>(),
        report.seconds
    );
    // K from the solve: σ_xx/σ_yy of the particles near the centre line at mid-depth.
    let p = sim.groups()[0].particles();
    let mid: Vec<Sym3> = (0..p.len())
        .filter(|&i| (p.position[i].x - 0.5 * w).abs() < 0.1 && (p.position[i].y - 1.5).abs() < 0.2)
        .map(|i| p.stress[i])
        .collect();
    let k = mid.iter().map(|s| s.xx / s.yy).sum::<f64>() / mid.len() as f64;
    // Wall pressure over the lower half, from the left wall's normal forces.
    let wall = &sim.walls()[0];
    let (mut sum, mut janssen, mut n) = (0.0, 0.0, 0);
    for (e, f) in wall.nodes().iter().zip(&report.wall_forces[0]) {
        let z = height - e.position.y;
        if e.position.y > 0.05 && e.position.y < 0.5 * height {
            sum += -f.normal / e.area;
            let r = 0.5 * w;
            janssen += k * RHO * G * r / (mu * k) * (1.0 - (-mu * k * z / r).exp());
            n += 1;
        }
    }
    let (mean, want) = (sum / n as f64, janssen / n as f64);
    println!("K = {k:.3}, mean wall pressure {mean:.1} Pa against Janssen's {want:.1} Pa");
    assert!((mean - want).abs() < 0.1 * want, "{mean} against {want}");
}

/// The bin of `plastic_bin` standing on a friction floor instead of fixed
/// nodes: its two bottom corners are nodes the floor and a side wall
/// share. At rest the two normals hold such a node, so neither entry's
/// friction acts there (the static form of the dynamic pass's normals
/// first); before, the floor's tangential spring took a share of the push
/// into the side wall. Elsewhere the floor's friction acts, and the walls
/// carry the weight.
#[test]
fn a_bin_corner_is_held_by_the_two_normals_and_no_friction() {
    let (w, height) = (1.0, 3.0);
    let (mut sim, mesh) = dp_bin(false);
    let mu = 20f64.to_radians().tan();
    let lines = [
        ("floor", [Vec2::new(0.0, 0.0), Vec2::new(w, 0.0)]),
        ("left", [Vec2::new(0.0, 0.0), Vec2::new(0.0, height + 0.3)]),
        ("right", [Vec2::new(w, 0.0), Vec2::new(w, height + 0.3)]),
    ];
    for (name, line) in lines {
        let law = PenaltyCoulomb::new(mu, 1.0).unwrap();
        let wall = Wall::on_mesh::<PlaneStrain>(name, law, &mesh, &line, 1e-6).unwrap();
        sim.add_wall(Box::new(wall));
    }
    let report = sim
        .settle(&QuasiStatic::default(), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    let weight: f64 = sim.groups()[0].particles().mass.iter().sum::<f64>() * G;
    let mut up = 0.0;
    let mut floor_friction = 0.0f64;
    for (k, wall) in sim.walls().iter().enumerate() {
        for (e, f) in wall.nodes().iter().zip(&report.wall_forces[k]) {
            up += f.vector(e.normal).y;
            let corner = e.position.y == 0.0 && (e.position.x == 0.0 || e.position.x == w);
            if corner {
                assert!(
                    f.tangential == 0.0,
                    "{} at ({}, {}): {f:?}",
                    wall.name(),
                    e.position.x,
                    e.position.y
                );
                assert!(f.normal < 0.0, "{}: the corner presses: {f:?}", wall.name());
            } else if k == 0 {
                floor_friction = floor_friction.max(f.tangential.abs());
            }
        }
    }
    println!("weight {weight:.1} N, walls {up:.1} N, floor friction up to {floor_friction:.1} N");
    assert!((up - weight).abs() < 1e-6 * weight, "{up} against {weight}");
    assert!(
        floor_friction > 1.0,
        "the floor's friction acts away from the corners"
    );
}
