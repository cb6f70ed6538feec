//! Scenes assembled in Rust (`mpm_io::SceneBuilder`, issue 35 item 1):
//! a law of one's own given by value with no registry behind it, the
//! observer of `run_in_memory`, refusals that name the part, and a
//! scenario file's silo with its wall law given in Rust running bit for
//! bit as the file does.

use std::ops::ControlFlow;
use std::path::Path;

use mpm_constitutive::{Material, ParamError, Sym3, Update};
use mpm_io::prelude::*;
use mpm_io::{Registries, WallLawRegistry};

const G: f64 = 9.81;

/// Linear elasticity written from scratch: a law no registry knows.
#[derive(Clone)]
struct Hooke {
    bulk: f64,
    shear: f64,
}

impl Material for Hooke {
    type State = ();
    fn name(&self) -> &'static str {
        "hooke"
    }
    fn init(&self, _: &Sym3, _: f64) {}
    fn update(&self, _: &mut (), stress: &mut Sym3, de: &Sym3, _: f64) -> Update {
        let lambda = self.bulk - 2.0 * self.shear / 3.0;
        *stress += 2.0 * self.shear * *de + Sym3::isotropic(lambda * de.trace());
        Update::Elastic
    }
    fn wave_speed(&self, _: &(), _: &Sym3, density: f64) -> f64 {
        ((self.bulk + 4.0 * self.shear / 3.0) / density).sqrt()
    }
    fn stored_energy_density(&self, _: &(), _: &Sym3) -> f64 {
        0.0
    }
    fn check_initial(&self, stress: &Sym3, _: f64) -> Result<(), ParamError> {
        match stress.trace().abs() > 1e3 {
            true => Err(ParamError::Law(format!(
                "hooke holds at most 1 kPa (trace {:.1} Pa)",
                stress.trace()
            ))),
            false => Ok(()),
        }
    }
}

/// An elastic block of law `law` dropped 0.1 m onto a smooth floor.
fn block(law: impl Material + Clone) -> SceneBuilder<'static> {
    SceneBuilder::plane("a block")
        .mesh(MeshSpec::Structured {
            x: (0.0, 1.0),
            y: (0.0, 0.5),
            cells: (10, 5),
            diagonal: Default::default(),
            elements: ElementKind::Triangles,
        })
        .material("block", 1000.0, law)
        .body(BodySpec::new(
            "block",
            ShapeSpec::Rectangle {
                x: (0.3, 0.7),
                y: (0.1, 0.3),
            },
            FillSpec::PerElement(2),
        ))
        .wall("floor", vec![(0.0, 0.0), (1.0, 0.0)], SmoothParams)
        .time(0.3, DtSpec::Courant(0.5))
}

fn no_laws() -> Registries {
    Registries {
        materials: mpm_io::MaterialRegistry::new(),
        wall_laws: WallLawRegistry::new(),
    }
}

#[test]
fn a_law_of_ones_own_runs_with_no_law_registered_and_the_observer_sees_every_step() {
    let law = Hooke {
        bulk: 1e6 / 1.2,
        shear: 1e6 / 2.6,
    };
    let mut built = block(law)
        .build_with(&no_laws())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(built.info.materials, ["block (hooke, 64 particles)"]);
    let planned = built.planned_steps.expect("a fixed step");
    let (mut seen, mut lowest, mut outputs) = (0u64, f64::INFINITY, Vec::new());
    let steps = run_in_memory(&mut built, &mut |p, solver| {
        seen += 1;
        if p.output {
            outputs.push(p.step);
        }
        assert_eq!(p.step, seen);
        let o = solver.observe();
        lowest = lowest.min(o.centre_of_mass.y);
        // Free fall until the block's cells reach the floor's nodes.
        if p.time < 0.05 {
            let free = -G * p.time;
            assert!((o.centre_of_mass_velocity.y - free).abs() < 1e-9, "{o:?}");
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!((steps, seen), (planned, planned));
    // `output.every` 0: the last step is the one output.
    assert_eq!(outputs, [planned]);
    // It fell onto the floor (its centre from 0.2 m) and bounced: MPM's
    // contact begins when the block's cells reach the floor's nodes, one
    // cell (0.1 m) above it, and the elastic block on the smooth floor
    // keeps its energy.
    assert!(lowest < 0.18 && lowest > 0.1, "lowest centre {lowest} m");
    // Break stops the run at the step it is returned.
    let mut again = block(Hooke {
        bulk: 1e6,
        shear: 4e5,
    })
    .build()
    .unwrap();
    let taken = run_in_memory(&mut again, &mut |p, _| match p.step {
        7 => ControlFlow::Break(()),
        _ => ControlFlow::Continue(()),
    })
    .unwrap();
    assert_eq!(taken, 7);
}

#[test]
fn a_refusal_names_the_part_by_its_place_in_the_scenario() {
    let sand = || {
        DruckerPragerParams {
            young: 1e6,
            poisson: 0.3,
            friction_angle: 30.0,
        }
        .build()
        .unwrap()
    };
    let message = |b: SceneBuilder| match b.build() {
        Ok(_) => panic!("built"),
        Err(e) => {
            assert_eq!(e.location, None);
            assert_eq!(e.file, Path::new(mpm_io::builder::BUILT_IN_RUST));
            e.message
        }
    };
    let unknown = block(sand()).body(BodySpec::new(
        "gravel",
        ShapeSpec::Rectangle {
            x: (0.1, 0.2),
            y: (0.1, 0.2),
        },
        FillSpec::PerElement(1),
    ));
    let m = message(unknown);
    assert!(
        m.contains("bodies[1]") && m.contains("no material named `gravel`"),
        "{m}"
    );
    // A law of one's own refuses an initial state in its own words.
    let mut pulled = block(Hooke {
        bulk: 1e6,
        shear: 4e5,
    });
    pulled.scenario_mut().bodies[0].stress = InitialStress::Geostatic {
        k0: Some(0.5),
        friction_angle: None,
    };
    let m = message(pulled);
    assert!(
        m.contains("bodies[0]")
            && m.contains("starts outside its law's states: hooke holds at most 1 kPa"),
        "{m}"
    );
    let mut light = block(sand());
    light.scenario_mut().materials[0].density = -1.0;
    let m = message(light);
    assert!(
        m.contains("material `block`: density must be positive"),
        "{m}"
    );
    // A wall law given by value, refused with its own sentence.
    let steep = block(sand()).wall(
        "side",
        vec![(0.0, 0.5), (0.0, 0.0)],
        PenaltyCoulombParams::new(95.0),
    );
    let m = message(steep);
    assert!(
        m.contains("walls[1] `side`") && m.contains("`PenaltyCoulomb`"),
        "{m}"
    );
    assert!(m.contains("95"), "{m}");
}

#[test]
fn a_silo_file_with_its_wall_law_given_in_rust_runs_as_the_file_does() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("scenarios/plane-discharge-dp.ron")).unwrap();
    let short = text
        .replace("t_end: 2.5", "t_end: 0.02")
        .replace("mean_over: (0.5, 2.5),", "");
    assert_ne!(short, text, "the default silo's t_end");
    let file = Path::new("plane-discharge-dp.ron");
    let trace = |built: &mut Built| {
        let mut out = Vec::new();
        run_in_memory(built, &mut |_, solver| {
            let f = mpm_io::run::gather(solver);
            out.extend(f.positions.iter().map(|p| p.y.to_bits()));
            ControlFlow::Continue(())
        })
        .unwrap();
        out
    };
    let mut from_file = mpm_io::load_str(&short, file, &Registries::with_builtin()).unwrap();
    let mut builder = SceneBuilder::from_scenario(mpm_io::parse(&short, file).unwrap());
    let silo = builder.scenario_mut().silo.as_mut().unwrap();
    assert_eq!(silo.wall.name(), "PenaltyCoulomb");
    silo.wall = WallLaw::given(PenaltyCoulombParams::new(20.0));
    // No wall law registered: the silo's walls take the law given (its
    // half model's symmetry line would need `Symmetry`).
    let registries = Registries {
        materials: mpm_io::MaterialRegistry::with_builtin(),
        wall_laws: WallLawRegistry::new(),
    };
    let mut from_rust = builder
        .build_with(&registries)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(from_rust.info.particles, from_file.info.particles);
    assert!(trace(&mut from_rust) == trace(&mut from_file));
}
