//! Memory: what a run needs per particle and per triangle (measured), and
//! what this process used and this machine has left (Linux `/proc`;
//! `None` elsewhere).

/// Resident bytes per particle while stepping: the particle arrays, the
/// material state, the stencils and the scatter's partial grids. Measured:
/// 3.6e6 particles on a 20 000-triangle mesh, snapshots off, peaked at
/// 1.07 GB (296 B per particle).
pub const PARTICLE_BYTES_STEPPING: f64 = 300.0;

/// Resident bytes per particle added by a snapshot and its figures (the
/// gathered frame, the VTU arrays before compression, the flow-pattern
/// picture read back from the file). Measured: the same run with
/// snapshots peaked at 2.67 GB (456 B per particle more).
pub const PARTICLE_BYTES_OUTPUT: f64 = 460.0;

/// Resident bytes per triangle of the mesh, its nodes and the grid arrays:
/// 980 000 structured triangles peaked at 349 MB in a run (346 B each);
/// Delaunay meshing 1.59e6 triangles peaked at 523 MB (330 B each).
pub const CELL_BYTES: f64 = 350.0;

/// The process itself (code, the figures' font): 11 MB for a run of
/// 1 280 particles.
pub const BASE_BYTES: f64 = 11.0e6;

/// Peak resident memory of a run of `particles` particles (at most) on
/// `cells` triangles, with snapshots if `snapshots`.
pub fn run_bytes(particles: f64, cells: f64, snapshots: bool) -> f64 {
    let per_particle = PARTICLE_BYTES_STEPPING
        + if snapshots {
            PARTICLE_BYTES_OUTPUT
        } else {
            0.0
        };
    BASE_BYTES + CELL_BYTES * cells + per_particle * particles
}

/// A `kB` field of a `/proc` file, in bytes.
fn proc_kb(file: &str, field: &str) -> Option<u64> {
    let text = std::fs::read_to_string(file).ok()?;
    let line = text.lines().find(|l| l.starts_with(field))?;
    let kb: u64 = line[field.len()..]
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

/// The most resident memory this process has used so far (`VmHWM`).
pub fn peak_memory() -> Option<u64> {
    proc_kb("/proc/self/status", "VmHWM:")
}

/// The memory the machine can give without swapping (`MemAvailable`).
pub fn available_memory() -> Option<u64> {
    proc_kb("/proc/meminfo", "MemAvailable:")
}

/// `b` bytes for people: `812 B`, `61.2 kB`, `2.4 GB` (SI).
pub fn bytes(b: f64) -> String {
    let units = [("GB", 1e9), ("MB", 1e6), ("kB", 1e3)];
    match units.iter().find(|(_, f)| b >= *f) {
        Some((u, f)) => format!("{:.1} {u}", b / f),
        None => format!("{b:.0} B"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_are_written_in_si_units() {
        assert_eq!(bytes(812.0), "812 B");
        assert_eq!(bytes(61_234.0), "61.2 kB");
        assert_eq!(bytes(2.4e9), "2.4 GB");
    }

    #[test]
    fn forty_million_particles_need_about_thirty_gigabytes() {
        let b = run_bytes(4e7, 2e4, true);
        assert!((2.9e10..3.2e10).contains(&b), "{b}");
    }
}
