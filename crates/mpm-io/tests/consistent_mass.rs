//! `solver.mass: NearlyConsistent(alpha, iterations)` (docs/equations.md
//! §Nearly consistent mass) through whole runs: `alpha = 0` is the lumped
//! step bit for bit (walls, gate, sink and MUSL included), and the
//! vibrating bar's period error against the analytical `T1 = 10 s` falls
//! with `alpha`.

use std::path::{Path, PathBuf};

use mpm_io::{Built, MaterialRegistry};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The scenario `file` with `mass` written first in its `solver` block and
/// the replacements `edits` made.
fn load_with(file: &Path, mass: Option<&str>, edits: &[(&str, &str)]) -> Built {
    let mut text = std::fs::read_to_string(file).unwrap();
    if let Some(mass) = mass {
        assert!(text.contains("solver: ("), "{}", file.display());
        text = text.replacen("solver: (", &format!("solver: (mass: {mass}, "), 1);
    }
    for (from, to) in edits {
        assert!(text.contains(from), "{from:?} not in {}", file.display());
        text = text.replace(from, to);
    }
    mpm_io::load_str(&text, file, &MaterialRegistry::with_builtin())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Every particle's id, position, velocity, volume and stress, as bits.
fn state(b: &Built) -> Vec<u64> {
    let mut out = Vec::new();
    for g in b.solver.groups() {
        let p = g.particles();
        for i in 0..p.len() {
            out.push(p.id[i] as u64);
            let s = p.stress[i];
            for v in [
                p.position[i].x,
                p.position[i].y,
                p.velocity[i].x,
                p.velocity[i].y,
                p.volume[i],
                s.xx,
                s.yy,
                s.zz,
                s.xy,
            ] {
                out.push(v.to_bits());
            }
        }
    }
    out
}

/// `alpha = 0` assembles the consistent mass and goes through the solve
/// (the sweeps hand every momentum back unchanged): the run is the lumped
/// one to the last bit. On the tiny half silo (penalty walls, a gate, the
/// outlet, MUSL, the nodal average) over its whole 0.35 s, and on the bar
/// (USL, rollers) over 300 steps. And at `alpha = 0.5` the results move,
/// the silo's walls still hold its particles and it discharges about as
/// much.
#[test]
fn alpha_zero_is_bit_identical_to_the_lumped_mass() {
    let silo = root().join("crates/mpm-io/tests/fingerprints/tiny-half-silo-gate.ron");
    let bar = root().join("scenarios/verification/vibrating-bar.ron");
    for (file, steps) in [(&silo, None), (&bar, Some(300))] {
        let run = |mass| {
            let mut b = load_with(file, mass, &[]);
            for _ in 0..steps.unwrap_or(b.info.steps) {
                b.solver.step().unwrap_or_else(|e| panic!("{e}"));
            }
            let balance = b.solver.mass_balance();
            let removed = balance.removed_count;
            (
                state(&b),
                balance.discharged_count,
                b.solver.observe(),
                removed,
            )
        };
        let lumped = run(None);
        let zero = run(Some("NearlyConsistent(alpha: 0.0, iterations: 3)"));
        assert!(
            lumped.0 == zero.0,
            "{}: the particles differ",
            file.display()
        );
        assert_eq!(lumped.1, zero.1, "{}", file.display());
        assert_eq!(format!("{:?}", lumped.2), format!("{:?}", zero.2));
        if steps.is_none() {
            assert!(
                lumped.1 > 0,
                "the silo discharged nothing: a weak comparison"
            );
        }
        // And the option does move results when alpha > 0.
        let half = run(Some("NearlyConsistent(alpha: 0.5, iterations: 3)"));
        assert!(
            half.0 != lumped.0,
            "{}: alpha = 0.5 changed nothing",
            file.display()
        );
        println!(
            "{}: discharged {} lumped, {} at alpha 0.5; left the mesh elsewhere {} and {}",
            file.display(),
            lumped.1,
            half.1,
            lumped.3,
            half.3
        );
        // The walls hold with alpha = 0.5: nothing leaves the mesh but
        // through the outlet, and about as much does (measured: 156
        // particles lumped, 160 at alpha 0.5).
        assert_eq!((lumped.3, half.3), (0, 0), "{}", file.display());
        let (a, b) = (lumped.1 as f64, half.1 as f64);
        assert!(
            (b - a).abs() <= 0.25 * a,
            "discharged {a} lumped, {b} at alpha 0.5"
        );
    }
}

/// The bar's mean period over its downward zero crossings of the centre
/// of mass's velocity in 25 s (three crossings, two periods), as
/// `mpm study` measures it, with `mass` written in.
fn bar_period(mass: Option<&str>) -> f64 {
    let file = root().join("scenarios/verification/vibrating-bar.ron");
    let mut b = load_with(&file, mass, &[("t_end: 50.0", "t_end: 25.0")]);
    let mut crossings = Vec::new();
    let mut prev = b.solver.observe();
    for _ in 0..b.info.steps {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        let o = b.solver.observe();
        let (v0, v1) = (prev.centre_of_mass_velocity.x, o.centre_of_mass_velocity.x);
        if v0 > 0.0 && v1 <= 0.0 {
            crossings.push(prev.time + (o.time - prev.time) * v0 / (v0 - v1));
        }
        prev = o;
    }
    assert!(crossings.len() >= 3, "crossings: {crossings:?}");
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

/// The vibrating bar as shipped (1 m cells, so the mode's `k h = π/(2L) ·
/// 1 m = 0.0628`; USL, FLIP, Courant 0.2), to 25 s: the relative error of
/// the period against `T1 = 4L/c = 10 s`.
///
/// With the velocities of both the grid update and the re-map solved with
/// `M_α` (docs/equations.md §Nearly consistent mass), the grid velocity
/// evolves by the inverse mass `M_α⁻¹ M M_α⁻¹` (the particles' consistent
/// mass `M` between two solves), and a linear element's leading period
/// error is `(kh)² (3 − 4α)/24`: `(kh)²/8 = 4.9e-4` lumped, a third of it
/// at `α = 0.5`, zero at `α = 3/4`. Measured: `6.08e-4` lumped, `2.33e-4`
/// at `α = 0.5` (2.6 × less), `0.53e-4` at `α = 0.75` (11.5 × less): the
/// leading term as predicted (slope `1.9e-4` per unit of `3 − 4α` against
/// `1.6e-4`) over a floor of about `0.5e-4` (the finite amplitude, the
/// particles' quadrature, the figure's resolution). Asserted with margin:
/// lumped within `[5e-4, 7e-4]`, `α = 0.5` at least 2 × and `α = 0.75` at
/// least 6 × below it. The periods with 2 and 8 sweeps agree with 3 to
/// `1e-6` relative: 3 sweeps have converged on this smooth mode. (With the
/// option the Courant step is `√(1 − 2α/3)` shorter; the time
/// integration's share of the error is below `1e-5` either way.)
#[test]
fn the_vibrating_bars_period_error_falls_with_the_nearly_consistent_mass() {
    let error = |mass| (bar_period(mass) - 10.0).abs() / 10.0;
    let lumped = error(None);
    let half = error(Some("NearlyConsistent(alpha: 0.5, iterations: 3)"));
    let three_quarters = error(Some("NearlyConsistent(alpha: 0.75, iterations: 3)"));
    println!(
        "vibrating bar, period error against T1 = 10 s: lumped {lumped:.3e}, alpha 0.5 {half:.3e} \
         ({:.2} × less), alpha 0.75 {three_quarters:.3e} ({:.1} × less)",
        lumped / half,
        lumped / three_quarters
    );
    assert!((5e-4..7e-4).contains(&lumped), "lumped: {lumped}");
    assert!(half < lumped / 2.0, "alpha 0.5: {half} against {lumped}");
    assert!(
        three_quarters < lumped / 6.0,
        "alpha 0.75: {three_quarters} against {lumped}"
    );
}
