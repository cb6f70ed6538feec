//! The μ(I) law on an infinite inclined chute (docs/equations.md §μ(I)
//! rheology; issue 15): a layer of thickness `H` on a rough base, gravity
//! tilted by `θ`, periodic along the slope, reaches the Bagnold profile
//! when `μ_s < tan θ < μ_2` and stops when `tan θ < μ_s`.
//!
//! The analytical profile (Jop, Forterre & Pouliquen, Nature 441, 2006;
//! GDR MiDi, Eur. Phys. J. E 14, 2004): in steady uniform flow the stress
//! is lithostatic, `p = φ ρ_s g cos θ (H − z)`, `τ = tan θ p`, so `μ(I) =
//! tan θ` fixes a uniform `I = I_θ = I_0 (tan θ − μ_s)/(μ_2 − tan θ)`, and
//! `du/dz = I_θ sqrt(p/ρ_s)/d` integrates to
//! `u(z) = (2 I_θ/(3 d)) sqrt(φ g cos θ) (H^{3/2} − (H − z)^{3/2})`.
//!
//! The chute is the whole MPM step ([`Simulation`]) on a strip of
//! triangles whose right edge's nodes are its left edge's
//! ([`PeriodicStrip`], a mesh of this test): what leaves on the right
//! enters on the left, so the layer is infinite along the slope. The base
//! nodes are fixed (a rough, no-slip base).

use mpm_constitutive::{MuI, MuIParams, Sym3};
use mpm_core::{
    Group, NodeConstraints, ParticleInit, PicFlip, PlaneStrain, Scheme, Simulation, SolverParams,
    Vec2,
};
use mpm_mesh::{rectangle, CellId, Diagonal, Mesh, NodeId, TriMesh, TriStencil};

/// A structured strip `[0, W] × [0, h]` made periodic in `x`: a point is
/// located at `x mod W` and the nodes of the right edge are replaced by
/// those of the left edge in every stencil (the right edge's own nodes
/// then carry no mass and take no part).
struct PeriodicStrip {
    inner: TriMesh,
    width: f64,
    image: Vec<NodeId>,
}

impl PeriodicStrip {
    fn new(width: f64, height: f64, nx: usize, ny: usize) -> PeriodicStrip {
        let inner = rectangle(0.0, 0.0, width, height, nx, ny, Diagonal::Alternating).unwrap();
        let nodes = inner.nodes();
        let tol = 1e-9 * width;
        let image = (0..nodes.len())
            .map(|i| {
                let x = nodes[i];
                if (x.x - width).abs() > tol {
                    return i as NodeId;
                }
                let j = nodes
                    .iter()
                    .position(|y| y.x.abs() < tol && (y.y - x.y).abs() < tol)
                    .expect("a left node opposite every right node");
                j as NodeId
            })
            .collect();
        PeriodicStrip {
            inner,
            width,
            image,
        }
    }

    fn wrap(&self, x: Vec2) -> Vec2 {
        Vec2::new(x.x.rem_euclid(self.width), x.y)
    }
}

impl Mesh for PeriodicStrip {
    type Stencil = TriStencil;

    fn node_count(&self) -> usize {
        self.inner.node_count()
    }
    fn cell_count(&self) -> usize {
        self.inner.cell_count()
    }
    fn nodes(&self) -> &[Vec2] {
        self.inner.nodes()
    }
    fn locate(&self, x: Vec2, hint: Option<CellId>) -> Option<CellId> {
        self.inner.locate(self.wrap(x), hint)
    }
    fn stencil(&self, cell: CellId, x: Vec2) -> TriStencil {
        let mut s = self.inner.stencil(cell, self.wrap(x));
        for n in s.nodes.iter_mut() {
            *n = self.image[*n as usize];
        }
        s
    }
    fn gradient_table(&self) -> &[[Vec2; 3]] {
        self.inner.gradient_table()
    }
    fn boundary_edges(&self) -> &[[NodeId; 2]] {
        self.inner.boundary_edges()
    }
    fn min_height(&self) -> f64 {
        self.inner.min_height()
    }
    fn cell_area(&self, cell: CellId) -> f64 {
        self.inner.cell_area(cell)
    }
    fn centroid(&self, cell: CellId) -> Vec2 {
        self.inner.centroid(cell)
    }
}

const G: f64 = 9.81;
/// Layer thickness (m).
const H: f64 = 0.05;
/// Solid fraction `φ` and grain density (glass, kg/m³).
const PHI: f64 = 0.6;
const RHO_S: f64 = 2450.0;
/// Elements across the layer, and along the slope.
const NY: usize = 20;
const NX: usize = 2;
/// Particles along each side of a square of the mesh (9 a square).
const PER_CELL: usize = 3;
/// The FLIP share of the particle velocity update (the rest PIC).
const FLIP: f64 = 0.997;

/// Glass beads' friction (Jop et al. 2006: μ_s = tan 20.9°, μ_2 = tan
/// 32.76°, I_0 = 0.279) with a grain of `d = H/5 = 1 cm`, so that the layer
/// is thin in grains and the flow settles within about a second (the
/// profile depends on `d` only through `I_θ/d`: a finer grain is a faster,
/// slower-settling flow). Soft elasticity (E = 1 MPa, the seed's) keeps
/// the step long; the elastic shear strain stays below 1e-3.
fn law() -> MuI {
    MuIParams {
        young: 1e6,
        poisson: 0.3,
        mu_s: 20.9f64.to_radians().tan(),
        mu_2: 32.76f64.to_radians().tan(),
        i0: 0.279,
        grain_diameter: H / 5.0,
        grain_density: RHO_S,
    }
    .build()
    .unwrap()
}

/// `u(z)` of the steady Bagnold profile at the slope `theta` (radians).
fn bagnold(law: &MuI, theta: f64, z: f64) -> f64 {
    let t = theta.tan();
    let i_theta = law.i0 * (t - law.mu_s) / (law.mu_2 - t);
    2.0 * i_theta / (3.0 * law.grain_diameter)
        * (PHI * G * theta.cos()).sqrt()
        * (H.powf(1.5) - (H - z).max(0.0).powf(1.5))
}

struct Chute {
    sim: Simulation<PlaneStrain, PeriodicStrip, PicFlip>,
    /// Each particle's starting height, by id.
    z0: Vec<f64>,
}

impl Chute {
    /// The layer at rest under its lithostatic, isotropic stress
    /// `σ = −φ ρ_s g cos θ (H − z) I`, or moving with `velocity(z)`, nine
    /// particles in each square of the mesh.
    fn new(theta: f64, velocity: impl Fn(f64) -> f64) -> Chute {
        let h = H / NY as f64;
        let width = NX as f64 * h;
        let mesh = PeriodicStrip::new(width, H + 2.0 * h, NX, NY + 2);
        let mut fixed = NodeConstraints::new(mesh.node_count());
        for (i, x) in mesh.nodes().iter().enumerate() {
            if x.y.abs() < 1e-12 {
                fixed.fix(i);
            }
        }
        let law = law();
        let rho = PHI * RHO_S;
        let c = (law.elasticity.constrained() / rho).sqrt();
        let params = SolverParams {
            dt: 0.4 * mesh.min_height() / c,
            gravity: Vec2::new(G * theta.sin(), -G * theta.cos()),
            scheme: Scheme::Musl,
            ..Default::default()
        };
        // 0.3 % PIC in the FLIP update (see the Bagnold test for why).
        let transfer = PicFlip::new(FLIP).unwrap();
        let mut sim =
            Simulation::<PlaneStrain, _, _>::with_transfer(mesh, params, fixed, transfer).unwrap();
        let g = sim.add_group(Box::new(Group::new(law, 0)));
        let per_cell = PER_CELL;
        let a = h / per_cell as f64;
        let mut particles = Vec::new();
        for j in 0..NY * per_cell {
            for i in 0..NX * per_cell {
                let z = (j as f64 + 0.5) * a;
                let p = rho * G * theta.cos() * (H - z);
                particles.push(ParticleInit {
                    position: Vec2::new((i as f64 + 0.5) * a, z),
                    velocity: Vec2::new(velocity(z), 0.0),
                    mass: rho * a * a,
                    volume: a * a,
                    stress: Sym3::isotropic(-p),
                    layer: 0,
                });
            }
        }
        sim.add_particles(g, &particles).unwrap();
        let z0 = particles.iter().map(|p| p.position.y).collect();
        Chute { sim, z0 }
    }

    fn run_to(&mut self, t: f64) {
        while self.sim.time() < t {
            if let Err(e) = self.sim.step() {
                panic!("t = {}: {e}", self.sim.time());
            }
        }
    }

    /// `(z, u)` of every particle.
    fn points(&self) -> Vec<(f64, f64)> {
        let p = self.sim.groups()[0].particles();
        p.position
            .iter()
            .zip(&p.velocity)
            .map(|(x, v)| (x.y, v.x))
            .collect()
    }

    /// `(z0, u)` of every particle, `z0` where it started.
    fn labelled(&self) -> Vec<(f64, f64)> {
        let p = self.sim.groups()[0].particles();
        p.id.iter()
            .zip(&p.velocity)
            .map(|(&i, v)| (self.z0[i as usize], v.x))
            .collect()
    }
}

/// The particles' mean `u` and the mean of `exact(z)` over the particles
/// with `z` in `[lo, hi)`.
fn band(points: &[(f64, f64)], lo: f64, hi: f64, exact: impl Fn(f64) -> f64) -> (f64, f64) {
    let inside: Vec<_> = points.iter().filter(|(z, _)| *z >= lo && *z < hi).collect();
    assert!(!inside.is_empty());
    let n = inside.len() as f64;
    (
        inside.iter().map(|(_, u)| u).sum::<f64>() / n,
        inside.iter().map(|(z, _)| exact(*z)).sum::<f64>() / n,
    )
}

/// θ = 25° (tan θ = 0.466, between μ_s = 0.382 and μ_2 = 0.644; I_θ =
/// 0.133): from rest, the layer reaches the Bagnold profile, whose surface
/// velocity is 0.229 m/s (H = 5 cm, d = 1 cm, φ = 0.6). Particles are
/// compared by where they started (`z0`: the positions of the layer's top
/// sink by about 2 % over the run, a drift of the FLIP positions that the
/// volumes do not show). After 2 s: the surface velocity (the particles
/// that started within H/40 of the surface, against the analytical u at
/// the same particles) within 5 %, and the shape `u(H/2)/u_surface`
/// (particles within H/40 of mid-depth; analytical 1 − 2^{−3/2} = 0.646 at
/// exactly H/2) within 5 %; the surface velocity changes by less than 1 %
/// over the last 0.25 s (steady). Measured: surface −0.00 %, shape
/// −0.29 %.
///
/// The figure depends on the transfer. Pure FLIP runs fast (surface
/// +6.4 % with 9 particles a square, +10 % with 4; presumably its velocity
/// noise turns the stress off the shear direction, so that a larger `τ`,
/// a larger `I`, carries the same `σ_xy`); 1 % PIC runs slow (−8.8 % with 4
/// a square), by its numerical viscosity ~ (1 − flip) h²/Δt. The test runs
/// 0.3 % PIC and 9 particles a square (0.3 % PIC with 4 a square: +2.7 %,
/// and +5.0 % on a mesh twice as fine).
#[test]
fn the_layer_reaches_the_bagnold_profile() {
    let theta = 25f64.to_radians();
    let law = law();
    let exact = |z: f64| bagnold(&law, theta, z);
    let mut chute = Chute::new(theta, |_| 0.0);
    chute.run_to(1.75);
    let a = H / (2 * NY) as f64;
    let (before, _) = band(&chute.labelled(), H - a, H, exact);
    chute.run_to(2.0);
    let pts = chute.labelled();
    let (surface, surface_exact) = band(&pts, H - a, H, exact);
    let (mid, mid_exact) = band(&pts, 0.5 * H - 0.5 * a, 0.5 * H + 0.5 * a, exact);
    let shape = mid / surface;
    let shape_exact = mid_exact / surface_exact;
    println!(
        "t = 2 s: surface u = {surface:.4} m/s (analytical {surface_exact:.4}, {:+.2} %; \
         {before:.4} at 1.75 s), u(H/2)/u_s = {shape:.4} (analytical {shape_exact:.4}, {:+.2} %), \
         {} steps",
        100.0 * (surface / surface_exact - 1.0),
        100.0 * (shape / shape_exact - 1.0),
        chute.sim.steps()
    );
    for k in 0..NY {
        let (u, e) = band(&pts, k as f64 * 2.0 * a, (k + 1) as f64 * 2.0 * a, exact);
        println!(
            "  z = {:.4}: u = {u:.4}, analytical {e:.4}",
            (k as f64 + 0.5) * 2.0 * a
        );
    }
    assert!((surface / surface_exact - 1.0).abs() < 0.05);
    assert!((shape / shape_exact - 1.0).abs() < 0.05);
    assert!((surface / before - 1.0).abs() < 0.01, "not steady");
}

/// θ = 15° (tan θ = 0.268 < μ_s = 0.382): the layer, started with the
/// 25° Bagnold profile (0.229 m/s at the surface), decelerates at least
/// at g (μ_s cos θ − sin θ) = 1.08 m/s² and stops: after 1 s no particle
/// moves faster than 1 % of the initial surface velocity. Measured: it is
/// below 0.2 % from t = 0.2 s on (what is left is a slow elastic sway).
#[test]
fn below_mu_s_the_layer_stops() {
    let law = law();
    let start = |z: f64| bagnold(&law, 25f64.to_radians(), z);
    let u0 = start(H);
    let mut chute = Chute::new(15f64.to_radians(), start);
    chute.run_to(1.0);
    let fastest = chute
        .points()
        .iter()
        .map(|(_, u)| u.abs())
        .fold(0.0, f64::max);
    println!("θ = 15°: fastest particle {fastest:.2e} m/s after 1 s (started at {u0:.3})");
    assert!(fastest < 0.01 * u0, "{fastest}");
}
