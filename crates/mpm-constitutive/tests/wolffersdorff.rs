//! von Wolffersdorff's hypoplasticity on its own analytical states
//! (docs/equations.md §von Wolffersdorff; docs/scenarios.md §von
//! Wolffersdorff single point): the loosest line in isotropic compression,
//! the critical state in drained and undrained triaxial compression and in
//! isochoric simple shear, dense against loose, and the oedometric `K0`.
//! Each test asserts a number, its tolerance and where it comes from.

use mpm_constitutive::*;

/// `params` with every particle at the void ratio `e`.
fn at(params: WolffersdorffParams, e: f64) -> WolffersdorffHypoplastic {
    WolffersdorffParams {
        grain_density: None,
        void_ratio: Some(e),
        ..params
    }
    .build()
    .unwrap()
}

/// Karlsruhe fine sand, the hypoplastic parameters calibrated on
/// Wichtmann & Triantafyllidis's database (scenarios/laws/karlsruhe-fine-sand.ron).
fn karlsruhe_fine() -> WolffersdorffParams {
    WolffersdorffParams {
        critical_friction_angle: 33.1,
        h_s: 4.0e9,
        n: 0.27,
        e_d0: 0.677,
        e_c0: 1.054,
        e_i0: 1.212,
        alpha: 0.14,
        beta: 2.5,
        ..WolffersdorffParams::hostun()
    }
}

/// The void ratio of each row: `1 + e = (1 + e0) exp(−ε_vol)`, ε_vol
/// compression positive (the law's own is that, tested in properties.rs).
fn void_ratio(e0: f64, row: &ElementRow) -> f64 {
    (1.0 + e0) * (-row.strain_vol).exp() - 1.0
}

/// `sin φ = (σ1 − σ3)/(σ1 + σ3)` of a triaxial row.
fn sin_phi(row: &ElementRow) -> f64 {
    (row.sigma_axial - row.sigma_radial) / (row.sigma_axial + row.sigma_radial)
}

fn run(law: &WolffersdorffHypoplastic, path: Path, steps: usize) -> Vec<ElementRow> {
    let start = Sym3::isotropic(-path.parts().0);
    law.check_initial(&start, 1500.0)
        .unwrap_or_else(|e| panic!("{e}"));
    run_path(law, &PathSpec::new(path, steps))
}

#[test]
fn isotropic_compression_from_the_loosest_state_stays_on_e_i() {
    // Bauer's loosest line e_i(p) = e_i0 exp(−(3p/h_s)^n), the one f_b is
    // made for (docs/equations.md §von Wolffersdorff): from e_i(10 kPa) to
    // past 1 MPa, e within 1 % of e_i(p) (the tolerance; measured
    // 6e-7 for Hostun sand).
    for params in [
        WolffersdorffParams::hostun(),
        WolffersdorffParams::karlsruhe(),
    ] {
        let probe = params.build().unwrap();
        let p0 = 10e3;
        let e0 = probe.limit_void_ratios(p0).2;
        let law = at(params, e0);
        let rows = run(
            &law,
            Path::Isotropic {
                confining: p0,
                vol_strain: 0.1,
                rate: 1.0,
            },
            1000,
        );
        let mut worst = 0.0f64;
        for r in rows.iter().filter(|r| r.p <= 1e6) {
            let e_i = law.limit_void_ratios(r.p).2;
            worst = worst.max((void_ratio(e0, r) / e_i - 1.0).abs());
        }
        println!(
            "e_i0 = {}: |e/e_i(p) − 1| ≤ {worst:.2e} over 10 kPa – 1 MPa",
            law.e_i0
        );
        assert!(rows.last().unwrap().p > 1e6, "did not reach 1 MPa");
        assert!(worst < 0.01, "{worst}");
    }
}

#[test]
fn drained_triaxial_compression_tends_to_the_critical_state() {
    // At the critical state σ° = 0 and tr d = 0: on the Matsuoka–Nakai cone
    // of φ_c, sin φ = sin φ_c in triaxial compression, and e = e_c(p). A
    // dense (0.62) and a loose (0.95) Hostun sample at σ3 = 100 kPa, to
    // ε_a = 2.5 (the approach is exponential in the strain: at ε_a = 1 the
    // dense sample was still 1.5 % and 2.8 % away). Tolerance 1 % (the
    // issue's); measured 0.07 % / 0.14 % dense, 0.03 % / 0.06 % loose.
    for e0 in [0.62, 0.95] {
        let law = at(WolffersdorffParams::hostun(), e0);
        let rows = run(
            &law,
            Path::Triaxial {
                confining: 1e5,
                axial_strain: 2.5,
                rate: 1.0,
            },
            25_000,
        );
        let last = rows.last().unwrap();
        let sin_c = law.critical_friction_angle.to_radians().sin();
        let e = void_ratio(e0, last);
        let e_c = law.limit_void_ratios(last.p).1;
        println!(
            "e0 = {e0}: sin φ = {:.5} (sin φ_c = {sin_c:.5}), e = {e:.5}, e_c(p) = {e_c:.5}",
            sin_phi(last)
        );
        assert!((sin_phi(last) / sin_c - 1.0).abs() < 0.01);
        assert!((e / e_c - 1.0).abs() < 0.01);
        assert!((last.sigma_radial - 1e5).abs() < 1e-3);
    }
}

#[test]
fn undrained_triaxial_compression_tends_to_the_critical_state() {
    // Isochoric: e stays e0, so the pressure goes to the critical one of
    // e0, p_c = h_s/3 (ln(e_c0/e0))^(1/n), up for a dilative (dense)
    // sample and down for a contractive (loose) one, and sin φ to sin φ_c.
    // Tolerance 1 % on e_c(p)/e and sin φ/sin φ_c; measured +0.22 % and
    // +0.07 % (e0 = 0.80: p = 904 kPa against p_c = 942 kPa), −0.02 % and
    // −0.01 % (e0 = 0.90: 26.5 against 26.2 kPa).
    for (e0, rises) in [(0.80, true), (0.90, false)] {
        let law = at(WolffersdorffParams::hostun(), e0);
        let rows = run(
            &law,
            Path::Undrained {
                confining: 1e5,
                axial_strain: 1.5,
                rate: 1.0,
            },
            15_000,
        );
        let last = rows.last().unwrap();
        assert!(last.strain_vol.abs() < 1e-12);
        let sin_c = law.critical_friction_angle.to_radians().sin();
        let e_c = law.limit_void_ratios(last.p).1;
        let p_c = law.h_s / 3.0 * (law.e_c0 / e0).ln().powf(1.0 / law.n);
        println!(
            "e0 = {e0}: p = {:.0} Pa (p_c = {p_c:.0}), sin φ = {:.5} ({sin_c:.5}), e_c(p) = {e_c:.5}",
            last.p,
            sin_phi(last)
        );
        assert!((sin_phi(last) / sin_c - 1.0).abs() < 0.01);
        assert!((e_c / e0 - 1.0).abs() < 0.01);
        assert_eq!(last.p > 1e5, rises);
    }
}

#[test]
fn isochoric_simple_shear_tends_to_the_critical_state() {
    // Constant-volume simple shear (the spin applied by the Jaumann
    // rotation): e = e_c(p) at the end, and the stress on the critical
    // surface F = a ‖T̂*‖ (docs/equations.md §von Wolffersdorff), with the
    // out-of-plane stress the mean one (plane strain at a critical state
    // whose flow is along −T̂*). Tolerances 1 %; measured F/(a‖T̂*‖) =
    // 0.99915 and 1.00010, e_c(p)/e = 1.0044 and 0.9999, σ_zz/p = 1 to 1e-4
    // (e0 = 0.75 and 0.90; τ/p = 0.570 at both).
    for e0 in [0.75, 0.90] {
        let law = at(WolffersdorffParams::hostun(), e0);
        let rows = run(
            &law,
            Path::SimpleShear {
                confining: 1e5,
                shear_strain: 3.0,
                rate: 1.0,
            },
            30_000,
        );
        let last = rows.last().unwrap();
        let k = law.factors(&last.stress, e0);
        let t_star = k.t_hat - Sym3::isotropic(1.0 / 3.0);
        let surface = k.f / (law.a() * t_star.norm());
        let e_c = law.limit_void_ratios(last.p).1;
        println!(
            "e0 = {e0}: p = {:.0} Pa, τ/p = {:.4}, F/(a‖T̂*‖) = {surface:.5}, e_c(p)/e = {:.5}, σ_zz/p = {:.4}",
            last.p,
            last.sigma_shear / last.p,
            e_c / e0,
            last.sigma_out_of_plane / last.p
        );
        assert!((surface - 1.0).abs() < 0.01);
        assert!((e_c / e0 - 1.0).abs() < 0.01);
        assert!((last.sigma_out_of_plane / last.p - 1.0).abs() < 0.01);
    }
}

#[test]
fn a_dense_sample_peaks_higher_and_dilates_a_loose_one_contracts() {
    // Karlsruhe fine sand against two drained triaxial tests of
    // Wichtmann & Triantafyllidis (2016, Acta Geotechnica 11, 739–761;
    // the database's TMD2 and TMD22), both at p0 = 100 kPa:
    // - dense, e0 = 0.735: peak q/p = 1.729 at ε1 = 5.9 %, i.e.
    //   φ_p = 42.1°; dilating, ε_v = −5.9 % at ε1 = 9.4 %;
    // - loose, e0 = 0.975: no peak, q/p = 1.36 at ε1 = 25 % (φ = 33.7°);
    //   contracting, ε_v up to +1.25 % and +0.38 % at 25 %.
    // Asserted: the model's peak angle within 1° of the dense test's
    // (measured 41.96° against 42.1°), the loose one's angle at 25 % within
    // 1° (33.2° against 33.7°), the dense one dilates and the loose one
    // contracts. The model dilates less than the test (ε_v = −3.1 % against
    // −5.9 % at 10 %), a known limit of the law (docs/equations.md).
    let params = karlsruhe_fine();
    let triaxial = |e0: f64| {
        let law = at(params.clone(), e0);
        run(
            &law,
            Path::Triaxial {
                confining: 1e5,
                axial_strain: 0.25,
                rate: 1.0,
            },
            2500,
        )
    };
    let angle = |s: f64| s.asin().to_degrees();
    let dense = triaxial(0.735);
    let loose = triaxial(0.975);
    let peak = |rows: &[ElementRow]| rows.iter().map(sin_phi).fold(0.0, f64::max);
    let (dense_peak, loose_peak) = (angle(peak(&dense)), angle(peak(&loose)));
    let loose_end = angle(sin_phi(loose.last().unwrap()));
    let at_10 = |rows: &[ElementRow]| rows[1000].strain_vol;
    let max_contraction = loose.iter().map(|r| r.strain_vol).fold(0.0, f64::max);
    println!(
        "dense: φ_p = {dense_peak:.2}°, ε_v(10 %) = {:.4}; loose: φ_max = {loose_peak:.2}°, \
         φ(25 %) = {loose_end:.2}°, max ε_v = {max_contraction:.4}, ε_v(25 %) = {:.4}",
        at_10(&dense),
        loose.last().unwrap().strain_vol
    );
    let test_peak = angle(3.0 * 1.7286 / (6.0 + 1.7286));
    let test_loose = angle(3.0 * 1.36 / (6.0 + 1.36));
    assert!(
        (dense_peak - test_peak).abs() < 1.0,
        "{dense_peak} vs {test_peak}"
    );
    assert!(
        (loose_end - test_loose).abs() < 1.0,
        "{loose_end} vs {test_loose}"
    );
    assert!(dense_peak > loose_peak + 5.0);
    assert!(at_10(&dense) < -0.01, "the dense sample dilates");
    assert!(loose.last().unwrap().strain_vol > 0.0 && max_contraction > 0.005);
}

/// The stress ratio `K = σ_r/σ_a` whose oedometric rate is proportional to
/// the stress, `σ°_r/σ°_a = K`, at the pressure `p` and void ratio `e`:
/// the oedometric path's own asymptote, by bisection.
fn proportional_k0(law: &WolffersdorffHypoplastic, p: f64, e: f64) -> f64 {
    let residual = |k: f64| {
        let s_a = 3.0 * p / (1.0 + 2.0 * k);
        let stress = Sym3::new(-k * s_a, -s_a, -k * s_a, 0.0);
        let r = law.stress_rate(&stress, e, &Sym3::new(0.0, -1e-6, 0.0, 0.0));
        r.xx / r.yy - k
    };
    let (mut lo, mut hi) = (0.05, 0.95);
    assert!(residual(lo) > 0.0 && residual(hi) < 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn oedometric_compression_reaches_k0() {
    // From 10 kPa isotropic, 5 % of uniaxial strain (to 1–4 MPa): the
    // tangent K0 = Δσ_r/Δσ_a over the last 1 % within 0.05 of Jaky's 1 − sin φ_c
    // (0.485 for Hostun sand), and within 0.01 of the law's own proportional
    // path solved directly (proportional_k0) at the final p and e.
    let law0 = WolffersdorffParams::hostun().build().unwrap();
    let jaky = 1.0 - law0.critical_friction_angle.to_radians().sin();
    for e0 in [0.65, 0.80, 0.95] {
        let law = at(WolffersdorffParams::hostun(), e0);
        let rows = run(
            &law,
            Path::Oedometric {
                confining: 1e4,
                axial_strain: 0.05,
                rate: 1.0,
            },
            5000,
        );
        let (a, b) = (&rows[4000], &rows[5000]);
        let k0 = (b.sigma_radial - a.sigma_radial) / (b.sigma_axial - a.sigma_axial);
        let own = proportional_k0(&law, b.p, void_ratio(e0, b));
        println!("e0 = {e0}: K0 = {k0:.4}, proportional {own:.4}, 1 − sin φ_c = {jaky:.4}");
        assert!((k0 - jaky).abs() < 0.05);
        assert!((k0 - own).abs() < 0.01);
    }
}

/// Drained cyclic simple shear at a constant mean stress: `n` cycles of
/// the shear increments `+a, −a` (the isotropic strain that keeps `p`
/// solved each increment by secant iteration); the final void ratio.
fn drained_shear_cycles(law: &WolffersdorffHypoplastic, e0: f64, p0: f64, a: f64, n: usize) -> f64 {
    let mut s = Sym3::isotropic(-p0);
    let mut state = WolffersdorffState { void_ratio: e0 };
    for k in 0..2 * n {
        let g = if k % 2 == 0 { a } else { -a };
        let step = |v: f64| {
            let (mut st, mut s2) = (state, s);
            law.update(&mut st, &mut s2, &Sym3::new(v, v, v, 0.5 * g), 1e-4);
            (s2.pressure() - p0, st, s2)
        };
        let (mut v0, mut v1) = (0.0, -1e-7);
        let mut r0 = step(v0).0;
        let mut best = step(v1);
        for _ in 0..50 {
            let r1 = best.0;
            if r1.abs() < 1e-9 * p0 || r1 == r0 {
                break;
            }
            let v2 = v1 - r1 * (v1 - v0) / (r1 - r0);
            (v0, r0, v1) = (v1, r1, v2);
            best = step(v1);
        }
        (state, s) = (best.1, best.2);
    }
    state.void_ratio
}

#[test]
fn small_strain_cycles_compact_a_loose_sample_by_their_path_length() {
    // A limit of the law, pinned (docs/equations.md §von Wolffersdorff,
    // Limits; docs/flow-laws.md §Hypoplastic silos): without intergranular
    // strain every increment adds f_d N ‖d‖, whatever its direction, so
    // back-and-forth shearing compacts a loose sample by an amount set by
    // the length of the strain path alone, not by the amplitude. Loose
    // Hostun sand (e = 0.98) at 10 kPa, drained, 0.04 of accumulated shear
    // strain as 200 cycles of ±1e-4 or 2000 of ±1e-5: e = 0.933 both
    // (measured 0.9326; the two within 1e-3), and 0.2 of path takes it to
    // 0.764, 0.6 to e_d = 0.581 (by hand runs). The plane silo's loose fill
    // compacts that way under the step-to-step oscillation of its strain
    // increments (median e 0.98 → 0.74 by 0.5 s), which intergranular
    // strain (Niemunis & Herle 1997) would stop.
    let law = at(WolffersdorffParams::hostun(), 0.98);
    let coarse = drained_shear_cycles(&law, 0.98, 1e4, 1e-4, 200);
    let fine = drained_shear_cycles(&law, 0.98, 1e4, 1e-5, 2000);
    println!("e after 0.04 of shear path: {coarse:.4} (±1e-4), {fine:.4} (±1e-5)");
    assert!((coarse - fine).abs() < 1e-3, "{coarse} {fine}");
    assert!((fine - 0.9326).abs() < 0.005, "{fine}");
}
