//! `particles.pvd`: the ParaView collection that lists the particle frames
//! with their times, so ParaView opens the run as one time series; written
//! by [`PvdCollection`], read back by [`read_pvd`].

use std::io::Write;
use std::path::{Path, PathBuf};

use super::atomic::write_atomic;
use super::number::format_f64;
use super::OutputError;

/// The frames written so far. Every [`PvdCollection::push`] rewrites the
/// whole file atomically, so the file on disk always lists exactly the
/// frames that exist, also when a run is interrupted.
#[derive(Clone, Debug)]
pub struct PvdCollection {
    path: PathBuf,
    entries: Vec<(f64, String)>,
}

impl PvdCollection {
    /// An empty collection to be written at `path` (nothing is written
    /// until the first `push`).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        PvdCollection::restored(path, Vec::new())
    }

    /// A collection that lists `entries` already (a restarted run's; see
    /// [`PvdCollection::entries`]).
    pub fn restored(path: impl Into<PathBuf>, entries: Vec<(f64, String)>) -> Self {
        PvdCollection {
            path: path.into(),
            entries,
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `(time, file name)` of every frame, in the order pushed.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Add the frame `file_name` (relative to the `.pvd`'s folder, as
    /// ParaView resolves it) at `time` and rewrite the file.
    pub fn push(&mut self, time: f64, file_name: impl Into<String>) -> Result<(), OutputError> {
        self.entries.push((time, file_name.into()));
        self.write()
    }

    /// Rewrite the file from the entries held.
    pub fn write(&self) -> Result<(), OutputError> {
        let mut xml = String::new();
        xml.push_str("<?xml version=\"1.0\"?>\n");
        xml.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
        xml.push_str("  <Collection>\n");
        for (time, file) in &self.entries {
            xml.push_str(&format!(
                "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                format_f64(*time),
                xml_escape(file)
            ));
        }
        xml.push_str("  </Collection>\n</VTKFile>\n");
        write_atomic(&self.path, |w| w.write_all(xml.as_bytes()))
            .map_err(|e| OutputError::write(&self.path, e))
    }
}

/// One entry of `particles.pvd`.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    pub t: f64,
    /// Relative to the run folder.
    pub file: String,
}

/// The `(timestep, file)` of every `<DataSet>` in a `.pvd` file.
pub fn read_pvd(path: &Path) -> Result<Vec<PvdEntry>, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::read(path, e))?;
    let mut entries = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let Some(start) = line.find("<DataSet") else {
            continue;
        };
        let tag = &line[start..];
        let attr = |key: &str| -> Option<String> {
            let pat = format!("{key}=\"");
            let a = tag.find(&pat)? + pat.len();
            let b = tag[a..].find('"')? + a;
            Some(xml_unescape(&tag[a..b]))
        };
        let bad = |what: &str| OutputError::parse(path, i + 1, format!("DataSet without a {what}"));
        let t = attr("timestep")
            .and_then(|s| s.parse::<f64>().ok())
            .ok_or_else(|| bad("numeric timestep"))?;
        let file = attr("file").ok_or_else(|| bad("file"))?;
        entries.push(PvdEntry { t, file });
    }
    Ok(entries)
}

/// Escape text for a double-quoted XML attribute.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// The inverse of [`xml_escape`].
fn xml_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::RunLayout;

    #[test]
    fn pvd_entries_read_back() {
        let dir = tempfile::tempdir().unwrap();
        let layout = RunLayout::new(dir.path());
        let mut pvd = PvdCollection::new(layout.particles_pvd());
        pvd.push(0.0, RunLayout::particles_vtu_name(0)).unwrap();
        pvd.push(0.25, "a&b\".vtu").unwrap();
        let e = read_pvd(pvd.path()).unwrap();
        assert_eq!(
            e,
            vec![
                PvdEntry {
                    t: 0.0,
                    file: "particles_0000.vtu".into()
                },
                PvdEntry {
                    t: 0.25,
                    file: "a&b\".vtu".into()
                }
            ]
        );
    }
}
