//! `mpm element LAW_FILE --path … --out DIR`: one material point of a law
//! along a laboratory path, through the same registry as `mpm run`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use mpm_constitutive::Path;
use mpm_io::element::{path_name, run_element, write_element};
use mpm_io::MaterialRegistry;

/// A laboratory path (compression positive).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PathKind {
    /// Drained axisymmetric triaxial compression, σ_r held at `--confining`.
    Triaxial,
    /// Drained plane-strain compression, ε_zz = 0, σ_xx held at `--confining`.
    PlaneStrain,
    /// Isotropic compression; `--strain` is the volumetric strain.
    Isotropic,
    /// Uniaxial-strain compression, lateral strains zero.
    Oedometric,
    /// Constant-volume simple shear; `--strain` is the shear strain γ.
    SimpleShear,
}

#[derive(Args)]
pub struct ElementArgs {
    /// A RON file with one material entry, e.g.
    /// `(name: "sand", density: 1500.0, law: DruckerPrager(young: 1.0e6, poisson: 0.3, friction_angle: 29.38))`.
    pub law_file: PathBuf,
    /// The loading path.
    #[arg(long, value_enum)]
    pub path: PathKind,
    /// Confining (initial isotropic) pressure in Pa, compression positive.
    #[arg(long, default_value_t = 100e3)]
    pub confining: f64,
    /// Strain to reach (axial; volumetric on `isotropic`, γ on
    /// `simple-shear`), compression positive. The default, 30 %, takes the
    /// seed sand (E = 1 MPa) well past failure at 100 kPa.
    #[arg(long, default_value_t = 0.3)]
    pub strain: f64,
    /// Strain rate in 1/s (matters for the rate-dependent laws only).
    #[arg(long, default_value_t = 0.01)]
    pub rate: f64,
    /// Number of equal increments.
    #[arg(long, default_value_t = 1000)]
    pub steps: usize,
    /// Output folder for `element.csv` and `element.png`.
    #[arg(long)]
    pub out: PathBuf,
}

impl ElementArgs {
    fn load_path(&self) -> Path {
        let (confining, strain, rate) = (self.confining, self.strain, self.rate);
        match self.path {
            PathKind::Triaxial => Path::Triaxial {
                confining,
                axial_strain: strain,
                rate,
            },
            PathKind::PlaneStrain => Path::PlaneStrain {
                confining,
                axial_strain: strain,
                rate,
            },
            PathKind::Isotropic => Path::Isotropic {
                confining,
                vol_strain: strain,
                rate,
            },
            PathKind::Oedometric => Path::Oedometric {
                confining,
                axial_strain: strain,
                rate,
            },
            PathKind::SimpleShear => Path::SimpleShear {
                confining,
                shear_strain: strain,
                rate,
            },
        }
    }
}

/// Run the element test and print the final state.
pub fn run(args: &ElementArgs, registry: &MaterialRegistry) -> Result<()> {
    let text = std::fs::read_to_string(&args.law_file)
        .with_context(|| format!("cannot read the law file {}", args.law_file.display()))?;
    let run = run_element(
        &text,
        &args.law_file,
        registry,
        args.load_path(),
        args.steps,
    )?;
    let written = write_element(&args.out, &run)?;
    let last = run.rows.last().context("the driver returned no rows")?;
    let plastic = run
        .rows
        .iter()
        .filter(|r| r.update != mpm_constitutive::Update::Elastic)
        .count();
    println!(
        "{} ({}) along {} at σ_c = {} Pa, {} steps ({} plastic or apex)",
        run.material,
        run.law,
        path_name(&run.spec.path),
        args.confining,
        run.spec.steps,
        plastic
    );
    println!(
        "  final  ε_a = {:.6}  ε_vol = {:.6}  σ_a = {:.2} Pa  σ_r = {:.2} Pa  p = {:.2} Pa  q = {:.2} Pa  q/p = {:.5}",
        last.strain_axial,
        last.strain_vol,
        last.sigma_axial,
        last.sigma_radial,
        last.p,
        last.q,
        last.q / last.p
    );
    for f in written {
        println!("  wrote  {}", f.display());
    }
    Ok(())
}
