//! The small writers: atomic replacement, CSV series, the PVD collection
//! and summary JSON.

use std::fs;
use std::io::{self, Write};
use std::path::Path;

use mpm_io::output::{
    read_csv, write_atomic, write_atomic_bytes, write_json, OutputError, PvdCollection, RunLayout,
    Series,
};

fn file_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn atomic_write_replaces_the_target_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.txt");
    write_atomic_bytes(&path, b"first").unwrap();
    write_atomic(&path, |w| w.write_all(b"second")).unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second");
    assert_eq!(file_names(dir.path()), ["a.txt"]);
}

#[test]
fn failed_atomic_write_keeps_the_old_file_and_removes_the_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.txt");
    write_atomic_bytes(&path, b"old").unwrap();
    let err = write_atomic(&path, |w| {
        w.write_all(b"half of the new")?;
        Err(io::Error::other("interrupted"))
    })
    .unwrap_err();
    assert_eq!(err.to_string(), "interrupted");
    assert_eq!(fs::read(&path).unwrap(), b"old");
    assert_eq!(file_names(dir.path()), ["a.txt"]);
}

#[test]
fn panicking_atomic_write_removes_the_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.txt");
    let result = std::panic::catch_unwind(|| {
        let _ = write_atomic(&path, |w| {
            w.write_all(b"partial")?;
            panic!("writer bug");
        });
    });
    assert!(result.is_err());
    assert!(file_names(dir.path()).is_empty());
}

#[test]
fn atomic_write_to_a_path_without_file_name_is_an_error() {
    assert!(write_atomic_bytes(Path::new("/"), b"x").is_err());
}

#[test]
fn csv_round_trips_every_value_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flow_rate.csv");
    let mut s = Series::new(&["t", "mass_rate", "beverloo"]);
    let rows = [
        [0.0, 0.0, 12.5],
        [1e-4, 0.1 + 0.2, -1.0 / 3.0],
        [2.5e-9, 6.02214076e23, f64::MIN_POSITIVE],
        [1e7, f64::INFINITY, f64::NEG_INFINITY],
    ];
    for r in &rows {
        s.push_row(r);
    }
    s.push_row(&[3.0, f64::NAN, -0.0]);
    assert_eq!(s.len(), 5);
    assert_eq!(s.column("beverloo").unwrap()[0], 12.5);
    s.write(&path).unwrap();

    let text = fs::read_to_string(&path).unwrap();
    assert!(
        text.starts_with("t,mass_rate,beverloo\n0,0,12.5\n"),
        "{text}"
    );
    let (columns, read) = read_csv(&path).unwrap();
    assert_eq!(columns, ["t", "mass_rate", "beverloo"]);
    assert_eq!(read.len(), 5);
    for (a, b) in read.iter().zip(&rows) {
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x.to_bits(), y.to_bits(), "{x} vs {y}");
        }
    }
    assert!(read[4][1].is_nan());
    assert_eq!(read[4][2].to_bits(), (-0.0f64).to_bits());
}

#[test]
fn empty_series_writes_only_the_header() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("wall_tractions.csv");
    Series::new(&["t", "x", "sigma_n"]).write(&path).unwrap();
    assert_eq!(fs::read_to_string(&path).unwrap(), "t,x,sigma_n\n");
    let (columns, rows) = read_csv(&path).unwrap();
    assert_eq!(columns.len(), 3);
    assert!(rows.is_empty());
}

#[test]
#[should_panic(expected = "Series row has 2 values")]
fn series_row_of_the_wrong_length_is_a_caller_bug() {
    Series::new(&["a", "b", "c"]).push_row(&[1.0, 2.0]);
}

#[test]
fn csv_reader_names_the_file_and_line_of_a_bad_row() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    fs::write(&path, "t,q\n0,1\n\n1,abc\n").unwrap();
    let err = read_csv(&path).unwrap_err();
    assert!(matches!(err, OutputError::Parse { line: 4, .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.contains("bad.csv:4") && msg.contains("\"abc\""),
        "{msg}"
    );

    fs::write(&path, "t,q\n0,1,2\n").unwrap();
    let msg = read_csv(&path).unwrap_err().to_string();
    assert!(
        msg.contains("bad.csv:2") && msg.contains("3 fields"),
        "{msg}"
    );

    fs::write(&path, "").unwrap();
    assert!(read_csv(&path).is_err());
    assert!(matches!(
        read_csv(&dir.path().join("missing.csv")),
        Err(OutputError::Read { .. })
    ));
}

#[test]
fn pvd_lists_every_pushed_frame_after_each_push() {
    let dir = tempfile::tempdir().unwrap();
    let path = RunLayout::new(dir.path()).particles_pvd();
    let mut pvd = PvdCollection::new(&path);
    assert!(!path.exists(), "nothing is written before the first frame");
    pvd.push(0.0, RunLayout::particles_vtu_name(0)).unwrap();
    let one = fs::read_to_string(&path).unwrap();
    assert_eq!(one.matches("<DataSet").count(), 1);
    pvd.push(0.1 + 0.2, RunLayout::particles_vtu_name(1))
        .unwrap();
    pvd.push(2.5e-5, "a&b\".vtu").unwrap();
    let text = fs::read_to_string(&path).unwrap();
    assert!(text.starts_with(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n"
    ));
    assert!(text.ends_with("  </Collection>\n</VTKFile>\n"));
    assert!(text.contains(
        "<DataSet timestep=\"0.30000000000000004\" group=\"\" part=\"0\" file=\"particles_0001.vtu\"/>"
    ));
    assert!(text.contains("timestep=\"2.5e-5\" group=\"\" part=\"0\" file=\"a&amp;b&quot;.vtu\""));
    assert_eq!(text.matches("<DataSet").count(), 3);
    assert_eq!(pvd.entries().len(), 3);
    assert_eq!(file_names(dir.path()), ["particles.pvd"]);
}

#[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
struct Summary {
    name: String,
    steps: u64,
    mean_flow_rate: f64,
    apex_events: Vec<u32>,
}

#[test]
fn summary_json_is_pretty_and_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let path = RunLayout::new(dir.path()).summary_json();
    let s = Summary {
        name: "silo".into(),
        steps: 12_000,
        mean_flow_rate: 0.1 + 0.2,
        apex_events: vec![0, 3],
    };
    write_json(&path, &s).unwrap();
    let text = fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("{\n  \"name\": \"silo\",\n"), "{text}");
    assert!(text.ends_with("}\n"));
    let back: Summary = serde_json::from_str(&text).unwrap();
    assert_eq!(back, s);
}
