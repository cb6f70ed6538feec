//! The sweep: the full product of the `--vary` values, one variant per
//! combination, its folder name (slug) and its scenario text; and the
//! study's folder (`study.json`, `variants/`, `runs/`, `logs/`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use mpm_io::output::RunLayout;
use serde_json::{json, Value};

use super::keys::{parse_key, substitute, Vary};

/// One run of the sweep: the value of each varied key (in `--vary` order).
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub slug: String,
    pub values: Vec<String>,
}

/// The sweep as `study.json` holds it, for running it and collecting it.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub scenario: PathBuf,
    pub vary: Vec<Vary>,
    pub variants: Vec<Variant>,
    /// `finest`, `last`, or a run folder or summary.json.
    pub reference: String,
}

/// The files of a study folder.
pub struct StudyDir(pub PathBuf);

impl StudyDir {
    pub fn manifest(&self) -> PathBuf {
        self.0.join("study.json")
    }
    pub fn variant(&self, slug: &str) -> PathBuf {
        self.0.join("variants").join(format!("{slug}.ron"))
    }
    pub fn run(&self, slug: &str) -> PathBuf {
        self.0.join("runs").join(slug)
    }
    pub fn log(&self, slug: &str) -> PathBuf {
        self.0.join("logs").join(format!("{slug}.log"))
    }

    /// Make the folder ready for `sweep` (issue 34 item 3): refuse a
    /// folder that holds another sweep (other keys, values or scenario) or
    /// a run's files, unless `overwrite`, which removes that sweep's files
    /// (its study files, variants and logs, and its runs' files, as `mpm
    /// run --overwrite` would) and nothing else. The same sweep again is
    /// resumed.
    pub fn claim(&self, sweep: &Sweep, overwrite: bool) -> Result<()> {
        let run_files = RunLayout::new(&self.0).run_files()?;
        if !run_files.is_empty() {
            bail!(
                "{} holds a run's files ({} files), not a study: give the study a folder of \
                 its own (--out)",
                self.0.display(),
                run_files.len()
            );
        }
        if !self.manifest().exists() {
            return Ok(());
        }
        let earlier = Sweep::load(self);
        if earlier.as_ref().is_ok_and(|e| e.same_as(sweep)) {
            return Ok(());
        }
        let what = earlier.as_ref().map_or_else(
            |_| "a study.json this mpm cannot read".to_string(),
            |e| format!("the study {}", e.describe()),
        );
        if !overwrite {
            bail!(
                "{} holds another study ({what}): rerun with --overwrite to replace it (its \
                 study files, variants, logs and runs' files are removed), or write elsewhere \
                 (--out)",
                self.0.display()
            );
        }
        if let Ok(e) = &earlier {
            for v in &e.variants {
                let run = self.run(&v.slug);
                if run.is_dir() {
                    drop(mpm_io::output::claim(&run, true)?);
                    let _ = std::fs::remove_dir(&run);
                }
                for f in [self.variant(&v.slug), self.log(&v.slug)] {
                    remove_if_there(&f)?;
                }
            }
        }
        for entry in std::fs::read_dir(&self.0)? {
            let name = entry?.file_name();
            let name = name.to_string_lossy();
            let study_file = name.starts_with("study.")
                || (name.starts_with("error_") && name.ends_with(".png"));
            if study_file {
                remove_if_there(&self.0.join(&*name))?;
            }
        }
        Ok(())
    }
}

/// Remove the file `path` if it is there.
fn remove_if_there(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("cannot remove {}", path.display()))
        }
        _ => Ok(()),
    }
}

/// `s` made safe for a file name: letters, digits, `.` and `-` kept, runs
/// of anything else one `_`, none at the ends.
pub fn safe(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        let c = if c.is_ascii_alphanumeric() || ".-".contains(c) {
            c
        } else {
            '_'
        };
        if !(c == '_' && out.ends_with('_')) {
            out.push(c);
        }
    }
    out.trim_matches('_').to_string()
}

/// `key=value` pairs as a folder name ([`safe`] each side), the pairs
/// joined by `__`.
fn slug(vary: &[Vary], values: &[String]) -> String {
    vary.iter()
        .zip(values)
        .map(|(v, x)| format!("{}={}", safe(&v.key), safe(x)))
        .collect::<Vec<_>>()
        .join("__")
}

/// Every combination of the values, the first key varying slowest; two
/// combinations whose slugs would be the same get `-2`, `-3`, ….
pub fn variants(vary: &[Vary]) -> Vec<Variant> {
    let mut combos: Vec<Vec<String>> = vec![Vec::new()];
    for v in vary {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                v.values.iter().map(move |x| {
                    let mut c = c.clone();
                    c.push(x.clone());
                    c
                })
            })
            .collect();
    }
    let mut out: Vec<Variant> = Vec::new();
    for values in combos {
        let base = slug(vary, &values);
        let mut slug = base.clone();
        let mut k = 1;
        while out.iter().any(|o| o.slug == slug) {
            k += 1;
            slug = format!("{base}-{k}");
        }
        out.push(Variant { slug, values });
    }
    out
}

impl Sweep {
    pub fn new(scenario: &Path, vary: Vec<Vary>, reference: String) -> Result<Sweep> {
        if vary.is_empty() {
            bail!("mpm study needs at least one --vary KEY=V1,V2,…");
        }
        for (i, v) in vary.iter().enumerate() {
            if vary[..i].iter().any(|w| w.path == v.path) {
                bail!("--vary {} is given twice", v.key);
            }
        }
        let variants = variants(&vary);
        Ok(Sweep {
            scenario: scenario.to_path_buf(),
            vary,
            variants,
            reference,
        })
    }

    /// Whether `other` is this sweep: the same keys with the same values,
    /// of a scenario of the same file name (the variants' texts name it).
    pub fn same_as(&self, other: &Sweep) -> bool {
        let pairs = |s: &Sweep| -> Vec<(String, Vec<String>)> {
            s.vary
                .iter()
                .map(|v| (v.key.clone(), v.values.clone()))
                .collect()
        };
        self.scenario.file_name() == other.scenario.file_name() && pairs(self) == pairs(other)
    }

    /// `of bar.ron: 2 × time.dt, 2 × silo.size`.
    pub fn describe(&self) -> String {
        format!(
            "of {}: {}",
            self.scenario.display(),
            self.vary
                .iter()
                .map(|v| format!("{} × {}", v.values.len(), v.key))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }

    /// The scenario text of `variant`: `text` with each key's value
    /// substituted, headed by a comment naming the scenario file and them.
    pub fn text(&self, text: &str, variant: &Variant) -> Result<String> {
        let mut out = text.to_string();
        for (v, value) in self.vary.iter().zip(&variant.values) {
            out = substitute(&out, &v.path, value)?;
        }
        let pairs: Vec<String> = self
            .vary
            .iter()
            .zip(&variant.values)
            .map(|(v, x)| format!("{}={x}", v.key))
            .collect();
        // The file's name only: the same sweep given by another path (from
        // another folder) makes the same text, so its runs count as done.
        let name = self
            .scenario
            .file_name()
            .unwrap_or_default()
            .to_string_lossy();
        Ok(format!(
            "// mpm study variant of {name}: {}\n{out}",
            pairs.join(", ")
        ))
    }

    /// Write `study.json` into `dir`.
    pub fn save(&self, dir: &StudyDir) -> Result<()> {
        let manifest = json!({
            "scenario": self.scenario,
            "reference": self.reference,
            "vary": self.vary.iter().map(|v| json!({"key": v.key, "values": v.values})).collect::<Vec<_>>(),
            "runs": self.variants.iter().map(|r| json!({"slug": r.slug, "values": r.values})).collect::<Vec<_>>(),
        });
        std::fs::create_dir_all(&dir.0)
            .with_context(|| format!("cannot create {}", dir.0.display()))?;
        let path = dir.manifest();
        let text = serde_json::to_string_pretty(&manifest)? + "\n";
        mpm_io::output::write_atomic_bytes(&path, text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))
    }

    /// Read back `study.json` of `dir`.
    pub fn load(dir: &StudyDir) -> Result<Sweep> {
        let path = dir.manifest();
        let text = std::fs::read_to_string(&path).with_context(|| {
            format!(
                "cannot read {}: is {} a study folder (mpm study … --out DIR)?",
                path.display(),
                dir.0.display()
            )
        })?;
        let m: Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not JSON", path.display()))?;
        let bad = || anyhow::anyhow!("{} is not a study.json mpm study wrote", path.display());
        let strings = |v: &Value| -> Option<Vec<String>> {
            v.as_array()?
                .iter()
                .map(|x| x.as_str().map(str::to_string))
                .collect()
        };
        let mut vary = Vec::new();
        for v in m["vary"].as_array().ok_or_else(bad)? {
            let key = v["key"].as_str().ok_or_else(bad)?.to_string();
            vary.push(Vary {
                path: parse_key(&key)?,
                key,
                values: strings(&v["values"]).ok_or_else(bad)?,
            });
        }
        let mut variants = Vec::new();
        for r in m["runs"].as_array().ok_or_else(bad)? {
            variants.push(Variant {
                slug: r["slug"].as_str().ok_or_else(bad)?.to_string(),
                values: strings(&r["values"]).ok_or_else(bad)?,
            });
        }
        Ok(Sweep {
            scenario: PathBuf::from(m["scenario"].as_str().ok_or_else(bad)?),
            reference: m["reference"].as_str().unwrap_or("finest").to_string(),
            vary,
            variants,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::keys::parse_vary;
    use super::*;

    #[test]
    fn the_product_in_order_with_safe_unique_slugs() {
        let vary = vec![
            parse_vary("time.dt=Courant(0.2),Courant(0.1)").unwrap(),
            parse_vary("bodies[0].fill=PerElement(1),PerElement(2)").unwrap(),
        ];
        let v = variants(&vary);
        assert_eq!(v.len(), 4);
        assert_eq!(v[1].values, ["Courant(0.2)", "PerElement(2)"]);
        assert_eq!(
            v[1].slug,
            "time.dt=Courant_0.2__bodies_0_.fill=PerElement_2"
        );
        let same = vec![parse_vary("a=(1),[1]").unwrap()];
        let v = variants(&same);
        assert_eq!((v[0].slug.as_str(), v[1].slug.as_str()), ("a=1", "a=1-2"));
    }

    /// Issue 34: the fuzz test of `mpm study`'s value lists. Random
    /// `--vary KEY=…` arguments (real keys and a few that are not; value
    /// lists of RON's punctuation, numbers and names) on the vibrating bar
    /// (512 cases, a fixed seed): none may panic; a list that parses makes
    /// variants whose folder names are unique, non-empty and of safe
    /// characters only, and each variant's text is refused by name or
    /// loads, built or refused at a line and column.
    #[test]
    fn random_value_lists_are_refused_or_make_safe_variants_that_load_or_are_placed() {
        use proptest::prelude::*;
        use proptest::test_runner::{Config, RngSeed, TestRunner};
        let bar = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios/verification/vibrating-bar.ron");
        let text = std::fs::read_to_string(&bar).unwrap();
        let registry = mpm_io::MaterialRegistry::with_builtin();
        let keys = proptest::sample::select(vec![
            "time.dt",
            "time.t_end",
            "bodies[0].fill",
            "bodies[0].velocity",
            "materials[0].density",
            "materials[0].law",
            "solver.flip",
            "solver.scheme",
            "output.every",
            "mesh",
            "nosuch.x",
            "bodies[3].fill",
            "time.dt.x",
            "a..b",
            "[0]",
        ]);
        let value = prop_oneof![
            proptest::sample::select(vec![
                "Courant(0.2)",
                "Courant(-1.0)",
                "Fixed(1e-4)",
                "PerElement(2)",
                "PerElement(0)",
                "Spacing(0.01)",
                "Usl",
                "Musl",
                "1.0",
                "0.95",
                "NaN",
                "-inf",
                "1e300",
                "0",
                "\"a,b\"",
                "(1.0, 2.0)",
                "Rigid(translation: (1.0, 0.0))",
                "LinearElastic(young: 1e6, poisson: 0.3)",
                "(",
                ")",
                "[",
                "Some(",
            ])
            .prop_map(String::from),
            "[(),\\[\\]\"a-z0-9.:_ =+-]{1,12}",
        ];
        let lists = proptest::collection::vec(value, 1..4).prop_map(|v| v.join(","));
        let mut runner = TestRunner::new(Config {
            cases: 512,
            rng_seed: RngSeed::Fixed(34),
            failure_persistence: None,
            ..Config::default()
        });
        // (refused lists, variants built, variants refused)
        let counts = std::cell::Cell::new((0, 0, 0));
        let add = |k: usize| {
            let mut c = counts.get();
            match k {
                0 => c.0 += 1,
                1 => c.1 += 1,
                _ => c.2 += 1,
            }
            counts.set(c);
        };
        let result = runner.run(&(keys, lists), |(key, list)| {
            let Ok(vary) = parse_vary(&format!("{key}={list}")) else {
                add(0);
                return Ok(());
            };
            let Ok(sweep) = Sweep::new(&bar, vec![vary], "finest".into()) else {
                return Ok(());
            };
            let mut slugs: Vec<&str> = sweep.variants.iter().map(|v| v.slug.as_str()).collect();
            for s in &slugs {
                prop_assert!(
                    !s.is_empty()
                        && *s != "."
                        && *s != ".."
                        && s.chars()
                            .all(|c| c.is_ascii_alphanumeric() || "._=-".contains(c)),
                    "slug {s:?}"
                );
            }
            slugs.sort_unstable();
            slugs.dedup();
            prop_assert_eq!(slugs.len(), sweep.variants.len());
            for v in &sweep.variants {
                let Ok(variant) = sweep.text(&text, v) else {
                    add(2);
                    continue;
                };
                match mpm_io::load_str(&variant, &bar, &registry) {
                    Ok(_) => add(1),
                    Err(e) => {
                        add(2);
                        prop_assert!(e.location.is_some(), "no position: {e}\n{variant}");
                    }
                }
            }
            Ok(())
        });
        if let Err(e) = result {
            panic!("{e}");
        }
        let (lists, built, refused) = counts.get();
        println!("{lists} lists refused; variants: {built} built, {refused} refused");
        assert!(built > 0 && refused > 0, "{built} built, {refused} refused");
    }
}
