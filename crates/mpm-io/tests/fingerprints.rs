//! A change of shape changes no result: every shipped scenario (the
//! verification problems and the paper's silos), cut to its first
//! [`STEPS`] steps, and the small whole runs of `tests/fingerprints/`, on
//! two threads, must reproduce the figures recorded in
//! `tests/fingerprints.txt` **bit for bit** — the summary's figures, the
//! last row of `series.csv`, a digest of `wall_tractions.csv` (its nodal
//! columns) and a digest of every particle's final state.
//!
//! The fingerprints are regenerated only on purpose, by a commit that says
//! why and by how much the results moved:
//!
//! ```sh
//! MPM_BLESS_FINGERPRINTS=1 cargo test --release -p mpm-io --test integration fingerprints::
//! ```

use crate::common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use common::{root, shipped_scenarios};
use mpm_io::output::RunLayout;
use mpm_io::run::SERIES_COLUMNS;
use mpm_io::MaterialRegistry;

/// Steps of each run: enough for contact, outlets and plasticity to act,
/// few enough that the whole check takes seconds.
const STEPS: u64 = 200;

/// Every shipped scenario (verification problems first) and the small
/// runs of `tests/fingerprints/` that reach what 200 steps of the shipped
/// ones do not (discharge, a gate opening, the filling law), sorted by name.
fn scenarios() -> Vec<PathBuf> {
    shipped_scenarios()
}

/// The last row of `series.csv` in the columns it had when the
/// fingerprints were recorded, [`SERIES_COLUMNS`], which still come first;
/// the columns added after them (the two conventions of the mass figures,
/// `mpm_io::conventions`) repeat these figures and are not fingerprinted.
fn recorded_columns(series: &str) -> String {
    let mut lines = series.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    assert_eq!(&header[..SERIES_COLUMNS.len()], SERIES_COLUMNS);
    let last = lines.last().unwrap_or_default();
    last.split(',')
        .take(SERIES_COLUMNS.len())
        .collect::<Vec<_>>()
        .join(",")
}

/// `wall_tractions.csv` in the columns it had when the fingerprints were
/// recorded, the nodal tractions (the first seven of
/// [`mpm_io::output::TRACTION_COLUMNS`]); the banded ones after them are
/// drawn from these and are not fingerprinted. A wall's name holds no
/// comma in the shipped scenarios.
fn recorded_traction_columns(tractions: &str) -> String {
    let mut header = tractions.lines().next().unwrap_or_default().split(',');
    assert!(header
        .by_ref()
        .take(7)
        .eq(mpm_io::output::TRACTION_COLUMNS[..7].iter().copied()));
    tractions
        .lines()
        .map(|l| l.split(',').take(7).collect::<Vec<_>>().join(",") + "\n")
        .collect()
}

/// FNV-1a over 64-bit words.
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f(&mut self, x: f64) {
        self.word(x.to_bits());
    }
}

/// The fingerprint of `file` cut to [`STEPS`] steps.
fn fingerprint(file: &Path, registry: &MaterialRegistry) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    let mut built = mpm_io::load_str(&text, file, registry).unwrap_or_else(|e| panic!("{e}"));
    if !file.starts_with(root().join("crates")) {
        built.planned_steps = Some(built.planned_steps.unwrap_or(STEPS).min(STEPS));
    }
    let out = tempfile::tempdir().unwrap();
    let (s, failure) = mpm_io::run(&mut built, &text, out.path(), &mut |_| {}).unwrap();
    let mut f = String::new();
    let mut line = |k: &str, v: String| writeln!(f, "{k} = {v}").unwrap();
    line("failure", format!("{:?}", failure.map(|e| e.to_string())));
    line("steps", format!("{}", s.steps));
    line("t", format!("{:?}", s.t_end));
    line("dt", format!("{:?}", s.dt));
    line("particles_final", format!("{}", s.particles_final));
    line("mass_final", format!("{:?}", s.mass_final));
    line("mass_removed", format!("{:?}", s.mass_removed));
    line("mass_discharged", format!("{:?}", s.mass_discharged));
    line("flow_rate_mean", format!("{:?}", s.flow_rate_mean));
    line("updates", format!("{:?}", s.updates));
    for t in &s.traction_max {
        line(
            "traction_max",
            format!(
                "{:?} {:?} {:?} {:?} {:?}",
                t.t, t.sigma_max, t.tau_max, t.sigma_max_interior, t.tau_max_interior
            ),
        );
    }
    for p in &s.velocity_profile {
        line("velocity_profile", format!("{:?} {:?}", p.t, p.strips));
    }
    let files = RunLayout::new(out.path());
    let series = std::fs::read_to_string(files.series_csv()).unwrap();
    line("series_last", recorded_columns(&series));
    let mut d = Digest::new();
    if let Ok(t) = std::fs::read_to_string(files.wall_tractions_csv()) {
        recorded_traction_columns(&t)
            .bytes()
            .for_each(|b| d.word(b as u64));
    }
    line("wall_tractions_digest", format!("{:016x}", d.0));
    let mut d = Digest::new();
    for g in built.solver.groups() {
        let p = g.particles();
        for i in 0..p.len() {
            d.word(p.id[i] as u64);
            d.f(p.position[i].x);
            d.f(p.position[i].y);
            d.f(p.velocity[i].x);
            d.f(p.velocity[i].y);
            d.f(p.volume[i]);
            let st = p.stress[i];
            for c in [st.xx, st.yy, st.zz, st.xy] {
                d.f(c);
            }
        }
    }
    line("particles_digest", format!("{:016x}", d.0));
    f
}

fn all_fingerprints() -> String {
    let registry = MaterialRegistry::with_builtin();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut all = String::new();
    for file in scenarios() {
        let name = file.strip_prefix(root()).unwrap().display().to_string();
        let fp = pool.install(|| fingerprint(&file, &registry));
        writeln!(all, "[{name}]\n{fp}").unwrap();
    }
    all
}

#[test]
fn short_runs_of_every_shipped_scenario_are_bit_identical_to_the_recorded_fingerprints() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fingerprints.txt");
    let now = all_fingerprints();
    if std::env::var_os("MPM_BLESS_FINGERPRINTS").is_some() {
        std::fs::write(&path, &now).unwrap();
        return;
    }
    let recorded = std::fs::read_to_string(&path).expect(
        "tests/fingerprints.txt is missing: record it with MPM_BLESS_FINGERPRINTS=1 (see the module docs)",
    );
    if now != recorded {
        let mut section = "";
        let mut diff = Vec::new();
        for (a, b) in recorded.lines().zip(now.lines()) {
            if a.starts_with('[') {
                section = a;
            }
            if a != b && diff.len() < 12 {
                diff.push(format!("{section}\n  recorded: {a}\n  now:      {b}"));
            }
        }
        panic!(
            "results moved (first differing lines below; {} lines recorded, {} now):\n{}",
            recorded.lines().count(),
            now.lines().count(),
            diff.join("\n")
        );
    }
}
