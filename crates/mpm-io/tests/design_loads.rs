//! The design view beside a run (issue 16, docs/design-loads.md): the
//! shipped silos read as EN 1991-4 reads them, a silo the code cannot
//! describe refused with a reason and the run untouched, and the report's
//! tables.

use crate::common;

use std::path::Path;

use common::{load, root, silo_with, with_solver, SILO, USL_ELEMENT};
use mpm_core::design_loads::{DesignLoads, Section, Slenderness};
use mpm_io::{MaterialRegistry, RunOptions};

fn shipped(name: &str) -> DesignLoads {
    let (built, _) = mpm_io::load(
        &root().join("scenarios").join(name),
        &MaterialRegistry::with_builtin(),
    )
    .unwrap();
    let file = built.design.expect("a silo has a design view");
    assert_eq!(file.refused, None);
    DesignLoads::new(file.silo.unwrap().data).unwrap()
}

fn close(what: &str, got: f64, expected: f64) {
    let rel = (got - expected).abs() / expected.abs();
    assert!(rel <= 0.005, "{what}: {got} against {expected} (0.5 %)");
}

/// The shipped plane DP silo and axisymmetric silo read off their
/// scenarios: the numbers for the paper's silos (recomputed by
/// hand: tests/design_loads.rs of mpm-core), each within 0.5 %. This
/// checks what the scenario gives the code: W = 2 half_width, h_c the fill
/// height, γ = 1500 · 9.81, μ = tan 20° from the wall law, φ_i = 29.38°
/// from the Janssen fill stress.
#[test]
fn the_shipped_silos_are_read_as_the_code_reads_them() {
    let plane = shipped("plane-discharge-dp.ron");
    assert_eq!(plane.data.section, Section::PlaneBin { width: 1.6 });
    assert_eq!(plane.slenderness, Slenderness::Intermediate);
    close("plane z_o", plane.max_normal.z_o, 3.923);
    close("plane p_ho", plane.max_normal.p_ho, 32.34e3);
    close("plane p_hf at the base", plane.wall(2.0).p_hf, 15.36e3);
    close("plane p_vf at the floor", plane.p_vft, 21.23e3);
    let axi = shipped("axisym-discharge.ron");
    assert_eq!(axi.data.section, Section::Circular { radius: 0.15 });
    assert_eq!(axi.slenderness, Slenderness::Squat);
    close("axisymmetric z_o", axi.max_normal.z_o, 0.3677);
    close(
        "axisymmetric p_hf at the base",
        axi.wall(0.25).p_hf,
        1.684e3,
    );
}

fn with_wall(law: &str) -> String {
    SILO.replace(
        "wall: PenaltyCoulomb(friction_angle: 20.0)",
        &format!("wall: {law}"),
    )
}

/// A `Rough` wall, a `Smooth` one and a silo without `φ_i` build and run;
/// only the design view is refused, with what to change.
#[test]
fn a_silo_the_code_cannot_describe_gets_a_reason_not_an_error() {
    let refused = |text: &str| {
        load(text)
            .expect("the scenario builds")
            .design
            .unwrap()
            .refused
            .expect("refused")
    };
    let rough = refused(&with_wall("Rough"));
    assert!(
        rough.contains("Rough") && rough.contains("Coulomb"),
        "{rough}"
    );
    let smooth = refused(&with_wall("Smooth"));
    assert!(smooth.contains("no wall friction"), "{smooth}");
    // SILO's fill has no initial stress with a friction angle.
    let no_phi = refused(SILO);
    assert!(no_phi.contains("silo.design: (friction_angle"), "{no_phi}");
    // Given it, the view is there.
    let given = load(&silo_with("design: (friction_angle: 30.0)")).unwrap();
    assert_eq!(given.design.unwrap().refused, None);
    // Issue 34 item 6: the view off is a warning of the build (printed by
    // `mpm check` and `mpm run`, in summary.json), not only a sentence in
    // design_loads.json.
    let rough = load(&with_wall("Rough")).unwrap();
    assert!(
        rough.info.warnings.iter().any(|w| w.starts_with(
            "the design view (design_loads.json, its figures) is not given: silo.wall is Rough"
        )),
        "{:?}",
        rough.info.warnings
    );
}

/// Issue 34 item 6: K −0.5, φ_i 95°, NaN or a factor below 1 in
/// `silo.design` exited 0 with `warnings: []` and six figures silently not
/// drawn; each is refused before the run at its key. So is a design block
/// the code cannot use (no φ_i to be had).
#[test]
fn out_of_range_design_values_are_refused_at_their_keys() {
    for (entry, key, message) in [
        (
            "k: -0.5",
            "k",
            "silo.design.k is the lateral pressure ratio K, in (0, 1) (got -0.5)",
        ),
        (
            "k: NaN",
            "k",
            "silo.design.k is the lateral pressure ratio K",
        ),
        (
            "friction_angle: 95.0",
            "friction_angle",
            "silo.design.friction_angle is an angle in (0°, 90°) (got 95°)",
        ),
        (
            "repose_angle: NaN",
            "repose_angle",
            "silo.design.repose_angle is an angle",
        ),
        (
            "a_k: 0.5",
            "a_k",
            "silo.design.a_k is a conversion factor, at least 1",
        ),
        (
            "a_phi: 0.9",
            "a_phi",
            "silo.design.a_phi is a conversion factor",
        ),
    ] {
        let text = silo_with(&format!("design: (friction_angle: 30.0, {entry})")).replace(
            "friction_angle: 30.0, friction_angle: 95.0",
            "friction_angle: 95.0",
        );
        let at = common::position_of(&text, &format!("{key}: "));
        let at = if key == "friction_angle" {
            common::position_of(&text, "friction_angle: 95.0")
        } else {
            at
        };
        common::assert_refused_at(&text, at, message);
    }
    let no_phi = silo_with("design: (k: 0.5)");
    let at = common::position_of(&no_phi, "design: (");
    common::assert_refused_at(
        &no_phi,
        at,
        "the code's pressures need the angle of internal friction φ_i",
    );
}

fn run_into(text: &str, out: &Path) {
    let mut built = load(text).unwrap();
    mpm_io::run_with(&mut built, text, out, &mut |_| {}, RunOptions::default()).unwrap();
}

/// The design view leaves the run untouched: the same silo with and
/// without a `design` block (one refused, one given with factors) writes
/// byte-identical tractions and particle frames; the report tables the
/// view, or says why it is not given.
#[test]
fn the_design_view_leaves_the_run_untouched_and_the_report_tables_it() {
    let dirs = [tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap()];
    let plain = with_solver(SILO, USL_ELEMENT).replace("t_end: 0.1", "t_end: 0.02");
    let designed = plain.replacen(
        "        fill:",
        "        design: (friction_angle: 30.0, a_k: 1.1, a_mu: 1.2),\n        fill:",
        1,
    );
    run_into(&plain, dirs[0].path());
    run_into(&designed, dirs[1].path());
    let layout = |i: usize| mpm_io::output::RunLayout::new(dirs[i].path());
    let read = |p: std::path::PathBuf| std::fs::read(p).unwrap();
    assert_eq!(
        read(layout(0).wall_tractions_csv()),
        read(layout(1).wall_tractions_csv())
    );
    let last = mpm_io::output::read_pvd(&layout(0).particles_pvd())
        .unwrap()
        .len()
        - 1;
    assert!(last > 0);
    assert_eq!(
        read(layout(0).particles_vtu(last)),
        read(layout(1).particles_vtu(last))
    );
    assert!(!layout(0).design_loads_csv().exists());
    assert!(layout(1).design_loads_csv().is_file());

    let refused = mpm_io::report::report(dirs[0].path()).unwrap();
    assert!(
        refused.contains("## Design loads (EN 1991-4)\n\nNot given: the code's pressures need the angle of internal friction"),
        "{refused}"
    );
    let md = mpm_io::report::report(dirs[1].path()).unwrap();
    // h_c/d_c = 0.5/0.8: squat; K = 1.1 · 1.1 (1 − sin 30°) = 0.605.
    assert!(md.contains("h_c/d_c = 0.625, squat (Y_R)"), "{md}");
    assert!(
        md.contains("| K (1.1 (1 − sin φ_i)), μ, φ_i, φ_r | 0.605,"),
        "{md}"
    );
    assert!(
        md.contains("| t (s) | wall | part | σ_n / filling |"),
        "{md}"
    );
    assert!(
        md.contains("| bin | wall |") && md.contains("| bin | floor |"),
        "{md}"
    );
    assert!(md.contains("| t (s) | σ_h/σ_v |"), "{md}");
}

/// The design view's figures: one `design_loads_NNNN.png` and one
/// `mobilised_NNNN.png` per output time of a silo the code describes, of
/// their size, with the computed points drawn: the first wall's σ_n
/// points in the palette's blue (0, 114, 178), the τ/σ_n points in its
/// vermillion (213, 94, 0), which nothing else in those figures uses, in
/// more pixels than the legend's marker.
#[cfg(feature = "figures")]
#[test]
fn the_design_figures_are_drawn_for_every_output_time() {
    use mpm_io::figures::{draw_all, DESIGN_SIZE};
    let dir = tempfile::tempdir().unwrap();
    let text = with_solver(SILO, USL_ELEMENT)
        .replace("t_end: 0.1", "t_end: 0.02")
        .replacen(
            "        fill:",
            "        design: (friction_angle: 30.0),\n        fill:",
            1,
        );
    run_into(&text, dir.path());
    let files = draw_all(dir.path()).unwrap();
    let layout = mpm_io::output::RunLayout::new(dir.path());
    let outputs = mpm_io::output::read_tractions(&layout.wall_tractions_csv())
        .unwrap()
        .snapshots
        .len();
    assert!(outputs > 0);
    for j in 0..outputs {
        for path in [layout.design_loads_png(j), layout.mobilised_png(j)] {
            assert!(files.contains(&path), "{} not drawn", path.display());
            let bytes = std::fs::read(&path).unwrap();
            let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
                .read_info()
                .unwrap();
            let mut buf = vec![0; reader.output_buffer_size()];
            let info = reader.next_frame(&mut buf).unwrap();
            assert_eq!((info.width, info.height), DESIGN_SIZE);
            let colour: [u8; 3] = if path == layout.mobilised_png(j) {
                [213, 94, 0]
            } else {
                [0, 114, 178]
            };
            let n = info.color_type.samples();
            let hits = buf[..info.buffer_size()]
                .chunks_exact(n)
                .filter(|c| c[..3] == colour)
                .count();
            // The legend's marker alone is a disc of radius 3 px (under 30
            // pixels); measured: 740 and 117–157 pixels.
            assert!(hits > 60, "{}: {hits} pixels of {colour:?}", path.display());
        }
    }
}
