//! PNG charts: size, non-blank content in the palette colours, text drawn
//! with the bundled font, and robustness to empty or non-finite data.

use std::collections::HashSet;
use std::path::Path;

use mpm_io::output::{draw_line_chart, draw_two_panel, LineChart, LineStyle, Series2};

/// Decode an 8-bit RGB PNG: (width, height, pixels).
fn decode(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let px = buf[..info.buffer_size()]
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width, info.height, px)
}

fn flow_chart() -> LineChart {
    let t: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.01).collect();
    LineChart {
        title: "Flow rate".into(),
        x_label: "time t [s]".into(),
        y_label: "mass flow rate W [kg/s]".into(),
        series: vec![
            Series2::new(
                "MPM",
                t.iter()
                    .map(|&t| (t, 10.0 * (1.0 - (-5.0 * t).exp()) + 0.3 * (40.0 * t).sin()))
                    .collect(),
                LineStyle::Solid,
                0,
            ),
            Series2::new(
                "Beverloo",
                vec![(0.0, 9.5), (2.0, 9.5)],
                LineStyle::Dashed,
                1,
            ),
            Series2::new(
                "experiment",
                (0..10)
                    .map(|i| (0.2 * f64::from(i), 9.0 + 0.1 * f64::from(i)))
                    .collect(),
                LineStyle::Points,
                2,
            ),
        ],
    }
}

#[test]
fn line_chart_png_has_the_requested_size_and_draws_each_series_colour() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flow_rate.png");
    draw_line_chart(&path, &flow_chart(), (800, 500)).unwrap();
    let (w, h, px) = decode(&path);
    assert_eq!((w, h), (800, 500));
    let non_white = px.iter().filter(|p| **p != [255, 255, 255]).count();
    assert!(non_white > 8_000, "{non_white} non-white pixels");
    let colours: HashSet<[u8; 3]> = px.iter().copied().collect();
    // Palette entries 0, 1, 2 (Okabe–Ito blue, vermillion, bluish green).
    for c in [[0, 114, 178], [213, 94, 0], [0, 158, 115]] {
        assert!(colours.contains(&c), "colour {c:?} not drawn");
    }
    // Anti-aliased text produces many grey levels.
    let greys = colours
        .iter()
        .filter(|c| c[0] == c[1] && c[1] == c[2])
        .count();
    assert!(greys > 20, "{greys} grey levels: no text drawn?");
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "temporary file left behind");
}

#[test]
fn two_panel_png_stacks_both_charts() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("element.png");
    let eps: Vec<f64> = (0..=100).map(|i| 0.001 * f64::from(i)).collect();
    let top = LineChart {
        title: "Triaxial compression".into(),
        x_label: "axial strain ε_a".into(),
        y_label: "q / p".into(),
        series: vec![Series2::new(
            "q/p",
            eps.iter()
                .map(|&e| (e, 1.2 * (1.0 - (-80.0 * e).exp())))
                .collect(),
            LineStyle::Solid,
            0,
        )],
    };
    let bottom = LineChart {
        title: String::new(),
        x_label: "axial strain ε_a".into(),
        y_label: "ε_vol".into(),
        series: vec![Series2::new(
            "ε_vol",
            eps.iter().map(|&e| (e, -0.3 * e + 4.0 * e * e)).collect(),
            LineStyle::Dashed,
            1,
        )],
    };
    draw_two_panel(&path, &top, &bottom, (800, 900)).unwrap();
    let (w, h, px) = decode(&path);
    assert_eq!((w, h), (800, 900));
    let row_has = |rows: std::ops::Range<u32>, c: [u8; 3]| {
        rows.flat_map(|y| (0..w).map(move |x| (y * w + x) as usize))
            .any(|i| px[i] == c)
    };
    assert!(row_has(0..450, [0, 114, 178]), "top curve missing");
    assert!(
        !row_has(450..900, [0, 114, 178]),
        "top curve in the bottom panel"
    );
    assert!(row_has(450..900, [213, 94, 0]), "bottom curve missing");
}

#[test]
fn chart_with_empty_constant_and_non_finite_series_still_draws() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("odd.png");
    let chart = LineChart {
        title: "odd data".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        series: vec![
            Series2::new("empty", vec![], LineStyle::Solid, 0),
            Series2::new(
                "constant with NaN",
                vec![
                    (0.0, 2.0),
                    (1.0, f64::NAN),
                    (2.0, 2.0),
                    (f64::INFINITY, 2.0),
                ],
                LineStyle::Solid,
                3,
            ),
            Series2::new("", vec![(1.0, 2.0)], LineStyle::Points, 9),
        ],
    };
    draw_line_chart(&path, &chart, (400, 300)).unwrap();
    assert_eq!(decode(&path).0, 400);
    let nothing = LineChart::default();
    draw_line_chart(&path, &nothing, (300, 200)).unwrap();
    assert_eq!(decode(&path).1, 200);
}

#[test]
fn plot_into_a_missing_folder_is_an_error_naming_the_file() {
    let path = Path::new("/nonexistent-folder-for-mpm-io-test/f.png");
    let err = draw_line_chart(path, &flow_chart(), (200, 100)).unwrap_err();
    assert!(err.to_string().contains("f.png"), "{err}");
}
