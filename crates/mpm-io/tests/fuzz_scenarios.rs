//! A fuzz test of what `mpm check` does (issue 10): every shipped scenario
//! (the verification problems, the paper's silos and the fingerprints'
//! small runs, and the inputs of issue 34: sources, a `silo.design`
//! block, a gate after the end), mutated — characters deleted, inserted or replaced,
//! numbers replaced by awkward ones, lines dropped, duplicated or swapped —
//! is parsed and built with [`mpm_io::load_str`], which must never panic
//! and must end in a scenario that builds or in an error placed at a line
//! and column of the text.
//!
//! No error lacks a position by nature here: a parse error has RON's span,
//! a refusal made while building is placed at its key path or at the
//! nearest ancestor written (the scenario itself at worst), a law's error
//! inside its parameters or at its name. (Only `mpm_io::load`'s "cannot
//! read the scenario" has none, and it is not reached from text.)
//!
//! A fixed number of cases from a fixed seed, so that CI runs the same
//! inputs every time (1024, 20–60 s in release on the shared 2-core
//! machine, most of it the silo-in-silo's quasi-static solves of the
//! mutations that build; 256 in a debug build); `MPM_FUZZ_CASES`, `MPM_FUZZ_SEED` and `MPM_FUZZ_DEPTH`
//! (mutations per case, 3) run more and others, `MPM_FUZZ_TRACE` prints
//! each case and its outcome. Mutations never insert a `0`, so a mesh size
//! or a spacing is not cut tenfold (a silo of a million cells), and number
//! edits at most halve or double a value (or make it 0, ±1, NaN, ±inf,
//! 1e±300, which the build refuses quickly).

use crate::common;

use std::path::{Path, PathBuf};

use common::{root, shipped_scenarios};
use mpm_io::{ErrorKind, MaterialRegistry, Part};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

/// `(path, text)` of every shipped scenario, and of the texts issue 34
/// added inputs for: a box fed by a source (`common::FED`, and by a source
/// of a given mass), a silo with a `design` block, a silo whose gate opens
/// after the end.
fn shipped() -> Vec<(PathBuf, String)> {
    let mut all: Vec<(PathBuf, String)> = shipped_scenarios()
        .into_iter()
        .map(|f| {
            let text = std::fs::read_to_string(&f).unwrap();
            (f, text)
        })
        .collect();
    for (name, text) in [
        ("fed.ron", common::FED.to_string()),
        (
            "fed-by-mass.ron",
            common::FED.replace(
                "amount: Density(1500.0)",
                "amount: Mass(2.5), period: 0.004",
            ),
        ),
        (
            "designed-silo.ron",
            common::silo_with("design: (friction_angle: 30.0, k: 0.5, a_k: 1.1, a_mu: 1.2)"),
        ),
        ("late-gate-silo.ron", common::silo_with("gate_open_at: 0.5")),
    ] {
        all.push((root().join(name), text));
    }
    all
}

/// Characters a mutation inserts or writes over one: RON's punctuation,
/// signs, letters of `e`, `inf`, `NaN`, `Some`, digits but `0`, blanks.
const CHARS: &[char] = &[
    '(', ')', '[', ']', '{', '}', ',', ':', '"', '/', '*', '-', '+', '.', 'e', 'E', 'N', 'a', 'i',
    'n', 'f', 'S', '_', '#', '!', '1', '2', '5', '9', ' ', '\n', 'é',
];

/// What replaces a number.
#[derive(Debug, Clone, Copy)]
enum NumberEdit {
    Zero,
    MinusOne,
    Negated,
    Halved,
    Doubled,
    PlusHalf,
    NaN,
    Infinity,
    MinusInfinity,
    Huge,
    Tiny,
}

/// A place among `n`: `u32::MAX` is the last.
#[derive(Debug, Clone, Copy)]
struct Index(u32);

impl Index {
    fn index(self, n: usize) -> usize {
        ((u64::from(self.0) * n as u64) >> 32) as usize
    }
}

fn index() -> impl Strategy<Value = Index> {
    any::<u32>().prop_map(Index)
}

#[derive(Debug, Clone)]
enum Mutation {
    DeleteChar(Index),
    InsertChar(Index, char),
    ReplaceChar(Index, char),
    Number(Index, NumberEdit),
    DropLine(Index),
    DuplicateLine(Index),
    SwapLines(Index, Index),
}

fn number_edit() -> impl Strategy<Value = NumberEdit> {
    prop_oneof![
        Just(NumberEdit::Zero),
        Just(NumberEdit::MinusOne),
        Just(NumberEdit::Negated),
        Just(NumberEdit::Halved),
        Just(NumberEdit::Doubled),
        Just(NumberEdit::PlusHalf),
        Just(NumberEdit::NaN),
        Just(NumberEdit::Infinity),
        Just(NumberEdit::MinusInfinity),
        Just(NumberEdit::Huge),
        Just(NumberEdit::Tiny),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let ch = proptest::sample::select(CHARS);
    let edit = number_edit();
    prop_oneof![
        1 => index().prop_map(Mutation::DeleteChar),
        1 => (index(), ch.clone()).prop_map(|(i, c)| Mutation::InsertChar(i, c)),
        1 => (index(), ch).prop_map(|(i, c)| Mutation::ReplaceChar(i, c)),
        3 => (index(), edit).prop_map(|(i, e)| Mutation::Number(i, e)),
        1 => index().prop_map(Mutation::DropLine),
        1 => index().prop_map(Mutation::DuplicateLine),
        1 => (index(), index()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
    ]
}

/// Byte ranges of the numbers in `text`: a digit run not inside a name,
/// with its sign, fraction and exponent.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            && (i == 0
                || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.'));
        if !starts {
            i += 1;
            continue;
        }
        let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
        let mut end = i;
        while end < b.len()
            && (b[end].is_ascii_digit()
                || b[end] == b'.'
                || b[end] == b'_'
                || matches!(b[end], b'e' | b'E')
                || (matches!(b[end], b'-' | b'+') && matches!(b[end - 1], b'e' | b'E')))
        {
            end += 1;
        }
        out.push((start, end));
        i = end;
    }
    out
}

fn edited(number: &str, edit: NumberEdit) -> String {
    let x: f64 = number.replace('_', "").parse().unwrap_or(1.0);
    let integer = !number.contains(['.', 'e', 'E']);
    let write = |y: f64| {
        if integer && y.fract() == 0.0 && y.abs() < 1e15 {
            format!("{}", y as i64)
        } else {
            format!("{y:?}")
        }
    };
    match edit {
        NumberEdit::Zero => "0".into(),
        NumberEdit::MinusOne => "-1".into(),
        NumberEdit::Negated => write(-x),
        NumberEdit::Halved => write(x / 2.0),
        NumberEdit::Doubled => write(x * 2.0),
        NumberEdit::PlusHalf => write(x + 0.5),
        NumberEdit::NaN => "NaN".into(),
        NumberEdit::Infinity => "inf".into(),
        NumberEdit::MinusInfinity => "-inf".into(),
        NumberEdit::Huge => "1e300".into(),
        NumberEdit::Tiny => "1e-300".into(),
    }
}

/// `text` with `m` applied (a no-op where it does not apply).
fn apply(text: &str, m: &Mutation) -> String {
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let at = |i: &Index| chars.get(i.index(chars.len())).copied();
    let mut lines: Vec<&str> = text.split_inclusive('\n').collect();
    match m {
        Mutation::DeleteChar(i) => match at(i) {
            Some((b, c)) => format!("{}{}", &text[..b], &text[b + c.len_utf8()..]),
            None => text.into(),
        },
        Mutation::InsertChar(i, c) => match at(i) {
            Some((b, _)) => format!("{}{c}{}", &text[..b], &text[b..]),
            None => format!("{text}{c}"),
        },
        Mutation::ReplaceChar(i, c) => match at(i) {
            Some((b, old)) => format!("{}{c}{}", &text[..b], &text[b + old.len_utf8()..]),
            None => text.into(),
        },
        Mutation::Number(i, edit) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.into();
            }
            let (s, e) = nums[i.index(nums.len())];
            format!("{}{}{}", &text[..s], edited(&text[s..e], *edit), &text[e..])
        }
        Mutation::DropLine(i) if !lines.is_empty() => {
            lines.remove(i.index(lines.len()));
            lines.concat()
        }
        Mutation::DuplicateLine(i) if !lines.is_empty() => {
            let k = i.index(lines.len());
            lines.insert(k, lines[k]);
            lines.concat()
        }
        Mutation::SwapLines(a, b) if !lines.is_empty() => {
            let n = lines.len();
            lines.swap(a.index(n), b.index(n));
            lines.concat()
        }
        _ => text.into(),
    }
}

/// Build `text` (as `path`) and check the outcome: built, or an error at a
/// line and column that lie in the text.
fn check(text: &str, path: &Path, registry: &MaterialRegistry) -> Result<(), TestCaseError> {
    let outcome = mpm_io::load_str(text, path, registry);
    if std::env::var_os("MPM_FUZZ_TRACE").is_some() {
        match &outcome {
            Ok(_) => eprintln!("  = built"),
            Err(e) => eprintln!("  = {e}"),
        }
    }
    match outcome {
        Ok(_) => Ok(()),
        Err(e) => {
            let Some(l) = e.location else {
                return Err(TestCaseError::fail(format!("no position: {e}")));
            };
            let lines = text.split('\n').count();
            prop_assert!(
                l.line >= 1 && l.line <= lines && l.col >= 1,
                "position {}:{} outside the text ({lines} lines): {e}",
                l.line,
                l.col
            );
            Ok(())
        }
    }
}

#[test]
fn mutated_shipped_scenarios_build_or_are_refused_at_a_line_and_column() {
    let scenarios = shipped();
    let registry = MaterialRegistry::with_builtin();
    // Every shipped scenario builds as it is.
    for (path, text) in &scenarios {
        mpm_io::load_str(text, path, &registry)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    let cases = std::env::var("MPM_FUZZ_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        // A quarter of them unoptimised (70 s for all of them there).
        .unwrap_or(if cfg!(debug_assertions) { 256 } else { 1024 });
    let mut runner = TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(
            std::env::var("MPM_FUZZ_SEED")
                .ok()
                .and_then(|n| n.parse().ok())
                .unwrap_or(10),
        ),
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..Config::default()
    });
    let depth = std::env::var("MPM_FUZZ_DEPTH")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(3);
    let input = (
        0..scenarios.len(),
        proptest::collection::vec(mutation(), 1..=depth),
    );
    let result = runner.run(&input, |(k, mutations)| {
        let (path, original) = &scenarios[k];
        let text = mutations.iter().fold(original.clone(), |t, m| apply(&t, m));
        if std::env::var_os("MPM_FUZZ_TRACE").is_some() {
            // The case, and the lines it changed (as far as they line up).
            eprintln!("{}: {mutations:?}", path.display());
            for (a, b) in original.lines().zip(text.lines()).filter(|(a, b)| a != b) {
                eprintln!("  - {a}\n  + {b}");
            }
        }
        check(&text, path, &registry).map_err(|e| {
            TestCaseError::fail(format!(
                "{}: {mutations:?}\n{e}\n--- mutated text:\n{text}",
                path.display()
            ))
        })
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn the_mutations_do_what_they_say() {
    let t = "(size: 0.047, cells: (4, 44))\nnext\n";
    assert_eq!(numbers(t).len(), 3);
    assert_eq!(
        apply(t, &Mutation::Number(Index(0), NumberEdit::Halved)),
        "(size: 0.0235, cells: (4, 44))\nnext\n"
    );
    assert_eq!(
        apply(t, &Mutation::Number(Index(u32::MAX), NumberEdit::PlusHalf)),
        "(size: 0.047, cells: (4, 44.5))\nnext\n"
    );
    assert_eq!(
        apply(t, &Mutation::DuplicateLine(Index(u32::MAX))),
        "(size: 0.047, cells: (4, 44))\nnext\nnext\n"
    );
    assert_eq!(numbers("x: -1.5e-3, name2: 7"), vec![(3, 10), (19, 20)]);
}

/// What the fuzzing found: a wall point far outside the mesh outline
/// (the mesher cut the wall into 2e9 pieces and ran out of memory; now
/// refused at the wall), a silo element size of 1e300 (the mesher's frame
/// overflowed and it ran out of memory; now a mesh of the silo's own
/// size), and a time step that rounds to 0 s over a very long run (a panic
/// in the core's `set_dt`; now refused at `time.dt`).
#[test]
fn what_the_fuzzing_found_is_refused_or_built() {
    let registry = MaterialRegistry::with_builtin();
    let load = |file: &str, edits: &[(&str, &str)]| {
        let path = root().join(file);
        let text = edits
            .iter()
            .fold(std::fs::read_to_string(&path).unwrap(), |t, (from, to)| {
                assert!(t.contains(from), "{file}: {from}");
                t.replacen(from, to, 1)
            });
        mpm_io::load_str(&text, &path, &registry)
    };
    let e = load(
        "scenarios/verification/partition.ron",
        &[(
            "path: [(0.5, 0.0), (0.5, 0.6)], law: MomentumCoulomb",
            "path: [(0.5, 0.0), (0.5, 1e300)], law: MomentumCoulomb",
        )],
    )
    .err()
    .expect("a wall out of the mesh");
    assert_eq!(e.kind, ErrorKind::Invalid(Part::Walls), "{e}");
    let b = load(
        "scenarios/silo-in-silo-open-tube.ron",
        &[("size: 0.047", "size: 1e300")],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(b.info.cells < 100, "{}", b.info.cells);
    let e = load(
        "scenarios/verification/self-weight-column.ron",
        &[
            ("young: 1.0e6", "young: 1.0e300"),
            ("t_end: 3.0", "t_end: 1e300"),
        ],
    )
    .err()
    .expect("a step of 0 s");
    assert_eq!(e.kind, ErrorKind::Invalid(Part::Time), "{e}");
}

/// Issue 34: a mutated scenario going on from a run's checkpoint (`mpm
/// run OTHER --from RUN_DIR`): the fed box run to its end once, then 512
/// times with its numbers changed (one or two; a fixed seed), built and, those that build, read
/// against its checkpoint as `mpm run --from` does before it steps
/// ([`mpm_io::resume_point`]: the mesh digest, the materials and walls
/// compared with the checkpoint's scenario, the state decoded). None may
/// panic; each goes on or is refused with an error that names the
/// checkpoint; some of each.
#[test]
fn mutated_scenarios_going_on_from_a_checkpoint_go_on_or_are_refused() {
    use mpm_io::output::RunLayout;
    use mpm_io::{RunError, RunOptions};
    let registry = MaterialRegistry::with_builtin();
    let path = root().join("fed.ron");
    let original = common::FED.replace(
        "dt: Fixed(1e-4)),",
        "dt: Fixed(1e-4)),\n    output: (every: 0.005),",
    );
    let first = tempfile::tempdir().unwrap();
    let mut built = mpm_io::load_str(&original, &path, &registry).unwrap();
    mpm_io::run(&mut built, &original, first.path(), &mut |_| {}).unwrap();
    let checkpoint = RunLayout::new(first.path()).checkpoint_bin();
    let out = tempfile::tempdir().unwrap();
    let mut runner = TestRunner::new(Config {
        cases: 512,
        rng_seed: RngSeed::Fixed(34),
        failure_persistence: None,
        max_shrink_iters: 500,
        ..Config::default()
    });
    let counts = std::cell::Cell::new((0, 0, 0));
    // Numbers only (a line or a character edited away rarely parses): a
    // density, a modulus, a friction angle, a time, a source's block.
    let numbers = (index(), number_edit()).prop_map(|(i, e)| Mutation::Number(i, e));
    let result = runner.run(&proptest::collection::vec(numbers, 1..=2), |mutations| {
        let text = mutations.iter().fold(original.clone(), |t, m| apply(&t, m));
        let Ok(built) = mpm_io::load_str(&text, &path, &registry) else {
            let (a, b, c) = counts.get();
            counts.set((a + 1, b, c));
            return Ok(());
        };
        let options = RunOptions {
            from: Some(first.path()),
            ..Default::default()
        };
        match mpm_io::resume_point(&built, &text, out.path(), &options) {
            Ok(p) => {
                prop_assert!(p.is_some());
                let (a, b, c) = counts.get();
                counts.set((a, b + 1, c));
            }
            Err(e) => {
                prop_assert!(matches!(e, RunError::Checkpoint(_)), "{e}");
                let m = e.to_string();
                prop_assert!(m.contains(&checkpoint.display().to_string()), "{m}");
                let (a, b, c) = counts.get();
                counts.set((a, b, c + 1));
            }
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (unbuilt, went_on, refused) = counts.get();
    println!("{unbuilt} did not build, {went_on} would go on, {refused} were refused");
    assert!(
        went_on > 0 && refused > 0,
        "{went_on} went on, {refused} refused"
    );
}
