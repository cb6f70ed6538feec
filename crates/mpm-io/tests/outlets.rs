//! A silo's outlets (`silo.outlets`, docs/scenarios.md §Outlets): a plane
//! silo with two outlets counts each one's discharge exactly (every
//! particle that leaves through an outlet is counted for it, once), and
//! closing one outlet's gate stops its flow alone; `series.csv` and
//! `summary.json` give each one's. The models with one central outlet (half,
//! axisymmetric) refuse several or an off-axis one at the key, and so do
//! outlets outside the bin, overlapping, or several above a hopper.

use crate::common;

use std::collections::HashMap;

use common::{assert_kind_at, load, position_of};
use mpm_io::output::{read_csv, read_summary, RunLayout};
use mpm_io::{ErrorKind, Part};

/// A coarse whole plane silo (1.0 m wide, flat bottom) with two slots
/// 0.2 m wide centred at x = ±0.25 m: the left one's gate opens at 0.02 s;
/// the right one's opens then too and closes at [`CLOSE`].
fn two_outlets(t_end: f64) -> String {
    format!(
        r#"Scenario(
    name: "two outlets",
    kinematics: PlaneStrain,
    materials: [
        (name: "sand", density: 1500.0,
         law: DruckerPrager(young: 1.0e6, poisson: 0.3, friction_angle: 29.38)),
    ],
    silo: (
        model: Whole,
        half_width: 0.5,
        height: 0.6,
        outlets: [
            (centre: -0.25, half_width: 0.1),
            (centre: 0.25, half_width: 0.1, gate: Some([Open(0.02), Close({CLOSE})])),
        ],
        gate_open_at: 0.02,
        catch_depth: 0.3,
        size: 0.05,
        wall: PenaltyCoulomb(friction_angle: 20.0),
        fill: (material: "sand", height: 0.5, fill: PerElement(2), layers: 5,
               stress: Janssen(friction_angle: 29.38)),
        flow_window: 0.05,
        mean_over: (0.05, {CLOSE}),
    ),
    solver: (scheme: Musl, flip: 1.0, volumetric: NodalAverage, density_floor: 0.5),
    time: (t_end: {t_end}, dt: Courant(0.5)),
    output: (every: 0.1, series_every: 0.01),
)"#
    )
}

/// When the right outlet's gate closes (s).
const CLOSE: f64 = 0.2;
/// How long what had passed the gate line before it closed takes to fall
/// out of the catch region (s): the column there, held at its top by the
/// gate's nodes, trickles out until 0.21 s after the closing (measured,
/// this scenario, one thread).
const DRAIN: f64 = 0.25;

/// The outlets' centres and half-width in [`two_outlets`].
const CENTRES: [f64; 2] = [-0.25, 0.25];
const HALF: f64 = 0.1;

#[test]
fn two_outlets_count_each_particle_for_the_outlet_it_left_through() {
    let mut b = load(&two_outlets(0.25)).unwrap_or_else(|e| panic!("{e}"));
    // Every particle's position and mass before the step.
    let state = |b: &mpm_io::Built| -> HashMap<u32, (f64, f64)> {
        let mut m = HashMap::new();
        for g in b.solver.groups() {
            let p = g.particles();
            for i in 0..p.len() {
                m.insert(p.id[i], (p.position[i].x, p.mass[i]));
            }
        }
        m
    };
    let mut before = state(&b);
    // Per outlet: the particles gone from below it, and their mass.
    let mut counted = [(0u64, 0.0f64); 2];
    while b.solver.time() < 0.25 - 1e-9 {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        let now = state(&b);
        for (id, &(x, m)) in &before {
            if now.contains_key(id) {
                continue;
            }
            // Gone: it was in the catch region (or above the mouth) of the
            // outlet it left through; the outlets are 0.3 m apart.
            let k = CENTRES
                .iter()
                .position(|c| (x - c).abs() <= HALF + 0.1)
                .unwrap_or_else(|| panic!("particle {id} left from x = {x}, by no outlet"));
            counted[k].0 += 1;
            counted[k].1 += m;
        }
        before = now;
    }
    let by_sink = b.solver.discharged_by_sink();
    let balance = b.solver.mass_balance();
    println!("by sink {by_sink:?}, counted {counted:?}, balance {balance:?}");
    assert_eq!(by_sink.len(), 2);
    assert_eq!(balance.removed_count, 0, "{balance:?}");
    for k in 0..2 {
        assert!(
            counted[k].0 > 50,
            "outlet {k} discharged too little to test"
        );
        assert_eq!(by_sink[k].count, counted[k].0, "outlet {k}");
        // (Summed in another order.)
        let m = by_sink[k].mass;
        assert!((m - counted[k].1).abs() <= 1e-12 * m, "outlet {k}: {m}");
    }
    assert_eq!(
        by_sink[0].count + by_sink[1].count,
        balance.discharged_count
    );
    let sum = by_sink[0].mass + by_sink[1].mass;
    assert!((sum - balance.discharged).abs() <= 1e-12 * sum);
    let left = b.solver.particle_count() as u64;
    assert_eq!(balance.supplied_count, left + balance.discharged_count);
}

/// One step's record for the right outlet: time, what each sink has
/// discharged, and the mass below the right outlet's gate line (kg/m).
#[derive(Clone, Copy, Debug)]
struct Row {
    t: f64,
    discharged: [f64; 2],
    below_right: f64,
}

#[test]
fn closing_one_outlets_gate_stops_its_flow_alone() {
    let t_end = 0.6;
    let mut b = load(&two_outlets(t_end)).unwrap_or_else(|e| panic!("{e}"));
    let mut rows = Vec::new();
    while b.solver.time() < t_end - 1e-9 {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        let mut below_right = 0.0;
        for g in b.solver.groups() {
            let p = g.particles();
            for (x, m) in p.position.iter().zip(&p.mass) {
                if x.y < 0.0 && x.x > 0.0 {
                    below_right += m;
                }
            }
        }
        let d = b.solver.discharged_by_sink();
        rows.push(Row {
            t: b.solver.time(),
            discharged: [d[0].mass, d[1].mass],
            below_right,
        });
    }
    // The last row at or before `t`.
    let at = |t: f64| *rows.iter().take_while(|r| r.t <= t).last().unwrap();
    for k in 1..=12 {
        let r = at(0.05 * k as f64);
        println!(
            "t = {:.3} s: discharged {:7.3} | {:7.3} kg/m, below the right gate {:6.3}",
            r.t, r.discharged[0], r.discharged[1], r.below_right
        );
    }
    // Both discharge while both are open, about alike (the silo is
    // symmetric).
    let closing = at(CLOSE + 1e-3);
    let [a, c] = closing.discharged;
    assert!(
        a > 5.0 && c > 5.0 && (a - c).abs() < 0.3 * a.max(c),
        "{closing:?}"
    );
    // Closed, the right gate holds the material above it: what has passed
    // its line (below it, or discharged by the right outlet) stays as it
    // was, but for a particle or two at the gate's ends (measured: one
    // particle, 0.21 kg/m, at 0.33 s; a central outlet's gate in the same
    // silo lets one particle back up through its line at 0.50 s).
    let passed = |r: &Row| r.below_right + r.discharged[1];
    for r in rows.iter().filter(|r| r.t > closing.t) {
        let moved = (passed(r) - passed(&closing)).abs();
        assert!(
            moved < 0.03 * passed(&closing),
            "{moved} kg/m crossed the closed gate by {r:?}"
        );
    }
    // The right outlet's flow stops once that has fallen out (but for a
    // particle now and then, held by the gate's nodes); the left one's
    // goes on.
    let (from, end) = (at(CLOSE + DRAIN), at(t_end));
    let gained = |k: usize| end.discharged[k] - from.discharged[k];
    println!(
        "from {:.3} s on: left {:.3}, right {:.3} kg/m",
        from.t,
        gained(0),
        gained(1)
    );
    assert!(
        gained(0) > 0.5 * a * (end.t - from.t) / CLOSE,
        "{from:?} {end:?}"
    );
    assert!(gained(1) < 0.02 * gained(0), "{from:?} {end:?}");
}

#[test]
fn series_and_summary_give_each_outlets_discharge() {
    let t_end = 0.3;
    let text = two_outlets(t_end);
    let mut b = load(&text).unwrap_or_else(|e| panic!("{e}"));
    let out = tempfile::tempdir().unwrap();
    let (summary, failure) = mpm_io::run(&mut b, &text, out.path(), &mut |_| {}).unwrap();
    assert!(failure.is_none(), "{failure:?}");
    let files = RunLayout::new(out.path());
    let (columns, rows) = read_csv(&files.series_csv()).unwrap();
    let col = |name: &str| {
        let j = columns.iter().position(|c| c == name).unwrap();
        rows.iter().map(|r| r[j]).collect::<Vec<_>>()
    };
    // The new columns come last, after the older ones.
    assert_eq!(
        &columns[columns.len() - 4..],
        [
            "mass_discharged_outlet0",
            "flow_rate_outlet0",
            "mass_discharged_outlet1",
            "flow_rate_outlet1"
        ]
    );
    let (m0, m1, total) = (
        col("mass_discharged_outlet0"),
        col("mass_discharged_outlet1"),
        col("mass_discharged"),
    );
    let (w0, w1, rate) = (
        col("flow_rate_outlet0"),
        col("flow_rate_outlet1"),
        col("flow_rate"),
    );
    for i in 0..rows.len() {
        let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(near(m0[i] + m1[i], total[i]), "row {i}");
        assert!(near(w0[i] + w1[i], rate[i]), "row {i}");
    }
    assert!(m0[rows.len() - 1] > 5.0 && m1[rows.len() - 1] > 5.0);
    // The summary: each one's figures, summing to the run's.
    let read = read_summary(&files.summary_json()).unwrap();
    let o = &summary.outlets;
    assert_eq!(read.outlets, *o);
    assert_eq!(o.len(), 2);
    assert_eq!(
        (o[0].centre, o[1].centre, o[1].half_width),
        (-0.25, 0.25, 0.1)
    );
    assert_eq!(o[1].mass_discharged, m1[rows.len() - 1]);
    let sum = o[0].mass_discharged + o[1].mass_discharged;
    assert!((sum - summary.mass_discharged).abs() <= 1e-12 * sum);
    let count = o[0].particles_discharged + o[1].particles_discharged;
    assert_eq!(count, summary.mass_balance.discharged_count);
    let rates = o[0].flow_rate_mean.unwrap() + o[1].flow_rate_mean.unwrap();
    let mean = summary.flow_rate_mean.unwrap();
    assert!((rates - mean).abs() <= 1e-9 * mean, "{rates} {mean}");
}

/// The tiny axisymmetric silo of the fingerprints with `outlets` for its
/// `outlet: 0.08,`.
fn axisymmetric(outlets: &str) -> String {
    let text = std::fs::read_to_string(
        common::root().join("crates/mpm-io/tests/fingerprints/tiny-axisym-silo.ron"),
    )
    .unwrap();
    assert!(text.contains("outlet: 0.08,"));
    text.replace("outlet: 0.08,", outlets)
}

#[test]
fn the_axisymmetric_and_half_models_refuse_several_or_off_axis_outlets() {
    let text = axisymmetric(
        "outlets: [(centre: 0.0, half_width: 0.05), (centre: 0.2, half_width: 0.05)],",
    );
    assert_kind_at(
        &text,
        position_of(&text, "outlets:"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = axisymmetric("outlets: [(centre: 0.1, half_width: 0.05)],");
    assert_kind_at(
        &text,
        position_of(&text, "centre: 0.1"),
        ErrorKind::Invalid(Part::Silo),
    );
    // One on the axis is the central outlet.
    let central = load(&axisymmetric("outlets: [(centre: 0.0, half_width: 0.08)],"))
        .unwrap_or_else(|e| panic!("{e}"));
    let legacy = load(&axisymmetric("outlet: 0.08,")).unwrap();
    assert_eq!(central.info.particles, legacy.info.particles);
    assert_eq!(central.info.nodes, legacy.info.nodes);

    let half = std::fs::read_to_string(
        common::root().join("crates/mpm-io/tests/fingerprints/tiny-half-silo-gate.ron"),
    )
    .unwrap();
    let text = half.replace(
        "outlet: 0.1,",
        "outlets: [(centre: 0.15, half_width: 0.1)],",
    );
    assert_kind_at(
        &text,
        position_of(&text, "centre: 0.15"),
        ErrorKind::Invalid(Part::Silo),
    );
}

#[test]
fn outlets_outside_the_bin_overlapping_or_above_a_hopper_are_refused_at_the_key() {
    let base = two_outlets(0.1);
    let with = |from: &str, to: &str| {
        assert!(base.contains(from), "{from}");
        base.replace(from, to)
    };
    let text = with(
        "(centre: -0.25, half_width: 0.1)",
        "(centre: -0.45, half_width: 0.1)",
    );
    assert_kind_at(
        &text,
        position_of(&text, "centre: -0.45"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = with(
        "(centre: 0.25, half_width: 0.1,",
        "(centre: -0.1, half_width: 0.1,",
    );
    assert_kind_at(
        &text,
        position_of(&text, "centre: -0.1"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = with(
        "        catch_depth:",
        "        hopper: (height: 0.2),\n        catch_depth:",
    );
    assert_kind_at(
        &text,
        position_of(&text, "outlets:"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = with(
        "        catch_depth:",
        "        outlet: 0.1,\n        catch_depth:",
    );
    assert_kind_at(
        &text,
        position_of(&text, "outlets:"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = with(&format!("Close({CLOSE})"), "Open(0.5)");
    assert_kind_at(
        &text,
        position_of(&text, "Open(0.5)"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = with(
        "(centre: -0.25, half_width: 0.1)",
        "(centre: -0.25, half_width: 0.0)",
    );
    assert_kind_at(
        &text,
        position_of(&text, "half_width: 0.0"),
        ErrorKind::Invalid(Part::Silo),
    );
}
