//! Extreme parameters and states, one test each (issue 3). Each asserts a
//! number with its tolerance and source, or finiteness where only that is
//! defined.

use mpm_constitutive::*;

const SIGMA3: f64 = 1e5;

fn dp(poisson: f64, friction_angle: f64) -> DruckerPrager {
    DruckerPragerParams {
        young: 1e7,
        poisson,
        friction_angle,
    }
    .build()
    .unwrap()
}

fn triaxial_q_f(law: &impl Material, axial_strain: f64) -> f64 {
    let rows = run_path(
        law,
        &PathSpec::new(
            Path::Triaxial {
                confining: SIGMA3,
                axial_strain,
                rate: 1.0,
            },
            1000,
        ),
    );
    rows.last().unwrap().q
}

fn q_f_formula(m: f64) -> f64 {
    // docs/scenarios.md, Drucker–Prager single point.
    3.0 * m * SIGMA3 / (3.0 - m)
}

#[test]
fn dp_friction_angle_half_degree() {
    // m = 18 sin 0.5°/(9 − sin² 0.5°) = 0.0174532; q_f = 1755.54 Pa
    // (hand value); 0.5 %.
    let law = dp(0.3, 0.5);
    assert!((law.m - 0.0174532).abs() < 1e-7);
    let q = triaxial_q_f(&law, 0.01);
    assert!((q / q_f_formula(law.m) - 1.0).abs() < 5e-3, "{q}");
    assert!((q / 1755.54 - 1.0).abs() < 5e-3, "{q}");
}

#[test]
fn dp_friction_angle_sixty_degrees() {
    // m = 18 sin 60°/(9 − 3/4) = 1.889510; q_f = 510.42 kPa; 0.5 %.
    let law = dp(0.3, 60.0);
    assert!((law.m - 1.889510).abs() < 1e-6);
    let q = triaxial_q_f(&law, 0.2);
    assert!((q / q_f_formula(law.m) - 1.0).abs() < 5e-3, "{q}");
}

#[test]
fn dp_nearly_incompressible_poisson_ratio() {
    // ν = 0.499: K/G = 2(1+ν)/(3(1−2ν)) ≈ 500, the lateral iteration must
    // still hold σ_r; q_f as the formula (0.5 %), elastic volume change
    // ε_v = (1−2ν)/E · (Δσ_a) ≈ 3e-5 at most, and zero once plastic.
    let law = dp(0.499, 29.38);
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::Triaxial {
                confining: SIGMA3,
                axial_strain: 0.05,
                rate: 1.0,
            },
            1000,
        ),
    );
    let last = rows.last().unwrap();
    assert!((last.q / q_f_formula(law.m) - 1.0).abs() < 5e-3);
    assert!((last.sigma_radial - SIGMA3).abs() < 1e-4);
    assert!(last.strain_vol.abs() < 1e-4, "{}", last.strain_vol);
    assert!(LinearElasticParams {
        young: 1e6,
        poisson: 0.499
    }
    .build()
    .is_ok());
}

#[test]
fn a_strain_increment_jumping_across_the_apex_gives_stress_free_state() {
    // From σ = −100 kPa I a large extension puts p_tr < 0: Drucker–Prager
    // and Perzyna return σ = 0 (docs/equations.md step 4), Kolymbas opens
    // (tr σ ≥ 0), the filling model's pressure drops to p_el ≥ 0.
    let start = Sym3::isotropic(-SIGMA3);
    let jump = Sym3::new(0.05, 0.01, 0.02, 0.03);
    let mut s = start;
    assert_eq!(
        dp(0.3, 30.0).update(&mut (), &mut s, &jump, 1e-3),
        Update::Apex
    );
    assert_eq!(s, Sym3::ZERO);
    let pz = PerzynaParams {
        young: 1e7,
        poisson: 0.3,
        friction_angle: 30.0,
        fluidity: 50.0,
        exponent: 1.0,
    }
    .build()
    .unwrap();
    let mut s = start;
    assert_eq!(pz.update(&mut (), &mut s, &jump, 1e-3), Update::Apex);
    assert_eq!(s, Sym3::ZERO);
    // Kolymbas unloads exponentially (per component +170 p a under d = aI):
    // a moderate jump only approaches the apex; one beyond what the capped
    // sub-steps can follow (each sub-step multiplies p by 1 − 1.7) opens it.
    let k = KolymbasParams::seed().build().unwrap();
    let mut s = start;
    k.update(&mut (), &mut s, &jump, 1e-3);
    assert!(s.is_finite() && s.pressure() > 0.0 && s.pressure() < 0.1 * SIGMA3);
    let mut s = start;
    assert_eq!(
        k.update(&mut (), &mut s, &Sym3::isotropic(10.0), 1e-3),
        Update::Apex
    );
    assert_eq!(s, Sym3::ZERO);
    // And back: compacting again, Drucker–Prager picks up pressure K tr Δε.
    let law = dp(0.3, 30.0);
    let mut s = Sym3::ZERO;
    assert_eq!(
        law.update(&mut (), &mut s, &Sym3::isotropic(-1e-4), 1e-3),
        Update::Elastic
    );
    assert!((s.pressure() - law.elasticity.bulk() * 3e-4).abs() < 1e-6);
    let f = FillingParams::seed().build().unwrap();
    let mut st = FillingState { eps_vol: 0.0 };
    let mut s = Sym3::isotropic(-600.0);
    f.update(&mut st, &mut s, &Sym3::isotropic(0.05), 1e-3);
    assert!(s.is_finite() && s.pressure() >= 0.0);
    assert!((s.pressure() - f.elastic_pressure(0.15)).abs() < 1e-12);
}

fn perzyna_simple_shear(fluidity: f64, exponent: f64, gamma_dot: f64) -> (f64, f64) {
    let law = PerzynaParams {
        young: 1e9,
        poisson: 0.3,
        friction_angle: 29.38,
        fluidity,
        exponent,
    }
    .build()
    .unwrap();
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::SimpleShear {
                confining: SIGMA3,
                shear_strain: 0.05,
                rate: gamma_dot,
            },
            1000,
        ),
    );
    let last = rows.last().unwrap();
    (
        last.q / (law.m * last.p),
        gamma_dot / 3f64.sqrt() / fluidity,
    )
}

#[test]
fn perzyna_exponent_ten_steady_shearing() {
    // Steady state (see verification.rs): Φ = ε̇_eq/γ, so
    // q/(m p) = 1 + (ε̇_eq/γ)^(1/N); N = 10 exercises the Newton solver. 1 %.
    let (ratio, x) = perzyna_simple_shear(50.0, 10.0, 20.0);
    let expect = 1.0 + x.powf(0.1);
    println!("Perzyna N = 10: q/(m p) = {ratio:.5}, expected {expect:.5}");
    assert!((ratio / expect - 1.0).abs() < 1e-2, "{ratio} vs {expect}");
}

#[test]
fn perzyna_tiny_fluidity_is_nearly_elastic() {
    // γ = 1e-6 1/s: a = 3GΔtγ ≈ 1e-3 Pa against overstresses of 1e5 Pa: the
    // drained triaxial test follows the Hookean line q = E ε_a (rel 1e-3).
    let law = PerzynaParams {
        young: 1e7,
        poisson: 0.3,
        friction_angle: 29.38,
        fluidity: 1e-6,
        exponent: 1.0,
    }
    .build()
    .unwrap();
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::Triaxial {
                confining: SIGMA3,
                axial_strain: 0.05,
                rate: 1.0,
            },
            500,
        ),
    );
    let last = rows.last().unwrap();
    assert!((last.q / (1e7 * 0.05) - 1.0).abs() < 1e-3, "{}", last.q);
}

#[test]
fn perzyna_huge_fluidity_any_exponent_is_on_the_cone() {
    // γ = 1e12: a single strongly yielding step lands on the cone to the
    // accuracy the overstress allows, (q − m p)/(m p) ≈ (y_tr/a)^(1/N) with
    // a ≈ 1e16 Pa: ≈ 1e-11 for N = 1, 1e-22 for N = ½, 0.08 for N = 10.
    for (n, tol) in [(1.0, 1e-9), (0.5, 1e-9), (10.0, 0.1)] {
        let law = PerzynaParams {
            young: 1e7,
            poisson: 0.3,
            friction_angle: 29.38,
            fluidity: 1e12,
            exponent: n,
        }
        .build()
        .unwrap();
        let mut s = Sym3::isotropic(-SIGMA3);
        law.update(&mut (), &mut s, &Sym3::new(0.01, -0.02, 0.01, 0.0), 1e-3);
        let over = s.q() / (law.m * s.pressure()) - 1.0;
        assert!(
            s.is_finite() && (-1e-12..tol).contains(&over),
            "N = {n}: Φ^(1/N) = {over}"
        );
    }
}

#[test]
fn kolymbas_from_a_nearly_stress_free_state() {
    // Seed eq. 16 is homogeneous of degree one in σ: isotropic compression
    // from p = 1e-6 Pa (no floor) multiplies p by the same factor as from
    // 10 kPa, exp(67.24 ε_v) (rel 1e-9); with the default 1 Pa floor the
    // point is lifted to 1 Pa and then grows by that factor (rel 1e-3).
    let no_floor = KolymbasParams {
        floor_pressure: 0.0,
        ..KolymbasParams::seed()
    }
    .build()
    .unwrap();
    let path = |p0: f64| {
        PathSpec::new(
            Path::Isotropic {
                confining: p0,
                vol_strain: 0.02,
                rate: 1.0,
            },
            200,
        )
    };
    let tiny = run_path(&no_floor, &path(1e-6));
    let big = run_path(&no_floor, &path(1e4));
    let (gt, gb) = (tiny.last().unwrap().p / 1e-6, big.last().unwrap().p / 1e4);
    assert!(gt.is_finite() && gt > 3.0);
    assert!((gt / gb - 1.0).abs() < 1e-9);
    let floored = run_path(&KolymbasParams::seed().build().unwrap(), &path(1e-6));
    assert!((floored.last().unwrap().p / gb - 1.0).abs() < 1e-3);
    // A stress-free point without the floor stays stress-free.
    let mut s = Sym3::ZERO;
    assert_eq!(
        no_floor.update(&mut (), &mut s, &Sym3::isotropic(-1e-3), 1e-3),
        Update::Apex
    );
    assert_eq!(s, Sym3::ZERO);
    // A sheared point with almost no pressure (σσ/tr σ large) stays finite.
    let mut s = Sym3::new(-1e-9, -1e-9, -1e-9, 1e-3);
    no_floor.update(&mut (), &mut s, &Sym3::new(0.0, -1e-3, 0.0, 1e-3), 1e-3);
    assert!(s.is_finite());
}

#[test]
fn filling_at_eps_vol_plus_minus_half() {
    // Seed eq. 14 at ε_vol = ∓0.5: p = 600 exp(95 (1 − e^∓0.5)), i.e.
    // 1.0278e19 Pa and 1.0309e-24 Pa (rel 1e-9 against the direct formula);
    // updates and moduli stay finite and non-negative.
    let f = FillingParams::seed().build().unwrap();
    for eps in [-0.5, 0.5] {
        let direct = 600.0 * (95.0 * (1.0 - f64::exp(eps))).exp();
        let p = f.elastic_pressure(eps);
        assert!(
            (p / direct - 1.0).abs() < 1e-9,
            "ε = {eps}: {p} vs {direct}"
        );
        let mut st = FillingState { eps_vol: eps };
        let mut s = Sym3::isotropic(-p);
        let u = f.update(&mut st, &mut s, &Sym3::new(-1e-4, 1e-4, 0.0, 2e-4), 1e-3);
        assert!(s.is_finite(), "ε = {eps}: {s:?} ({u:?})");
        let (k, g) = (f.tangent_bulk(st.eps_vol), f.shear_modulus(st.eps_vol));
        assert!(k.is_finite() && k >= 0.0 && g.is_finite() && g >= 0.0);
        assert!(f.wave_speed(&st, &s, 1500.0).is_finite());
    }
    assert!((f.elastic_pressure(-0.5) / 1.0278e19 - 1.0).abs() < 1e-4);
    assert!((f.elastic_pressure(0.5) / 1.0309e-24 - 1.0).abs() < 1e-4);
    // Far beyond: the overflow guard keeps everything finite.
    for eps in [-1e3, -50.0, 50.0, 1e3] {
        let mut st = FillingState { eps_vol: eps };
        let mut s = Sym3::ZERO;
        f.update(&mut st, &mut s, &Sym3::new(-1e-3, 0.0, 0.0, 1e-3), 1e-3);
        assert!(
            s.is_finite() && f.wave_speed(&st, &s, 1500.0).is_finite(),
            "ε = {eps}"
        );
    }
}
