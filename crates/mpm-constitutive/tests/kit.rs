//! The plugin kit (`mpm_constitutive::testing`) fails a law that lacks a
//! property, naming the law, the property and the input; and passes the
//! same law with the defect mended. Each broken law is linear elasticity
//! (`E = 1e7 Pa`, `ν = 0.3`) with one defect.

use mpm_constitutive::testing::{Failure, Kit};
use mpm_constitutive::*;

/// The defects.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Defect {
    None,
    /// `σ_xx` twice as stiff as `σ_yy`: not isotropic.
    Anisotropic,
    /// The block update adds a rounding to the last particle of a block of
    /// more than three.
    Block,
    /// NaN past a strain increment of `0.05` in any component.
    Nan,
    /// A zero increment relaxes the stress by `1e-6`.
    Creep,
    /// Elastic only, though said to have a von Mises yield surface at
    /// `q = 1 kPa`.
    NoReturn,
    /// Gives a closed-form tangent with the shear stiffness halved.
    Tangent,
}

struct Flawed {
    elasticity: Elasticity,
    defect: Defect,
}

fn flawed(defect: Defect) -> Flawed {
    Flawed {
        elasticity: Elasticity::new(1e7, 0.3).unwrap(),
        defect,
    }
}

impl Material for Flawed {
    type State = ();
    fn name(&self) -> &'static str {
        "flawed"
    }
    fn init(&self, _: &Sym3, _: f64) {}
    fn update(&self, _: &mut (), stress: &mut Sym3, de: &Sym3, _dt: f64) -> Update {
        let mut inc = self.elasticity.stress_increment(de);
        match self.defect {
            Defect::Anisotropic => inc.xx += self.elasticity.shear() * de.xx,
            Defect::Nan if de.to_array().iter().any(|x| x.abs() > 0.05) => inc.xx = f64::NAN,
            Defect::Creep if *de == Sym3::ZERO => inc = *stress * -1e-6,
            _ => {}
        }
        *stress += inc;
        Update::Elastic
    }
    fn update_block(
        &self,
        state: &mut [()],
        stress: &mut [Sym3],
        de: &[Sym3],
        dt: f64,
    ) -> UpdateCounts {
        let counts = update_each(self, state, stress, de, dt);
        if self.defect == Defect::Block && stress.len() > 3 {
            let last = stress.last_mut().unwrap();
            last.xx += last.xx.abs() * 1e-15 + 1e-300;
        }
        counts
    }
    fn wave_speed(&self, _: &(), _: &Sym3, density: f64) -> f64 {
        (self.elasticity.constrained() / density).sqrt()
    }
    fn stored_energy_density(&self, _: &(), stress: &Sym3) -> f64 {
        self.elasticity.energy_density(stress)
    }
    fn elastic_moduli(&self, _: &(), _: &Sym3, _: f64) -> (f64, f64) {
        (self.elasticity.bulk(), self.elasticity.shear())
    }
    fn tangent(&self, _: &(), _: &Sym3, _: &Sym3, _: f64) -> [[f64; 4]; 4] {
        let g = match self.defect {
            Defect::Tangent => 0.5 * self.elasticity.shear(),
            _ => self.elasticity.shear(),
        };
        let k = self.elasticity.bulk();
        tangent_of(|de| linear_elastic::apply_isotropic(k, g, de))
    }
}

/// The kit over `law` with every check asked for: a von Mises surface at
/// `q = 1 kPa` only for [`Defect::NoReturn`] (the others are elastic).
fn kit(law: &Flawed) -> Kit<'_, Flawed> {
    let kit = Kit::new(law).rate_independent(0.0).tangent(1e-6);
    if law.defect == Defect::NoReturn {
        kit.yield_function(|_, s| s.q() - 1e3, 1e-10)
    } else {
        kit
    }
}

/// `check` fails on `defect` with the property named, and passes without
/// the defect.
fn fails(defect: Defect, property: &str, check: impl Fn(&Kit<'_, Flawed>) -> Result<(), Failure>) {
    let law = flawed(defect);
    let e = check(&kit(&law)).expect_err("the kit passed a flawed law");
    println!("{defect:?}: {e}");
    assert_eq!((e.law, e.property), ("flawed", property), "{e}");
    assert!(e.message.contains("the input: "), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("law `flawed`, {property}: ")),
        "{e}"
    );
    assert_eq!(format!("{e:?}"), e.to_string());
    let sound = flawed(Defect::None);
    check(&kit(&sound)).unwrap();
}

#[test]
fn the_kit_fails_an_anisotropic_law_on_objectivity() {
    fails(Defect::Anisotropic, "objectivity", |k| {
        k.check_objectivity()
    });
}

#[test]
fn the_kit_fails_a_block_update_off_by_a_rounding() {
    fails(Defect::Block, "block update", |k| k.check_block_update());
}

#[test]
fn the_kit_fails_a_law_that_gives_nan() {
    fails(Defect::Nan, "finite", |k| k.check_finite());
}

#[test]
fn the_kit_fails_a_rate_independent_law_that_creeps() {
    fails(Defect::Creep, "zero increment", |k| {
        k.check_zero_increment()
    });
}

#[test]
fn the_kit_fails_a_stress_outside_the_yield_surface() {
    let law = flawed(Defect::NoReturn);
    let e = kit(&law).check_admissibility().unwrap_err();
    println!("{e}");
    assert_eq!(e.property, "admissibility");
    assert!(e.message.contains("the yield function is"), "{e}");
}

#[test]
fn the_kit_fails_a_wrong_closed_form_tangent() {
    fails(Defect::Tangent, "tangent", |k| k.check_tangent());
}

#[test]
fn check_all_stops_at_the_first_failure_and_passes_a_sound_law() {
    kit(&flawed(Defect::None)).check_all().unwrap();
    let law = flawed(Defect::Creep);
    assert_eq!(
        kit(&law).check_all().unwrap_err().property,
        "zero increment"
    );
}

#[test]
fn a_check_not_asked_for_says_what_it_needs() {
    let law = flawed(Defect::None);
    let e = Kit::new(&law).check_admissibility().unwrap_err();
    assert!(e.message.contains("Kit::yield_function"), "{e}");
    let e = Kit::new(&law).check_tangent().unwrap_err();
    assert!(e.message.contains("Kit::tangent"), "{e}");
    let e = Kit::new(&law).check_zero_increment().unwrap_err();
    assert!(e.message.contains("Kit::rate_independent"), "{e}");
    // check_all runs only what applies.
    Kit::new(&law).check_all().unwrap();
}
