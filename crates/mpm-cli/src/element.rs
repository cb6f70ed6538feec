//! `mpm element LAW_FILE --path … --out DIR`: one material point of a law
//! along a laboratory path, through the same registry as `mpm run`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::builder::PossibleValue;
use clap::{Args, ValueEnum};
use mpm_io::element::{element_defaults, path_name, run_element, write_element, PathKind};
use mpm_io::MaterialRegistry;

/// A laboratory path as a `--path` value: the names and what each does
/// are [`PathKind`]'s.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathArg(pub PathKind);

impl ValueEnum for PathArg {
    fn value_variants<'a>() -> &'a [Self] {
        const ALL: [PathArg; 6] = [
            PathArg(PathKind::ALL[0]),
            PathArg(PathKind::ALL[1]),
            PathArg(PathKind::ALL[2]),
            PathArg(PathKind::ALL[3]),
            PathArg(PathKind::ALL[4]),
            PathArg(PathKind::ALL[5]),
        ];
        &ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(PossibleValue::new(self.0.name()).help(self.0.about()))
    }
}

#[derive(Args)]
pub struct ElementArgs {
    /// A RON file with one material entry, e.g.
    /// `(name: "sand", density: 1500.0, law: DruckerPrager(young: 1.0e6, poisson: 0.3, friction_angle: 29.38))`.
    pub law_file: PathBuf,
    /// The loading path (compression positive).
    #[arg(long, value_enum)]
    pub path: PathArg,
    /// Confining (initial isotropic) pressure in Pa, compression positive.
    /// Default: the law's own pressure at the law file's density where its
    /// pressure follows from the density (the filling law: 600 Pa at
    /// 1500 kg/m³), else 100 kPa.
    #[arg(long, allow_negative_numbers = true)]
    pub confining: Option<f64>,
    /// Strain to reach (axial; volumetric on `isotropic`, γ on
    /// `simple-shear`), compression positive. Default by path and law: 0.3
    /// on triaxial, plane-strain, undrained-triaxial and simple-shear (well
    /// past failure);
    /// 0.05 on isotropic and oedometric (0.02 for Kolymbas, whose stiffness
    /// grows with the pressure). A state past 10 MPa is warned about.
    #[arg(long, allow_negative_numbers = true)]
    pub strain: Option<f64>,
    /// Strain rate in 1/s (matters for the rate-dependent laws only).
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true,
          value_parser = crate::values::positive)]
    pub rate: f64,
    /// Number of equal increments.
    #[arg(long, default_value_t = 1000, allow_negative_numbers = true,
          value_parser = crate::values::at_least_one_usize)]
    pub steps: usize,
    /// Output folder for `element.csv` and `element.png`.
    #[arg(long)]
    pub out: PathBuf,
}

/// Run the element test and print the final state.
pub fn run(args: &ElementArgs, registry: &MaterialRegistry) -> Result<()> {
    let text = mpm_io::read_text(&args.law_file).map_err(|e| anyhow::anyhow!("{e}"))?;
    let kind = args.path.0;
    let (confining, strain) = match (args.confining, args.strain) {
        (Some(c), Some(e)) => (c, e),
        (c, e) => {
            let d = element_defaults(&text, &args.law_file, registry, kind)?;
            if c.is_none() {
                println!("  confining {} Pa: {}", d.confining, d.confining_why);
            }
            if e.is_none() {
                println!("  strain    {}: {}", d.strain, d.strain_why);
            }
            (c.unwrap_or(d.confining), e.unwrap_or(d.strain))
        }
    };
    let run = run_element(
        &text,
        &args.law_file,
        registry,
        kind.path(confining, strain, args.rate),
        args.steps,
    )?;
    for w in &run.warnings {
        eprintln!("warning: {w}");
    }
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
        confining,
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
    if let mpm_constitutive::Path::SimpleShear { .. } = run.spec.path {
        // The mobilised friction τ/p (μ(I) of the rate for the μ(I) law).
        println!(
            "  final  γ = {:.6}  σ_xy = {:.2} Pa  σ_xy/p = {:.6}",
            last.strain_shear,
            last.sigma_shear,
            last.sigma_shear / last.p
        );
    }
    for f in written {
        println!("  wrote  {}", f.display());
    }
    Ok(())
}
