//! `mpm element`: the Drucker–Prager law file through the binary, along the
//! drained triaxial path at σ3 = 100 kPa (docs/scenarios.md, Drucker–Prager
//! single point: q_f = 3 m σ3/(3 − m) = 151.84 kPa at m = 1.00816).

use crate::common;

use std::path::{Path, PathBuf};

use common::{mpm, out_dir, shipped};
use mpm_io::output::RunLayout;

fn law_file(name: &str) -> PathBuf {
    shipped(&format!("laws/{name}"))
}

#[test]
fn dp_triaxial_at_100_kpa_fails_at_151_84_kpa() {
    let out = out_dir("element-dp-triaxial");
    let law = law_file("drucker-prager.ron");
    let run = mpm(&[
        "element",
        law.to_str().unwrap(),
        "--path",
        "triaxial",
        "--confining",
        "100e3",
        "--strain",
        "0.3",
        "--steps",
        "3000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success());
    let files = RunLayout::new(&out);
    let csv = std::fs::read_to_string(files.element_csv()).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("strain_axial,strain_vol,sigma_axial,sigma_radial,p,q")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3001);
    let last = rows.last().unwrap();
    let q = last[5];
    println!("q_f = {q:.2} Pa");
    // 0.5 % (docs/scenarios.md tolerance for the single-point checks).
    assert!((q / 151.84e3 - 1.0).abs() < 5e-3, "q_f = {q}");
    assert!((last[0] - 0.3).abs() < 1e-12, "ε_a = {}", last[0]);
    let png = std::fs::read(files.element_png()).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
}

#[test]
fn a_typo_in_the_law_file_is_reported_with_file_line_and_column() {
    let dir = out_dir("element-typo");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(law_file("drucker-prager.ron"))
        .unwrap()
        .replace("friction_angle:", "friction_angel:");
    let file = dir.join("typo.ron");
    std::fs::write(&file, &text).unwrap();
    let run = mpm(&[
        "element",
        file.to_str().unwrap(),
        "--path",
        "oedometric",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    let line = text
        .lines()
        .position(|l| l.contains("friction_angel"))
        .unwrap()
        + 1;
    let col = text
        .lines()
        .nth(line - 1)
        .unwrap()
        .find("friction_angel")
        .unwrap()
        + 1;
    assert!(
        err.contains(&format!("typo.ron:{line}:{col}: in `DruckerPrager`")),
        "{err}"
    );
    assert!(err.contains("friction_angel"), "{err}");
    assert!(!RunLayout::new(dir.join("out")).element_csv().exists());
}

fn rows_of(out: &Path) -> Vec<Vec<f64>> {
    let csv = std::fs::read_to_string(RunLayout::new(out).element_csv()).unwrap();
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

fn element(law: &str, extra: &[&str], out: &Path) -> (Vec<Vec<f64>>, String) {
    let law = law_file(law);
    let mut args = vec!["element", law.to_str().unwrap()];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", out.to_str().unwrap()]);
    let run = mpm(&args);
    assert!(run.status.success());
    (
        rows_of(out),
        String::from_utf8_lossy(&run.stderr).into_owned(),
    )
}

/// The filling law's pressure follows from its density (600 Pa at
/// 1500 kg/m³): by default the triaxial test starts there and stays there
/// (σ_r = 600 Pa), reaching q/p = m = 1.02857 at φ = 30°
/// (docs/equations.md §Filling model), with no warning. At the old default,
/// 100 kPa, the first step collapses it to 717.7 Pa: warned, with the
/// density that holds 100 kPa (1585.4 kg/m³).
#[test]
fn the_filling_law_starts_at_its_own_pressure_and_warns_at_another() {
    let out = out_dir("element-filling-default");
    let (rows, err) = element("filling.ron", &["--path", "triaxial"], &out);
    assert!(!err.contains("warning"), "{err}");
    let (first, second, last) = (&rows[0], &rows[1], rows.last().unwrap());
    assert!((first[4] - 600.0).abs() < 1e-9, "p0 = {}", first[4]);
    assert!((second[4] / 600.0 - 1.0).abs() < 0.02, "p1 = {}", second[4]);
    assert!((last[3] - 600.0).abs() < 1e-3, "σ_r = {}", last[3]);
    assert!(
        (last[5] / last[4] - 1.02857).abs() < 1e-4,
        "q/p = {}",
        last[5] / last[4]
    );

    let (rows, err) = element(
        "filling.ron",
        &["--path", "triaxial", "--confining", "100e3"],
        &out_dir("element-filling-100kpa"),
    );
    assert!((rows[1][4] - 717.7).abs() < 0.1, "p1 = {}", rows[1][4]);
    assert!(
        err.contains("warning: the law does not hold the confining pressure 100000 Pa: the first increment took p to 717.7 Pa"),
        "{err}"
    );
    assert!(err.contains("--confining 600.0"), "{err}");
    assert!(
        err.contains("density to 1585.4 kg/m³ for 100000 Pa"),
        "{err}"
    );
}

/// On the isotropic path the default strain keeps each pressure-dependent
/// law below 10 MPa (filling: 600 Pa → 61.8 kPa at 5 %; Kolymbas:
/// 100 kPa → 383 kPa at 2 %), without a warning; `--strain 0.3` drives
/// both past 1e13 Pa, and that is warned about.
#[test]
fn the_isotropic_defaults_stay_in_range_and_thirty_percent_is_warned() {
    for (law, p_end) in [("filling.ron", 61805.87), ("kolymbas.ron", 383413.58)] {
        let out = out_dir(&format!("element-iso-{law}"));
        let (rows, err) = element(law, &["--path", "isotropic"], &out);
        assert!(!err.contains("warning"), "{law}: {err}");
        let p = rows.last().unwrap()[4];
        assert!((p / p_end - 1.0).abs() < 1e-6, "{law}: p = {p}");

        let (rows, err) = element(law, &["--path", "isotropic", "--strain", "0.3"], &out);
        assert!(rows.last().unwrap()[4] > 1e13);
        assert!(
            err.contains("warning: the pressure passes 10 MPa"),
            "{law}: {err}"
        );
    }
}

/// The μ(I) law file (`scenarios/laws/mu-i.ron`) along steady simple
/// shear at 1 kPa: `σ_xy/p` at the end is `μ(I)` of the imposed rate,
/// `μ_s + (μ_2 − μ_s)/(I_0/I + 1)` with `I = γ̇ d/sqrt(p/ρ_s)`, at three
/// rates (to 1e-4: the Jaumann rotation turns the stress off the shear
/// direction by about τ/G = 1.5e-3, which changes the ratio by ~1e-6).
#[test]
fn mu_i_simple_shear_shows_mu_of_i_at_its_rate() {
    let (mu_s, mu_2, i0, d, rho_s) = (0.58206, 0.84368, 0.279, 0.53e-3, 2450.0);
    for rate in ["1", "100", "1000"] {
        let out = out_dir(&format!("element-mu-i-{rate}"));
        let (rows, err) = element(
            "mu-i.ron",
            &[
                "--path",
                "simple-shear",
                "--confining",
                "1e3",
                "--rate",
                rate,
            ],
            &out,
        );
        assert!(err.is_empty(), "{err}");
        let last = rows.last().unwrap();
        let (p, tau) = (last[4], last[7]);
        let i = rate.parse::<f64>().unwrap() * d / (p / rho_s).sqrt();
        let mu = mu_s + (mu_2 - mu_s) / (i0 / i + 1.0);
        println!(
            "γ̇ = {rate}: I = {i:.4e}, σ_xy/p = {:.6}, μ(I) = {mu:.6}",
            tau / p
        );
        assert!((tau / p / mu - 1.0).abs() < 1e-4, "{rate}: {}", tau / p);
    }
}

/// Hostun sand (`scenarios/laws/hostun-sand.ron`, e = 0.767 at
/// 1500 kg/m³, denser than critical at 100 kPa: e_c = 0.873) along the
/// undrained path through the binary: the volume is kept, so the pressure
/// rises towards the critical one of e = 0.767, p_c = h_s/3
/// (ln(e_c0/e))^(1/n) = 1.93 MPa, and the stress ratio towards
/// sin φ_c = sin 31°, q/p = 6 sin φ_c/(3 − sin φ_c) = 1.2436 (measured at
/// ε_a = 0.3: p = 661 kPa, q/p = 1.2734, still on the way). A start at
/// 10 kPa with a density looser than e_i there (1280 kg/m³: e = 1.070
/// against e_i = 1.038) is refused, naming it.
#[test]
fn hostun_sand_undrained_rises_towards_its_critical_pressure() {
    let out = out_dir("element-hostun-undrained");
    let (rows, err) = element(
        "hostun-sand.ron",
        &["--path", "undrained-triaxial", "--strain", "0.3"],
        &out,
    );
    assert!(err.is_empty(), "{err}");
    let last = rows.last().unwrap();
    let (strain_vol, p, q) = (last[1], last[4], last[5]);
    println!("ε_v = {strain_vol:e}, p = {p:.0} Pa, q/p = {:.4}", q / p);
    assert!(strain_vol.abs() < 1e-12);
    assert!(p > 5e5 && p < 1.93e6, "{p}");
    let m = 6.0 * 31f64.to_radians().sin() / (3.0 - 31f64.to_radians().sin());
    assert!((q / p / m - 1.0).abs() < 0.05, "{}", q / p);
    let dir = out_dir("element-hostun-loose");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(law_file("hostun-sand.ron"))
        .unwrap()
        .replace("density: 1500.0", "density: 1280.0");
    let file = dir.join("loose.ron");
    std::fs::write(&file, &text).unwrap();
    let run = mpm(&[
        "element",
        file.to_str().unwrap(),
        "--path",
        "triaxial",
        "--confining",
        "10e3",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("looser") && err.contains("e_i(p)"), "{err}");
}

/// Issue 34 item 17: negative numbers as option values were taken for
/// flags ("unexpected argument '-0'"); now they are values, and a value
/// out of its range gets the range: a negative confining pressure the
/// law's sentence, `--threads -1` and `--steps -5` theirs, while a
/// negative strain (triaxial extension) runs.
#[test]
fn negative_option_values_are_values_with_their_range_messages() {
    let out = out_dir("element-negative");
    let law = law_file("drucker-prager.ron");
    let element = |extra: &[&str]| {
        let mut args = vec![
            "element",
            law.to_str().unwrap(),
            "--path",
            "triaxial",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        mpm(&args)
    };
    let stderr = |o: &std::process::Output| String::from_utf8_lossy(&o.stderr).into_owned();
    let extension = element(&[
        "--strain",
        "-0.01",
        "--confining",
        "100e3",
        "--steps",
        "200",
    ]);
    assert!(extension.status.success(), "{}", stderr(&extension));
    let confining = element(&["--confining", "-100e3", "--strain", "0.1"]);
    assert!(!confining.status.success());
    assert!(
        stderr(&confining)
            .contains("the confining pressure must be non-negative and finite (got -100000 Pa"),
        "{}",
        stderr(&confining)
    );
    let steps = element(&["--steps", "-5"]);
    assert!(
        stderr(&steps).contains(
            "invalid value '-5' for '--steps <STEPS>': give a whole number of at least 1"
        ),
        "{}",
        stderr(&steps)
    );
    let threads = mpm(&["check", "--threads", "-1", law.to_str().unwrap()]);
    assert!(
        stderr(&threads)
            .contains("invalid value '-1' for '--threads <N>': give a number of threads, or 0 for all the cores"),
        "{}",
        stderr(&threads)
    );
}
