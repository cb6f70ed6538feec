//! The solver's defaults are the settings the shipped discharge scenarios
//! run with (MUSL, FLIP, the nodal-average volumetric strain, a density
//! floor of 0.5), `preset: Seed` gives the paper's (USL, PIC, each
//! element's own, no floor), fields written win over either, and `mpm
//! check`'s solver line says which values are defaults (issue 10).

use crate::common;

use common::{load, with_solver, SILO};

/// A silo written without `solver:`, as from the README: before, it got
/// USL, the element's volumetric strain and no floor, which lock or blow
/// up in a silo.
#[test]
fn a_silo_without_solver_settings_gets_the_shipped_silos_settings() {
    let b = load(SILO).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        b.info.solver,
        "Musl (default), PIC/FLIP, flip 1 (default), volumetric strain NodalAverage (default), \
         density floor 0.5 (default), damping None, lumped mass (default), shape functions Linear \
         (default), wall ends Held (default)"
    );
    let b = load(&with_solver(
        SILO,
        "mass: NearlyConsistent(alpha: 0.5, iterations: 3)",
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        b.info
            .solver
            .contains("damping None, nearly consistent mass (α = 0.5, 3 Jacobi sweeps),"),
        "{}",
        b.info.solver
    );
}

#[test]
fn the_seed_preset_gives_the_papers_settings_and_written_fields_win() {
    let b = load(&with_solver(SILO, "preset: Seed")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        b.info.solver,
        "Usl (preset Seed), PIC/FLIP, flip 0 (preset Seed), volumetric strain Element (preset Seed), \
         density floor none (preset Seed), damping None, lumped mass (default), shape functions \
         Linear (preset Seed), wall ends Held (preset Seed)"
    );
    let b = load(&with_solver(
        SILO,
        "preset: Seed, scheme: Musl, flip: 0.5, density_floor: 0.4",
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        b.info.solver,
        "Musl, PIC/FLIP, flip 0.5, volumetric strain Element (preset Seed), density floor 0.4, \
         damping None, lumped mass (default), shape functions Linear (preset Seed), wall ends \
         Held (preset Seed)"
    );
    // APIC takes no flip from the preset.
    let b = load(&with_solver(SILO, "transfer: Apic")).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        b.info.solver.starts_with("Musl (default), APIC"),
        "{}",
        b.info.solver
    );
}
