//! A state read from a checkpoint, checked before it is stepped (issue 34
//! item 5). The checkpoint's hash refuses a file damaged by accident, but
//! not one whose bytes were changed and its hash written anew (or one
//! written by a faulty program): of 30 such, 29 restarted and completed
//! without a word. What any state a run reaches has is checked here: every
//! number finite; each particle inside the mesh and in a cell of it, with a
//! positive mass, volume and density, and an id of its own; the counts and
//! masses of the mass balance adding up (`supplied = in the domain +
//! discharged + removed`, the counts exactly, the masses to 1e-9), and on
//! a restart of the same scenario as many particles at the start as it
//! makes; the clock, the snapshot list, the series and the tractions
//! finite and not past the checkpoint's time, and the series' last row
//! (taken at the checkpoint) what the restored particles give. A change
//! that keeps all of this (a low bit of an earlier row of the series)
//! goes through: it is a state a run could have reached.

use mpm_core::{MassBalance, Particles, Solver};
use mpm_mesh::{Mesh, TriMesh, Vec2};

use crate::output::{RunLayout, Series};

/// What the restored state is checked against.
pub(crate) struct Expected<'a> {
    /// The scene's mesh (the solver's, or its quads cut in two).
    pub mesh: &'a TriMesh,
    /// The solver's cells.
    pub cells: usize,
    /// The particles the scenario starts with, on a restart of it (`None`
    /// going on under another scenario).
    pub initial: Option<usize>,
    /// The steps the run loop had taken.
    pub steps: u64,
}

fn finite(what: &str, x: f64) -> Result<(), String> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(format!("{what} is {x}"))
    }
}

fn positive(what: &str, x: f64) -> Result<(), String> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(format!("{what} is {x}, not a positive number"))
    }
}

/// What is wrong with the state restored into `solver`, if anything.
pub(crate) fn check_solver(solver: &dyn Solver, e: &Expected) -> Result<(), String> {
    check_clock(solver, e)?;
    let b = solver.mass_balance();
    check_counts(solver, &b, e)?;
    let mut ids = Vec::with_capacity(solver.particle_count());
    let mut mass = 0.0;
    for g in solver.groups() {
        let p = g.particles();
        for i in 0..p.len() {
            check_particle(p, i, g.material_id(), e)?;
            ids.push(p.id[i]);
            mass += p.mass[i];
        }
    }
    ids.sort_unstable();
    if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("two particles have the id {}", w[0]));
    }
    let expected = b.supplied - b.discharged - b.removed;
    if (mass - expected).abs() > 1e-9 * b.supplied.max(f64::MIN_POSITIVE) {
        return Err(format!(
            "its particles' masses add up to {mass:e} where the mass balance leaves {expected:e} \
             in the domain"
        ));
    }
    Ok(())
}

/// The time finite and not negative, the step positive, and as many steps
/// as the run loop took.
fn check_clock(solver: &dyn Solver, e: &Expected) -> Result<(), String> {
    let (t, dt) = (solver.time(), solver.dt());
    finite("the time", t)?;
    if t < 0.0 {
        return Err(format!("the time is {t} s"));
    }
    positive("the time step", dt)?;
    if solver.steps() != e.steps {
        return Err(format!(
            "the clock has taken {} steps and the run loop {}",
            solver.steps(),
            e.steps
        ));
    }
    Ok(())
}

/// The mass balance's masses finite and not negative, and its counts
/// adding up to the particles held (and, on a restart of the same
/// scenario, to those it starts with).
fn check_counts(solver: &dyn Solver, b: &MassBalance, e: &Expected) -> Result<(), String> {
    for (what, m) in [
        ("the mass supplied", b.supplied),
        ("the mass released", b.released),
        ("the mass discharged", b.discharged),
        ("the mass removed", b.removed),
    ] {
        finite(what, m)?;
        if m < 0.0 {
            return Err(format!("{what} is {m}"));
        }
    }
    let held = b
        .supplied_count
        .checked_sub(b.discharged_count)
        .and_then(|n| n.checked_sub(b.removed_count));
    if held != Some(solver.particle_count() as u64) {
        return Err(format!(
            "it holds {} particles where the mass balance counts {} supplied, {} discharged \
             and {} removed",
            solver.particle_count(),
            b.supplied_count,
            b.discharged_count,
            b.removed_count
        ));
    }
    if let Some(n) = e.initial {
        let at_start = b.supplied_count.checked_sub(b.released_count);
        if at_start != Some(n as u64) {
            return Err(format!(
                "the mass balance counts {} particles supplied and {} released (so {} at the \
                 start), where the scenario starts with {n}",
                b.supplied_count,
                b.released_count,
                b.supplied_count as i128 - b.released_count as i128
            ));
        }
    }
    Ok(())
}

/// Particle `i` of `p` (of material `material`): its numbers finite, its
/// mass, volume and density positive, inside the mesh and in a cell of it.
fn check_particle(p: &Particles, i: usize, material: u32, e: &Expected) -> Result<(), String> {
    let name = || format!("particle {} (material {material})", p.id[i]);
    let x = p.position[i];
    let v: Vec2 = p.velocity[i];
    let s = p.stress[i];
    for (what, value) in [
        ("x", x.x),
        ("y", x.y),
        ("velocity x", v.x),
        ("velocity y", v.y),
        ("stress xx", s.xx),
        ("stress yy", s.yy),
        ("stress zz", s.zz),
        ("stress xy", s.xy),
    ] {
        finite(&format!("the {what} of {}", name()), value)?;
    }
    positive(&format!("the mass of {}", name()), p.mass[i])?;
    positive(&format!("the volume of {}", name()), p.volume[i])?;
    positive(
        &format!("the initial density of {}", name()),
        p.initial_density[i],
    )?;
    if e.mesh.locate(x, None).is_none() {
        return Err(format!(
            "{} lies outside the mesh, at ({}, {})",
            name(),
            x.x,
            x.y
        ));
    }
    if p.cell[i] as usize >= e.cells {
        return Err(format!(
            "{} is in cell {} of a mesh of {} cells",
            name(),
            p.cell[i],
            e.cells
        ));
    }
    Ok(())
}

/// What is wrong with the series' last row, if it is of the checkpoint's
/// time: the figures of the restored state it was taken from (observed
/// again, they come out bit for bit the same, as a restart does; the
/// potential energy is left out, as a run going on under another
/// scenario may have another gravity).
pub(crate) fn check_last_row(solver: &dyn Solver, series: &Series) -> Result<(), String> {
    let Some(row) = series.rows().last() else {
        return Ok(());
    };
    let o = solver.observe();
    if row[0] != o.time {
        return Ok(());
    }
    let column = |name: &str| series.columns().iter().position(|c| c == name);
    for (name, value) in [
        ("kinetic_energy", o.kinetic_energy),
        ("strain_energy", o.strain_energy),
        ("com_x", o.centre_of_mass.x),
        ("com_y", o.centre_of_mass.y),
        ("vcom_x", o.centre_of_mass_velocity.x),
        ("vcom_y", o.centre_of_mass_velocity.y),
        ("mass", o.mass),
    ] {
        let Some(j) = column(name) else { continue };
        if row[j] != value {
            return Err(format!(
                "the series' last row has {name} = {:e}, where its particles give {value:e}",
                row[j]
            ));
        }
    }
    Ok(())
}

/// What is wrong with the output a run had written up to the checkpoint
/// at time `t` (`factor` the outlet's from the model to the whole silo):
/// the snapshot list (`particles_0000.vtu`, … in order), the series and
/// the tractions' rows.
pub(crate) fn check_outputs(
    t: f64,
    factor: f64,
    snapshots: &[(f64, String)],
    series: &Series,
    tractions: &str,
) -> Result<(), String> {
    let late = |x: f64| x > t + 1e-9 * t.abs().max(1.0);
    let mut before = f64::NEG_INFINITY;
    for (k, (time, name)) in snapshots.iter().enumerate() {
        if *name != RunLayout::particles_vtu_name(k) {
            return Err(format!("snapshot {k} is called {name:?}"));
        }
        finite(&format!("the time of snapshot {k}"), *time)?;
        if *time < before || late(*time) {
            return Err(format!("snapshot {k} is at t = {time} s"));
        }
        before = *time;
    }
    let mut before: Option<&[f64]> = None;
    for (k, row) in series.rows().enumerate() {
        if let Some((j, x)) = row.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(format!(
                "row {k} of the series has {x} in {}",
                series.columns()[j]
            ));
        }
        row_holds_together(series, row, before, factor)
            .map_err(|m| format!("row {k} of the series: {m}"))?;
        if late(row[0]) {
            return Err(format!("row {k} of the series is at t = {} s", row[0]));
        }
        before = Some(row);
    }
    for (k, line) in tractions.lines().enumerate().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let numbers = fields
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != 1)
            .all(|(_, f)| f.parse::<f64>().is_ok_and(f64::is_finite));
        if fields.len() != crate::output::TRACTION_COLUMNS.len() || !numbers {
            return Err(format!(
                "line {} of the wall tractions reads {line:?}",
                k + 1
            ));
        }
    }
    Ok(())
}

/// What does not hold together in one row of the series (`before` the
/// row above it): time, removed and discharged mass going on, the total
/// energy the sum of its parts, the mass figures of both conventions
/// those of the model's and the outlet's `factor`
/// ([`crate::conventions::series_values`]).
fn row_holds_together(
    series: &Series,
    row: &[f64],
    before: Option<&[f64]>,
    factor: f64,
) -> Result<(), String> {
    let at = |name: &str| series.columns().iter().position(|c| c == name);
    let get = |name: &str| at(name).map(|j| row[j]);
    for name in ["t", "mass_removed", "mass_discharged"] {
        if let (Some(j), Some(b)) = (at(name), before) {
            if row[j] < b[j] {
                return Err(format!("{name} falls from {} to {}", b[j], row[j]));
            }
        }
    }
    for name in ["kinetic_energy", "mass"] {
        if get(name).is_some_and(|x| x < 0.0) {
            return Err(format!("{name} is negative"));
        }
    }
    if let (Some(ke), Some(se), Some(pe), Some(total)) = (
        get("kinetic_energy"),
        get("strain_energy"),
        get("potential_energy"),
        get("total_energy"),
    ) {
        if ke + se + pe != total {
            return Err(format!(
                "total_energy {total:e} is not the sum of its parts"
            ));
        }
    }
    let model = [
        "mass_model",
        "mass_removed_model",
        "mass_discharged_model",
        "flow_rate_model",
    ];
    let Some(m) = model.iter().map(|n| get(n)).collect::<Option<Vec<f64>>>() else {
        return Ok(());
    };
    let expected = crate::conventions::series_values(m[0], m[1], m[2], m[3], factor);
    // The older columns: the model's mass and mass removed, the whole
    // silo's mass discharged and flow rate.
    let older = [
        ("mass", expected[0]),
        ("mass_removed", expected[1]),
        ("mass_discharged", expected[6]),
        ("flow_rate", expected[7]),
    ];
    let checks = crate::conventions::SERIES_CONVENTION_COLUMNS
        .iter()
        .copied()
        .zip(expected)
        .chain(older)
        .filter_map(|(n, x)| get(n).map(|y| (n, x, y)));
    for (name, expected, got) in checks {
        if (expected - got).abs() > 1e-12 * expected.abs().max(got.abs()) {
            return Err(format!(
                "{name} is {got:e} where the model's figures give {expected:e}"
            ));
        }
    }
    Ok(())
}
