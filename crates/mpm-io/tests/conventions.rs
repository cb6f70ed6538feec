//! A half model's mass figures in both conventions (README §What a run
//! writes, `mpm_io::conventions`): in `series.csv` and `summary.json` the
//! model's figures balance (`mass + removed + discharged` = the initial
//! mass, at every row), the whole silo's are the model's times the
//! symmetry factor and balance too, and the older columns keep their
//! meaning — whose mix (`mass` of the model, `mass_discharged` of the whole
//! silo) does not balance.

use std::path::PathBuf;

use mpm_io::conventions::SERIES_CONVENTION_COLUMNS;
use mpm_io::output::{read_csv, read_summary, RunLayout};
use mpm_io::run::SERIES_COLUMNS;
use mpm_io::MaterialRegistry;

#[test]
fn a_half_silos_series_and_summary_balance_in_each_convention() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fingerprints/tiny-half-silo-gate.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut built = mpm_io::load_str(&text, &path, &MaterialRegistry::with_builtin()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (s, failure) = mpm_io::run(&mut built, &text, dir.path(), &mut |_| {}).unwrap();
    assert!(failure.is_none(), "{failure:?}");
    assert_eq!(s.symmetry_factor, 2.0);
    let layout = RunLayout::new(dir.path());

    let (columns, rows) = read_csv(&layout.series_csv()).unwrap();
    assert_eq!(
        columns,
        [SERIES_COLUMNS, SERIES_CONVENTION_COLUMNS].concat()
    );
    let col = |name: &str| columns.iter().position(|c| c == name).unwrap();
    let m0 = s.model.mass_initial;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    for r in &rows {
        let pick = |names: &[&str]| -> [f64; 4] { std::array::from_fn(|k| r[col(names[k])]) };
        let [mass, removed, discharged, rate] = pick(&SERIES_CONVENTION_COLUMNS[..4]);
        let [mass_w, removed_w, discharged_w, rate_w] = pick(&SERIES_CONVENTION_COLUMNS[4..]);
        assert!(close(mass + removed + discharged, m0), "{r:?}");
        assert!(close(mass_w + removed_w + discharged_w, 2.0 * m0), "{r:?}");
        assert!(
            close(mass_w, 2.0 * mass) && close(rate_w, 2.0 * rate),
            "{r:?}"
        );
        // The older columns, unchanged.
        assert_eq!(r[col("mass")], mass);
        assert_eq!(r[col("mass_removed")], removed);
        assert_eq!(r[col("mass_discharged")], discharged_w);
        assert_eq!(r[col("flow_rate")], rate_w);
    }
    let last = rows.last().unwrap();
    let mix = last[col("mass")] + last[col("mass_discharged")];
    assert!(
        mix - m0 > 10.0,
        "the older mix should not balance: {mix} vs {m0}"
    );

    let file = read_summary(&layout.summary_json()).unwrap();
    let (model, whole) = (file.model.unwrap(), file.whole.unwrap());
    let sum = |f: &mpm_io::output::MassFiguresFile| {
        f.mass_final.unwrap() + f.mass_removed.unwrap() + f.mass_discharged.unwrap()
    };
    assert!(s.model.mass_discharged > 10.0, "{:?}", s.model);
    assert!(close(sum(&model), model.mass_initial.unwrap()));
    assert!(close(sum(&whole), whole.mass_initial.unwrap()));
    assert!(close(whole.mass_initial.unwrap(), 2.0 * m0));
    assert_eq!(whole.mass_discharged, file.mass_discharged);
    assert_eq!(whole.flow_rate_mean, file.flow_rate_mean);
    assert!(close(
        model.flow_rate_mean.unwrap() * 2.0,
        file.flow_rate_mean.unwrap()
    ));
    let md = mpm_io::report::report(dir.path()).unwrap();
    assert!(md.contains("| | model (kg) | whole silo (kg) |"), "{md}");
}
