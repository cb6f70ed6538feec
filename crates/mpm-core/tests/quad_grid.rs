//! The vibrating bar and the self-weight column (docs/scenarios.md
//! §Verification problems) run by the whole MPM step ([`Simulation`]) on
//! the structured quadrilateral grid ([`QuadGrid`], bilinear and uGIMP)
//! as on the structured triangles the shipped scenarios use, with the
//! material, loads, constraints and solver settings of
//! `scenarios/verification/vibrating-bar.ron` and
//! `self-weight-column.ron`, built here from the core alone (the same
//! files run on the grid from a scenario with `mesh: Structured(…,
//! elements: Bilinear | Gimp(2))`, and give these figures to every
//! printed digit: crates/mpm-io/tests/verification.rs).
//!
//! The measured figures and what they show are in
//! docs/accuracy-vs-speed.md §Structured quadrilateral grid; the table
//! there is printed by the ignored `measure_triangles_bilinear_gimp`:
//!
//! ```sh
//! cargo test --release -p mpm-core --test integration quad_grid:: -- --ignored --nocapture
//! ```

use std::time::Instant;

use mpm_constitutive::{LinearElastic, Sym3};
use mpm_core::{
    Damping, Group, NodeConstraints, ParticleInit, PicFlip, PlaneStrain, Scheme, Simulation,
    SolverParams, Vec2,
};
use mpm_mesh::{rectangle, Bilinear, Diagonal, Gimp, Mesh, QuadGrid, TriMesh};

/// A particle's position and the area it stands for.
#[derive(Clone, Copy)]
struct Seed {
    x: Vec2,
    area: f64,
}

/// `n × n` particles in each `h.x × h.y` square of the box `lo`–`hi`, at
/// the centres of the sub-squares (the box a uGIMP particle of
/// `Gimp::PerSide(n)` stands for).
fn lattice(lo: Vec2, hi: Vec2, h: Vec2, n: usize) -> Vec<Seed> {
    let a = Vec2::new(h.x / n as f64, h.y / n as f64);
    let counts = (
        ((hi.x - lo.x) / a.x).round() as usize,
        ((hi.y - lo.y) / a.y).round() as usize,
    );
    mpm_mesh::seeding::lattice(lo, a, counts, 1, |_| true)
        .into_iter()
        .map(|s| Seed {
            x: s.position,
            area: s.area,
        })
        .collect()
}

/// The scenario files' `PerElement(2)`: four particles in each triangle
/// whose centroid is in the box, at the centroids of its four congruent
/// sub-triangles (crates/mpm-io/src/fill.rs), a quarter of its area each.
fn per_triangle(mesh: &TriMesh, lo: Vec2, hi: Vec2) -> Vec<Seed> {
    let mut s = Vec::new();
    for c in 0..mesh.cell_count() as u32 {
        let [a, b, d] = mesh.cell_nodes(c);
        let g = (a + b + d) / 3.0;
        if g.x < lo.x || g.x > hi.x || g.y < lo.y || g.y > hi.y {
            continue;
        }
        let area = 0.25 * mesh.cell_area(c);
        for x in [
            (a * 4.0 + b + d) / 6.0,
            (b * 4.0 + a + d) / 6.0,
            (d * 4.0 + a + b) / 6.0,
            g,
        ] {
            s.push(Seed { x, area });
        }
    }
    s
}

/// Node constraints from `(fix x?, fix y?)` of each node position.
fn constraints<M: Mesh>(mesh: &M, rule: impl Fn(Vec2) -> (bool, bool)) -> NodeConstraints {
    let mut c = NodeConstraints::new(mesh.node_count());
    for (i, &x) in mesh.nodes().iter().enumerate() {
        let (fx, fy) = rule(x);
        if fx {
            c.fix_x(i);
        }
        if fy {
            c.fix_y(i);
        }
    }
    c
}

/// `dt = C h_min / c`, rounded down so that whole steps end at `t_end`
/// (as mpm-io does for `Courant(C)`); the number of steps.
fn set_courant<M: Mesh>(sim: &mut Simulation<PlaneStrain, M, PicFlip>, c: f64, t_end: f64) -> u64 {
    let n = (t_end / sim.stable_dt(c)).ceil();
    sim.set_dt(t_end / n);
    n as u64
}

/// What one run gave, and what it cost.
#[derive(Clone, Debug, Default)]
struct Run {
    /// The bar: the mean period of the centre of mass velocity over its
    /// downward zero crossings (s); the column: mean σ_yy over the
    /// mid-height band (Pa).
    figure: f64,
    /// The bar: max |E(t) − E(0)| / max(kinetic + strain energy); the
    /// column: the band's stress noise, the root mean square of
    /// `σ_yy − (−ρ g (H − Y))` over the band, over the mean of the latter.
    noise: f64,
    /// Relative error of `figure` against the analytical answer.
    error: f64,
    particles: usize,
    steps: u64,
    wall: f64,
    failed: Option<String>,
}

/// A step error in a few words, for a table.
fn why(e: &str) -> &str {
    if e.contains("unstable") {
        "unstable"
    } else if e.contains("left the mesh") {
        "a particle left the mesh"
    } else {
        e
    }
}

/// The bar's solver settings (the file's: USL, FLIP, Courant 0.2).
#[derive(Clone, Copy)]
struct BarSettings {
    scheme: Scheme,
    flip: f64,
    courant: f64,
    t_end: f64,
}

const BAR_FILE: BarSettings = BarSettings {
    scheme: Scheme::Usl,
    flip: 1.0,
    courant: 0.2,
    t_end: 25.0,
};

/// `scenarios/verification/vibrating-bar.ron` on `mesh` (which must cover
/// `[0, 27] × [0, 1]`): L = 25 m, E = 100 Pa, ν = 0, ρ = 1 kg/m³, rollers
/// on y = 0 and y = 1, fixed in x at x = 0, v(x, 0) = 0.1 sin(π x / 2L).
/// T1 = 4 L / sqrt(E/ρ) = 10 s.
fn bar<M: Mesh>(mesh: M, seeds: &[Seed], s: BarSettings) -> Run {
    let fixed = constraints(&mesh, |x| {
        (
            x.x.abs() < 1e-9,
            x.y.abs() < 1e-9 || (x.y - 1.0).abs() < 1e-9,
        )
    });
    let params = SolverParams {
        gravity: Vec2::zeros(),
        scheme: s.scheme,
        ..Default::default()
    };
    let mut sim = Simulation::<PlaneStrain, _, _>::with_transfer(
        mesh,
        params,
        fixed,
        PicFlip::new(s.flip).unwrap(),
    )
    .unwrap();
    let g = sim.add_group(Box::new(Group::new(
        LinearElastic::new(100.0, 0.0).unwrap(),
        0,
    )));
    let k = std::f64::consts::PI / 50.0;
    let inits: Vec<ParticleInit> = seeds
        .iter()
        .map(|p| ParticleInit {
            position: p.x,
            velocity: Vec2::new(0.1 * (k * p.x.x).sin(), 0.0),
            mass: p.area,
            volume: p.area,
            stress: Sym3::ZERO,
            layer: 0,
        })
        .collect();
    sim.add_particles(g, &inits).unwrap();
    let steps = set_courant(&mut sim, s.courant, s.t_end);
    let start = Instant::now();
    let mut prev = sim.observe();
    let e0 = prev.total_energy();
    let (mut crossings, mut drift, mut emax) = (Vec::new(), 0.0f64, e0);
    let mut run = Run {
        particles: seeds.len(),
        ..Default::default()
    };
    for _ in 0..steps {
        if let Err(e) = sim.step() {
            run.failed = Some(format!("t = {:.2} s ({})", sim.time(), why(&e.to_string())));
            break;
        }
        let o = sim.observe();
        let (v0, v1) = (prev.centre_of_mass_velocity.x, o.centre_of_mass_velocity.x);
        if v0 > 0.0 && v1 <= 0.0 {
            crossings.push(prev.time + (o.time - prev.time) * v0 / (v0 - v1));
        }
        drift = drift.max((o.total_energy() - e0).abs());
        emax = emax.max(o.kinetic_energy + o.strain_energy);
        prev = o;
    }
    run.wall = start.elapsed().as_secs_f64();
    run.steps = sim.steps();
    if crossings.len() >= 2 {
        run.figure = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        run.error = (run.figure - 10.0).abs() / 10.0;
    } else if run.failed.is_none() {
        run.failed = Some(format!("{} crossings", crossings.len()));
    }
    run.noise = drift / emax;
    run
}

/// The column's solver settings (the file's: MUSL, PIC, local damping
/// 0.15, Courant 0.5, 3 s).
#[derive(Clone, Copy)]
struct ColumnSettings {
    courant: f64,
    t_end: f64,
}

const COLUMN_FILE: ColumnSettings = ColumnSettings {
    courant: 0.5,
    t_end: 3.0,
};

/// `scenarios/verification/self-weight-column.ron` on `mesh` (covering
/// `[0, 0.2] × [0, 2.2]`): H = 2 m, ρ = 1500 kg/m³, E = 1 MPa, ν = 0.3,
/// rollers on x = 0 and x = 0.2 and on the floor, g = 9.81, stress free at
/// the start, brought to rest by local damping 0.15. At rest σ_yy =
/// −ρ g (H − Y), `Y` the initial height: the figure is the mean σ_yy of
/// the particles that started within 0.1 m of mid-height, against the
/// mean of −ρ g (H − Y) over them (≈ −ρ g H/2 = −14 715 Pa), as
/// crates/mpm-io/tests/verification.rs measures it.
fn column<M: Mesh>(mesh: M, seeds: &[Seed], s: ColumnSettings) -> Run {
    let (rho, grav, height) = (1500.0, 9.81, 2.0);
    let fixed = constraints(&mesh, |x| {
        (
            x.x.abs() < 1e-9 || (x.x - 0.2).abs() < 1e-9,
            x.y.abs() < 1e-9,
        )
    });
    let params = SolverParams {
        gravity: Vec2::new(0.0, -grav),
        scheme: Scheme::Musl,
        damping: Damping::Local { alpha: 0.15 },
        ..Default::default()
    };
    let mut sim = Simulation::<PlaneStrain, _, _>::with_transfer(
        mesh,
        params,
        fixed,
        PicFlip::new(0.0).unwrap(),
    )
    .unwrap();
    let g = sim.add_group(Box::new(Group::new(
        LinearElastic::new(1e6, 0.3).unwrap(),
        0,
    )));
    let inits: Vec<ParticleInit> = seeds
        .iter()
        .map(|p| ParticleInit {
            position: p.x,
            velocity: Vec2::zeros(),
            mass: rho * p.area,
            volume: p.area,
            stress: Sym3::ZERO,
            layer: 0,
        })
        .collect();
    sim.add_particles(g, &inits).unwrap();
    let steps = set_courant(&mut sim, s.courant, s.t_end);
    let start = Instant::now();
    let mut run = Run {
        particles: seeds.len(),
        ..Default::default()
    };
    for _ in 0..steps {
        if let Err(e) = sim.step() {
            run.failed = Some(format!("t = {:.3} s ({})", sim.time(), why(&e.to_string())));
            break;
        }
    }
    run.wall = start.elapsed().as_secs_f64();
    run.steps = sim.steps();
    let p = sim.groups()[0].particles();
    let (mut sum, mut sq, mut expect, mut n) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let y0 = seeds[p.id[i] as usize].x.y;
        if (y0 - 0.5 * height).abs() < 0.1 {
            let exact = -rho * grav * (height - y0);
            sum += p.stress[i].yy;
            sq += (p.stress[i].yy - exact).powi(2);
            expect += exact;
            n += 1.0;
        }
    }
    assert!(n > 0.0, "no particle in the band");
    run.figure = sum / n;
    run.noise = (sq / n).sqrt() / (expect / n).abs();
    run.error = (run.figure - expect / n).abs() / (expect / n).abs();
    run
}

/// The bar's three discretisations at refinement `r` (cells `(27r, r)`).
fn bar_meshes(r: usize) -> (TriMesh, QuadGrid<Bilinear>, QuadGrid<Gimp>) {
    let (nx, ny) = (27 * r, r);
    (
        rectangle(0.0, 0.0, 27.0, 1.0, nx, ny, Diagonal::Alternating).unwrap(),
        QuadGrid::new(0.0, 0.0, 27.0, 1.0, nx, ny, Bilinear).unwrap(),
        QuadGrid::new(0.0, 0.0, 27.0, 1.0, nx, ny, Gimp::PerSide(2)).unwrap(),
    )
}

/// The column's at refinement `r` (cells `(2r, 22r)`, the file's at 2).
fn column_meshes(r: usize) -> (TriMesh, QuadGrid<Bilinear>, QuadGrid<Gimp>) {
    let (nx, ny) = (2 * r, 22 * r);
    (
        rectangle(0.0, 0.0, 0.2, 2.2, nx, ny, Diagonal::Alternating).unwrap(),
        QuadGrid::new(0.0, 0.0, 0.2, 2.2, nx, ny, Bilinear).unwrap(),
        QuadGrid::new(0.0, 0.0, 0.2, 2.2, nx, ny, Gimp::PerSide(2)).unwrap(),
    )
}

fn bar_body() -> (Vec2, Vec2) {
    (Vec2::new(0.0, 0.0), Vec2::new(25.0, 1.0))
}

fn column_body() -> (Vec2, Vec2) {
    (Vec2::new(0.0, 0.0), Vec2::new(0.2, 2.0))
}

fn print(name: &str, r: &Run) {
    println!(
        "{name}: figure {:.6}, error {:.3e}, noise {:.4}, {} particles × {} steps, {:.2} s{}",
        r.figure,
        r.error,
        r.noise,
        r.particles,
        r.steps,
        r.wall,
        r.failed
            .as_deref()
            .map(|f| format!(", FAILED {f}"))
            .unwrap_or_default()
    );
}

/// `p = log(e1/e2)/log(h1/h2)` between successive rows (h halves).
fn order(prev: Option<f64>, e: f64) -> String {
    match prev {
        Some(p) if p > 0.0 && e > 0.0 => format!("{:.2}", (p / e).ln() / 2f64.ln()),
        _ => "—".into(),
    }
}

/// One table row per discretisation and refinement, markdown.
fn table(problem: &str, cells: impl Fn(usize) -> (usize, usize), runs: &[(&str, Vec<Run>)]) {
    println!("\n{problem}\n");
    println!("| mesh | cells | particles | figure | error vs analytical | p | noise | p (noise) | particle-steps | wall (s) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, rows) in runs {
        let (mut pe, mut pn) = (None, None);
        for (k, r) in rows.iter().enumerate() {
            let (nx, ny) = cells(1 << k);
            let ps = r.particles as f64 * r.steps as f64;
            match &r.failed {
                Some(f) => {
                    println!("| {name} | ({nx},{ny}) | {} | — | failed at {f} | — | — | — | {ps:.2e} | {:.2} |", r.particles, r.wall);
                    pe = None;
                    pn = None;
                }
                None => {
                    println!(
                        "| {name} | ({nx},{ny}) | {} | {:.6} | {:.2e} | {} | {:.4} | {} | {ps:.2e} | {:.2} |",
                        r.particles,
                        r.figure,
                        r.error,
                        order(pe, r.error),
                        r.noise,
                        order(pn, r.noise),
                        r.wall
                    );
                    pe = Some(r.error);
                    pn = Some(r.noise);
                }
            }
        }
    }
}

/// The table of docs/accuracy-vs-speed.md §Structured quadrilateral grid:
/// triangles (the files' `PerElement(2)`, 8 particles a square) against
/// bilinear and uGIMP quads (2 × 2 a cell), three meshes each; the bar
/// under the file's USL and under MUSL (USL does not survive refinement
/// on triangles), 25 s; the column as the file has it.
#[test]
#[ignore = "a measurement (50 s on the 2-core machine): run by hand with --ignored --nocapture"]
fn measure_triangles_bilinear_gimp() {
    let (lo, hi) = bar_body();
    for (label, s) in [
        ("USL, FLIP", BAR_FILE),
        (
            "MUSL, FLIP",
            BarSettings {
                scheme: Scheme::Musl,
                ..BAR_FILE
            },
        ),
    ] {
        let (mut t, mut b, mut g) = (Vec::new(), Vec::new(), Vec::new());
        for r in [1, 2, 4] {
            let (tm, bm, gm) = bar_meshes(r);
            let seeds_t = per_triangle(&tm, lo, hi);
            let seeds_q = lattice(lo, hi, bm.cell_size(), 2);
            t.push(bar(tm, &seeds_t, s));
            b.push(bar(bm, &seeds_q, s));
            g.push(bar(gm, &seeds_q, s));
        }
        table(
            &format!("Vibrating bar, {label}, Courant {}, {} s: figure = period (s), noise = energy drift", s.courant, s.t_end),
            |r| (27 * r, r),
            &[("triangles", t), ("bilinear", b), ("uGIMP", g)],
        );
    }
    let (lo, hi) = column_body();
    let (mut t, mut b, mut g) = (Vec::new(), Vec::new(), Vec::new());
    for r in [1, 2, 4] {
        let (tm, bm, gm) = column_meshes(r);
        let seeds_t = per_triangle(&tm, lo, hi);
        let seeds_q = lattice(lo, hi, bm.cell_size(), 2);
        t.push(column(tm, &seeds_t, COLUMN_FILE));
        b.push(column(bm, &seeds_q, COLUMN_FILE));
        g.push(column(gm, &seeds_q, COLUMN_FILE));
    }
    table(
        "Self-weight column, MUSL, PIC, local damping 0.15, Courant 0.5, 3 s: figure = mid-height σ_yy (Pa), noise = RMS of σ_yy − (−ρ g (H − Y)) over the band, relative",
        |r| (2 * r, 22 * r),
        &[("triangles", t), ("bilinear", b), ("uGIMP", g)],
    );
}

/// The bar on the file's mesh (27 × 1 cells, USL, FLIP, Courant 0.2),
/// 25 s: the mean period within 0.2 % of T1 = 10 s and the energy within
/// 2 % (the triangle test's bound, crates/mpm-io/tests/verification.rs).
/// Measured: bilinear 10.0058 s (+0.058 %), drift 0.75 %; uGIMP 10.0064 s
/// (+0.064 %), drift 0.76 %; triangles (PerElement(2)) 10.0061 s, 0.58 %.
/// The 0.2 % is three times the error, and catches the derivative of the
/// clipped mean (quad_shape.rs), which gave +2.5 % at ℓ just over h/4.
fn check_bar<M: Mesh>(name: &str, mesh: M) {
    let (lo, hi) = bar_body();
    let h = Vec2::new(1.0, 1.0);
    let r = bar(mesh, &lattice(lo, hi, h, 2), BAR_FILE);
    print(name, &r);
    assert!(r.failed.is_none(), "{:?}", r.failed);
    assert!(r.error < 2e-3, "period {} s", r.figure);
    assert!(r.noise < 0.02, "energy drift {}", r.noise);
}

#[test]
fn vibrating_bar_on_bilinear_quads() {
    check_bar("bar, bilinear", bar_meshes(1).1);
}

#[test]
fn vibrating_bar_on_gimp_quads() {
    check_bar("bar, uGIMP", bar_meshes(1).2);
}

/// The column on the file's mesh (4 × 44 cells; MUSL, PIC, local damping
/// 0.15, Courant 0.5, 3 s), 2 × 2 particles a cell: the mean mid-height
/// σ_yy within 2 % of −ρ g (H − Y) on both grids (the triangle test asks
/// 3 %, measured 1.28 %). Measured: bilinear −14 819 Pa (0.71 %), uGIMP
/// −14 633 Pa (0.56 %). And the smoothing at work: the stress noise
/// over the band (the root mean square of σ_yy − (−ρ g (H − Y)) over the
/// band's mean, what particles crossing cells as the column settles leave
/// in the stress) is 0.186 with bilinear functions and 0.0090 with uGIMP
/// (triangles: docs/accuracy-vs-speed.md §Structured quadrilateral grid):
/// asserted below a fifth.
#[test]
fn self_weight_column_on_bilinear_and_gimp_quads() {
    let (lo, hi) = column_body();
    let (_, bm, gm) = column_meshes(2);
    let seeds = lattice(lo, hi, bm.cell_size(), 2);
    let b = column(bm, &seeds, COLUMN_FILE);
    let g = column(gm, &seeds, COLUMN_FILE);
    print("column, bilinear", &b);
    print("column, uGIMP", &g);
    for r in [&b, &g] {
        assert!(r.failed.is_none(), "{:?}", r.failed);
        assert!(r.error < 0.02, "σ_yy = {} Pa", r.figure);
    }
    assert!(
        g.noise < 0.2 * b.noise,
        "σ_yy spread: uGIMP {}, bilinear {}",
        g.noise,
        b.noise
    );
}
