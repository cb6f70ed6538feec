//! Single-point verification problems (docs/scenarios.md §Verification problems,
//! docs/equations.md). Each test asserts a number, its tolerance and its source.

use mpm_constitutive::kolymbas::kolymbas_rate;
use mpm_constitutive::*;

const SIGMA3: f64 = 1e5;

fn dp(young: f64, poisson: f64, friction_angle: f64) -> DruckerPrager {
    DruckerPragerParams {
        young,
        poisson,
        friction_angle,
    }
    .build()
    .unwrap()
}

fn perzyna(young: f64, fluidity: f64, exponent: f64) -> Perzyna {
    PerzynaParams {
        young,
        poisson: 0.3,
        friction_angle: 29.38,
        fluidity,
        exponent,
    }
    .build()
    .unwrap()
}

#[test]
fn dp_drained_triaxial_fails_at_151_84_kpa() {
    // docs/scenarios.md, Drucker–Prager single point: q_f = 3 m σ3/(3 − m),
    // m = 1.00816 → 151.84 kPa at σ3 = 100 kPa; tolerance 0.5 %.
    let law = dp(1e6, 0.3, 29.38);
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::Triaxial {
                confining: SIGMA3,
                axial_strain: 0.3,
                rate: 1.0,
            },
            3000,
        ),
    );
    let last = rows.last().unwrap();
    let q_formula = 3.0 * law.m * SIGMA3 / (3.0 - law.m);
    println!(
        "DP triaxial: q_f = {:.2} Pa (formula {q_formula:.2} Pa)",
        last.q
    );
    assert!((last.q / 151.84e3 - 1.0).abs() < 5e-3, "q_f = {}", last.q);
    // And against the formula with the exact m, to the driver's tolerance.
    assert!((last.q / q_formula - 1.0).abs() < 1e-8);
    assert!((last.sigma_radial - SIGMA3).abs() < 1e-4);
    // Elastic until q reaches q_f at ε_a = q_f/E (Hookean triaxial), then
    // plastic with isochoric flow (g = q).
    let first_plastic = rows
        .iter()
        .position(|r| r.update == Update::Plastic)
        .unwrap();
    let ea_yield = rows[first_plastic].strain_axial;
    assert!(
        (ea_yield - q_formula / 1e6).abs() < 2e-4,
        "ε_a at yield {ea_yield}"
    );
    let (a, b) = (&rows[2500], &rows[3000]);
    let dilatancy = (b.strain_vol - a.strain_vol) / (b.strain_axial - a.strain_axial);
    assert!(dilatancy.abs() < 1e-9, "dε_v/dε_a = {dilatancy}");
}

#[test]
fn dp_isotropic_compression_stays_elastic() {
    // docs/equations.md §Drucker–Prager: q = 0 ≤ m p, so no return; p = σ_c + K ε_v.
    let law = dp(1e6, 0.3, 29.38);
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::Isotropic {
                confining: SIGMA3,
                vol_strain: 0.05,
                rate: 1.0,
            },
            100,
        ),
    );
    assert!(rows.iter().all(|r| r.update == Update::Elastic));
    let last = rows.last().unwrap();
    let k = law.elasticity.bulk();
    assert!((last.p - (SIGMA3 + k * 0.05)).abs() < 1e-6 * last.p);
    assert!(last.q < 1e-6);
}

#[test]
fn dp_oedometric_is_elastic_when_k0_line_is_inside_the_cone() {
    // ν = 0.3: the elastic path Δσ_r/Δσ_a = ν/(1 − ν) has q/p → 3(1−K0)/(1+2K0)
    // = 0.923 < m = 1.008, so it never yields; ratio exact to 1e-12.
    let law = dp(1e6, 0.3, 29.38);
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::Oedometric {
                confining: SIGMA3,
                axial_strain: 0.2,
                rate: 1.0,
            },
            200,
        ),
    );
    assert!(rows.iter().all(|r| r.update == Update::Elastic));
    let last = rows.last().unwrap();
    let k0 = (last.sigma_radial - SIGMA3) / (last.sigma_axial - SIGMA3);
    assert!((k0 - 0.3 / 0.7).abs() < 1e-12, "K0 = {k0}");
}

#[test]
fn dp_oedometric_yields_and_follows_the_cone_when_k0_line_is_outside() {
    // ν = 0.2: elastic q/p → 3(1−K0)/(1+2K0) = 1.5 > m, so it yields. On the
    // cone (plastic flow isochoric) p = σ_c + K ε_v, σ_a = p(1 + 2m/3),
    // σ_r = p(1 − m/3) exactly (docs/equations.md §Drucker–Prager); rel 1e-10.
    let law = dp(1e6, 0.2, 29.38);
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::Oedometric {
                confining: SIGMA3,
                axial_strain: 0.5,
                rate: 1.0,
            },
            500,
        ),
    );
    let last = rows.last().unwrap();
    assert_eq!(last.update, Update::Plastic);
    let p = SIGMA3 + law.elasticity.bulk() * last.strain_vol;
    assert!((last.p / p - 1.0).abs() < 1e-10);
    assert!((last.sigma_axial / (p * (1.0 + 2.0 * law.m / 3.0)) - 1.0).abs() < 1e-10);
    assert!((last.sigma_radial / (p * (1.0 - law.m / 3.0)) - 1.0).abs() < 1e-10);
}

#[test]
fn dp_plane_strain_compression_reaches_the_plane_strain_limit() {
    // Plane strain, g = q: at the limit the elastic rates vanish, so
    // dᵖ_zz = 0 ⇒ s_zz = 0 ⇒ σ_zz = −p, and q = m p gives
    // (σ1 − σ3)/(σ1 + σ3) = m/√3, σ1 = σ3 (1 + m/√3)/(1 − m/√3) = 378.5 kPa
    // for m = 1.00816. E = 1e8 so the approach (strain scale ~ q/3G) is
    // short; tolerance 0.1 %.
    let law = dp(1e8, 0.3, 29.38);
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::PlaneStrain {
                confining: SIGMA3,
                axial_strain: 0.05,
                rate: 1.0,
            },
            2000,
        ),
    );
    let last = rows.last().unwrap();
    let r = law.m / 3f64.sqrt();
    let s1 = SIGMA3 * (1.0 + r) / (1.0 - r);
    println!(
        "DP plane strain: σ1 = {:.1} Pa (formula {s1:.1} Pa)",
        last.sigma_axial
    );
    assert!(
        (last.sigma_axial / s1 - 1.0).abs() < 1e-3,
        "σ1 = {}",
        last.sigma_axial
    );
    assert!((last.sigma_out_of_plane / last.p - 1.0).abs() < 1e-3);
    assert!((last.q / (law.m * last.p) - 1.0).abs() < 1e-10);
}

#[test]
fn perzyna_steady_shearing_gives_q_eq_mp_times_one_plus_rate_over_fluidity() {
    // docs/scenarios.md, viscoplastic single point: q = m p (1 + ε̇_eq/γ), N = 1.
    // At steady state the stress is stationary, so (neglecting the Jaumann
    // term, O(τ/G) = 1e-4 here with E = 1e9) the whole deviatoric rate is
    // viscoplastic: ė = γΦ (3/2) s/q, whence ε̇_eq ≡ sqrt(2/3 ė:ė) = γΦ.
    // Constant-volume simple shear: ė_xy = γ̇/2, ė:ė = γ̇²/2, ε̇_eq = γ̇/√3,
    // and p stays at σ_c. Tolerance 1 %.
    let (fluidity, gamma_dot) = (50.0, 20.0);
    let law = perzyna(1e9, fluidity, 1.0);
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
    let eq_rate = gamma_dot / 3f64.sqrt();
    let expect = law.m * last.p * (1.0 + eq_rate / fluidity);
    println!(
        "Perzyna steady shear: q/(m p) = {:.5}, 1 + ε̇_eq/γ = {:.5}",
        last.q / (law.m * last.p),
        1.0 + eq_rate / fluidity
    );
    assert!((last.p / SIGMA3 - 1.0).abs() < 1e-9);
    assert!(
        (last.q / expect - 1.0).abs() < 1e-2,
        "q = {} vs {expect}",
        last.q
    );
}

#[test]
fn perzyna_with_huge_fluidity_reproduces_drucker_prager() {
    // docs/equations.md: γ → ∞ gives the perfectly plastic answer; γ = 1e12,
    // relative 1e-6 on every row of a drained triaxial test.
    let path = PathSpec::new(
        Path::Triaxial {
            confining: SIGMA3,
            axial_strain: 0.3,
            rate: 1.0,
        },
        600,
    );
    let a = run_path(&dp(1e6, 0.3, 29.38), &path);
    let b = run_path(&perzyna(1e6, 1e12, 1.0), &path);
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| ((x.q - y.q).abs() / x.q.max(1.0)).max((x.p - y.p).abs() / x.p))
        .fold(0.0_f64, f64::max);
    println!("Perzyna γ = 1e12 vs DP: worst relative difference {worst:.2e}");
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn perzyna_with_vanishing_fluidity_keeps_the_trial_stress() {
    // docs/equations.md: γ → 0 leaves the trial stress; relative 1e-12.
    let law = perzyna(1e6, 1e-20, 1.0);
    let mut s = Sym3::new(-5e4, -2.5e5, -1e5, 4e4);
    let de = Sym3::new(1e-3, -4e-3, 0.0, 1e-3);
    let trial = s + law.elasticity.stress_increment(&de);
    assert!(
        trial.q() > law.m * trial.pressure(),
        "trial must be outside the cone"
    );
    law.update(&mut (), &mut s, &de, 1e-3);
    assert!((s - trial).norm() < 1e-12 * trial.norm());
}

#[test]
fn filling_bulk_viscosity_acts_only_in_compaction() {
    // Seed eq. 14: p = p_el(ε_vol) + ⟨−μ ε̇_vol⟩.
    let f = FillingParams::seed().build().unwrap();
    let dt = 1e-3;
    for sign in [-1.0, 1.0] {
        let mut st = FillingState { eps_vol: -0.01 };
        let mut s = Sym3::isotropic(-f.elastic_pressure(-0.01));
        let de = Sym3::isotropic(sign * 1e-5 / 3.0);
        f.update(&mut st, &mut s, &de, dt);
        let p_el = f.elastic_pressure(-0.01 + sign * 1e-5);
        let visc = if sign < 0.0 {
            f.bulk_viscosity * 1e-5 / dt
        } else {
            0.0
        };
        // Compaction: +μ|ε̇| = +100 Pa; extension: elastic part only (1e-12 rel).
        assert!(
            (s.pressure() - (p_el + visc)).abs() < 1e-12 * p_el,
            "sign {sign}: {}",
            s.pressure()
        );
    }
}

#[test]
fn filling_pressure_and_moduli_match_scenarios() {
    // docs/scenarios.md, filling-model pressure: p(−0.01) = 1544.1 Pa (0.1 %);
    // at ε_vol = 0: K = 57 000 Pa, G = 26 308 Pa (0.1 %).
    let f = FillingParams::seed().build().unwrap();
    let (p, k, g) = (
        f.elastic_pressure(-0.01),
        f.tangent_bulk(0.0),
        f.shear_modulus(0.0),
    );
    println!("filling: p(-0.01) = {p:.2} Pa, K(0) = {k:.1} Pa, G(0) = {g:.1} Pa");
    assert!((p / 1544.1 - 1.0).abs() < 1e-3);
    assert!((k / 57_000.0 - 1.0).abs() < 1e-3);
    assert!((g / 26_308.0 - 1.0).abs() < 1e-3);
    // Through `update`: compacting a reference-state point by 1 % at a slow
    // rate (viscous part μ ε̇ = 1e4 · 1e-6 = 0.01 Pa) gives the same p.
    let mut st = FillingState { eps_vol: 0.0 };
    let mut s = Sym3::isotropic(-600.0);
    for _ in 0..100 {
        f.update(&mut st, &mut s, &Sym3::isotropic(-1e-4 / 3.0), 100.0);
    }
    assert!(
        (s.pressure() / 1544.1 - 1.0).abs() < 1e-3,
        "{}",
        s.pressure()
    );
}

#[test]
fn kolymbas_isotropic_compression_stiffens_with_pressure() {
    // Seed eq. 16 with σ = −pI, d = −aI: dp/dε_v = 201.73 p / 3 = 67.24 p,
    // so p = p0 exp(67.24 ε_v) (module docs of kolymbas.rs); the explicit
    // integration is first order: tolerance 0.5 %.
    let law = KolymbasParams::seed().build().unwrap();
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::Isotropic {
                confining: 1e4,
                vol_strain: 0.03,
                rate: 1.0,
            },
            1000,
        ),
    );
    let coef = 201.7271324 / 3.0;
    let last = rows.last().unwrap();
    let exact = 1e4 * (coef * 0.03f64).exp();
    assert!((last.p / exact - 1.0).abs() < 5e-3, "{} vs {exact}", last.p);
    // Tangent bulk modulus increases along the path.
    let tangents: Vec<f64> = rows
        .windows(2)
        .map(|w| (w[1].p - w[0].p) / (w[1].strain_vol - w[0].strain_vol))
        .collect();
    assert!(tangents.windows(2).all(|t| t[1] > t[0]));
    assert!(tangents.last().unwrap() / tangents[0] > 7.0);
}

/// The stationary triaxial state of seed eq. 16 solved directly:
/// `σ = −σ3 diag(1, R, 1)`, `d = diag(δ, −1, δ)` with `σ° = 0`
/// (two equations, xx and yy, in R and δ; Newton with finite differences).
fn kolymbas_stationary_triaxial(c: &[f64; 4]) -> (f64, f64) {
    let res = |r: f64, d: f64| {
        let rate = kolymbas_rate(
            c,
            &Sym3::new(-1.0, -r, -1.0, 0.0),
            &Sym3::new(d, -1.0, d, 0.0),
        );
        (rate.xx, rate.yy)
    };
    let (mut r, mut d) = (3.0, 0.5);
    for _ in 0..50 {
        let (f, g) = res(r, d);
        let h = 1e-7;
        let (fr, gr) = res(r + h, d);
        let (fd, gd) = res(r, d + h);
        let (a, b, cc, dd) = ((fr - f) / h, (fd - f) / h, (gr - g) / h, (gd - g) / h);
        let det = a * dd - b * cc;
        r -= (dd * f - b * g) / det;
        d -= (-cc * f + a * g) / det;
    }
    (r, d)
}

#[test]
fn kolymbas_triaxial_reaches_a_steady_ratio_with_isochoric_flow() {
    // docs/equations.md §Kolymbas: drained triaxial compression at σ3 = 100 kPa
    // reaches a stationary stress ratio. Checked against the stationary
    // point solved directly from seed eq. 16 (rel 1e-4), flow there nearly
    // isochoric (|dε_v/dε_a| < 0.01), and the implied friction angle
    // sin φ = (σ1 − σ3)/(σ1 + σ3) reported.
    let law = KolymbasParams::seed().build().unwrap();
    let rows = run_path(
        &law,
        &PathSpec::new(
            Path::Triaxial {
                confining: SIGMA3,
                axial_strain: 0.2,
                rate: 1.0,
            },
            4000,
        ),
    );
    let (mid, last) = (&rows[3000], rows.last().unwrap());
    let ratio = last.sigma_axial / last.sigma_radial;
    assert!(
        (mid.sigma_axial / mid.sigma_radial / ratio - 1.0).abs() < 1e-6,
        "not steady"
    );
    let (r_exact, delta) = kolymbas_stationary_triaxial(&law.c);
    let dilatancy = (last.strain_vol - mid.strain_vol) / (last.strain_axial - mid.strain_axial);
    let phi = ((ratio - 1.0) / (ratio + 1.0)).asin().to_degrees();
    println!(
        "Kolymbas triaxial: σ1/σ3 = {ratio:.5} (stationary point {r_exact:.5}), \
         dε_v/dε_a = {dilatancy:.5} (stationary {:.5}), implied φ = {phi:.3}°, peak q = {:.1} Pa",
        1.0 - 2.0 * delta,
        rows.iter().map(|r| r.q).fold(0.0, f64::max)
    );
    assert!((ratio / r_exact - 1.0).abs() < 1e-4);
    assert!(dilatancy.abs() < 1e-2);
    assert!(((1.0 - 2.0 * delta) - dilatancy).abs() < 1e-3);
    // The seed's constants imply the seed's Drucker–Prager angle, 29.38°
    // (docs/scenarios.md common data), to 0.05°.
    assert!((phi - 29.38).abs() < 0.05, "φ = {phi}");
}
