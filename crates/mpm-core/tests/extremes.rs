//! Stability at the extremes of the particle layout (issue 14, item 4):
//! the critical time step when every particle of an element sits close to
//! one of its edges, so that the opposite node carries almost no mass.
//!
//! With linear triangles a node's stiffness `Σ V_P ∇N_I · D ∇N_I` does not
//! depend on where in the element the particles are, but its lumped mass
//! `Σ M_P N_I(X_P)` does: particles at a fraction `ε` of the height from
//! the edge opposite node `I` give it a mass `∝ ε`, and that node's own
//! frequency grows as `1/√ε`. The test measures by bisection the largest
//! stable Courant number `C = Δt c / h_min` there and checks that the
//! step the scenarios allow (`Fixed` up to the limit `h_min / c`, i.e.
//! `C ≤ 1`, the default scheme MUSL) is safe against it.
//!
//! And the stability check itself: a value that is not finite stops the
//! step it appears in, naming the step, the particle and what is wrong.

use mpm_constitutive::{LinearElastic, Sym3};
use mpm_core::{
    Group, Instability, NodeConstraints, ParticleInit, PlaneStrain, Scheme, Simulation,
    SolverParams, StepError, Vec2,
};
use mpm_mesh::{rectangle, Diagonal, Mesh, TriMesh};

const RHO: f64 = 1500.0;

/// Three particles per cell of `mesh`, all at distance `eps × height` from
/// the cell's edge opposite its first node (barycentric `(ε, …)`), spread
/// along that edge; each a third of the cell. Velocities are a fixed
/// pseudo-random field of amplitude 1 mm/s (it excites every mode, the
/// highest included).
fn particles(mesh: &TriMesh, eps: f64) -> Vec<ParticleInit> {
    let mut out = Vec::new();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut noise = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for c in 0..mesh.cell_count() as u32 {
        let [a, b, d] = mesh.cell_nodes(c);
        for s in [0.2, 0.5, 0.8] {
            let rest = 1.0 - eps;
            let x = a * eps + b * (rest * s) + d * (rest * (1.0 - s));
            let volume = mesh.cell_area(c) / 3.0;
            out.push(ParticleInit {
                position: x,
                velocity: Vec2::new(noise(), noise()) * 1e-3,
                mass: RHO * volume,
                volume,
                stress: Sym3::ZERO,
                layer: 0,
            });
        }
    }
    out
}

/// Whether 600 steps of `courant × h_min / c` on a free elastic square of
/// 4 × 4 cells (no gravity) keep the kinetic plus strain energy below
/// twice its start (an unstable mode grows by orders of magnitude in that
/// many steps; a stable one exchanges energy without growth) and stop
/// with no error.
fn stable(scheme: Scheme, eps: f64, courant: f64) -> bool {
    let mut sim = square(scheme, eps);
    let dt = sim.stable_dt(courant);
    sim.set_dt(dt);
    let e0 = sim.observe().kinetic_energy;
    for _ in 0..600 {
        if sim.step().is_err() {
            return false;
        }
    }
    let o = sim.observe();
    o.kinetic_energy + o.strain_energy < 2.0 * e0
}

/// The free elastic square of 4 × 4 cells of [`particles`] at `eps`.
fn square(scheme: Scheme, eps: f64) -> Simulation<PlaneStrain, TriMesh> {
    let mesh = rectangle(0.0, 0.0, 1.0, 1.0, 4, 4, Diagonal::Alternating).unwrap();
    let params = SolverParams {
        gravity: Vec2::zeros(),
        scheme,
        ..SolverParams::default()
    };
    let n = mesh.node_count();
    let mut sim =
        Simulation::<PlaneStrain, TriMesh>::new(mesh.clone(), params, NodeConstraints::new(n))
            .unwrap();
    let g = sim.add_group(Box::new(Group::new(
        LinearElastic::new(1e6, 0.3).unwrap(),
        0,
    )));
    sim.add_particles(g, &particles(&mesh, eps)).unwrap();
    sim.set_dt(sim.stable_dt(0.5));
    sim
}

/// The largest stable Courant number in `(0, 2]`, to 1 % by bisection
/// (stability is taken as monotone in the step).
fn critical_courant(scheme: Scheme, eps: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 2.0);
    if stable(scheme, eps, hi) {
        return hi;
    }
    while hi - lo > 0.01 {
        let mid = 0.5 * (lo + hi);
        if stable(scheme, eps, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Measured: MUSL (the default scheme) is stable up to C ≥ 2 (the
/// bisection's ceiling) with the particles on the centroid's line
/// (ε = 1/3), 1.73 at ε = 0.1 and 1.30 at ε = 0.01; USL up to 0.84, 0.63
/// and 0.24. The scenarios refuse a fixed step above `C = 1` (the limit
/// `h_min/c`) and the shipped ones run at `C ≤ 0.5`: with the default
/// scheme that is safe, by a margin of 30 % at ε = 0.01. With USL it is
/// not, however well the particles are spread (module docs of this file,
/// docs/extremes.md). The test asks that MUSL stays stable at `C = 1` with
/// every particle at 1 % of the height from an edge, and that the
/// bisection finds its limit above 1 (to its 1 %).
#[test]
fn particles_gathered_at_an_edge_keep_the_default_step_stable() {
    for eps in [1.0 / 3.0, 0.1, 0.01] {
        let musl = critical_courant(Scheme::Musl, eps);
        let usl = critical_courant(Scheme::Usl, eps);
        println!("ε = {eps:.3}: critical Courant number MUSL {musl:.3}, USL {usl:.3}");
        assert!(musl > 1.0, "ε = {eps}: MUSL unstable above C = {musl}");
    }
    assert!(stable(Scheme::Musl, 0.01, 1.0));
}

/// A velocity, position or stress that is not finite — put into one
/// particle after ten good steps — stops the next step with `Unstable`,
/// naming that step and what is not finite (every such field of the
/// particle named). A spoiled value spreads
/// through the particle's nodes to its neighbours within the step (here
/// to the whole small body, so the particle named is the first, 0); in a
/// run, where a value goes bad inside a step, the check at that step's
/// end names the particle it went bad in. A NaN position is caught before
/// the mesh would call the particle lost.
#[test]
fn a_value_that_is_not_finite_stops_the_step_it_appears_in() {
    type Spoil = fn(&mut mpm_core::Particles);
    let spoil: [(&str, Spoil); 4] = [
        ("velocity", |p| p.velocity[7].x = f64::NAN),
        ("velocity", |p| p.velocity[7].y = f64::INFINITY),
        ("position", |p| p.position[7].x = f64::NAN),
        ("stress", |p| p.stress[7].xy = f64::NAN),
    ];
    for (what, spoil) in spoil {
        let mut sim = square(Scheme::Musl, 1.0 / 3.0);
        for _ in 0..10 {
            sim.step().unwrap();
        }
        spoil(sim.groups_mut()[0].particles_mut());
        match sim.step() {
            Err(StepError::Unstable {
                step: 11,
                reason,
                particle,
                ..
            }) => {
                println!("{what}: particle {particle}: {reason}");
                // The value spreads to the whole body within the step, so
                // the particle named (the first) may have another field
                // spoiled than the one set.
                assert!(
                    matches!(reason, Instability::NotFinite { .. }),
                    "{what}: {reason:?}"
                );
                assert!(
                    reason.to_string().contains("not finite"),
                    "{what}: {reason}"
                );
            }
            other => panic!("{what}: {other:?}"),
        }
    }
}
