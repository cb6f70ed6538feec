//! `particles.pvd`: the ParaView collection that lists the particle frames
//! with their times, so ParaView opens the run as one time series.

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
        PvdCollection {
            path: path.into(),
            entries: Vec::new(),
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
