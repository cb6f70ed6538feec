//! Both laws pass the plugin kit (`mpm_constitutive::testing`), each in one
//! call: objectivity through the step's own update, the block update bit
//! for bit, finite results, a zero increment, admissibility to the yield
//! surface, and for the hardening law its closed-form tangent against
//! central differences.

use custom_material::{Hardened, VonMisesHardeningParams, VonMisesParams};
use mpm_constitutive::testing::proptest::prelude::*;
use mpm_constitutive::testing::Kit;

/// `VonMises` on or inside `q = σ_y` after any step (to `1e-10` of
/// `‖σ‖ + 1 Pa`); a zero increment keeps its stress to `1e-12` (a stress
/// returned to the cylinder may be returned again by a rounding).
#[test]
fn von_mises_passes_the_kit() {
    let law = VonMisesParams {
        young: 1e6,
        poisson: 0.3,
        yield_stress: 2e3,
    }
    .build()
    .unwrap();
    let y = law.yield_stress;
    Kit::new(&law)
        .yield_function(move |_, s| s.q() - y, 1e-10)
        .rate_independent(1e-12)
        .check_all()
        .unwrap();
}

/// `VonMisesHardening` over plastic strains from none to 0.1: on or inside
/// its hardened surface after any step; a zero increment keeps the stress
/// and the plastic strain bit for bit (a trial on the surface to a
/// rounding is elastic); its consistent tangent is the central difference
/// of its update to `1e-6` (the differences are good to about `1e-9`).
#[test]
fn the_hardening_law_passes_the_kit() {
    let law = VonMisesHardeningParams {
        young: 1e6,
        poisson: 0.3,
        yield_stress: 2e3,
        hardening: 1e5,
    }
    .build()
    .unwrap();
    let states =
        prop_oneof![Just(0.0), 0.0f64..0.1].prop_map(|plastic_strain| Hardened { plastic_strain });
    Kit::new(&law)
        .states(states)
        .yield_function(|state, s| s.q() - law.yield_stress(state), 1e-10)
        .rate_independent(0.0)
        .tangent(1e-6)
        .check_all()
        .unwrap();
}
