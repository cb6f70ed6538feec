//! `RunLayout`: the names of the files in a run folder, defined once for
//! the run loop that writes them and for the figures, the report and the
//! tests that read them back (docs/architecture.md §Files a run writes).
//! `mpm element`'s two files are named here too, in the folder it is
//! given.

use std::path::{Path, PathBuf};

/// The files of the run folder `dir`: one method per file, each the path
/// of that file inside `dir` (whether or not it exists). Numbered files
/// (`particles_NNNN.vtu`, `flow_pattern_NNNN.png`, …) take their number,
/// printed with at least four digits.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunLayout {
    dir: PathBuf,
}

impl RunLayout {
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        RunLayout { dir: dir.into() }
    }

    /// The run folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// `scenario.ron`: a copy of the scenario that ran.
    pub fn scenario_ron(&self) -> PathBuf {
        self.file("scenario.ron")
    }

    /// `summary.json`: figures, timings and event counts.
    pub fn summary_json(&self) -> PathBuf {
        self.file("summary.json")
    }

    /// `series.csv`: the time series of energies, mass and flow rate.
    pub fn series_csv(&self) -> PathBuf {
        self.file("series.csv")
    }

    /// `wall_tractions.csv`: the tractions at every wall node and output.
    pub fn wall_tractions_csv(&self) -> PathBuf {
        self.file("wall_tractions.csv")
    }

    /// `mesh.vtu`: the triangle mesh.
    pub fn mesh_vtu(&self) -> PathBuf {
        self.file("mesh.vtu")
    }

    /// `geometry.json`: the walls, gates, outlet box and axis labels.
    pub fn geometry_json(&self) -> PathBuf {
        self.file("geometry.json")
    }

    /// `particles.pvd`: the ParaView collection of the particle frames.
    pub fn particles_pvd(&self) -> PathBuf {
        self.file("particles.pvd")
    }

    /// `particles_NNNN.vtu`, the name alone: what `particles.pvd` lists
    /// (ParaView resolves it against the `.pvd`'s folder).
    pub fn particles_vtu_name(frame: usize) -> String {
        format!("particles_{frame:04}.vtu")
    }

    /// `particles_NNNN.vtu`: particle frame `frame`.
    pub fn particles_vtu(&self, frame: usize) -> PathBuf {
        self.file(&Self::particles_vtu_name(frame))
    }

    /// The number `NNNN` of a frame file named as [`Self::particles_vtu_name`]
    /// names it, or of any `STEM_DIGITS.EXT` (a hand-made `.pvd` may list
    /// other names); `None` when the stem does not end in `_` and digits.
    pub fn frame_number(file_name: &str) -> Option<usize> {
        let stem = Path::new(file_name).file_stem()?.to_str()?;
        let (_, digits) = stem.rsplit_once('_')?;
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        digits.parse().ok()
    }

    /// `report.md`: what `mpm report` prints.
    pub fn report_md(&self) -> PathBuf {
        self.file("report.md")
    }

    /// `flow_rate.png`: the discharge rate against time.
    pub fn flow_rate_png(&self) -> PathBuf {
        self.file("flow_rate.png")
    }

    /// `flow_pattern_NNNN.png`: particle frame `frame`, coloured by layer.
    pub fn flow_pattern_png(&self, frame: usize) -> PathBuf {
        self.file(&format!("flow_pattern_{frame:04}.png"))
    }

    /// `wall_tractions_NNNN.png`: the `output`-th output time's tractions
    /// drawn along the walls.
    pub fn wall_tractions_png(&self, output: usize) -> PathBuf {
        self.file(&format!("wall_tractions_{output:04}.png"))
    }

    /// `wall_tractions_profile_NNNN.png`: the `output`-th output time's
    /// tractions against the arc length.
    pub fn wall_tractions_profile_png(&self, output: usize) -> PathBuf {
        self.file(&format!("wall_tractions_profile_{output:04}.png"))
    }

    /// `element.csv`: the single-element driver's rows (`mpm element`).
    pub fn element_csv(&self) -> PathBuf {
        self.file("element.csv")
    }

    /// `element.png`: the single-element driver's curves (`mpm element`).
    pub fn element_png(&self) -> PathBuf {
        self.file("element.png")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbered_files_have_four_digits_at_least() {
        let l = RunLayout::new("run");
        assert_eq!(l.particles_vtu(7), Path::new("run/particles_0007.vtu"));
        assert_eq!(RunLayout::particles_vtu_name(12345), "particles_12345.vtu");
        assert_eq!(
            l.flow_pattern_png(3),
            Path::new("run/flow_pattern_0003.png")
        );
        assert_eq!(
            l.wall_tractions_profile_png(10),
            Path::new("run/wall_tractions_profile_0010.png")
        );
    }

    #[test]
    fn frame_numbers_come_from_the_file_name() {
        assert_eq!(RunLayout::frame_number("particles_0012.vtu"), Some(12));
        assert_eq!(
            RunLayout::frame_number(&RunLayout::particles_vtu_name(4)),
            Some(4)
        );
        assert_eq!(RunLayout::frame_number("frame.vtu"), None);
        assert_eq!(RunLayout::frame_number("frame_.vtu"), None);
        assert_eq!(RunLayout::frame_number("frame_1a.vtu"), None);
    }
}
