//! Verification problems with analytical answers (docs/scenarios.md), run from
//! the shipped scenario files in `scenarios/verification/`.

use std::collections::HashMap;
use std::path::PathBuf;

use mpm_io::{Built, MaterialRegistry};

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/verification")
        .join(name)
}

fn load(name: &str) -> Built {
    mpm_io::load(&scenario(name), &MaterialRegistry::with_builtin())
        .unwrap_or_else(|e| panic!("{e}"))
        .0
}

fn run_to_end(b: &mut Built) {
    let steps = b.info.steps;
    for _ in 0..steps {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
    }
}

/// Particle id → initial position.
fn initial_positions(b: &Built) -> HashMap<u32, (f64, f64)> {
    let mut m = HashMap::new();
    for g in b.solver.groups() {
        let p = g.particles();
        for i in 0..p.len() {
            m.insert(p.id[i], (p.position[i].x, p.position[i].y));
        }
    }
    m
}

/// Self-weight column at rest: σ_yy = −ρ g (H − Y) with Y the initial
/// height (the weight above a point does not change as the column settles),
/// σ_xx = ν/(1−ν) σ_yy. Averaged over the particles whose initial height is
/// within 0.1 m of mid-height.
fn check_column(file: &str) {
    check_column_built(file, load(file));
}

/// [`check_column`] on the grid of quads with `elements` (the shipped
/// column's mesh, its cells kept as quads), run to 5 s rather than 3: on
/// quads the kinetic energy falls less steadily, as particles cross cell
/// edges while the column settles. Kinetic over strain energy at 1–6 s,
/// plane strain: triangles 7e-4, 2e-6, 7e-8, 8e-9, 4e-12, 2e-11;
/// bilinear 1e-2, 3e-5, 6e-5, 8e-7, 3e-7, 1e-8; uGIMP 6e-2, 4e-5,
/// 4e-4 (above the 1e-4 of "at rest"), 1e-6, 2e-6, 1e-8.
fn check_column_on_grid(file: &str, elements: &str) {
    let path = scenario(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let grid = text
        .replace("diagonal: Alternating)", &format!("elements: {elements})"))
        .replace("t_end: 3.0", "t_end: 5.0");
    assert_ne!(grid, text);
    let b = mpm_io::load_str(&grid, &path, &MaterialRegistry::with_builtin())
        .unwrap_or_else(|e| panic!("{e}"));
    let (nx, ny) = (4, 44);
    assert_eq!(
        (b.info.nodes, b.info.cells, b.quads.as_ref().map(Vec::len)),
        ((nx + 1) * (ny + 1), nx * ny, Some(nx * ny))
    );
    check_column_built(&format!("{file} on {elements}"), b);
}

fn check_column_built(file: &str, mut b: Built) {
    let y0 = initial_positions(&b);
    run_to_end(&mut b);
    let (rho, g, h, nu) = (1500.0, 9.81, 2.0, 0.3);
    let (mut syy, mut sxx, mut szz, mut expect, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for grp in b.solver.groups() {
        let p = grp.particles();
        for i in 0..p.len() {
            let y = y0[&p.id[i]].1;
            if (y - 1.0).abs() < 0.1 {
                syy += p.stress[i].yy;
                sxx += p.stress[i].xx;
                szz += p.stress[i].zz;
                expect += -rho * g * (h - y);
                n += 1.0;
            }
        }
    }
    let (syy, sxx, szz, expect) = (syy / n, sxx / n, szz / n, expect / n);
    let k0 = nu / (1.0 - nu);
    let e_yy = (syy - expect) / expect;
    let e_xx = (sxx - k0 * syy) / (k0 * syy);
    let e_zz = (szz - k0 * syy) / (k0 * syy);
    println!(
        "{file}: σ_yy = {syy:.1} Pa vs {expect:.1} ({:+.2} %), σ_xx/σ_yy = {:.4} vs {k0:.4} ({:+.2} %), σ_zz/σ_yy = {:.4} ({:+.2} %)",
        100.0 * e_yy,
        sxx / syy,
        100.0 * e_xx,
        szz / syy,
        100.0 * e_zz
    );
    assert!(e_yy.abs() < 0.03, "σ_yy off by {:.2} %", 100.0 * e_yy);
    assert!(e_xx.abs() < 0.05, "σ_xx off by {:.2} %", 100.0 * e_xx);
    assert!(e_zz.abs() < 0.05, "σ_zz off by {:.2} %", 100.0 * e_zz);
    // It is at rest: the kinetic energy is a negligible part of the strain
    // energy.
    let o = b.solver.observe();
    assert!(
        o.kinetic_energy < 1e-4 * o.strain_energy,
        "not at rest: {o:?}"
    );
}

#[test]
fn self_weight_column_plane_strain_matches_geostatic_stress() {
    check_column("self-weight-column.ron");
}

#[test]
fn self_weight_column_axisymmetric_matches_geostatic_stress() {
    check_column("self-weight-column-axisym.ron");
}

#[test]
fn self_weight_column_on_bilinear_quads_matches_geostatic_stress() {
    check_column_on_grid("self-weight-column.ron", "Bilinear");
}

#[test]
fn self_weight_column_on_gimp_quads_matches_geostatic_stress() {
    check_column_on_grid("self-weight-column.ron", "Gimp(2)");
    check_column_on_grid("self-weight-column-axisym.ron", "Gimp(2)");
}

/// Vibrating bar: the first period from the zero crossings of the centre
/// of mass velocity, T1 = 4 L / c = 10.0 s (within 1 %); with FLIP the
/// total energy drifts by less than 2 % over five periods.
#[test]
fn vibrating_bar_period_and_energy_with_flip() {
    let mut b = load("vibrating-bar.ron");
    let e0 = b.solver.observe().total_energy();
    let mut crossings = Vec::new();
    let mut prev = b.solver.observe();
    let mut max_drift: f64 = 0.0;
    for _ in 0..b.info.steps {
        b.solver.step().unwrap();
        let o = b.solver.observe();
        let (v0, v1) = (prev.centre_of_mass_velocity.x, o.centre_of_mass_velocity.x);
        if v0 > 0.0 && v1 <= 0.0 {
            crossings.push(prev.time + (o.time - prev.time) * v0 / (v0 - v1));
        }
        max_drift = max_drift.max(((o.total_energy() - e0) / e0).abs());
        prev = o;
    }
    assert!(crossings.len() >= 5, "crossings: {crossings:?}");
    let t1 = crossings[1] - crossings[0];
    let t_mean = (crossings[4] - crossings[0]) / 4.0;
    println!("vibrating bar: T1 = {t1:.5} s, mean over 4 periods {t_mean:.5} s, max energy drift {:.3} %", 100.0 * max_drift);
    assert!((t1 - 10.0).abs() < 0.1, "T1 = {t1}");
    assert!(max_drift < 0.02, "energy drift {max_drift}");
}

/// With PIC the same bar loses energy (the seed's velocity update is
/// dissipative): a contrast that shows the FLIP option does something.
#[test]
fn vibrating_bar_loses_energy_with_pic() {
    let text = std::fs::read_to_string(scenario("vibrating-bar.ron"))
        .unwrap()
        .replace("flip: 1.0", "flip: 0.0")
        .replace("t_end: 50.0", "t_end: 20.0");
    let mut b = mpm_io::load_str(
        &text,
        &scenario("vibrating-bar.ron"),
        &MaterialRegistry::with_builtin(),
    )
    .unwrap();
    let e0 = b.solver.observe().total_energy();
    run_to_end(&mut b);
    let loss = 1.0 - b.solver.observe().total_energy() / e0;
    println!(
        "vibrating bar, PIC: energy loss over 2 periods {:.2} %",
        100.0 * loss
    );
    assert!(loss > 0.05, "PIC should dissipate, lost {loss}");
}

/// The Lamé cylinder's σ_θ(a), σ_θ(b) and u_r(a) relative errors, for a
/// run of `b` at Poisson's ratio `nu`: the particle values are fitted to
/// σ_θ = A + B/r², u_r = C r + D/r by least squares and evaluated at
/// r = a, b. Plane strain along the axis, inner pressure p = 100 kPa,
/// E = 1e8 Pa: σ_θ = p a²/(b² − a²) (1 + b²/r²),
/// u_r = (1 + ν)/E p a²/(b² − a²) ((1 − 2ν) r + b²/r).
fn lame_errors(mut b: Built, nu: f64) -> [f64; 3] {
    let init = initial_positions(&b);
    run_to_end(&mut b);
    let (mut rows_s, mut rows_u) = (Vec::new(), Vec::new());
    for grp in b.solver.groups() {
        let p = grp.particles();
        for i in 0..p.len() {
            let r0 = init[&p.id[i]].0;
            let r = p.position[i].x;
            rows_s.push(([1.0, 1.0 / (r * r)], p.stress[i].zz));
            rows_u.push(([r0, 1.0 / r0], r - r0));
        }
    }
    let fit = |rows: &[([f64; 2], f64)]| {
        let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (x, y) in rows {
            a11 += x[0] * x[0];
            a12 += x[0] * x[1];
            a22 += x[1] * x[1];
            b1 += x[0] * y;
            b2 += x[1] * y;
        }
        let det = a11 * a22 - a12 * a12;
        ((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det)
    };
    let (sa, sb) = fit(&rows_s);
    let (ua, ub) = fit(&rows_u);
    let (a, bb, pressure, young) = (0.1, 0.2, 1e5, 1e8);
    let k = pressure * a * a / (bb * bb - a * a);
    let hoop = |r: f64| k * (1.0 + bb * bb / (r * r));
    let u_exact = (1.0 + nu) / young * k * ((1.0 - 2.0 * nu) * a + bb * bb / a);
    let e = |x: f64, y: f64| (x - y) / y;
    let errors = [
        e(sa + sb / (a * a), hoop(a)),
        e(sa + sb / (bb * bb), hoop(bb)),
        e(ua * a + ub / a, u_exact),
    ];
    println!(
        "Lamé (ν = {nu}): σ_θ(a) {:+.2} %, σ_θ(b) {:+.2} %, u_r(a) {:+.2} % (u_r(a) = {u_exact:.5e} m)",
        100.0 * errors[0],
        100.0 * errors[1],
        100.0 * errors[2]
    );
    errors
}

/// Lamé cylinder at ν = 0.3 (E = 1e8 Pa, small strain; see the scenario
/// file for E = 1e7): σ_θ(a) = 166 667 Pa, σ_θ(b) = 66 667 Pa,
/// u_r(a) = 1.9067e-4 m, each within 3 %.
#[test]
fn lame_cylinder_hoop_stress_and_displacement() {
    for err in lame_errors(load("lame-cylinder.ron"), 0.3) {
        assert!(err.abs() < 0.03);
    }
}

/// The nearly incompressible Lamé cylinder (ν = 0.499) locks with the
/// element's own volumetric strain, and the nodal average cures it: within
/// 3 % with `NodalAverage`, while with `Element` (the same file with the
/// one option changed) the pressure checkerboards and the fitted σ_θ miss
/// by more than 10 % (measured: +21 % at a, −26 % at b).
#[test]
fn nearly_incompressible_lame_cylinder_needs_the_nodal_average() {
    let file = scenario("lame-cylinder-incompressible.ron");
    let text = std::fs::read_to_string(&file).unwrap();
    let registry = MaterialRegistry::with_builtin();
    let averaged = mpm_io::load_str(&text, &file, &registry).unwrap();
    for err in lame_errors(averaged, 0.499) {
        assert!(err.abs() < 0.03);
    }
    let element = text.replace("volumetric: NodalAverage", "volumetric: Element");
    assert_ne!(element, text);
    let locked = mpm_io::load_str(&element, &file, &registry).unwrap();
    let errors = lame_errors(locked, 0.499);
    assert!(
        errors[0].abs() > 0.10 && errors[1].abs() > 0.10,
        "expected locking, got {errors:?}"
    );
}

/// Free fall: with symplectic Euler the centre of mass after n steps has
/// fallen exactly g Δt² n(n+1)/2 = g t_n t_(n+1)/2 (→ g t²/2 as Δt → 0);
/// asserted to 1e-9 relative at every step, with the mass unchanged to the
/// last bit.
#[test]
fn free_fall_follows_gravity_and_conserves_mass() {
    let mut b = load("free-fall.ron");
    let o0 = b.solver.observe();
    let dt = b.solver.dt();
    for n in 1..=b.info.steps {
        b.solver.step().unwrap();
        let o = b.solver.observe();
        let expected = 9.81 * dt * dt * (n * (n + 1)) as f64 / 2.0;
        let fallen = o0.centre_of_mass.y - o.centre_of_mass.y;
        assert!(
            ((fallen - expected) / expected).abs() < 1e-9,
            "step {n}: {fallen} vs {expected}"
        );
        assert!((o.centre_of_mass.x - o0.centre_of_mass.x).abs() < 1e-12);
        assert_eq!(o.mass, o0.mass);
    }
    let t = b.solver.time();
    let fallen = o0.centre_of_mass.y - b.solver.observe().centre_of_mass.y;
    println!(
        "free fall: fell {fallen:.6} m in {t} s; g t²/2 = {:.6} m (differs by Δt/t = {:.2} %, the integrator's O(Δt))",
        9.81 * t * t / 2.0,
        100.0 * (fallen / (9.81 * t * t / 2.0) - 1.0)
    );
}

/// The same scenario run twice on the same thread count gives bit-identical
/// results (deterministic parallel scatter).
#[test]
fn runs_are_deterministic_for_a_thread_count() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let run = || {
        pool.install(|| {
            let mut b = load("self-weight-column.ron");
            for _ in 0..200 {
                b.solver.step().unwrap();
            }
            let p = b.solver.groups()[0].particles().clone();
            (p.position, p.stress)
        })
    };
    assert_eq!(run(), run());
}
