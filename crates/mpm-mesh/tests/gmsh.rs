//! Gmsh `.msh` reader: the unit square split into 4 triangles around its
//! centre, written by hand in MSH 2.2 and 4.1 (tests/data/square_v*.msh),
//! parses to the same mesh; sparse tags, unused nodes, physical groups,
//! refused inputs with their line numbers, and a no-panic fuzz.

use std::path::PathBuf;

use mpm_mesh::{read_msh, read_msh_file, GmshError, GmshMesh, Mesh, Vec2};
use proptest::prelude::*;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn fixture(name: &str) -> String {
    std::fs::read_to_string(data(name)).unwrap()
}

fn square(name: &str) -> GmshMesh {
    read_msh_file(&data(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The error of `text`, with its message for assertions.
fn err(text: &str) -> (GmshError, String) {
    let e = read_msh(text).expect_err("should be refused");
    let msg = e.to_string();
    (e, msg)
}

fn check_square(g: &GmshMesh) {
    let m = &g.mesh;
    assert_eq!(m.cell_count(), 4);
    assert_eq!(m.node_count(), 5);
    assert!((m.stats().area - 1.0).abs() < 1e-12);
    assert_eq!(g.node_tags, vec![1, 2, 3, 4, 5]);
    assert_eq!(
        g.physical_names,
        vec![
            (1, 1, "floor".to_string()),
            (1, 2, "walls".to_string()),
            (2, 3, "domain".to_string()),
        ]
    );
    let floor = g.lines_named("floor");
    assert_eq!(floor.len(), 1);
    let p = floor[0].map(|n| m.nodes()[n as usize]);
    assert_eq!(p, [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)]);
    assert_eq!(g.lines_named("walls").len(), 2);
    assert_eq!(g.lines_tagged(0).len(), 1, "top line is in no group");
    assert!(g.lines_named("domain").is_empty(), "a surface name");
    assert!(g.lines_named("nothing").is_empty());
    assert_eq!(g.physical_tag(1, "walls"), Some(2));
    assert_eq!(g.physical_tag(2, "walls"), None);
    // Every Gmsh line is a boundary edge of the mesh.
    let mut edges: Vec<[u32; 2]> = m
        .boundary_edges()
        .iter()
        .map(|&[a, b]| [a.min(b), a.max(b)])
        .collect();
    edges.sort_unstable();
    let mut lines: Vec<[u32; 2]> = g
        .boundary_lines
        .iter()
        .map(|&(_, [a, b])| [a.min(b), a.max(b)])
        .collect();
    lines.sort_unstable();
    assert_eq!(lines, edges);
}

#[test]
fn v22_and_v41_fixtures_give_the_same_square() {
    let a = square("square_v22.msh");
    let b = square("square_v41.msh");
    check_square(&a);
    check_square(&b);
    assert_eq!(a.mesh.nodes(), b.mesh.nodes());
    assert_eq!(a.mesh.cells(), b.mesh.cells());
    assert_eq!(a.boundary_lines, b.boundary_lines);
    assert_eq!(a.physical_names, b.physical_names);
}

#[test]
fn crlf_line_endings_and_unknown_sections() {
    for name in ["square_v22.msh", "square_v41.msh"] {
        let text = fixture(name);
        let crlf = text.replace('\n', "\r\n");
        check_square(&read_msh(&crlf).unwrap());
        // Unknown sections (comments, node data) are skipped anywhere
        // after $MeshFormat, even with `$` lines inside.
        let extra = text.replacen(
            "$EndMeshFormat\n",
            "$EndMeshFormat\n$Comments\nmade by hand\n$ not a section\n$EndComments\n\n",
            1,
        ) + "$NodeData\n1\n\"u\"\n1\n0.0\n3\n0\n1\n1\n1 2.5\n$EndNodeData\n";
        check_square(&read_msh(&extra).unwrap());
    }
}

/// Sparse node tags, an unused node, a line touching it, a triangle in two
/// physical groups (written twice in 2.2), and a clockwise triangle.
#[test]
fn v22_sparse_tags_unused_nodes_and_repeated_elements() {
    let text = "\
$MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
1 7 \"left wall\"
2 1 \"sand\"
$EndPhysicalNames
$Nodes
5
40 0 1 2.5
10 0 0 2.5
999 5 5 2.5
30 1 1 2.5
20 1 0 2.5
$EndNodes
$Elements
7
1 1 2 7 1 40 10
2 1 2 7 1 999 10
3 2 2 1 1 10 20 30
4 2 2 2 1 10 20 30
5 2 2 1 1 10 40 30
6 15 2 0 1 999
7 1 0 20 30
$EndElements
";
    let g = read_msh(text).unwrap();
    assert_eq!(g.mesh.node_count(), 4, "node 999 dropped");
    assert_eq!(g.node_tags, vec![40, 10, 30, 20]);
    assert_eq!(g.mesh.cell_count(), 2, "repeated triangle kept once");
    assert!((g.mesh.stats().area - 1.0).abs() < 1e-12);
    assert_eq!(g.mesh.nodes()[0], Vec2::new(0.0, 1.0));
    // Line 40–10 kept (ids 0, 1), line 999–10 dropped, untagged line 20–30.
    assert_eq!(g.boundary_lines, vec![(7, [0, 1]), (0, [3, 2])]);
    assert_eq!(g.lines_named("left wall"), vec![[0, 1]]);
}

/// Parametric nodes, a curve in two physical groups, an untagged curve,
/// non-contiguous node tags across blocks.
#[test]
fn v41_parametric_nodes_and_multiple_groups() {
    let text = "\
$MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
2
1 5 \"floor\"
1 6 \"everything\"
$EndPhysicalNames
$Entities
0 2 1 0
1 0 0 0 1 0 0 2 5 6 0
2 0 1 0 1 1 0 0 0
3 0 0 0 1 1 0 0 0
$EndEntities
$Nodes
3 5 2 50
1 1 1 2
2
4
0 0 0 0
1 0 0 1
1 2 1 1
50
0 2 0 0.5
2 3 1 2
8
6
1 1 0 0.2 0.3
0 1 0 0.1 0.9
$EndNodes
$Elements
3 4 1 4
1 1 1 1
1 2 4
1 2 1 1
2 6 8
2 3 2 2
3 2 4 8
4 2 8 6
$EndElements
";
    let g = read_msh(text).unwrap();
    assert_eq!(g.mesh.node_count(), 4);
    assert_eq!(g.node_tags, vec![2, 4, 8, 6]);
    assert!((g.mesh.stats().area - 1.0).abs() < 1e-12);
    assert_eq!(g.lines_named("floor"), vec![[0, 1]]);
    assert_eq!(g.lines_named("everything"), vec![[0, 1]]);
    assert_eq!(g.lines_tagged(0), vec![[3, 2]]);
}

fn v22_with_elements(nodes: &str, elements: &str) -> String {
    let n_nodes = nodes.lines().count();
    let n_elements = elements.lines().count();
    format!(
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n{n_nodes}\n{nodes}$EndNodes\n\
         $Elements\n{n_elements}\n{elements}$EndElements\n"
    )
}

const NODES: &str = "1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n";

#[test]
fn refuses_binary_and_other_versions() {
    let text = fixture("square_v41.msh").replacen("4.1 0 8", "4.1 1 8", 1);
    let (e, msg) = err(&text);
    assert!(matches!(e, GmshError::Unsupported { line: 2, .. }), "{msg}");
    assert!(
        msg.contains("binary") && msg.contains("Mesh.Binary = 0"),
        "{msg}"
    );

    for v in ["4.0", "2.1", "3", "1.0"] {
        let text = fixture("square_v22.msh").replacen("2.2 0 8", &format!("{v} 0 8"), 1);
        let (e, msg) = err(&text);
        assert!(matches!(e, GmshError::Unsupported { line: 2, .. }), "{msg}");
        assert!(
            msg.contains(&format!("version {v} is not supported")),
            "{msg}"
        );
        assert!(msg.contains("2.2 or 4.1"), "{msg}");
    }

    let (e, msg) = err("$NOD\n1\n1 0 0 0\n$ENDNOD\n");
    assert_eq!(e.line(), Some(1));
    assert!(msg.contains("MSH 1"), "{msg}");

    // A binary file read from disk: header refused, no UTF-8 error.
    let dir = std::env::temp_dir().join(format!("gmsh-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("binary.msh");
    let mut bytes = b"$MeshFormat\n4.1 1 8\n".to_vec();
    bytes.extend_from_slice(&[1, 0, 0, 0, 0xff, 0xfe, b'\n']);
    bytes.extend_from_slice(b"$EndMeshFormat\n");
    std::fs::write(&path, bytes).unwrap();
    let e = read_msh_file(&path).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, GmshError::InFile { .. }), "{msg}");
    assert_eq!(e.line(), Some(2));
    assert!(msg.contains("binary.msh: line 2: binary"), "{msg}");
    std::fs::remove_dir_all(&dir).ok();

    let e = read_msh_file(&data("no_such_file.msh")).unwrap_err();
    assert!(matches!(e, GmshError::Io { .. }));
    assert_eq!(e.line(), None);
}

#[test]
fn refuses_higher_order_and_quads() {
    let hint = "export linear triangles: Mesh.ElementOrder = 1, no recombination";
    // 6-node triangle in 2.2, on line 17.
    let nodes = format!("{NODES}5 0.5 0 0\n6 1 0.5 0\n7 0.5 0.5 0\n");
    let text = v22_with_elements(&nodes, "1 1 2 0 1 1 2\n2 9 2 0 1 1 2 3 5 6 7\n");
    let (e, msg) = err(&text);
    assert!(
        matches!(e, GmshError::Unsupported { line: 17, .. }),
        "{msg}"
    );
    assert!(
        msg.contains("6-node triangle") && msg.contains(hint),
        "{msg}"
    );
    // Quadrangle block in 4.1: refused at its block header.
    let text = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n2 1 0 4\n1\n2\n3\n4\n\
                0 0 0\n1 0 0\n1 1 0\n0 1 0\n$EndNodes\n$Elements\n1 1 1 1\n2 1 3 1\n\
                1 1 2 3 4\n$EndElements\n";
    let (e, msg) = err(text);
    assert!(
        matches!(e, GmshError::Unsupported { line: 18, .. }),
        "{msg}"
    );
    assert!(msg.contains("quadrangle") && msg.contains(hint), "{msg}");
}

#[test]
fn refuses_non_planar_meshes() {
    let nodes = "1 0 0 0\n2 1 0 0\n3 1 1 0.5\n4 0 1 0\n";
    let text = v22_with_elements(nodes, "1 2 0 1 2 3\n2 2 0 1 3 4\n");
    let (e, msg) = err(&text);
    assert!(matches!(e, GmshError::Unsupported { line: 8, .. }), "{msg}");
    assert!(msg.contains("planar in x–y"), "{msg}");
    // Constant nonzero z, and rounding noise, are fine.
    let nodes = "1 0 0 3\n2 1 0 3.0000000000000004\n3 1 1 3\n4 0 1 3\n";
    let text = v22_with_elements(nodes, "1 2 0 1 2 3\n2 2 0 1 3 4\n");
    assert_eq!(read_msh(&text).unwrap().mesh.cell_count(), 2);
    // z only matters for nodes the triangles use.
    let nodes = format!("{NODES}5 7 7 7\n");
    let text = v22_with_elements(&nodes, "1 2 0 1 2 3\n2 2 0 1 3 4\n");
    assert_eq!(read_msh(&text).unwrap().mesh.node_count(), 4);
}

#[test]
fn syntax_errors_name_the_line_and_what_was_expected() {
    let good = fixture("square_v22.msh");
    // Bad coordinate on line 16 (node 5).
    let (e, msg) = err(&good.replacen("5 0.5 0.5 0", "5 0.5 abc 0", 1));
    assert_eq!(e.line(), Some(16), "{msg}");
    assert!(
        msg.contains("expected the y coordinate") && msg.contains("abc"),
        "{msg}"
    );
    // Missing $EndNodes: the next `$` line is the culprit.
    let (e, msg) = err(&good.replacen("$EndNodes\n", "", 1));
    assert_eq!(e.line(), Some(17), "{msg}");
    assert!(
        msg.contains("expected $EndNodes") && msg.contains("$Elements"),
        "{msg}"
    );
    // Too few elements for the announced count.
    let (e, msg) = err(&good.replacen("\n12\n", "\n13\n", 1));
    assert_eq!(e.line(), Some(32), "{msg}");
    assert!(
        msg.contains("expected an element") && msg.contains("$EndElements"),
        "{msg}"
    );
    // Triangle with 2 nodes.
    let (e, msg) = err(&good.replacen("12 2 2 3 1 4 1 5", "12 2 2 3 1 4 1", 1));
    assert_eq!(e.line(), Some(31), "{msg}");
    assert!(msg.contains("expected 3 node tags"), "{msg}");
    // Truncated file.
    let cut = &good[..good.find("9 2 2 3").unwrap()];
    let (e, msg) = err(cut);
    assert!(matches!(e, GmshError::Syntax { line: 27, .. }), "{msg}");
    assert!(msg.contains("end of file"), "{msg}");
    // Absurd tag count (must not overflow).
    let (e, msg) = err(&good.replacen("12 2 2 3 1", "12 2 18446744073709551615 3 1", 1));
    assert_eq!(e.line(), Some(31), "{msg}");
    // Unquoted physical name.
    let (e, msg) = err(&good.replacen("\"walls\"", "walls", 1));
    assert_eq!(e.line(), Some(7), "{msg}");
    assert!(msg.contains("double quotes"), "{msg}");
    // 4.1: node count in the header disagrees with the blocks.
    let (e, msg) = err(&fixture("square_v41.msh").replacen("9 5 1 5", "9 6 1 5", 1));
    assert_eq!(e.line(), Some(23), "{msg}");
    assert!(msg.contains("announces 6 nodes"), "{msg}");
    // 4.1: element block on a curve missing from $Entities.
    let (e, msg) = err(&fixture("square_v41.msh").replacen("1 4 1 1\n8 4 1", "1 9 1 1\n8 4 1", 1));
    assert_eq!(e.line(), Some(61), "{msg}");
    assert!(msg.contains("curve entity 9"), "{msg}");
}

#[test]
fn inconsistent_data_is_refused_with_its_line() {
    // Undefined node tag.
    let text = v22_with_elements(NODES, "1 2 0 1 2 3\n2 2 0 1 3 8\n");
    let (e, msg) = err(&text);
    assert!(matches!(e, GmshError::Invalid { line: 14, .. }), "{msg}");
    assert!(msg.contains("node tag 8"), "{msg}");
    // Duplicate node tag.
    let text = v22_with_elements("1 0 0 0\n2 1 0 0\n1 1 1 0\n", "1 2 0 1 2 3\n");
    let (e, msg) = err(&text);
    assert!(matches!(e, GmshError::Invalid { line: 8, .. }), "{msg}");
    assert!(msg.contains("defined twice (first at line 6)"), "{msg}");
    // Degenerate triangle.
    let text = v22_with_elements(
        "1 0 0 0\n2 1 0 0\n3 2 0 0\n4 0 1 0\n",
        "1 2 0 1 2 4\n2 2 0 1 2 3\n",
    );
    let (e, msg) = err(&text);
    assert!(matches!(e, GmshError::Invalid { line: 14, .. }), "{msg}");
    assert!(msg.contains("degenerate"), "{msg}");
    // Three triangles on one edge.
    let text = v22_with_elements(
        "1 0 0 0\n2 1 0 0\n3 0.5 1 0\n4 0.5 -1 0\n5 0.5 2 0\n",
        "1 2 0 1 2 3\n2 2 0 1 4 2\n3 2 0 1 2 5\n",
    );
    let (e, msg) = err(&text);
    assert!(matches!(e, GmshError::Invalid { line: 16, .. }), "{msg}");
    assert!(msg.contains("more than two triangles"), "{msg}");
    // Lines only.
    let text = v22_with_elements(NODES, "1 1 0 1 2\n");
    let (e, msg) = err(&text);
    assert!(matches!(e, GmshError::Invalid { line: 11, .. }), "{msg}");
    assert!(msg.contains("no 3-node triangles"), "{msg}");
}

/// Small edits of a valid file: replace, delete or insert one character
/// from a set that keeps the text near the format, or truncate.
#[derive(Debug, Clone)]
enum Edit {
    Truncate(usize),
    Replace(usize, char),
    Delete(usize),
    Insert(usize, char),
    DuplicateLine(usize),
    /// Overwrite the whitespace-separated token at this index.
    Token(usize, &'static str),
}

fn edit_strategy() -> impl Strategy<Value = Edit> {
    let ch = prop::sample::select(vec![
        '0', '1', '2', '3', '9', '-', '.', 'e', ' ', '\n', '$', '"', 'x', '\r',
    ]);
    prop_oneof![
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), ch.clone()).prop_map(|(i, c)| Edit::Replace(i, c)),
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), ch).prop_map(|(i, c)| Edit::Insert(i, c)),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (
            any::<usize>(),
            prop::sample::select(vec![
                "18446744073709551615",
                "18446744073709551616",
                "4294967295",
                "2147483648",
                "-1",
                "0",
                "1e308",
                "1e200",
                "-1e-320",
                "NaN",
                "inf",
                "9",
                "3",
                "\"a b\"",
            ]),
        )
            .prop_map(|(i, t)| Edit::Token(i, t)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut s: Vec<char> = text.chars().collect();
    for e in edits {
        let n = s.len().max(1);
        match *e {
            Edit::Truncate(i) => s.truncate(i % n),
            Edit::Replace(i, c) if !s.is_empty() => s[i % n] = c,
            Edit::Delete(i) if !s.is_empty() => {
                s.remove(i % n);
            }
            Edit::Insert(i, c) => s.insert(i % (s.len() + 1), c),
            Edit::DuplicateLine(i) => {
                let text: String = s.iter().collect();
                let lines: Vec<&str> = text.lines().collect();
                if !lines.is_empty() {
                    let k = i % lines.len();
                    let mut out = lines[..=k].join("\n");
                    out.push('\n');
                    out.push_str(&lines[k..].join("\n"));
                    s = out.chars().collect();
                }
            }
            Edit::Token(i, t) => {
                let text: String = s.iter().collect();
                let starts: Vec<usize> = text
                    .char_indices()
                    .filter(|&(k, c)| {
                        !c.is_whitespace() && (k == 0 || text[..k].ends_with(char::is_whitespace))
                    })
                    .map(|(k, _)| k)
                    .collect();
                if !starts.is_empty() {
                    let k = starts[i % starts.len()];
                    let len = text[k..]
                        .find(char::is_whitespace)
                        .unwrap_or(text.len() - k);
                    let out = format!("{}{}{}", &text[..k], t, &text[k + len..]);
                    s = out.chars().collect();
                }
            }
            _ => {}
        }
    }
    s.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn corrupted_files_never_panic(
        v41 in any::<bool>(),
        edits in prop::collection::vec(edit_strategy(), 1..6),
    ) {
        let text = fixture(if v41 { "square_v41.msh" } else { "square_v22.msh" });
        let bad = apply(&text, &edits);
        match read_msh(&bad) {
            Ok(g) => {
                // Whatever parses is a valid mesh with lines on its nodes.
                prop_assert!(g.mesh.cell_count() >= 1);
                prop_assert_eq!(g.node_tags.len(), g.mesh.node_count());
                for (_, l) in &g.boundary_lines {
                    prop_assert!(l.iter().all(|&n| (n as usize) < g.mesh.node_count()));
                }
            }
            Err(e) => {
                let line = e.line().unwrap();
                prop_assert!(line >= 1 && line <= bad.lines().count().max(1));
                prop_assert!(!e.to_string().is_empty());
            }
        }
    }
}
