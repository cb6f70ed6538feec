//! Values that parse but cannot run are refused before the run, each at
//! its key with a sentence that names the key and the fix (issue 10): a
//! gravity that is not a number, output intervals that are negative or
//! not numbers, a flow-rate averaging interval that is reversed or outside
//! the run, a gate that opens before the start, a filling law whose grains
//! are lighter than the bulk, and a number where an integer belongs.

use crate::common;

use common::{assert_kind_at, assert_refused_at, error, load, position_of, silo_with, FED, GOOD};
use mpm_io::{ErrorKind, Location, Part};

/// `test.ron:3:14: gravity must be a finite vector (got (NaN, -9.81) m/s²)
/// …`, at `gravity:`; before, a NaN gravity built and ran NaNs.
#[test]
fn a_gravity_that_is_not_a_number_is_refused_at_gravity() {
    for g in ["(NaN, -9.81)", "(0.0, -inf)", "(inf, 0.0)"] {
        let text = GOOD.replace(
            "kinematics: PlaneStrain,",
            &format!("kinematics: PlaneStrain,\n    gravity: {g},"),
        );
        let e = error(&text);
        assert_eq!(e.location, Some(Location { line: 3, col: 5 }), "{e}");
        assert!(
            e.message.starts_with("gravity must be a finite vector") && e.message.contains("e.g."),
            "{e}"
        );
    }
}

/// `output.every`, `output.series_every`, `output.traction_window` and
/// `output.traction_band` negative or NaN, at their keys (before: a
/// negative `every` wrote one snapshot per step).
#[test]
fn negative_or_nan_output_intervals_are_refused_at_their_keys() {
    for (key, bad) in [
        ("every", "-0.5"),
        ("every", "NaN"),
        ("series_every", "-0.01"),
        ("series_every", "NaN"),
        ("traction_window", "-1.0"),
        ("traction_band", "-0.05"),
        ("traction_band", "NaN"),
    ] {
        let text = GOOD.replace(
            "    time:",
            &format!("    output: (particles: false, {key}: {bad}),\n    time:"),
        );
        let col = "    output: (particles: false, ".len() + 1;
        assert_refused_at(&text, (9, col), &format!("output.{key} must be"));
        assert!(error(&text).message.contains("0 for"), "{}", error(&text));
    }
}

/// `silo.mean_over` reversed, or reaching outside `[0, t_end]`, at
/// `mean_over:` (before: a reversed interval gave a NaN mean flow rate).
#[test]
fn a_mean_over_interval_reversed_or_outside_the_run_is_refused() {
    for bad in ["(0.08, 0.02)", "(0.05, 0.5)", "(-0.1, 0.05)", "(0.05, NaN)"] {
        let text = silo_with(&format!("mean_over: {bad}"));
        assert_refused_at(&text, (9, 9), "silo.mean_over must be");
        assert!(error(&text).message.contains("t_end = 0.1 s"));
    }
    let ok = silo_with("mean_over: (0.0, 0.1)");
    load(&ok).unwrap_or_else(|e| panic!("{e}"));
}

/// `silo.gate_open_at` negative, at its key (before: accepted, the gate
/// open from the start).
#[test]
fn a_gate_that_opens_before_the_start_is_refused() {
    let text = silo_with("gate_open_at: -0.5");
    assert_kind_at(&text, (9, 9), ErrorKind::Invalid(Part::Silo));
    let text = FED.replace("law: Smooth)", "law: Smooth, open_at: -1.0)");
    assert_kind_at(
        &text,
        position_of(&text, "open_at"),
        ErrorKind::Invalid(Part::Walls),
    );
}

/// A filling law whose grains are no denser than the bulk (a void ratio
/// `e = ρ_s/ρ − 1 ≤ 0`): refused at the law, naming both densities;
/// before, `mpm check` said ok with `dt = 1.5e-16 s`.
#[test]
fn a_filling_law_with_solid_density_below_the_bulk_density_is_refused() {
    let filling = "Filling(kappa: 0.02, poisson: 0.3, e0: 0.9, p0: 600.0, friction_angle: 30.0, \
                   bulk_viscosity: 1.0e4, fluidity: 1.0e4, exponent: 1.0, solid_density: 1400.0)";
    let text = GOOD.replace("LinearElastic(young: 1.0e6, poisson: 0.3)", filling);
    let e = error(&text);
    assert_eq!(e.location, Some(Location { line: 5, col: 46 }), "{e}");
    assert!(
        e.message.contains("solid_density")
            && e.message.contains("1400")
            && e.message.contains("1500")
            && e.message.contains("void ratio"),
        "{e}"
    );
    load(&text.replace("solid_density: 1400.0", "solid_density: 2850.0"))
        .unwrap_or_else(|e| panic!("{e}"));
}

/// A number with a fraction where an integer belongs says so, at the
/// number (before: "Expected comma", one column past it).
#[test]
fn a_fraction_where_an_integer_belongs_says_an_integer_was_expected() {
    for (from, to, number) in [
        ("cells: (4, 4)", "cells: (4.5, 4)", "4.5"),
        ("cells: (4, 4)", "cells: (4, 4.0)", "4.0)"),
        ("PerElement(2)", "PerElement(2.5)", "2.5"),
        ("PerElement(2)", "PerElement(2e1)", "2e1"),
        (
            "Courant(0.5)",
            "Adaptive(courant: 0.5, min: 1e-6, max: 1e-3, every: 2.5)",
            "2.5",
        ),
        // Inside a law's parameters, placed in the file as well.
        (
            "LinearElastic(young: 1.0e6, poisson: 0.3)",
            "Kolymbas(c1: -208.2, c2: 7.450, c3: 233.1, c4: -671.8, max_substeps: 2.5)",
            "2.5",
        ),
    ] {
        let text = GOOD.replace(from, to);
        let e = error(&text);
        let (line, col) = position_of(&text, number);
        assert_eq!(e.location, Some(Location { line, col }), "{to}: {e}");
        assert!(
            e.message.contains("expected an integer") && !e.message.contains("comma"),
            "{to}: {e}"
        );
    }
    let e = error(&GOOD.replace("cells: (4, 4)", "cells: (-4, 4)"));
    assert_eq!(e.kind, ErrorKind::Syntax, "{e}");
}

/// A source whose portion, or whose portions over the run, would hold more
/// than 2e7 particles is refused at `particles:` or `period:` (before: the
/// first ran out of memory building the portion).
#[test]
fn a_source_of_too_many_particles_is_refused() {
    let text = FED.replace("particles: Grid(9, 3)", "particles: Spacing(1e-6)");
    assert_kind_at(
        &text,
        position_of(&text, "particles: Spacing"),
        ErrorKind::Invalid(Part::Sources),
    );
    let text = FED.replace(
        "first: 0.0, last: 0.0",
        "first: 0.0, period: 1e-9, last: 1.0",
    );
    assert_kind_at(
        &text,
        position_of(&text, "period:"),
        ErrorKind::Invalid(Part::Sources),
    );
}

/// Issue 34 item 7: a gravity of −1e300 or −9810 m/s² was accepted and
/// failed at step 1 or 13 asking for a smaller step; refused above
/// 1000 m/s² (about 100 g) unless `allow_strong_gravity: true`.
#[test]
fn a_gravity_beyond_a_centrifuges_is_refused_unless_allowed() {
    let with = |g: &str, extra: &str| {
        GOOD.replace(
            "kinematics: PlaneStrain,",
            &format!("kinematics: PlaneStrain,\n    gravity: {g},{extra}"),
        )
    };
    for g in ["(0.0, -1e300)", "(0.0, -9810.0)", "(800.0, -800.0)"] {
        assert_refused_at(&with(g, ""), (3, 5), "gravity (");
        assert!(
            error(&with(g, ""))
                .message
                .contains("allow_strong_gravity: true"),
            "{g}"
        );
    }
    load(&with("(0.0, -981.0)", "")).unwrap_or_else(|e| panic!("100 g: {e}"));
    load(&with("(0.0, -9810.0)", " allow_strong_gravity: true,"))
        .unwrap_or_else(|e| panic!("allowed: {e}"));
}

/// Issue 34 item 8: a gate that opens at or after `t_end` built a run that
/// discharges nothing and reports a mean flow of 0 without a word; now a
/// warning of the build (printed by `mpm check` and `mpm run`, kept in
/// the summary).
#[test]
fn a_gate_that_opens_after_the_end_is_warned_about() {
    let late = load(&silo_with("gate_open_at: 0.5")).unwrap();
    let gate: Vec<&String> = late
        .info
        .warnings
        .iter()
        .filter(|w| w.contains("gate"))
        .collect();
    assert_eq!(gate.len(), 1, "{:?}", late.info.warnings);
    assert!(
        gate[0].starts_with(
            "the outlet's gate opens at 0.5 s, not before the run's end (time.t_end = 0.1 s): \
             nothing is discharged"
        ),
        "{:?}",
        late.info.warnings
    );
    let early = load(&silo_with("gate_open_at: 0.05")).unwrap();
    assert!(
        !early.info.warnings.iter().any(|w| w.contains("gate")),
        "{:?}",
        early.info.warnings
    );
}

/// Issue 34 item 9: a coarse polygon mesh filled a 225 kg body with
/// 159–450 kg (each element whose centre lies in the shape filled whole);
/// now the build warns when the particles' mass is more than 5 % off the
/// shape's ρ A (ρ V of the ring in axisymmetry), saying by how much.
/// Expected here: a 0.3 × 0.5 m block of 1500 kg/m³ is 225 kg/m.
#[test]
fn a_body_whose_particles_are_off_its_shapes_mass_is_warned_about() {
    let body = |size: &str, kin: &str| {
        format!(
            r#"Scenario(
    kinematics: {kin},
    mesh: Polygon(outline: [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)], size: {size}),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.33, 0.63), y: (0.0, 0.5)), fill: PerElement(2))],
    boundaries: [(at: Y(0.0), condition: Fixed)],
    time: (t_end: 0.01, dt: Courant(0.5)),
)"#
        )
    };
    let coarse = load(&body("0.4", "PlaneStrain")).unwrap();
    let mass = coarse.info.mass;
    assert!((mass - 225.0).abs() > 0.05 * 225.0, "{mass}");
    let w = &coarse.info.warnings;
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("bodies[0]: its particles hold a mass of ")
            && w[0].contains("off its shape's ρ V = 2.2500e2 kg"),
        "{w:?}"
    );
    let fine = load(&body("0.02", "PlaneStrain")).unwrap();
    assert!(
        (fine.info.mass - 225.0).abs() < 0.05 * 225.0,
        "{}",
        fine.info.mass
    );
    assert!(fine.info.warnings.is_empty(), "{:?}", fine.info.warnings);
    // A ring: V = 2π x̄ A = 2π · 0.48 · 0.15 m³, ρ V = 678.6 kg.
    let ring = load(&body("0.4", "Axisymmetric")).unwrap();
    assert!(
        ring.info.warnings[0].contains("off its shape's ρ V = 6.7858e2 kg"),
        "{:?}",
        ring.info.warnings
    );
}

/// Issue 34 item 10: an axisymmetric mesh from x = −0.2 failed with "mass
/// −0.54 and volume … both must be positive"; now refused at the mesh,
/// saying that x is the radius.
#[test]
fn an_axisymmetric_mesh_across_the_axis_is_refused_at_the_mesh() {
    let text = GOOD
        .replace("PlaneStrain", "Axisymmetric")
        .replace("Structured(x: (0.0, 1.0)", "Structured(x: (-0.2, 1.0)")
        .replace("Rectangle(x: (0.0, 1.0)", "Rectangle(x: (-0.2, 1.0)");
    let at = position_of(&text, "x: (-0.2, 1.0), y");
    assert_refused_at(
        &text,
        at,
        "mesh.x: the mesh reaches x = -0.2 m, but in Axisymmetric kinematics x is the radius and \
         must be ≥ 0",
    );
}

/// Issue 34 item 19: `silo.flow_window: 0` was refused naming `outlet` and
/// `symmetry_factor`, which the user never wrote.
#[test]
fn a_silo_flow_window_of_zero_is_refused_in_the_silos_words() {
    let text = silo_with("flow_window: 0.0");
    let e = error(&text);
    assert_eq!(e.location, Some(Location { line: 9, col: 9 }), "{e}");
    assert!(
        e.message
            .starts_with("silo.flow_window must be positive (got 0 s: the flow rate is"),
        "{e}"
    );
    assert!(
        !e.message.contains("symmetry_factor") && !e.message.contains("outlet"),
        "{e}"
    );
    let own = GOOD.replace(
        "    time:",
        "    outlet: (min: (0.0, 0.0), max: (1.0, 0.1), symmetry_factor: -2.0),\n    time:",
    );
    assert!(
        error(&own)
            .message
            .starts_with("outlet.symmetry_factor must be positive (got -2"),
        "{}",
        error(&own)
    );
}
