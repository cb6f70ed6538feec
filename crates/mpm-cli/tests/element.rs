//! `mpm element`: the Drucker–Prager law file through the binary, along the
//! drained triaxial path at σ3 = 100 kPa (docs/scenarios.md, Drucker–Prager
//! single point: q_f = 3 m σ3/(3 − m) = 151.84 kPa at m = 1.00816).

use std::path::{Path, PathBuf};
use std::process::Command;

use mpm_io::output::RunLayout;

fn law_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/laws")
        .join(name)
}

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn mpm(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args(args)
        .output()
        .expect("mpm runs");
    println!("{}", String::from_utf8_lossy(&out.stdout));
    eprintln!("{}", String::from_utf8_lossy(&out.stderr));
    out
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
