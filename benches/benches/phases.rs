//! Each phase of the step on its own, at 1 and 2 threads, over the shipped
//! plane Drucker–Prager silo (20 900 particles) after 400 steps (0.05 s,
//! the discharge starting): criterion's "elements" are particles (nodes for
//! the grid update), so throughput is particle-phases per second.
//!
//! The kernels are called through mpm-core's public API, one thin call per
//! bench so that a changed signature is a one-line fix:
//!
//! | bench | kernel |
//! |---|---|
//! | `stencils` | `Mesh::stencil` of every particle |
//! | `p2g` | `p2g::parallel_scatter` of `p2g::scatter_all` (PIC/FLIP) |
//! | `grid_update` | `grid_update::update_grid` with the silo's walls (penalty Coulomb) |
//! | `g2p` | `Transfer::gather` (FLIP 1) of every particle |
//! | `strain_and_move` | `g2p::strain_and_move`: the increments, the move, and the relocation with the stability check of speed and position |
//! | `volumetric_average` | `smoothing::Smoother::apply` |
//! | `stress/<law>` | `Group::update_stress` (volumes and stresses) of each built-in law on the silo's particles |
//! | `relocation` | `Mesh::relocate` from the old cell, after one step's move (the next step's cells and stencils) |
//! | `outlet` | `sinks::taken` of the silo's `Outlet` (the indices of the particles it takes) |
//! | `p2g_coloured` | P2G by a colouring of cells (`phases/colouring.rs`): the particles bucketed by cell, colour by colour, then scattered straight into one grid |
//! | `p2g_coloured_scatter` | the same scatter with the buckets built beforehand, the particles read in bucket order from their own |
//! | `p2g_coloured_sorted` | the same with the particles themselves in bucket order (what it would cost with them kept so) |
//!
//! The MUSL re-map, the stability check (of stress and volume in the stress
//! update, of speed and position in the move) and the time step are not
//! benched on their own: `mpm bench` reports their share of the whole step
//! (`Solver::profile_phases`).

use std::path::Path;

#[path = "phases/colouring.rs"]
mod colouring;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use mpm_constitutive::{
    DruckerPragerParams, FillingParams, KolymbasParams, LinearElastic, Material, PerzynaParams,
};
use mpm_contact::{PenaltyCoulomb, SlipVelocity, Wall, WallPass};
use mpm_core::grid::{Grid, NodalSums};
use mpm_core::grid_update::{self, GridUpdate};
use mpm_core::sinks;
use mpm_core::smoothing::Smoother;
use mpm_core::{
    g2p, p2g, Damping, Group, MaterialGroup, NodeConstraints, Outlet, Particles, PicFlip,
    PlaneStrain, Sink, Transfer, Vec2,
};
use mpm_io::MaterialRegistry;
use mpm_mesh::{Mesh, TriMesh};
use rayon::prelude::*;

const SILO: &str = include_str!("../../scenarios/plane-discharge-dp.ron");
const WARMUP_STEPS: u64 = 400;
const DT: f64 = 1.25e-4;
/// The silo's `density_floor`.
const DENSITY_FLOOR: f64 = 0.5;
const GRAVITY: Vec2 = Vec2::new(0.0, -9.81);
type Stencil = <TriMesh as Mesh>::Stencil;

/// The silo after the warm-up, with one step's worth of grid and
/// increments computed by the kernels themselves.
struct Fixture {
    mesh: TriMesh,
    walls: Vec<Vec<Vec2>>,
    outlet: Outlet,
    /// The particles at the start of a step.
    particles: Particles,
    stencils: Vec<Stencil>,
    /// The grid after P2G and the grid update.
    grid: Grid,
    /// The particles after G2P and the strain and move (increments set).
    moved: Particles,
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn stencils(mesh: &TriMesh, p: &Particles) -> Vec<Stencil> {
    p.cell
        .par_iter()
        .zip(p.position.par_iter())
        .map(|(&c, &x)| mesh.stencil(c, x))
        .collect()
}

fn scatter(grid: &mut Grid, partials: &mut Vec<NodalSums>, f: &Fixture) {
    let n = f.mesh.node_count();
    let states = vec![(); f.particles.len()];
    p2g::parallel_scatter(
        &mut grid.sums,
        partials,
        n,
        &[&f.particles],
        rayon::current_num_threads(),
        |out, _, range| {
            p2g::scatter_all::<PlaneStrain, PicFlip, _>(
                out,
                &f.particles,
                &states,
                &f.stencils,
                &f.mesh,
                range,
                GRAVITY,
            )
        },
    );
}

fn mass_cutoff(grid: &Grid) -> f64 {
    1e-6 * grid_update::max_mass(grid)
}

/// The silo's walls with its law (penalty Coulomb, φ_w = 20°, the default
/// tangential penalty of the mean active nodal mass).
fn walls_of(f: &Fixture, grid: &Grid) -> Vec<Wall<PenaltyCoulomb>> {
    let active: Vec<f64> = grid
        .sums
        .mass
        .iter()
        .copied()
        .filter(|&m| m > 0.0)
        .collect();
    let typical = active.iter().sum::<f64>() / active.len().max(1) as f64;
    let (lo, hi) = f.mesh.bounding_box();
    let tol = 1e-6 * (hi - lo).norm();
    let law = PenaltyCoulomb::new(
        20f64.to_radians().tan(),
        PenaltyCoulomb::default_c_t(typical, DT),
    )
    .unwrap()
    .with_slip_velocity(SlipVelocity::Final);
    f.walls
        .iter()
        .enumerate()
        .map(|(k, path)| {
            Wall::on_mesh::<PlaneStrain>(format!("wall {k}"), law, &f.mesh, path, tol).unwrap()
        })
        .collect()
}

fn update(grid: &mut Grid, walls: &mut [Wall<PenaltyCoulomb>], constraints: &NodeConstraints) {
    let mut walls: Vec<&mut dyn WallPass> = walls.iter_mut().map(|w| w as _).collect();
    let u = GridUpdate {
        dt: DT,
        mass_cutoff: mass_cutoff(grid),
        external: None,
        damping: Damping::None,
        constraints,
    };
    let mut solved = grid_update::SolvedMomenta::default();
    let mut shared = mpm_contact::SharedNodes::default();
    grid_update::update_grid(grid, &u, &mut walls, &mut shared, None, &mut solved);
}

fn gather(p: &mut Particles, stencils: &[Stencil], nodes: &[Vec2], grid: &Grid) {
    let flip = PicFlip::new(1.0).unwrap();
    p.velocity
        .par_iter_mut()
        .zip(stencils.par_iter().zip(p.position.par_iter()))
        .for_each(|(v, (st, &x))| {
            flip.gather(
                st,
                nodes,
                x,
                v,
                &mut (),
                &grid.velocity,
                &grid.acceleration,
                DT,
            )
        });
}

fn fixture() -> Fixture {
    let registry = MaterialRegistry::with_builtin();
    let built = pool(2).install(|| {
        let mut b = mpm_io::load_str(SILO, Path::new("phases"), &registry).unwrap();
        for _ in 0..WARMUP_STEPS {
            b.solver.step().unwrap();
        }
        b
    });
    let particles = built.solver.groups()[0].particles().clone();
    let walls = built
        .geometry
        .walls
        .iter()
        .map(|w| w.path.iter().map(|&(x, y)| Vec2::new(x, y)).collect())
        .collect();
    let (min, max) = built.geometry.outlet.expect("the silo has an outlet");
    let outlet = Outlet {
        min: Vec2::new(min.0, min.1),
        max: Vec2::new(max.0, max.1),
        catch: None,
    };
    let mesh = built.mesh;
    let mut f = Fixture {
        grid: Grid::new(mesh.node_count()),
        stencils: stencils(&mesh, &particles),
        mesh,
        walls,
        outlet,
        moved: particles.clone(),
        particles,
    };
    let mut grid = Grid::new(f.mesh.node_count());
    scatter(&mut grid, &mut Vec::new(), &f);
    let mut w = walls_of(&f, &grid);
    update(
        &mut grid,
        &mut w,
        &NodeConstraints::new(f.mesh.node_count()),
    );
    let mut moved = f.particles.clone();
    gather(&mut moved, &f.stencils, f.mesh.nodes(), &grid);
    g2p::strain_and_move::<PlaneStrain, _>(
        &mut moved,
        &f.stencils,
        &f.mesh,
        &grid.velocity,
        &grid.velocity,
        Some(&grid.sums.mass),
        DT,
        &mut g2p::Relocated::default(),
    );
    f.grid = grid;
    f.moved = moved;
    f
}

/// A group of `material` holding the moved particles (their strain and
/// spin increments set), each state from its stress and density.
fn group_of<M: Material>(material: M, p: &Particles) -> Group<M> {
    let state = p
        .stress
        .iter()
        .zip(p.mass.iter().zip(&p.volume))
        .map(|(s, (&m, &v))| material.init(s, m / v))
        .collect();
    let mut g = Group::new(material, 0);
    g.particles = p.clone();
    g.state = state;
    g
}

/// The stress update of every particle with `material`, each sample from
/// the same stresses.
fn bench_law<M: Material + Clone>(
    c: &mut Criterion,
    pool: &rayon::ThreadPool,
    threads: usize,
    f: &Fixture,
    material: M,
) {
    let name = format!("stress/{}/{threads}t", material.name());
    let group = group_of(material, &f.moved);
    let mut g = c.benchmark_group("phases");
    configure(&mut g, f.particles.len());
    g.bench_function(name, |b| {
        b.iter_batched_ref(
            || Group {
                material: group.material.clone(),
                material_id: 0,
                particles: group.particles.clone(),
                state: group.state.clone(),
            },
            |g| pool.install(|| g.update_stress(DT, DENSITY_FLOOR, false)),
            BatchSize::LargeInput,
        )
    });
}

/// `f` in `pool` with its other workers kept awake, as in a step
/// (`mpm_core::with_workers_awake`): the scatters give each thread one
/// chunk, which a sleeping worker would leave to the other.
fn awake<R: Send>(pool: &rayon::ThreadPool, f: impl FnOnce() -> R + Send) -> R {
    pool.install(|| mpm_core::with_workers_awake(f))
}

fn configure(g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>, elements: usize) {
    g.sample_size(20)
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_millis(800))
        .throughput(Throughput::Elements(elements as u64));
}

/// The colouring, checked, and the buckets of the fixture's particles,
/// whose coloured scatter gives the step's sums to rounding (the same
/// terms in another order).
fn coloured(f: &Fixture) -> (colouring::Colouring, colouring::Buckets) {
    let colours = colouring::Colouring::greedy(&f.mesh);
    assert!(colours.is_proper(&f.mesh));
    let mut buckets = colouring::Buckets::default();
    buckets.fill(&colours, &f.particles.cell);
    let mut sums = Grid::new(f.mesh.node_count()).sums;
    colouring::scatter(
        &mut sums,
        &f.particles,
        &f.stencils,
        &f.mesh,
        &buckets,
        GRAVITY,
    );
    let scale = f.grid.sums.mass.iter().fold(0.0f64, |a, &m| a.max(m));
    for (a, b) in sums.mass.iter().zip(&f.grid.sums.mass) {
        assert!((a - b).abs() <= 1e-12 * scale, "{a} against {b}");
    }
    let scale = f
        .grid
        .sums
        .force
        .iter()
        .fold(0.0f64, |a, f| a.max(f.norm()));
    for (a, b) in sums.force.iter().zip(&f.grid.sums.force) {
        assert!((a - b).norm() <= 1e-12 * scale, "{a} against {b}");
    }
    println!(
        "{} colours over {} cells",
        colours.colours(),
        f.mesh.cell_count()
    );
    (colours, buckets)
}

fn phases(c: &mut Criterion) {
    mpm_core::keep_awake();
    let f = fixture();
    let n = f.particles.len();
    let nodes = f.mesh.nodes();
    let constraints = NodeConstraints::new(f.mesh.node_count());
    let (colours, buckets) = coloured(&f);
    let sorted = buckets.sorted(&f.particles, &f.stencils);
    for threads in [1, 2] {
        let pool = pool(threads);
        let mut g = c.benchmark_group("phases");
        configure(&mut g, n);
        g.bench_function(format!("stencils/{threads}t"), |b| {
            let mut out = Vec::with_capacity(n);
            b.iter(|| {
                pool.install(|| {
                    f.particles
                        .cell
                        .par_iter()
                        .zip(f.particles.position.par_iter())
                        .map(|(&c, &x)| f.mesh.stencil(c, x))
                        .collect_into_vec(&mut out)
                })
            })
        });
        g.bench_function(format!("p2g/{threads}t"), |b| {
            let (mut grid, mut partials) = (Grid::new(f.mesh.node_count()), Vec::new());
            b.iter(|| awake(&pool, || scatter(&mut grid, &mut partials, &f)))
        });
        // P2G by a colouring: bucketed every time, the buckets given, the
        // particles themselves in bucket order.
        for (name, p, stencils, given) in [
            ("p2g_coloured", &f.particles, &f.stencils[..], None),
            (
                "p2g_coloured_scatter",
                &f.particles,
                &f.stencils[..],
                Some(&buckets),
            ),
            (
                "p2g_coloured_sorted",
                &sorted.1,
                &sorted.2[..],
                Some(&sorted.0),
            ),
        ] {
            g.bench_function(format!("{name}/{threads}t"), |b| {
                let mut sums = Grid::new(f.mesh.node_count()).sums;
                let mut own = colouring::Buckets::default();
                b.iter(|| {
                    awake(&pool, || {
                        let buckets = given.unwrap_or_else(|| {
                            own.fill(&colours, &p.cell);
                            &own
                        });
                        colouring::scatter(&mut sums, p, stencils, &f.mesh, buckets, GRAVITY)
                    })
                })
            });
        }
        g.bench_function(format!("g2p/{threads}t"), |b| {
            let mut p = f.particles.clone();
            b.iter(|| pool.install(|| gather(&mut p, &f.stencils, nodes, &f.grid)))
        });
        g.bench_function(format!("strain_and_move/{threads}t"), |b| {
            let mut next = g2p::Relocated::default();
            // A fresh copy each time, so that the walks start from where
            // the particles are (`iter_batched_ref` leaves the copy untimed).
            b.iter_batched_ref(
                || f.moved.clone(),
                |p| {
                    pool.install(|| {
                        g2p::strain_and_move::<PlaneStrain, _>(
                            p,
                            &f.stencils,
                            &f.mesh,
                            &f.grid.velocity,
                            &f.grid.velocity,
                            Some(&f.grid.sums.mass),
                            DT,
                            &mut next,
                        )
                    })
                },
                BatchSize::LargeInput,
            )
        });
        g.bench_function(format!("volumetric_average/{threads}t"), |b| {
            let (mut p, mut smoother) = (f.moved.clone(), Smoother::default());
            let stencils = [f.stencils.clone()];
            b.iter(|| {
                pool.install(|| {
                    smoother.apply::<PlaneStrain, _>(
                        &mut [&mut p],
                        &stencils,
                        &f.grid.sums.mass,
                        threads,
                        0.0,
                        None,
                    )
                })
            })
        });
        g.bench_function(format!("relocation/{threads}t"), |b| {
            let (mut cells, mut stencils) = (f.particles.cell.clone(), f.stencils.clone());
            b.iter(|| {
                pool.install(|| {
                    cells.copy_from_slice(&f.particles.cell);
                    f.moved
                        .position
                        .par_iter()
                        .zip(cells.par_iter_mut().zip(stencils.par_iter_mut()))
                        .for_each(|(&x, (c, st))| {
                            f.mesh.relocate(x, c, st);
                        })
                })
            })
        });
        g.bench_function(format!("outlet/{threads}t"), |b| {
            let sinks: &[Box<dyn Sink>] = &[Box::new(f.outlet)];
            b.iter(|| pool.install(|| sinks::taken(&f.moved, sinks).len()))
        });
        configure(&mut g, f.mesh.node_count());
        g.bench_function(format!("grid_update/{threads}t"), |b| {
            let mut walls = walls_of(&f, &f.grid);
            b.iter_batched_ref(
                || f.grid.clone(),
                |grid| pool.install(|| update(grid, &mut walls, &constraints)),
                BatchSize::LargeInput,
            )
        });
        g.finish();

        let (e, nu, phi) = (1e6, 0.3, 29.38);
        bench_law(c, &pool, threads, &f, LinearElastic::new(e, nu).unwrap());
        let dp = DruckerPragerParams {
            young: e,
            poisson: nu,
            friction_angle: phi,
        };
        bench_law(c, &pool, threads, &f, dp.build().unwrap());
        let perzyna = PerzynaParams {
            young: e,
            poisson: nu,
            friction_angle: phi,
            fluidity: 50.0,
            exponent: 1.0,
        };
        bench_law(c, &pool, threads, &f, perzyna.build().unwrap());
        bench_law(
            c,
            &pool,
            threads,
            &f,
            KolymbasParams::seed().build().unwrap(),
        );
        bench_law(
            c,
            &pool,
            threads,
            &f,
            FillingParams::seed().build().unwrap(),
        );
    }
}

criterion_group!(benches, phases);
criterion_main!(benches);
