//! Property tests of the constitutive laws (docs/equations.md §Drucker–Prager
//! invariants, §Objective stress rate). 256 cases each.

use mpm_constitutive::jaumann::rotate;
use mpm_constitutive::*;
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        ..ProptestConfig::default()
    }
}

/// A number of either sign with a magnitude spread over `10^lo..10^hi`.
fn wide(lo: i32, hi: i32) -> impl Strategy<Value = f64> {
    (-1.0f64..1.0, lo..hi).prop_map(|(a, k)| a * 10f64.powi(k))
}

fn stress(lo: i32, hi: i32) -> impl Strategy<Value = Sym3> {
    (wide(lo, hi), wide(lo, hi), wide(lo, hi), wide(lo, hi))
        .prop_map(|(a, b, c, d)| Sym3::new(a, b, c, d))
}

/// A compressive stress: pressure in `[1 kPa, 1 MPa]` plus a deviator up to
/// `2 p` in each component.
pub(crate) fn compressive() -> impl Strategy<Value = Sym3> {
    (
        1e3f64..1e6,
        -2.0f64..2.0,
        -2.0f64..2.0,
        -2.0f64..2.0,
        -2.0f64..2.0,
    )
        .prop_map(|(p, a, b, c, d)| {
            let dev = Sym3::new(a, b, c, d).deviator() * p;
            dev - Sym3::isotropic(p)
        })
}

fn strain(scale: f64) -> impl Strategy<Value = Sym3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_map(move |(a, b, c, d)| Sym3::new(a, b, c, d) * scale)
}

pub(crate) fn dp_law(phi: f64) -> DruckerPrager {
    DruckerPragerParams {
        young: 1e7,
        poisson: 0.3,
        friction_angle: phi,
    }
    .build()
    .unwrap()
}

pub(crate) fn perzyna_law(n: f64) -> Perzyna {
    PerzynaParams {
        young: 1e7,
        poisson: 0.3,
        friction_angle: 30.0,
        fluidity: 50.0,
        exponent: n,
    }
    .build()
    .unwrap()
}

/// Hostun sand (scenarios/laws/hostun-sand.ron) with its void ratio from
/// the particle's density.
pub(crate) fn hostun() -> WolffersdorffHypoplastic {
    WolffersdorffParams::hostun().build().unwrap()
}

/// A void ratio between Hostun sand's densest and loosest at zero pressure.
pub(crate) fn hostun_void_ratio() -> impl Strategy<Value = f64> {
    0.61f64..1.09
}

/// `update(RσRᵀ, R Δε Rᵀ) = R update(σ, Δε) Rᵀ` for a rigid in-plane
/// rotation by `theta`, to `tol` relative to the larger of the stress norms.
fn check_objective<M: Material>(
    law: &M,
    state: M::State,
    s: Sym3,
    de: Sym3,
    dt: f64,
    theta: f64,
    tol: f64,
) -> Result<(), TestCaseError> {
    let r = (theta.cos(), theta.sin());
    let (mut st_a, mut a) = (state.clone(), s);
    let ua = law.update(&mut st_a, &mut a, &de, dt);
    let (mut st_b, mut b) = (state, rotate(&s, r));
    let ub = law.update(&mut st_b, &mut b, &rotate(&de, r), dt);
    let scale = a.norm().max(s.norm()).max(1.0);
    let err = (rotate(&a, r) - b).norm() / scale;
    prop_assert!(err <= tol, "{}: err {err:e}, {ua:?} vs {ub:?}", law.name());
    Ok(())
}

/// Stresses of every kind a block meets: any sign and size, compressive,
/// isotropic (a deviator of zero: `q = 0`), zero.
fn any_stress() -> impl Strategy<Value = Sym3> {
    prop_oneof![
        stress(-3, 7),
        compressive(),
        wide(-3, 7).prop_map(Sym3::isotropic),
        Just(Sym3::ZERO),
    ]
}

/// A block of 0 to 13 particles: stresses and increments.
fn block() -> impl Strategy<Value = Vec<(Sym3, Sym3)>> {
    prop::collection::vec(
        (any_stress(), prop_oneof![strain(1e-3), strain(1.0)]),
        0..14,
    )
}

/// `law`'s `update_block` gives every particle, bit for bit, what its
/// `update` gives, and the counts of those updates.
fn check_block<M: Material<State = ()>>(
    law: &M,
    particles: &[(Sym3, Sym3)],
    dt: f64,
) -> Result<(), TestCaseError> {
    check_block_of_states(law, particles, &vec![(); particles.len()], dt, |_| 0)
}

/// [`check_block`] for a law with a state, each particle's own in
/// `states`, whose bits `state_bits` gives.
fn check_block_of_states<M: Material>(
    law: &M,
    particles: &[(Sym3, Sym3)],
    states: &[M::State],
    dt: f64,
    state_bits: impl Fn(&M::State) -> u64,
) -> Result<(), TestCaseError> {
    let (mut block, de): (Vec<Sym3>, Vec<Sym3>) = particles.iter().copied().unzip();
    let mut block_states = states.to_vec();
    let counts = law.update_block(&mut block_states, &mut block, &de, dt);
    let mut want = UpdateCounts::default();
    for (i, (s, d)) in particles.iter().enumerate() {
        let (mut one, mut state) = (*s, states[i].clone());
        want.record(law.update(&mut state, &mut one, d, dt));
        let (n, name) = (particles.len(), law.name());
        prop_assert_eq!(
            bits(&block[i]),
            bits(&one),
            "{}: particle {} of {}",
            name,
            i,
            n
        );
        prop_assert_eq!(
            state_bits(&block_states[i]),
            state_bits(&state),
            "{}: state {}",
            name,
            i
        );
    }
    prop_assert_eq!(counts, want);
    Ok(())
}

/// The bits of each component (signed zeros told apart).
fn bits(s: &Sym3) -> [u64; 4] {
    s.to_array().map(f64::to_bits)
}

proptest! {
    #![proptest_config(config())]

    /// Drucker–Prager's block update (four particles at a time, outcomes
    /// by selects) gives every particle, bit for bit, what its `update`
    /// gives, and the same counts, for blocks of 0 to 13 particles (whole
    /// groups of four and a remainder).
    #[test]
    fn dp_block_update_is_the_particle_update_bit_for_bit(
        particles in block(), phi in 0.5f64..60.0,
    ) {
        check_block(&dp_law(phi), &particles, 1e-4)?;
    }

    /// μ(I)'s likewise (its own return: `τ`, the apex of a non-finite
    /// `τ`, the overstress's clamp), glass beads at two stiffnesses.
    #[test]
    fn mu_i_block_update_is_the_particle_update_bit_for_bit(
        particles in block(), young in prop_oneof![Just(1e6), Just(1e8)],
        dt in prop_oneof![Just(0.0), 1e-6f64..1e-2],
    ) {
        let law = crate::mu_i::beads(young);
        check_block(&law, &particles, dt)?;
    }

    /// The filling model's likewise (`ε_vol` from loose to dense, the bulk
    /// viscosity's `Δt = 0` case included; its `N = 1` four at a time).
    #[test]
    fn filling_block_update_is_the_particle_update_bit_for_bit(
        particles in block(), dt in prop_oneof![Just(0.0), 1e-6f64..1e-2],
        eps in prop::collection::vec(-0.3f64..0.05, 14),
    ) {
        let law = FillingParams::seed().build().unwrap();
        let states: Vec<FillingState> =
            eps[..particles.len()].iter().map(|&eps_vol| FillingState { eps_vol }).collect();
        let scaled: Vec<(Sym3, Sym3)> = particles.iter().map(|&(s, d)| (s * 1e-2, d)).collect();
        check_block_of_states(&law, &scaled, &states, dt, |s| s.eps_vol.to_bits())?;
    }

    /// Perzyna's likewise: with `N = 1` four at a time (the closed form,
    /// its rate-free case at `Δt = 0` included), otherwise one by one.
    #[test]
    fn perzyna_block_update_is_the_particle_update_bit_for_bit(
        particles in block(), n in prop_oneof![Just(1.0), Just(2.0)],
        dt in prop_oneof![Just(0.0), 1e-6f64..1e-2],
    ) {
        check_block(&perzyna_law(n), &particles, dt)?;
    }

    #[test]
    fn dp_return_is_admissible_keeps_pressure_and_deviator_direction(
        trial in stress(-3, 7), phi in 0.5f64..60.0,
    ) {
        let m = dp_slope(phi);
        let (s, u) = return_to_cone(&trial, m);
        let p = s.pressure();
        // docs/equations.md §Drucker–Prager: f ≤ tol·(m p + 1 Pa), tol = 1e-10.
        prop_assert!(s.q() - m * p <= 1e-10 * (m * p.abs() + 1.0));
        if u == Update::Apex {
            prop_assert_eq!(s, Sym3::ZERO);
            prop_assert!(trial.pressure() <= 0.0);
        } else {
            prop_assert!((p - trial.pressure()).abs() <= 1e-12 * trial.norm());
            // s = λ s_tr with 0 ≤ λ ≤ 1: the residual off the s_tr line is zero.
            let (sd, td) = (s.deviator(), trial.deviator());
            let tt = td.ddot(&td);
            if tt > 0.0 {
                let lambda = sd.ddot(&td) / tt;
                prop_assert!((0.0..=1.0 + 1e-12).contains(&lambda));
                prop_assert!((sd - td * lambda).norm() <= 1e-12 * td.norm());
            }
        }
    }

    #[test]
    fn dp_return_of_a_stress_on_the_cone_is_the_identity(
        p in 1.0f64..1e7, dir in strain(1.0), phi in 0.5f64..60.0,
    ) {
        let m = dp_slope(phi);
        let d = dir.deviator();
        prop_assume!(d.norm() > 1e-3);
        let on_cone = d * (m * p / d.q()) - Sym3::isotropic(p);
        let (s, _) = return_to_cone(&on_cone, m);
        prop_assert!((s - on_cone).norm() <= 1e-12 * on_cone.norm());
    }

    #[test]
    fn every_law_is_objective_under_in_plane_rotation(
        s in compressive(), de in strain(1e-3), theta in -3.2f64..3.2,
        dt in 1e-5f64..1e-2, eps_vol in -0.05f64..0.05,
    ) {
        // Isotropic laws commute with rigid rotations; only rounding differs
        // (relative 1e-9: Kolymbas chains up to a few hundred sub-steps).
        let tol = 1e-9;
        check_objective(&LinearElastic::new(1e7, 0.3).unwrap(), (), s, de, dt, theta, tol)?;
        check_objective(&dp_law(30.0), (), s, de, dt, theta, tol)?;
        check_objective(&perzyna_law(1.0), (), s, de, dt, theta, tol)?;
        check_objective(&perzyna_law(2.5), (), s, de, dt, theta, tol)?;
        check_objective(&KolymbasParams::seed().build().unwrap(), (), s, de, dt, theta, tol)?;
        let f = FillingParams::seed().build().unwrap();
        check_objective(&f, FillingState { eps_vol }, s * 1e-2, de, dt, theta, tol)?;
    }

    /// von Wolffersdorff's hypoplasticity likewise, over its states
    /// (`e_d0 ≤ e ≤ e_i0`), with principal tensions (cut off, in the
    /// principal axes, which turn with the body) and increments large
    /// enough to be sub-stepped; relative 1e-9.
    #[test]
    fn the_hypoplastic_law_is_objective_under_in_plane_rotation(
        s in prop_oneof![compressive(), stress(2, 6)], de in prop_oneof![strain(1e-4), strain(1e-2)],
        theta in -3.2f64..3.2, e in hostun_void_ratio(),
    ) {
        let state = WolffersdorffState { void_ratio: e };
        check_objective(&hostun(), state, s, de, 1e-3, theta, 1e-9)?;
    }

    /// `σ°(σ, e, λd) = λ σ°(σ, e, d)` for `λ > 0`: the law is rate
    /// independent, homogeneous of degree one in `d` (relative 1e-12).
    #[test]
    fn the_hypoplastic_rate_is_homogeneous_of_degree_one_in_d(
        s in compressive(), d in strain(1.0), lambda in prop_oneof![1e-6f64..1e-3, 0.5f64..1e3],
        e in hostun_void_ratio(),
    ) {
        let law = hostun();
        let s = mpm_constitutive::wolffersdorff::tension_cutoff(&s);
        prop_assume!(s.pressure() > 0.0);
        let one = law.stress_rate(&s, e, &d);
        let scaled = law.stress_rate(&s, e, &(d * lambda));
        prop_assert!((scaled - one * lambda).norm() <= 1e-12 * (one * lambda).norm(),
            "{scaled:?} vs {:?}", one * lambda);
    }

    /// The void ratio follows the volume exactly: after any sequence of
    /// volumetric increments (and changes of volume without a rate, the
    /// gap closing), `1 + e = (1 + e0) exp(Σ tr Δε)` to 1e-12 relative,
    /// whatever the stress does.
    #[test]
    fn the_hypoplastic_void_ratio_follows_the_volume_exactly(
        e0 in hostun_void_ratio(), p in 1e2f64..1e6,
        steps in prop::collection::vec((-1e-2f64..1e-2, any::<bool>()), 1..60),
    ) {
        let law = hostun();
        let mut state = WolffersdorffState { void_ratio: e0 };
        let mut s = Sym3::isotropic(-p);
        let mut total = 0.0;
        for &(v, as_rate) in &steps {
            if as_rate {
                law.update(&mut state, &mut s, &Sym3::isotropic(v / 3.0), 1e-3);
            } else {
                law.change_volume(&mut state, v);
            }
            total += v;
        }
        let want = (1.0 + e0) * f64::exp(total);
        prop_assert!(((1.0 + state.void_ratio) / want - 1.0).abs() <= 1e-12,
            "{} vs {}", 1.0 + state.void_ratio, want);
    }

    /// A zero increment leaves a compressed state as it is, and any
    /// increment from any stress and state gives a compressed or
    /// stress-free state (no principal tension).
    #[test]
    fn the_hypoplastic_law_keeps_no_tension(
        s in prop_oneof![compressive(), stress(-3, 7)], de in prop_oneof![strain(1e-4), strain(1e-1)],
        e in 0.3f64..1.5,
    ) {
        let law = hostun();
        let mut state = WolffersdorffState { void_ratio: e };
        let mut after = s;
        law.update(&mut state, &mut after, &de, 1e-3);
        prop_assert!(after.eigenvalues()[0] <= 1e-9 * after.norm(), "{after:?}");
        let c = mpm_constitutive::wolffersdorff::tension_cutoff(&s);
        if c == s && s.pressure() > law.floor_pressure {
            let mut still = s;
            law.update(&mut state, &mut still, &Sym3::ZERO, 1e-3);
            prop_assert_eq!(still, s);
        }
    }

    #[test]
    fn no_law_returns_nan_for_finite_input(
        s in stress(-6, 8), de in (stress(-8, 0)), dt in 1e-9f64..1.0,
        eps_vol in -2.0f64..2.0,
    ) {
        fn go<M: Material>(law: &M, mut st: M::State, mut s: Sym3, de: &Sym3, dt: f64)
            -> Result<(), TestCaseError> {
            law.update(&mut st, &mut s, de, dt);
            prop_assert!(s.is_finite(), "{}: {s:?}", law.name());
            let c = law.wave_speed(&st, &s, 1500.0);
            prop_assert!(c.is_finite() && c >= 0.0, "{}: c = {c}", law.name());
            prop_assert!(law.stored_energy_density(&st, &s).is_finite());
            Ok(())
        }
        go(&dp_law(30.0), (), s, &de, dt)?;
        go(&perzyna_law(1.0), (), s, &de, dt)?;
        go(&perzyna_law(0.3), (), s, &de, dt)?;
        go(&perzyna_law(10.0), (), s, &de, dt)?;
        go(&KolymbasParams::seed().build().unwrap(), (), s, &de, dt)?;
        go(&FillingParams::seed().build().unwrap(), FillingState { eps_vol }, s, &de, dt)?;
        let void_ratio = 0.61 + 0.24 * (eps_vol + 2.0);
        go(&hostun(), WolffersdorffState { void_ratio }, s, &de, dt)?;
    }

    #[test]
    fn zero_increment_leaves_rate_independent_stress_unchanged(
        s in compressive(), phi in 0.5f64..60.0,
    ) {
        let zero = Sym3::ZERO;
        let mut a = s;
        LinearElastic::new(1e7, 0.3).unwrap().update(&mut (), &mut a, &zero, 1e-3);
        prop_assert_eq!(a, s);
        // Drucker–Prager: for an admissible stress (returned first).
        let law = dp_law(phi);
        let (adm, _) = return_to_cone(&s, law.m);
        let mut b = adm;
        law.update(&mut (), &mut b, &zero, 1e-3);
        prop_assert!((b - adm).norm() <= 1e-12 * adm.norm());
        // Kolymbas: ‖d‖ = 0 makes every term of seed eq. 16 vanish.
        let mut c = s;
        KolymbasParams::seed().build().unwrap().update(&mut (), &mut c, &zero, 1e-3);
        prop_assert_eq!(c, s);
    }
}
