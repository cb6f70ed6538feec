//! The plane Drucker–Prager silo of `plane-silo.ron` (beside this crate's
//! `Cargo.toml`) assembled in Rust alone: a flat-bottomed bin 1.6 m wide
//! and 2 m high, filled with sand at Janssen's stress, a central slot
//! 0.4 m wide in its floor, walls with the seed's penalty Coulomb
//! friction, on smooth shape functions over linear triangles. The test
//! `tests/same_as_ron.rs` runs it beside the RON file and finds the two
//! runs bit for bit alike.

use mpm_io::prelude::*;

/// The silo's half-width, height and the slot's half-width (m).
const HALF_WIDTH: f64 = 0.8;
const HEIGHT: f64 = 2.0;
const SLOT: f64 = 0.2;

/// The silo on triangles of size `size` (m), run to `t_end` (s) with the
/// seed's step, 1.25e-4 s.
pub fn plane_silo(size: f64, t_end: f64) -> SceneBuilder<'static> {
    let (w, h, b) = (HALF_WIDTH, HEIGHT, SLOT);
    let sand = DruckerPragerParams {
        young: 1.0e6,
        poisson: 0.3,
        friction_angle: 29.38,
    }
    .build()
    .expect("the seed's sand is a valid Drucker–Prager law");
    // Its outline divided evenly at `size`: every wall node has the same
    // share of the wall.
    let mesh = MeshSpec::Polygon {
        outline: vec![(-w, 0.0), (w, 0.0), (w, h), (-w, h)],
        holes: Vec::new(),
        constraints: Vec::new(),
        size,
        min_angle: 25.0,
        even_boundary: true,
    };
    let fill = BodySpec {
        layers: 10,
        stress: InitialStress::Janssen {
            k0: None,
            friction_angle: Some(29.38),
            wall_friction_angle: Some(20.0),
            hydraulic_radius: Some(w),
            centre: 0.0,
        },
        ..BodySpec::new(
            "sand",
            ShapeSpec::Rectangle {
                x: (-w, w),
                y: (0.0, h),
            },
            FillSpec::PerElement(2),
        )
    };
    // The slot is the stretch of the floor no wall covers; a particle
    // that leaves the mesh through it from a cell of the bottom row (the
    // catch box) is discharged, counted in the outlet box below the mesh.
    let outlet = OutletSpec {
        mean_over: Some((0.5 * t_end, t_end)),
        opening: Some(2.0 * b),
        catch: Some(((-b, 0.0), (b, 0.05))),
        ..OutletSpec::new((-b, -1.0), (b, -0.5))
    };
    SceneBuilder::plane("plane discharge, Drucker–Prager, built in Rust")
        .mesh(mesh)
        .material("sand", 1500.0, sand)
        .body(fill)
        .wall(
            "left",
            vec![(-b, 0.0), (-w, 0.0), (-w, h)],
            PenaltyCoulombParams::new(20.0),
        )
        .wall(
            "right",
            vec![(b, 0.0), (w, 0.0), (w, h)],
            PenaltyCoulombParams::new(20.0),
        )
        .outlet(outlet)
        .solver(SolverSpec {
            lost_particles: LostKind::Remove,
            shape: Some(ShapeKind::Smooth(2)),
            wall_ends: Some(WallEndsKind::Split),
            ..SolverSpec::silo()
        })
        .time(t_end, DtSpec::Fixed(1.25e-4))
        .output(OutputSpec {
            every: 0.25,
            series_every: 0.01,
            ..OutputSpec::default()
        })
}
