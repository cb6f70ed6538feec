//! Options that trade speed for accuracy, on the paper's plane
//! Drucker–Prager silo (`scenarios/plane-discharge-dp.ron`) cut to its
//! first second, the flow rate taken over 0.5–1.0 s (on the full run it
//! is taken over 0.5–2.5 s; the rate still grows a little after 1 s):
//!
//! - APIC discharges within 25 % of Beverloo's 1261 kg/(m s), where PIC,
//!   the seed's update, gives nothing;
//! - the adaptive step `Adaptive(courant: 0.5, …)` gives the fixed step's
//!   flow rate within 3 %.

use std::path::PathBuf;
use std::time::Instant;

use mpm_io::MaterialRegistry;

struct Outcome {
    flow_rate: f64,
    beverloo: f64,
    steps: u64,
    wall_s: f64,
    discharged: f64,
}

fn run(edit: impl Fn(String) -> String) -> Outcome {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/plane-discharge-dp.ron");
    let text = edit(
        std::fs::read_to_string(&path)
            .unwrap()
            .replace("mean_over: (0.5, 2.5)", "mean_over: (0.5, 1.0)")
            .replace("t_end: 2.5,", "t_end: 1.0,")
            .replace(
                "output: (every: 0.5,",
                "output: (particles: false, every: 0.5,",
            ),
    );
    let mut b = mpm_io::load_str(&text, &path, &MaterialRegistry::with_builtin())
        .unwrap_or_else(|e| panic!("{e}"));
    let out = tempfile::tempdir().unwrap();
    let t0 = Instant::now();
    let (s, failure) = mpm_io::run(&mut b, &text, out.path(), &mut |_| {}).unwrap();
    assert!(failure.is_none(), "{failure:?}");
    Outcome {
        flow_rate: s.flow_rate_mean.unwrap_or(0.0),
        beverloo: s.beverloo.unwrap(),
        steps: s.steps,
        wall_s: t0.elapsed().as_secs_f64(),
        discharged: s.mass_discharged,
    }
}

#[test]
fn the_plane_silo_discharges_with_apic_and_not_with_pic() {
    let apic = run(|t| t.replace("flip: 1.0,", "transfer: Apic,"));
    let pic = run(|t| {
        // The averaging interval inside the shorter run (what it says is
        // not looked at here).
        t.replace("flip: 1.0,", "flip: 0.0,")
            .replace("t_end: 1.0,", "t_end: 0.5,")
            .replace("mean_over: (0.5, 1.0)", "mean_over: (0.25, 0.5)")
    });
    println!(
        "plane DP silo over 0.5–1.0 s: APIC W = {:.1} kg/(m s) ({:.3} × Beverloo {:.1}), {} steps, {:.1} s; PIC: {:.2} kg discharged in 0.5 s",
        apic.flow_rate,
        apic.flow_rate / apic.beverloo,
        apic.beverloo,
        apic.steps,
        apic.wall_s,
        pic.discharged
    );
    assert!((apic.flow_rate / apic.beverloo - 1.0).abs() < 0.25);
    assert!(
        pic.discharged < 0.01 * apic.discharged,
        "PIC discharged {}",
        pic.discharged
    );
}

#[test]
fn an_adaptive_step_gives_the_fixed_step_s_flow_rate_within_3_percent() {
    let fixed = run(|t| t);
    let adaptive = run(|t| {
        t.replace(
            "dt: Fixed(1.25e-4)",
            "dt: Adaptive(courant: 0.5, min: 1.0e-6, max: 1.0e-3)",
        )
    });
    println!(
        "plane DP silo over 0.5–1.0 s: fixed 1.25e-4 s: W = {:.1} kg/(m s), {} steps, {:.1} s; Adaptive(0.5): W = {:.1}, {} steps, {:.1} s",
        fixed.flow_rate, fixed.steps, fixed.wall_s, adaptive.flow_rate, adaptive.steps, adaptive.wall_s
    );
    assert!((adaptive.flow_rate / fixed.flow_rate - 1.0).abs() < 0.03);
    assert!(adaptive.steps < fixed.steps);
}
