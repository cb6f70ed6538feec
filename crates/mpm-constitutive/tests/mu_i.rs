//! The μ(I) rheology (docs/equations.md §μ(I) rheology): the single-point
//! driver's steady simple shear gives `μ(I)` at five rates, the stress
//! stays on `τ = μ(I) p` while flowing, slow shearing is Drucker–Prager with
//! `μ_s`, no NaN as `p → 0`, objectivity under rigid rotation.

use mpm_constitutive::jaumann::rotate;
use mpm_constitutive::*;
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        ..ProptestConfig::default()
    }
}

/// Glass beads (Jop, Forterre & Pouliquen, Nature 441, 2006): μ_s = tan
/// 20.9°, μ_2 = tan 32.76°, I_0 = 0.279, d = 0.53 mm, ρ_s = 2450 kg/m³.
pub(crate) fn beads(young: f64) -> MuI {
    MuIParams {
        young,
        poisson: 0.3,
        mu_s: 20.9f64.to_radians().tan(),
        mu_2: 32.76f64.to_radians().tan(),
        i0: 0.279,
        grain_diameter: 0.53e-3,
        grain_density: 2450.0,
    }
    .build()
    .unwrap()
}

/// `τ = sqrt(½ s:s)`, the shear stress of the law (`|σ_xy|` in simple
/// shear), scaled so that tiny stresses do not underflow.
fn tau(s: &Sym3) -> f64 {
    let d = s.deviator();
    let m = [d.xx, d.yy, d.zz, d.xy]
        .iter()
        .fold(0.0f64, |a, x| a.max(x.abs()));
    if m == 0.0 {
        return 0.0;
    }
    let d = d * (1.0 / m);
    m * (0.5 * d.ddot(&d)).sqrt()
}

/// Steady constant-volume simple shear (`mpm element --path simple-shear`)
/// at five rates spanning `I` from 8e-4 to 0.8: the last row's `τ/p` and
/// `σ_xy/p` are `μ(I)` of the imposed rate to 1e-8 (relative). Stiff
/// grains (E = 1e8 Pa) at p = 1 kPa keep the elastic shear strain τ/G near
/// 1.6e-5, so that the Jaumann rotation turns the stress off the shear
/// direction by an angle α ≈ τ/G and the plastic rate differs from the
/// imposed one by ≈ α²/2 ≈ 1e-10, below the tolerance; a law that ignores
/// the rate (μ = μ_s) misses by up to 40 %.
#[test]
fn driver_reproduces_mu_of_i_at_five_shear_rates() {
    let law = beads(1e8);
    let confining = 1e3;
    for rate in [1.0, 10.0, 100.0, 300.0, 1000.0] {
        let rows = run_path(
            &law,
            &PathSpec::new(
                Path::SimpleShear {
                    confining,
                    shear_strain: 0.02,
                    rate,
                },
                2000,
            ),
        );
        let last = rows.last().unwrap();
        assert_eq!(last.update, Update::Plastic);
        assert!((last.p / confining - 1.0).abs() < 1e-12, "p = {}", last.p);
        let i = law.inertial_number(rate, last.p);
        let expect = law.mu(i);
        let by_tau = tau(&last.stress) / last.p;
        let by_xy = last.sigma_shear / last.p;
        println!(
            "γ̇ = {rate:6} 1/s: I = {i:.4e}, μ(I) = {expect:.10}, τ/p = {by_tau:.10}, σ_xy/p = {by_xy:.10}"
        );
        assert!((by_tau / expect - 1.0).abs() < 1e-8, "τ/p at {rate}");
        assert!((by_xy / expect - 1.0).abs() < 1e-8, "σ_xy/p at {rate}");
    }
}

/// A compressive stress: pressure in `[1 kPa, 1 MPa]` plus a deviator up to
/// `2 p` in each component.
fn compressive() -> impl Strategy<Value = Sym3> {
    (
        1e3f64..1e6,
        -2.0f64..2.0,
        -2.0f64..2.0,
        -2.0f64..2.0,
        -2.0f64..2.0,
    )
        .prop_map(|(p, a, b, c, d)| Sym3::new(a, b, c, d).deviator() * p - Sym3::isotropic(p))
}

fn strain(scale: f64) -> impl Strategy<Value = Sym3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_map(move |(a, b, c, d)| Sym3::new(a, b, c, d) * scale)
}

/// A μ(I) law with its parameters spread over grains from 0.1 mm to 10 mm.
fn law() -> impl Strategy<Value = MuI> {
    (
        5.0f64..8.0,
        0.1f64..0.8,
        0.01f64..0.5,
        0.05f64..1.0,
        -4.0f64..-2.0,
    )
        .prop_map(|(log_e, mu_s, dmu, i0, log_d)| {
            MuIParams {
                young: 10f64.powf(log_e),
                poisson: 0.3,
                mu_s,
                mu_2: mu_s + dmu,
                i0,
                grain_diameter: 10f64.powf(log_d),
                grain_density: 2500.0,
            }
            .build()
            .unwrap()
        })
}

fn check_objective(
    law: &MuI,
    s: Sym3,
    de: Sym3,
    dt: f64,
    theta: f64,
    tol: f64,
) -> Result<(), TestCaseError> {
    let r = (theta.cos(), theta.sin());
    let mut a = s;
    let ua = law.update(&mut (), &mut a, &de, dt);
    let mut b = rotate(&s, r);
    let ub = law.update(&mut (), &mut b, &rotate(&de, r), dt);
    prop_assert_eq!(ua, ub);
    let scale = a.norm().max(s.norm()).max(1.0);
    let err = (rotate(&a, r) - b).norm() / scale;
    prop_assert!(err <= tol, "err {err:e}, {ua:?}");
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    /// While flowing, the returned stress keeps `p`, keeps the trial
    /// deviator's direction, and lies on `τ = μ(I) p` with `I` from the
    /// plastic shear rate of the step, `γ̇_p = (τ_tr − τ)/(G Δt)` (relative
    /// 1e-9); an elastic step had its trial inside `τ ≤ μ_s p`.
    #[test]
    fn flowing_stress_stays_on_tau_equal_mu_of_i_p(
        law in law(), s in compressive(), de in strain(1e-2), log_dt in -7.0f64..0.0,
    ) {
        let dt = 10f64.powf(log_dt);
        let trial = s + law.elasticity.stress_increment(&de);
        let mut out = s;
        let u = law.update(&mut (), &mut out, &de, dt);
        let p = trial.pressure();
        match u {
            Update::Elastic => {
                prop_assert_eq!(out, trial);
                prop_assert!(tau(&trial) <= law.mu_s * p);
            }
            Update::Apex => {
                prop_assert_eq!(out, Sym3::ZERO);
                prop_assert!(p <= 0.0);
            }
            Update::Plastic => {
                prop_assert!((out.pressure() - p).abs() <= 1e-12 * trial.norm());
                let (t, t_tr) = (tau(&out), tau(&trial));
                let (sd, td) = (out.deviator(), trial.deviator());
                prop_assert!((sd - td * (t / t_tr)).norm() <= 1e-12 * td.norm());
                let rate = (t_tr - t) / (law.elasticity.shear() * dt);
                let mu = law.mu(law.inertial_number(rate, p));
                prop_assert!(
                    (t / (mu * p) - 1.0).abs() <= 1e-9,
                    "τ/p = {}, μ(I) = {mu}, I = {}", t / p, law.inertial_number(rate, p)
                );
                prop_assert!(t >= law.mu_s * p * (1.0 - 1e-12) && t <= law.mu_2 * p);
            }
        }
    }

    /// Vanishing pressure: a trial stress with `p` from 1e-300 Pa to 1 Pa
    /// (and exactly 0, and tension) at any step, including `Δt = 0`, gives
    /// a finite stress with `p ≥ 0`, and `τ ≤ μ_2 p` above 1e-150 Pa.
    #[test]
    fn no_nan_as_the_pressure_vanishes(
        law in law(), log_p in -300.0f64..0.0, dev in strain(1.0), scale in 0.0f64..10.0,
        dt in prop_oneof![Just(0.0), Just(1e-300), 1e-9f64..1.0, Just(1e300)],
        sign in prop_oneof![Just(1.0), Just(0.0), Just(-1.0)],
    ) {
        let size = 10f64.powf(log_p);
        let p = sign * size;
        let mut s = dev.deviator() * (scale * size) - Sym3::isotropic(p);
        // The pressure as the law sees it (p = 0 rounds to either sign).
        let p = s.pressure();
        let u = law.update(&mut (), &mut s, &Sym3::ZERO, dt);
        prop_assert!(s.is_finite(), "{s:?} {u:?}");
        prop_assert!(s.pressure() >= 0.0);
        // (Below 1e-150 Pa, ½ s:s is subnormal and τ itself imprecise.)
        if log_p > -150.0 {
            prop_assert!(tau(&s) <= law.mu_2 * s.pressure() * (1.0 + 1e-12), "{s:?} {u:?}");
        }
        // Tension or p = 0 with a deviator returns σ = 0, where ½ s:s does
        // not underflow (the deviator's components above 1e-150 Pa; below
        // that τ rounds to 0 and the stress is left as it is, finite).
        if p <= 0.0 && log_p > -150.0 && scale > 1e-3 && dev.deviator().norm() > 1e-3 {
            prop_assert_eq!((s, u), (Sym3::ZERO, Update::Apex));
        }
    }

    /// `update(RσRᵀ, R Δε Rᵀ) = R update(σ, Δε) Rᵀ` for a rigid in-plane
    /// rotation, to rounding (1e-12 relative), the same outcome on both.
    #[test]
    fn mu_i_is_objective_under_in_plane_rotation(
        law in law(), s in compressive(), de in strain(1e-3), theta in -3.2f64..3.2,
        log_dt in -7.0f64..0.0,
    ) {
        check_objective(&law, s, de, 10f64.powf(log_dt), theta, 1e-12)?;
    }
}

/// Slow shearing (`γ̇ → 0`, so `I → 0`) is Drucker–Prager with `μ_s`. The
/// match is made in the deviatoric plane: the repository's Drucker–Prager
/// cone `q = m p` is the circle `τ = q/√3 = (m/√3) p`, so μ(I) with
/// `μ_s = m/√3` has the same yield surface and the same radial return
/// (this is how the shipped μ(I) silos match the seed's φ = 29.38°,
/// m = 1.00816, μ_s = 0.58206). Along drained triaxial compression and
/// simple shear the curves agree to 1e-9 of the confining pressure at a
/// rate of 1e-6 1/s (I ≈ 8e-11), and the difference, ≈ (μ_2 − μ_s)(I/I_0) p, grows
/// in proportion to the rate: at 10 1/s it is 1000 times that at
/// 1e-2 1/s, within 5 % (I/I_0 ≤ 3e-3 there, so μ(I) is still linear).
#[test]
fn slow_shearing_is_drucker_prager_with_mu_s() {
    let dp = DruckerPragerParams {
        young: 1e6,
        poisson: 0.3,
        friction_angle: 29.38,
    }
    .build()
    .unwrap();
    let mu_s = dp.m / 3f64.sqrt();
    assert!((mu_s - 0.58206).abs() < 1e-5, "{mu_s}");
    let law = MuIParams {
        young: 1e6,
        poisson: 0.3,
        mu_s,
        mu_2: mu_s + 0.2616,
        i0: 0.279,
        grain_diameter: 0.53e-3,
        grain_density: 2450.0,
    }
    .build()
    .unwrap();
    // Drained triaxial compression at 100 kPa, well past failure (the
    // Drucker–Prager sand fails near 15 %), and constant-volume simple
    // shear: the worst difference along either path.
    let paths = |rate| {
        [
            Path::Triaxial {
                confining: 1e5,
                axial_strain: 0.3,
                rate,
            },
            Path::SimpleShear {
                confining: 1e5,
                shear_strain: 0.3,
                rate,
            },
        ]
    };
    let worst = |rate: f64| {
        let mut worst = 0.0f64;
        for path in paths(rate) {
            let spec = PathSpec::new(path, 600);
            let a = run_path(&law, &spec);
            let b = run_path(&dp, &spec);
            assert!(
                a.iter().any(|r| r.update == Update::Plastic),
                "{path:?}: never flowed"
            );
            for (x, y) in a.iter().zip(&b) {
                worst = worst.max((x.stress - y.stress).norm() / 1e5);
            }
        }
        worst
    };
    let (slow, mid, fast) = (worst(1e-6), worst(1e-2), worst(10.0));
    println!(
        "μ(I) vs DP along triaxial and simple shear: {slow:.2e} at 1e-6 1/s, {mid:.2e} at 1e-2, {fast:.2e} at 10"
    );
    assert!(slow < 1e-9, "{slow}");
    let ratio = fast / mid;
    assert!((ratio / 1000.0 - 1.0).abs() < 0.05, "{ratio}");
}
