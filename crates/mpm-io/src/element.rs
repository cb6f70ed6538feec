//! The single-element driver wired to the registry (`mpm element`): read a
//! law file holding one material entry, drive one material point of its law
//! along a laboratory path ([`mpm_constitutive::run_path`]) and write
//! `element.csv` and, with the `figures` feature, `element.png`.
//!
//! A law file is one [`MaterialSpec`] in RON, e.g.
//! `(name: "sand", density: 1500.0, law: DruckerPrager(young: 1.0e6,
//! poisson: 0.3, friction_angle: 29.38))`; its errors name the file, line and
//! column as a scenario's do. Everything written is compression positive
//! (the lab habit, as the driver's rows are).

use std::path::{Path, PathBuf};

use mpm_constitutive::{
    density_for_pressure, range_warnings, ElementRow, Path as LoadPath, PathSpec, RangeWarning,
};

use crate::error::{location_of, Location, ScenarioError};
use crate::law_lookup::resolve;
#[cfg(feature = "figures")]
use crate::output::{draw_two_panel, LineChart, LineStyle, Series2};
use crate::output::{OutputError, RunLayout, Series};
use crate::registry::MaterialRegistry;
use crate::scenario::MaterialSpec;

/// Columns of `element.csv`; the simple-shear path adds
/// [`SHEAR_COLUMNS`] after them.
pub const ELEMENT_COLUMNS: &[&str] = &[
    "strain_axial",
    "strain_vol",
    "sigma_axial",
    "sigma_radial",
    "p",
    "q",
];

/// Extra columns of `element.csv` on the simple-shear path (engineering
/// shear strain `γ` and shear stress `σ_xy`).
pub const SHEAR_COLUMNS: &[&str] = &["strain_shear", "sigma_shear"];

/// Why an element test could not run or be written.
#[derive(Debug, thiserror::Error)]
pub enum ElementError {
    /// The law file does not parse, names an unknown law, or its law
    /// refuses its parameters.
    #[error(transparent)]
    LawFile(#[from] ScenarioError),
    /// The path is not one the driver can follow.
    #[error("{0}")]
    Path(String),
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// One element test: which material, along which path, and the rows.
#[derive(Debug, Clone)]
pub struct ElementRun {
    /// The material's `name`.
    pub material: String,
    /// The law's registered name (`DruckerPrager`, …).
    pub law: String,
    /// The path, in increments, at the material's density.
    pub spec: PathSpec,
    /// The initial state, then one row per increment.
    pub rows: Vec<ElementRow>,
    /// Where the driven state left the law's range
    /// ([`mpm_constitutive::range_warnings`]), in sentences that say what
    /// to change.
    pub warnings: Vec<String>,
}

/// The laboratory paths (compression positive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathKind {
    Triaxial,
    PlaneStrain,
    Isotropic,
    Oedometric,
    Undrained,
    SimpleShear,
}

impl PathKind {
    pub const ALL: [PathKind; 6] = [
        PathKind::Triaxial,
        PathKind::PlaneStrain,
        PathKind::Isotropic,
        PathKind::Oedometric,
        PathKind::Undrained,
        PathKind::SimpleShear,
    ];

    /// The name the CLI spells it by (`triaxial`, `plane-strain`, …).
    pub fn name(self) -> &'static str {
        path_name(&self.path(0.0, 0.0, 0.0))
    }

    /// What the path does, in a line.
    pub fn about(self) -> &'static str {
        match self {
            PathKind::Triaxial => {
                "drained axisymmetric triaxial compression, σ_r held at --confining"
            }
            PathKind::PlaneStrain => {
                "drained plane-strain compression, ε_zz = 0, σ_xx held at --confining"
            }
            PathKind::Isotropic => "isotropic compression; --strain is the volumetric strain",
            PathKind::Oedometric => "uniaxial-strain compression, lateral strains zero",
            PathKind::Undrained => "undrained (isochoric) triaxial compression, ε_r = −ε_a/2",
            PathKind::SimpleShear => "constant-volume simple shear; --strain is the shear strain γ",
        }
    }

    /// The path to `strain` (axial; volumetric on `Isotropic`, γ on
    /// `SimpleShear`) from the confining pressure, at `rate` (1/s).
    pub fn path(self, confining: f64, strain: f64, rate: f64) -> LoadPath {
        use LoadPath as P;
        match self {
            PathKind::Triaxial => P::Triaxial {
                confining,
                axial_strain: strain,
                rate,
            },
            PathKind::PlaneStrain => P::PlaneStrain {
                confining,
                axial_strain: strain,
                rate,
            },
            PathKind::Isotropic => P::Isotropic {
                confining,
                vol_strain: strain,
                rate,
            },
            PathKind::Oedometric => P::Oedometric {
                confining,
                axial_strain: strain,
                rate,
            },
            PathKind::Undrained => P::Undrained {
                confining,
                axial_strain: strain,
                rate,
            },
            PathKind::SimpleShear => P::SimpleShear {
                confining,
                shear_strain: strain,
                rate,
            },
        }
    }
}

/// Where an element test starts and how far it goes when the call does
/// not say, with why.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementDefaults {
    pub confining: f64,
    pub confining_why: String,
    pub strain: f64,
    pub strain_why: &'static str,
}

/// The confining pressure without a law's own: the seed's triaxial tests
/// (docs/scenarios.md, Drucker–Prager single point).
pub const DEFAULT_CONFINING: f64 = 100e3;

/// The strain to drive a law along `kind` to by default, and why: on the
/// compression paths the law's own where it states one (`compression`,
/// [`mpm_constitutive::Material::compression_strain`]).
fn default_strain(compression: Option<(f64, &'static str)>, kind: PathKind) -> (f64, &'static str) {
    match kind {
        PathKind::Triaxial | PathKind::PlaneStrain | PathKind::Undrained => (
            0.3,
            "well past failure (the seed's Drucker–Prager sand fails near 15 % at 100 kPa)",
        ),
        PathKind::SimpleShear => (0.3, "γ well past failure"),
        PathKind::Isotropic | PathKind::Oedometric => compression.unwrap_or((
            0.05,
            "a sand compacts by a few per cent; the filling law goes from 600 Pa to about \
             62 kPa (isotropic), a silo's pressures",
        )),
    }
}

/// The defaults of an element test of the law in `text` (a law file,
/// named `file` in errors) along `kind`: the law's own pressure at the
/// file's density if it has one ([`mpm_constitutive::Material::reference_pressure`]),
/// else [`DEFAULT_CONFINING`]; the strain by path and law.
pub fn element_defaults(
    text: &str,
    file: &Path,
    registry: &MaterialRegistry,
    kind: PathKind,
) -> Result<ElementDefaults, ElementError> {
    let entry = read_entry(text, file)?;
    let (law, (reference, compression)) =
        resolve(registry, text, file, law_text(&entry), |name, params| {
            let density = entry.density;
            let reference = match registry.reference_pressure(name, params, density)? {
                Ok(p) => p,
                Err(e) => return Some(Err(e)),
            };
            let compression = registry.compression_strain(name, params, density)?;
            Some(compression.map(|c| (name.to_string(), (reference, c))))
        })?;
    let (confining, confining_why) = match reference {
        Some(p) => (
            p,
            format!(
                "the {law} law's pressure at the law file's density, {} kg/m³",
                entry.density
            ),
        ),
        None => (
            DEFAULT_CONFINING,
            "the seed's triaxial tests (docs/scenarios.md)".into(),
        ),
    };
    let (strain, strain_why) = default_strain(compression, kind);
    Ok(ElementDefaults {
        confining,
        confining_why,
        strain,
        strain_why,
    })
}

/// The path's name as the CLI spells it (`triaxial`, `plane-strain`, …).
pub fn path_name(path: &LoadPath) -> &'static str {
    match path {
        LoadPath::Triaxial { .. } => "triaxial",
        LoadPath::PlaneStrain { .. } => "plane-strain",
        LoadPath::Isotropic { .. } => "isotropic",
        LoadPath::Oedometric { .. } => "oedometric",
        LoadPath::Undrained { .. } => "undrained-triaxial",
        LoadPath::SimpleShear { .. } => "simple-shear",
    }
}

/// Refuse a path the driver cannot follow meaningfully, saying what to
/// change.
fn check_path(path: &LoadPath, steps: usize) -> Result<(), ElementError> {
    let (confining, strain, rate) = path.parts();
    let bad = |m: String| Err(ElementError::Path(m));
    if steps == 0 {
        return bad("the path needs at least one step (`--steps` ≥ 1)".into());
    }
    if !(confining.is_finite() && confining >= 0.0) {
        return bad(format!(
            "the confining pressure must be non-negative and finite (got {confining} Pa, compression positive), e.g. 100e3"
        ));
    }
    if !(strain.is_finite() && strain != 0.0) {
        return bad(format!(
            "the strain to reach must be finite and non-zero (got {strain}; compression positive), e.g. 0.1"
        ));
    }
    if !(rate.is_finite() && rate > 0.0) {
        return bad(format!(
            "the strain rate must be positive and finite (got {rate} 1/s), e.g. 0.01"
        ));
    }
    Ok(())
}

/// Run the element test of the material entry in `text` (the law file,
/// named `file` in errors) along `path` in `steps` increments, building its
/// law with `registry`.
pub fn run_element(
    text: &str,
    file: &Path,
    registry: &MaterialRegistry,
    path: LoadPath,
    steps: usize,
) -> Result<ElementRun, ElementError> {
    check_path(&path, steps)?;
    let entry = read_entry(text, file)?;
    let raw = law_text(&entry);
    let spec = PathSpec {
        path,
        steps,
        density: entry.density,
    };
    let (law, rows, warnings) = resolve(registry, text, file, raw, |name, params| {
        let rows = match registry.element(name, params, &spec)? {
            Ok(rows) => rows,
            Err(e) => return Some(Err(e)),
        };
        let reference = |rho: f64| {
            registry
                .reference_pressure(name, params, rho)
                .and_then(Result::ok)
                .flatten()
        };
        let warnings = range_warnings(&rows)
            .into_iter()
            .map(|w| explain(&w, &reference, entry.density))
            .collect();
        Some(Ok((name.to_string(), rows, warnings)))
    })?;
    Ok(ElementRun {
        material: entry.name,
        law,
        spec,
        rows,
        warnings,
    })
}

/// `w` in a sentence, with what to change: for a start the law does not
/// hold, the pressure it holds at `density` and the density that holds
/// the confining one (`reference` gives the law's pressure at a density).
fn explain(w: &RangeWarning, reference: &dyn Fn(f64) -> Option<f64>, density: f64) -> String {
    match *w {
        RangeWarning::StartNotHeld { confining, .. } => {
            match reference(density) {
                Some(p) => {
                    let other = density_for_pressure(reference, confining, density)
                    .map(|rho| format!(", or set the law file's density to {rho:.1} kg/m³ for {confining} Pa"))
                    .unwrap_or_default();
                    format!(
                    "{w}; its pressure follows from the density: {p:.1} Pa at {density} kg/m³. \
                     Start at --confining {p:.1} (the default){other}"
                )
                }
                None => format!("{w}: start at a pressure the law holds"),
            }
        }
        _ => w.to_string(),
    }
}

/// The one material entry of law file `text` (named `file` in errors),
/// its density checked.
/// The RON text of a law file's law (a file's laws are RON).
fn law_text<'a>(entry: &MaterialSpec<'a>) -> &'a str {
    entry.law.ron().unwrap_or_default()
}

fn read_entry<'a>(text: &'a str, file: &Path) -> Result<MaterialSpec<'a>, ElementError> {
    let entry: MaterialSpec = ron::Options::default().from_str(text).map_err(|e| {
        ScenarioError::new(
            file,
            Some(Location {
                line: e.span.start.line,
                col: e.span.start.col,
            }),
            format!("{}", e.code),
        )
        .of_kind(crate::ErrorKind::Syntax)
    })?;
    let raw = law_text(&entry);
    if !(entry.density.is_finite() && entry.density > 0.0) {
        let offset = (raw.as_ptr() as usize).saturating_sub(text.as_ptr() as usize);
        return Err(ScenarioError::new(
            file,
            Some(location_of(text, offset)),
            format!(
                "material `{}`: density must be positive (got {} kg/m³); give the bulk density, e.g. 1500.0",
                entry.name, entry.density
            ),
        )
        .of_kind(crate::ErrorKind::Invalid(crate::Part::Materials))
        .into());
    }
    Ok(entry)
}

/// The rows as the `element.csv` table.
pub fn element_series(run: &ElementRun) -> Series {
    let shear = matches!(run.spec.path, LoadPath::SimpleShear { .. });
    let mut columns = ELEMENT_COLUMNS.to_vec();
    if shear {
        columns.extend_from_slice(SHEAR_COLUMNS);
    }
    let mut s = Series::new(&columns);
    for r in &run.rows {
        let base = [
            r.strain_axial,
            r.strain_vol,
            r.sigma_axial,
            r.sigma_radial,
            r.p,
            r.q,
        ];
        if shear {
            let mut row = base.to_vec();
            row.extend([r.strain_shear, r.sigma_shear]);
            s.push_row(&row);
        } else {
            s.push_row(&base);
        }
    }
    s
}

/// Write `element.csv` and, with the `figures` feature, `element.png`
/// into `out` (created if needed), each atomically. Returns the files
/// written.
pub fn write_element(out: &Path, run: &ElementRun) -> Result<Vec<PathBuf>, ElementError> {
    std::fs::create_dir_all(out).map_err(|source| OutputError::Write {
        path: out.to_path_buf(),
        source,
    })?;
    let layout = RunLayout::new(out);
    let csv = layout.element_csv();
    element_series(run).write(&csv)?;
    #[cfg(feature = "figures")]
    {
        let png = layout.element_png();
        draw_element(&png, run)?;
        Ok(vec![csv, png])
    }
    #[cfg(not(feature = "figures"))]
    Ok(vec![csv])
}

/// Draw `element.png` at `path`: `q/p` (top) and `ε_vol` (bottom) against
/// the axial strain, or against the shear strain `γ` on the simple-shear
/// path (where the axial strain stays zero); strains in per cent.
#[cfg(feature = "figures")]
pub fn draw_element(path: &Path, run: &ElementRun) -> Result<(), OutputError> {
    let shear = matches!(run.spec.path, LoadPath::SimpleShear { .. });
    let (x_label, x_of): (&str, fn(&ElementRow) -> f64) = if shear {
        ("shear strain γ (%)", |r| 100.0 * r.strain_shear)
    } else {
        ("axial strain ε_a (%)", |r| 100.0 * r.strain_axial)
    };
    let curve = |y_of: fn(&ElementRow) -> f64| -> Vec<(f64, f64)> {
        run.rows.iter().map(|r| (x_of(r), y_of(r))).collect()
    };
    let title = format!(
        "{} ({}): {} path, confining {} kPa",
        run.material,
        run.law,
        path_name(&run.spec.path),
        run.spec.path.parts().0 / 1e3
    );
    let top = LineChart {
        title,
        x_label: x_label.into(),
        y_label: "stress ratio q/p".into(),
        // q/p is undefined at p = 0 (the stress-free apex): those samples
        // are NaN and the plot leaves a gap there.
        series: vec![Series2::new(
            "",
            curve(|r| if r.p > 0.0 { r.q / r.p } else { f64::NAN }),
            LineStyle::Solid,
            0,
        )],
    };
    let bottom = LineChart {
        title: String::new(),
        x_label: x_label.into(),
        y_label: "volumetric strain ε_vol (%, compaction +)".into(),
        series: vec![Series2::new(
            "",
            curve(|r| 100.0 * r.strain_vol),
            LineStyle::Solid,
            1,
        )],
    };
    draw_two_panel(path, &top, &bottom, (900, 900))
}

#[cfg(test)]
mod tests {
    use super::*;
    use mpm_constitutive::{
        KolymbasParams, LinearElastic, LinearElasticParams, Material, Sym3, Update,
    };

    /// A downstream law that states its own compression strain: linear
    /// elasticity under another name.
    struct Stiffening(LinearElastic);

    impl Material for Stiffening {
        type State = ();
        fn name(&self) -> &'static str {
            "stiffening"
        }
        fn init(&self, _stress: &Sym3, _density: f64) {}
        fn update(&self, s: &mut (), stress: &mut Sym3, de: &Sym3, dt: f64) -> Update {
            self.0.update(s, stress, de, dt)
        }
        fn wave_speed(&self, s: &(), stress: &Sym3, density: f64) -> f64 {
            self.0.wave_speed(s, stress, density)
        }
        fn stored_energy_density(&self, s: &(), stress: &Sym3) -> f64 {
            self.0.stored_energy_density(s, stress)
        }
        fn compression_strain(&self) -> Option<(f64, &'static str)> {
            Some((0.01, "its own words"))
        }
    }

    fn defaults(registry: &MaterialRegistry, law: &str, kind: PathKind) -> (f64, &'static str) {
        let text = format!("(name: \"sand\", density: 1500.0, law: {law})");
        let d = element_defaults(&text, Path::new("law.ron"), registry, kind).unwrap();
        (d.strain, d.strain_why)
    }

    /// The default compression strain is the law's to state, whatever
    /// name it is registered under: Kolymbas's 2 % under its own name and
    /// another, a downstream law's own, and the driver's 5 % for a law
    /// that states none; the shear paths keep 0.3 for every law.
    #[test]
    fn the_compression_strain_is_the_laws_own_not_its_names() {
        let mut registry = MaterialRegistry::with_builtin();
        registry.register("Hypo", |p: KolymbasParams| p.build());
        registry.register("Stiffening", |p: LinearElasticParams| {
            p.build().map(Stiffening)
        });
        let kolymbas = "(c1: -208.2, c2: 7.450, c3: 233.1, c4: -671.8)";
        let words = "the hypoplastic stiffness grows with the pressure: 2 % takes 100 kPa to \
                     about 0.4 MPa, 5 % to 2.9 MPa";
        for name in ["Kolymbas", "Hypo"] {
            for kind in [PathKind::Isotropic, PathKind::Oedometric] {
                let law = format!("{name}{kolymbas}");
                assert_eq!(defaults(&registry, &law, kind), (0.02, words), "{name}");
            }
            let law = format!("{name}{kolymbas}");
            assert_eq!(defaults(&registry, &law, PathKind::Triaxial).0, 0.3);
        }
        let elastic = "(young: 1.0e6, poisson: 0.3)";
        let own = defaults(
            &registry,
            &format!("Stiffening{elastic}"),
            PathKind::Isotropic,
        );
        assert_eq!(own, (0.01, "its own words"));
        let plain = defaults(
            &registry,
            &format!("LinearElastic{elastic}"),
            PathKind::Oedometric,
        );
        assert_eq!(plain.0, 0.05);
        assert!(
            plain.1.starts_with("a sand compacts by a few per cent"),
            "{}",
            plain.1
        );
        let shear = defaults(
            &registry,
            &format!("Stiffening{elastic}"),
            PathKind::SimpleShear,
        );
        assert_eq!(shear, (0.3, "γ well past failure"));
    }
}
