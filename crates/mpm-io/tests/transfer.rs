//! The transfer schemes (docs/equations.md §Transfer schemes) on problems
//! with a known answer: APIC keeps the angular momentum of a spinning disc
//! where PIC loses it, and keeps the vibrating bar's period.

use std::path::PathBuf;

use mpm_io::{Built, MaterialRegistry};

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/verification")
        .join(name)
}

fn load_with(name: &str, edit: impl Fn(String) -> String) -> Built {
    let text = edit(std::fs::read_to_string(scenario(name)).unwrap());
    mpm_io::load_str(&text, &scenario(name), &MaterialRegistry::with_builtin())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Angular momentum `Σ M (x × V + spin)` after every step of the disc.
fn disc_angular_momentum(transfer: &str) -> (f64, Vec<f64>) {
    let mut b = load_with("spinning-disc.ron", |t| {
        t.replace("transfer: Apic", transfer)
    });
    let l0 = b.solver.observe().angular_momentum;
    let mut history = Vec::new();
    for _ in 0..b.planned_steps.unwrap() {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        history.push(b.solver.observe().angular_momentum);
    }
    (l0, history)
}

/// APIC: `|L − L0| / L0 < 1e-10` at every one of 1000 steps (the
/// transfers and the torque-free internal forces conserve it exactly;
/// what is left is rounding). PIC: the same disc loses more than 5 % of
/// it (each G2P filters the rotation within an element).
#[test]
fn spinning_disc_keeps_its_angular_momentum_with_apic_and_loses_it_with_pic() {
    let (l0, apic) = disc_angular_momentum("transfer: Apic");
    assert_eq!(apic.len(), 1000);
    // ω ∫ r² dm about the centre plus the centre's own term: L0 = ω M R²/2
    // for a disc about its centre (the polygon and the seeding make it
    // close, not equal).
    let about_centre = 2.0 * 286.4 * 0.3 * 0.3 / 2.0;
    assert!((l0 / about_centre - 1.0).abs() < 0.05, "L0 = {l0}");
    let worst = apic
        .iter()
        .map(|l| ((l - l0) / l0).abs())
        .fold(0.0, f64::max);
    let (_, pic) = disc_angular_momentum("transfer: PicFlip, flip: 0.0");
    let pic_loss = (pic.last().unwrap() - l0) / l0;
    println!(
        "spinning disc: L0 = {l0:.6} kg m²/s; APIC worst |ΔL/L0| = {worst:.3e} over 1000 steps; PIC ΔL/L0 = {:.3} %",
        100.0 * pic_loss
    );
    assert!(worst < 1e-10, "APIC: |ΔL/L0| reached {worst:e}");
    assert!(pic_loss < -0.05, "PIC: ΔL/L0 = {pic_loss}");
}

/// The vibrating bar with APIC: the first period within 1 % of
/// `T1 = 4 L / c = 10.0 s`, from the zero crossings of the centre of mass
/// velocity.
#[test]
fn vibrating_bar_keeps_its_period_with_apic() {
    let mut b = load_with("vibrating-bar.ron", |t| {
        t.replace("scheme: Usl, flip: 1.0", "scheme: Musl, transfer: Apic")
            .replace("t_end: 50.0", "t_end: 25.0")
    });
    let mut crossings = Vec::new();
    let mut prev = b.solver.observe();
    let e0 = prev.total_energy();
    for _ in 0..b.planned_steps.unwrap() {
        b.solver.step().unwrap();
        let o = b.solver.observe();
        let (v0, v1) = (prev.centre_of_mass_velocity.x, o.centre_of_mass_velocity.x);
        if v0 > 0.0 && v1 <= 0.0 {
            crossings.push(prev.time + (o.time - prev.time) * v0 / (v0 - v1));
        }
        prev = o;
    }
    assert!(crossings.len() >= 2, "crossings: {crossings:?}");
    let t1 = crossings[1] - crossings[0];
    let drift = (prev.total_energy() - e0) / e0;
    println!(
        "vibrating bar, APIC: T1 = {t1:.5} s; total energy after 2.5 periods {:+.3} %",
        100.0 * drift
    );
    assert!((t1 - 10.0).abs() < 0.1, "T1 = {t1}");
}
