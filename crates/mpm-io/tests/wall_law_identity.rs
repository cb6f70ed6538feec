//! A wall law says for itself whether it sticks or has a Coulomb friction
//! coefficient ([`mpm_contact::WallLawParams::friction`]): the design view
//! refuses a silo whose wall sticks, whatever the law is called, and takes
//! a Coulomb law under any name (issue 35 item 3: law identity by type, not
//! by its name string).

use crate::common::{silo_with, SILO};

use std::convert::Infallible;
use std::path::Path;

use mpm_contact::params::{PenaltyCoulombParams, RoughParams};
use mpm_contact::{Rough, WallContext, WallFriction, WallLawParams};
use mpm_io::Registries;

/// A downstream law that glues the material to the wall: it answers
/// `Sticks` itself (the default would read its angle as Coulomb's).
#[derive(Clone, Copy, Debug, serde::Deserialize)]
struct GluedParams;

impl WallLawParams for GluedParams {
    type Law = Rough;
    type Error = Infallible;
    fn build(&self, _: &WallContext) -> Result<Rough, Infallible> {
        Ok(Rough)
    }
    fn wall_friction_angle(&self) -> Result<f64, Infallible> {
        Ok(80.0)
    }
    fn friction(&self) -> Result<WallFriction, Infallible> {
        Ok(WallFriction::Sticks {
            janssen_angle: 80.0,
        })
    }
}

/// The design view's refusal of [`SILO`] (with a friction angle for
/// `φ_i`) whose wall is `wall`, with laws `registries`.
fn refusal(wall: &str, registries: &Registries) -> Option<String> {
    let text = silo_with("design: (friction_angle: 30.0)").replace(
        "wall: PenaltyCoulomb(friction_angle: 20.0)",
        &format!("wall: {wall}"),
    );
    assert_ne!(text, silo_with("design: (friction_angle: 30.0)"), "{SILO}");
    let built = mpm_io::load_str(&text, Path::new("test.ron"), registries)
        .unwrap_or_else(|e| panic!("{wall}: {e}"));
    built.design.expect("a silo has a design view").refused
}

#[test]
fn a_sticking_wall_is_told_by_its_law_not_its_name() {
    let mut r = Registries::with_builtin();
    r.wall_laws.register::<GluedParams>("Glued");
    r.wall_laws.register::<RoughParams>("NoSlip");
    // The shipped Rough, and the same law under another name.
    for name in ["Rough", "NoSlip", "Glued"] {
        let why = refusal(name, &r).unwrap_or_else(|| panic!("{name}: not refused"));
        assert!(
            why.starts_with(&format!("silo.wall is {name} (no slip at all)")),
            "{name}: {why}"
        );
    }
    // A Coulomb law registered as `Rough` is not refused for its name.
    r.wall_laws.register::<PenaltyCoulombParams>("Rough");
    assert_eq!(refusal("Rough(friction_angle: 20.0)", &r), None);
}
