//! Wall tractions averaged over bands of the walls (issue 36, item 5;
//! docs/design-loads.md §Pressures averaged as a wall feels them): the
//! band's length from `output.traction_band` or its default, and the
//! columns a run writes. The averaging itself is checked against the
//! integral of the nodal tractions in `mpm-contact`'s tests (`band::`).

use crate::common;

use common::{load, GOOD, SILO};
use mpm_io::output::{read_tractions, RunLayout};

/// A tenth of the bin's width for a silo (`half_width` 0.4 m: 0.08 m), a
/// tenth of the mesh's width elsewhere (1 m: 0.1 m), the scenario's when
/// it gives one.
#[test]
fn the_band_is_a_tenth_of_the_bin_s_width_unless_the_scenario_says() {
    assert!((load(SILO).unwrap().traction_band - 0.08).abs() < 1e-15);
    assert!((load(GOOD).unwrap().traction_band - 0.1).abs() < 1e-15);
    let given = SILO.replace("    time:", "    output: (traction_band: 0.25),\n    time:");
    assert_eq!(load(&given).unwrap().traction_band, 0.25);
}

/// `wall_tractions.csv` holds the banded columns after the nodal ones;
/// with `traction_band: 0` they are the nodal tractions, and with a band
/// longer than every wall each wall's banded `σ_n` is one value per face.
#[test]
fn a_run_writes_the_banded_tractions_beside_the_nodal_ones() {
    for (band, check) in [(0.0, "nodal"), (0.08, "default")] {
        let text = SILO.replace(
            "    time:",
            &format!("    output: (traction_band: {band}, particles: false),\n    time:"),
        );
        let mut built = load(&text).unwrap();
        built.planned_steps = Some(40);
        let out = tempfile::tempdir().unwrap();
        let (s, _) = mpm_io::run(&mut built, &text, out.path(), &mut |_| {}).unwrap();
        assert_eq!(s.traction_band, band);
        let csv = RunLayout::new(out.path()).wall_tractions_csv();
        let header = std::fs::read_to_string(&csv).unwrap();
        assert!(
            header.starts_with("t,wall,s,x,y,sigma_n,tau,sigma_n_band,tau_band\n"),
            "{header}"
        );
        let table = read_tractions(&csv).unwrap();
        let last = table.snapshots.last().unwrap();
        let max = s.traction_max.last().unwrap();
        let banded_max = last
            .rows
            .iter()
            .map(|r| r.sigma_n_band.unwrap())
            .fold(0.0f64, f64::max);
        assert_eq!(banded_max, max.sigma_max_band, "{check}");
        if band == 0.0 {
            for r in &last.rows {
                assert_eq!(r.sigma_n_band, Some(r.sigma_n), "{r:?}");
                assert_eq!(r.tau_band, Some(r.tau), "{r:?}");
            }
        } else {
            // Averaging lowers the peaks.
            assert!(max.sigma_max_band <= max.sigma_max, "{max:?}");
            assert!(max.sigma_max_band > 0.0, "{max:?}");
        }
    }
}
