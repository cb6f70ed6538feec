//! The plugin kit: the properties a constitutive law should have, each
//! checked in one call (feature `testing`).
//!
//! A [`Kit`] holds a law and the inputs to draw (states, stresses, strain
//! and spin increments, time steps: [`inputs`] has the defaults); each
//! check draws a few hundred of them with proptest and, where one fails,
//! shrinks it to a small failing input and returns that input in a
//! [`Failure`]:
//!
//! | check | the property | for |
//! | --- | --- | --- |
//! | [`Kit::check_objectivity`] | a superposed rigid rotation of the old stress and the strain increment turns the step's result and changes nothing else, through the step's own update ([`objective_update_one`](crate::objective_update_one): the Jaumann rotation by the spin, then the law) | every law |
//! | [`Kit::check_block_update`] | [`Material::update_block`] gives each particle of a block of 0 to 13, bit for bit, what [`Material::update`] gives it, its state included, and the same counts | every law |
//! | [`Kit::check_finite`] | from any finite input a finite stress, wave speed and stored energy | every law |
//! | [`Kit::check_zero_increment`] | after a step, a zero increment keeps the stress (and the state, asked bit for bit) | a rate-independent law, [`Kit::rate_independent`] |
//! | [`Kit::check_admissibility`] | after a step from any stress, the yield function is at most zero (to a tolerance) | a law with a yield surface, [`Kit::yield_function`] |
//! | [`Kit::check_tangent`] | [`Material::tangent`] is the central difference of `update` (a kink between the differences' points is passed over) | a law that gives its own tangent, [`Kit::tangent`] |
//! | [`Kit::check_all`] | each of them that applies, in this order | |
//!
//! ```
//! use mpm_constitutive::testing::Kit;
//! use mpm_constitutive::DruckerPragerParams;
//!
//! let params = DruckerPragerParams { young: 1e7, poisson: 0.3, friction_angle: 30.0 };
//! let law = params.build()?;
//! let m = law.m;
//! Kit::new(&law)
//!     .yield_function(move |_, s| s.q() - m * s.pressure(), 1e-10)
//!     .rate_independent(1e-12)
//!     .cases(16)
//!     .check_all()?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A law's crate asks for the kit in its dev-dependencies only:
//! `mpm-constitutive = { …, features = ["testing"] }` (examples/custom-material
//! does); the kit re-exports the [`proptest`](mod@proptest) it is built with, for the
//! law's own strategies.
//!
//! # Choices
//!
//! - **proptest, behind a feature.** A failure comes back shrunk (the
//!   smallest stress, increment and state proptest finds that still fail),
//!   which is what a law's author debugs from; the inputs are the
//!   strategies the shipped laws' tests draw from. Behind the feature a
//!   build of the laws has no proptest in it.
//! - **A `Result`, not a panic.** A check returns `Err(Failure)`, whose
//!   message names the law, the property, why and the failing input; its
//!   `Debug` is that message, so `kit.check_all().unwrap()` in a test and
//!   a test returning `Result<(), Failure>` print it as it is, and a law's
//!   own code can collect failures. A panic of the law on an input is a
//!   failure with that input.
//! - **The seed is proptest's**: random each run, as in the crate's
//!   property tests, and no file of regressions (a law's own `proptest!`
//!   keeps those); proptest's environment variables (`PROPTEST_CASES`)
//!   set the default number of cases.

mod checks;
pub mod inputs;

use std::fmt;
use std::rc::Rc;

pub use proptest;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestError, TestRunner};

pub use checks::Step;
use inputs::{compressive, spin, strain, stress, wide};

use crate::{Material, Sym3};

/// The mass density (kg/m³) at which the kit asks for wave speeds and
/// elastic moduli, and makes the default state (docs/scenarios.md).
pub const DENSITY: f64 = 1500.0;

/// A property a law does not have: which, and the (shrunk) input that
/// shows it. Displayed, and `Debug`-printed, as its sentence.
#[derive(Clone, PartialEq, Eq)]
pub struct Failure {
    /// The law's [`Material::name`].
    pub law: &'static str,
    /// The property: `"objectivity"`, `"block update"`, `"finite"`,
    /// `"zero increment"`, `"admissibility"`, `"tangent"`.
    pub property: &'static str,
    /// Why, and the failing input.
    pub message: String,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "law `{}`, {}: {}", self.law, self.property, self.message)
    }
}

impl fmt::Debug for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl std::error::Error for Failure {}

/// A yield function `f(state, σ)`, at most zero on admissible stresses.
type YieldFunction<'a, S> = Rc<dyn Fn(&S, &Sym3) -> f64 + 'a>;

/// A law and the inputs its properties are checked over (module docs).
pub struct Kit<'a, M: Material> {
    law: &'a M,
    states: BoxedStrategy<M::State>,
    stresses: Option<BoxedStrategy<Sym3>>,
    increments: BoxedStrategy<Sym3>,
    time_steps: BoxedStrategy<f64>,
    scale: f64,
    tolerance: f64,
    cases: u32,
    zero_increment: Option<f64>,
    yield_function: Option<(YieldFunction<'a, M::State>, f64)>,
    tangent: Option<f64>,
}

impl<M: Material> Clone for Kit<'_, M> {
    fn clone(&self) -> Self {
        Kit {
            law: self.law,
            states: self.states.clone(),
            stresses: self.stresses.clone(),
            increments: self.increments.clone(),
            time_steps: self.time_steps.clone(),
            scale: self.scale,
            tolerance: self.tolerance,
            cases: self.cases,
            zero_increment: self.zero_increment,
            yield_function: self.yield_function.clone(),
            tangent: self.tangent,
        }
    }
}

impl<'a, M: Material> Kit<'a, M>
where
    M::State: fmt::Debug,
{
    /// The kit for `law`, with the default inputs: the state
    /// [`Material::init`] gives a stress-free particle at [`DENSITY`],
    /// [`compressive`] stresses, [`strain`] increments up to `1e-3`, time
    /// steps in `[1e-6, 1e-2]` s, 256 cases a check (proptest's default),
    /// an objectivity tolerance of `1e-9`; no zero-increment, admissibility
    /// or tangent check until asked for.
    pub fn new(law: &'a M) -> Self {
        Kit {
            law,
            states: Just(law.init(&Sym3::ZERO, DENSITY)).boxed(),
            stresses: None,
            increments: strain(1e-3).boxed(),
            time_steps: (1e-6f64..1e-2).boxed(),
            scale: 1.0,
            tolerance: 1e-9,
            cases: Config::default().cases,
            zero_increment: None,
            yield_function: None,
            tangent: None,
        }
    }

    /// The particles' states (a law with history: its range, e.g. void
    /// ratios between the densest and the loosest).
    pub fn states(mut self, states: impl Strategy<Value = M::State> + 'static) -> Self {
        self.states = states.boxed();
        self
    }

    /// The stresses a step starts from for objectivity, the zero increment,
    /// admissibility and the tangent, and among those of a block (by
    /// default [`compressive`] times [`Kit::stress_scale`]).
    pub fn stresses(mut self, stresses: impl Strategy<Value = Sym3> + 'static) -> Self {
        self.stresses = Some(stresses.boxed());
        self
    }

    /// The strain increments of a step (a block also takes increments up
    /// to 1).
    pub fn increments(mut self, increments: impl Strategy<Value = Sym3> + 'static) -> Self {
        self.increments = increments.boxed();
        self
    }

    /// The steps' lengths (s); a block also takes `0`.
    pub fn time_steps(mut self, time_steps: impl Strategy<Value = f64> + 'static) -> Self {
        self.time_steps = time_steps.boxed();
        self
    }

    /// The factor on the stresses the kit makes (the default stresses and
    /// the block's and admissibility's stresses of any sign, up to `1e6`
    /// Pa): `1e-2` for a law of a low pressure range, such as the
    /// filling model's.
    pub fn stress_scale(mut self, scale: f64) -> Self {
        self.scale = scale;
        self
    }

    /// The objectivity tolerance, relative to the stress (default `1e-9`:
    /// the rounding of a law that chains a few hundred sub-steps).
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// The number of inputs each check draws.
    pub fn cases(mut self, cases: u32) -> Self {
        self.cases = cases;
        self
    }

    /// The law is rate independent: [`Kit::check_zero_increment`] applies,
    /// to `tolerance` relative to the stress (`0`: bit for bit, the state
    /// too).
    pub fn rate_independent(mut self, tolerance: f64) -> Self {
        self.zero_increment = Some(tolerance);
        self
    }

    /// The law has a yield surface `f(state, σ) = 0` with admissible
    /// stresses at `f ≤ 0` (in Pa): [`Kit::check_admissibility`] applies,
    /// to `tolerance (‖σ‖ + 1 Pa)`.
    pub fn yield_function(
        mut self,
        f: impl Fn(&M::State, &Sym3) -> f64 + 'a,
        tolerance: f64,
    ) -> Self {
        self.yield_function = Some((Rc::new(f), tolerance));
        self
    }

    /// The law gives its own [`Material::tangent`] (a closed form):
    /// [`Kit::check_tangent`] applies, to `tolerance` of the tangent's
    /// largest entry (the differences themselves are good to about
    /// `1e-9`).
    pub fn tangent(mut self, tolerance: f64) -> Self {
        self.tangent = Some(tolerance);
        self
    }

    /// Every check that applies: objectivity, the block update, finite
    /// results, then the zero increment, admissibility and the tangent
    /// where asked for; the first failure.
    pub fn check_all(&self) -> Result<(), Failure> {
        self.check_objectivity()?;
        self.check_block_update()?;
        self.check_finite()?;
        if self.zero_increment.is_some() {
            self.check_zero_increment()?;
        }
        if self.yield_function.is_some() {
            self.check_admissibility()?;
        }
        if self.tangent.is_some() {
            self.check_tangent()?;
        }
        Ok(())
    }

    /// A superposed rigid in-plane rotation by `θ ∈ [−3.2, 3.2]` of the old
    /// stress and the strain increment turns the stress after the step by
    /// the same rotation, to [`Kit::tolerance`]: the law is isotropic, so
    /// the step (the Jaumann rotation by the spin, then the law) is
    /// objective.
    pub fn check_objectivity(&self) -> Result<(), Failure> {
        let tol = self.tolerance;
        let inputs = (
            self.steps(self.held(), self.increments.clone()),
            -3.2f64..3.2,
        );
        self.run("objectivity", inputs, |(step, theta)| {
            checks::objectivity(self.law, &step, theta, tol).map(|_| true)
        })
    }

    /// [`Material::update_block`] of a block of 0 to 13 particles (stresses
    /// of any kind and size, increments up to `1e-3` and up to 1, steps
    /// of zero length too) gives each particle, bit for bit, the stress
    /// and state its `update` gives, and the same counts.
    pub fn check_block_update(&self) -> Result<(), Failure> {
        let k = self.scale;
        let any = prop_oneof![
            stress(-3, 7).prop_map(move |s| s * k),
            self.held(),
            wide(-3, 7).prop_map(move |p| Sym3::isotropic(p * k)),
            Just(Sym3::ZERO),
        ];
        let particle = (
            self.states.clone(),
            any,
            prop_oneof![self.increments.clone(), strain(1.0)],
        );
        let dt = prop_oneof![Just(0.0), self.time_steps.clone()];
        let inputs = (prop::collection::vec(particle, 0..14), dt);
        self.run("block update", inputs, |(particles, dt)| {
            checks::block_update(self.law, &particles, dt).map(|_| true)
        })
    }

    /// From any finite input (stress components of either sign up to
    /// `1e7` Pa, strain increments up to `0.1`, steps from `1e-9` to 1 s)
    /// a finite stress, and a finite non-negative wave speed and a finite
    /// stored energy at [`DENSITY`].
    pub fn check_finite(&self) -> Result<(), Failure> {
        let inputs = steps(
            self.states.clone(),
            stress(-6, 8),
            stress(-8, 0),
            spin(),
            1e-9f64..1.0,
        );
        self.run("finite", inputs, |step| {
            checks::finite(self.law, &step, DENSITY).map(|_| true)
        })
    }

    /// After a step (of a zero increment too), a zero increment keeps the
    /// stress to the tolerance of [`Kit::rate_independent`] (bit for bit
    /// with the state at `0`).
    pub fn check_zero_increment(&self) -> Result<(), Failure> {
        let Some(tol) = self.zero_increment else {
            return Err(self.not_asked("zero increment", "Kit::rate_independent"));
        };
        let increments = prop_oneof![Just(Sym3::ZERO), self.increments.clone()];
        self.run(
            "zero increment",
            self.steps(self.held(), increments),
            |step| checks::zero_increment(self.law, &step, tol).map(|_| true),
        )
    }

    /// After a step from any stress (of any sign and size, and the held
    /// ones) by any increment (zero too), the yield function of
    /// [`Kit::yield_function`] is at most its tolerance.
    pub fn check_admissibility(&self) -> Result<(), Failure> {
        let Some((f, tol)) = self.yield_function.clone() else {
            return Err(self.not_asked("admissibility", "Kit::yield_function"));
        };
        let k = self.scale;
        let stresses = prop_oneof![self.held(), stress(-3, 7).prop_map(move |s| s * k)];
        let increments = prop_oneof![Just(Sym3::ZERO), self.increments.clone()];
        self.run(
            "admissibility",
            self.steps(stresses.boxed(), increments),
            |step| checks::admissibility(self.law, &step, &*f, tol).map(|_| true),
        )
    }

    /// [`Material::tangent`] at a step's state, stress and increment is
    /// the central difference of [`Material::update`], to the tolerance of
    /// [`Kit::tangent`]; where a kink of the update lies between the
    /// differences' points the input is drawn again.
    pub fn check_tangent(&self) -> Result<(), Failure> {
        let Some(tol) = self.tangent else {
            return Err(self.not_asked("tangent", "Kit::tangent"));
        };
        let inputs = steps(
            self.states.clone(),
            self.held(),
            self.increments.clone(),
            Just(0.0),
            self.time_steps.clone(),
        );
        self.run("tangent", inputs, |step| {
            checks::tangent(self.law, &step, DENSITY, tol)
        })
    }

    /// The stresses a step starts from: the law's, or [`compressive`]
    /// scaled.
    fn held(&self) -> BoxedStrategy<Sym3> {
        let k = self.scale;
        self.stresses
            .clone()
            .unwrap_or_else(|| compressive().prop_map(move |s| s * k).boxed())
    }

    /// Steps from `stresses` by `increments`, with the kit's states,
    /// spins and time steps.
    fn steps(
        &self,
        stresses: BoxedStrategy<Sym3>,
        increments: impl Strategy<Value = Sym3>,
    ) -> impl Strategy<Value = Step<M::State>> {
        steps(
            self.states.clone(),
            stresses,
            increments,
            spin(),
            self.time_steps.clone(),
        )
    }

    /// A check asked for without what it needs.
    fn not_asked(&self, property: &'static str, how: &str) -> Failure {
        Failure {
            law: self.law.name(),
            property,
            message: format!("not asked for: give what it needs with `{how}`"),
        }
    }

    /// Run `test` over `inputs`: `Ok(true)` holds, `Ok(false)` passes the
    /// input over (drawn again), `Err` fails with why.
    fn run<S>(
        &self,
        property: &'static str,
        inputs: S,
        test: impl Fn(S::Value) -> Result<bool, String>,
    ) -> Result<(), Failure>
    where
        S: Strategy,
    {
        let mut runner = TestRunner::new(Config {
            cases: self.cases,
            failure_persistence: None,
            ..Config::default()
        });
        runner
            .run(&inputs, |input| match test(input) {
                Ok(true) => Ok(()),
                Ok(false) => Err(TestCaseError::reject("not differentiable here")),
                Err(why) => Err(TestCaseError::fail(why)),
            })
            .map_err(|e| Failure {
                law: self.law.name(),
                property,
                message: match e {
                    TestError::Fail(why, input) => format!("{why}; the input: {input:?}"),
                    TestError::Abort(why) => format!("no verdict: {why}"),
                },
            })
    }
}

/// The steps of the states, stresses, strain and spin increments and time
/// steps drawn.
fn steps<S: Clone + fmt::Debug>(
    states: impl Strategy<Value = S>,
    stresses: impl Strategy<Value = Sym3>,
    increments: impl Strategy<Value = Sym3>,
    spins: impl Strategy<Value = f64>,
    time_steps: impl Strategy<Value = f64>,
) -> impl Strategy<Value = Step<S>> {
    (states, stresses, increments, spins, time_steps).prop_map(|(state, stress, de, dw, dt)| Step {
        state,
        stress,
        de,
        dw,
        dt,
    })
}
