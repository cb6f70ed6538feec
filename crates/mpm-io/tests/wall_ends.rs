//! `solver.wall_ends: Split` (docs/equations.md §Wall ends): the node at a
//! wall's end where the material goes on past it gets a copy for the cells
//! beyond; where another wall or the axis holds the end, or nothing lies
//! beyond it, the mesh is as before. And `solver.shape: Smooth(n)` on the
//! same silos (docs/equations.md §Smooth shape functions on triangles).

use crate::common;

use common::{error, load, root, with_solver, SILO};

fn nodes(text: &str) -> usize {
    load(text).unwrap_or_else(|e| panic!("{e}")).info.nodes
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(root().join("scenarios").join(name)).unwrap()
}

/// The whole plane silo has two outlet edges, the half model one (its
/// symmetry line's ends are held by the symmetry wall and the bin's top
/// has nothing beyond it), the axisymmetric one one (the axis holds the
/// insert's ends on it).
#[test]
fn the_outlets_edges_are_split_and_nothing_else() {
    // The plane silo ships split; held, and with the key left out, it
    // has the two nodes less.
    let split = shipped("plane-discharge-dp.ron");
    assert!(split.contains(", wall_ends: Split"));
    let held = split.replace("wall_ends: Split", "wall_ends: Held");
    assert_eq!(nodes(&split), nodes(&held) + 2);
    let default = split.replace(", wall_ends: Split", "");
    assert_eq!(nodes(&default), nodes(&held));
    assert_eq!(
        nodes(&with_solver(SILO, "wall_ends: Split")),
        nodes(SILO) + 1
    );
    let insert = shipped("axisym-insert.ron");
    let split = insert.replacen("solver: (", "solver: (wall_ends: Split, ", 1);
    assert_eq!(nodes(&split), nodes(&insert) + 1);
}

/// A tube open at both ends inside the silo: each tube's two tips are
/// wall ends the material goes round, besides the outlet's two edges.
#[test]
fn a_partitions_tips_are_split() {
    let tube = shipped("silo-in-silo-open-tube.ron");
    let split = tube.replacen("solver: (", "solver: (wall_ends: Split, ", 1);
    assert_eq!(nodes(&split), nodes(&tube) + 2 + 4);
}

/// The half silo discharging for 0.25 s: with its outlet's edge split,
/// no particle leaves the mesh but through the outlet (none sinks through
/// the floor beside the edge), and more flows out than with the edge held.
#[test]
fn a_split_edge_lets_more_out_and_loses_nothing_through_the_floor() {
    let text = |ends: &str| {
        with_solver(
            &SILO
                .replace(
                    "LinearElastic(young: 1.0e6, poisson: 0.3)",
                    "DruckerPrager(young: 1.0e6, poisson: 0.3, friction_angle: 30.0)",
                )
                .replace("t_end: 0.1", "t_end: 0.25")
                .replace("dt: Courant(0.5)", "dt: Fixed(2.5e-4)"),
            &format!("wall_ends: {ends}, lost_particles: Remove"),
        )
    };
    let run = |ends: &str| {
        let mut b = load(&text(ends)).unwrap_or_else(|e| panic!("{e}"));
        while b.solver.time() < 0.25 - 1e-9 {
            b.solver.step().unwrap();
        }
        (b.solver.mass_discharged(), b.solver.mass_removed())
    };
    let (held, held_lost) = run("Held");
    let (split, split_lost) = run("Split");
    assert!(held > 0.0, "the held silo discharged nothing");
    assert_eq!(held_lost, 0.0);
    assert_eq!(split_lost, 0.0, "material sank through the floor");
    assert!(
        split > 1.05 * held,
        "split {split} kg against held {held} kg"
    );
}

/// The smooth functions run a silo (the half model, a few steps) and the
/// check line names them; on a grid of quads they are refused at the key.
#[test]
fn smooth_shape_functions_run_a_silo_and_are_refused_on_a_grid() {
    let mut b = load(&with_solver(SILO, "shape: Smooth(1), wall_ends: Split"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        b.info
            .solver
            .contains("shape functions Smooth(1), wall ends Split"),
        "{}",
        b.info.solver
    );
    let m0 = b.solver.observe().mass;
    for _ in 0..20 {
        b.solver.step().unwrap();
    }
    assert!((b.solver.observe().mass - m0).abs() < 1e-9 * m0);
    let grid = common::GOOD.replace("cells: (4, 4))", "cells: (4, 4), elements: Gimp(2))");
    let e = error(&with_solver(&grid, "shape: Smooth(2)"));
    assert_eq!(
        e.kind,
        mpm_io::ErrorKind::Invalid(mpm_io::Part::Solver),
        "{e}"
    );
}

/// The seed's filling (`scenarios/filling.ron`) on smooth shape functions
/// to 2.5 s: portions land on the floor and compact the fill there, the
/// nodes above the floor move towards it, and a particle whose box reaches
/// them steps a hair through the floor; the wall puts it back
/// (docs/equations.md §Walls that return a particle). Without that the run
/// stops at 2.31 s with a particle that left the mesh through the floor
/// (`lost_particles` is an error in the file); with it, none leaves.
#[test]
fn a_smooth_filling_keeps_its_particles_on_the_floor() {
    let text = shipped("filling.ron")
        .replace("time: (t_end: 45.0,", "time: (t_end: 2.5,")
        .replace(
            "gap_closing: Some((time: 0.05, tolerance: 0.3))),",
            "gap_closing: Some((time: 0.05, tolerance: 0.3)), shape: Smooth(2)),",
        );
    assert!(text.contains("t_end: 2.5,") && text.contains("Smooth(2)"));
    let mut b = load(&text).unwrap_or_else(|e| panic!("{e}"));
    let t_end = b.t_end;
    while b.solver.time() < t_end - 1e-9 {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
    }
    let m = b.solver.mass_balance();
    assert!(m.released_count > 1000, "{m:?}");
    assert_eq!((m.removed_count, m.discharged_count), (0, 0), "{m:?}");
}
