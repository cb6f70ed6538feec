//! The parameter structs deserialize from the field names the RON scenarios
//! use, refuse unknown fields, and refuse unphysical values with a message
//! that names what to change. Uses serde's in-memory map deserializer so the
//! crate needs no format dependency.

use mpm_constitutive::*;
use serde::de::value::{Error, MapDeserializer};
use serde::Deserialize;

fn from_map<'de, T: Deserialize<'de>>(fields: &[(&'static str, f64)]) -> Result<T, Error> {
    T::deserialize(MapDeserializer::<_, Error>::new(fields.iter().copied()))
}

#[test]
fn drucker_prager_params_read_the_scenario_field_names() {
    // docs/scenarios.md common data: E = 1e6 Pa, ν = 0.3, φ = 29.38°.
    let p: DruckerPragerParams =
        from_map(&[("young", 1e6), ("poisson", 0.3), ("friction_angle", 29.38)]).unwrap();
    let law = p.build().unwrap();
    assert!((law.m - 1.00816).abs() < 5e-6);
    let err = from_map::<DruckerPragerParams>(&[
        ("young", 1e6),
        ("poisson", 0.3),
        ("friction_angle", 29.38),
        ("cohesion", 1.0),
    ])
    .unwrap_err()
    .to_string();
    assert!(err.contains("cohesion"), "{err}");
}

#[test]
fn every_params_struct_reads_its_fields() {
    let le: LinearElasticParams = from_map(&[("young", 1e6), ("poisson", 0.3)]).unwrap();
    assert!(le.build().is_ok());
    let pz: PerzynaParams = from_map(&[
        ("young", 1e6),
        ("poisson", 0.3),
        ("friction_angle", 29.38),
        ("fluidity", 50.0),
        ("exponent", 1.0),
    ])
    .unwrap();
    assert_eq!(pz.build().unwrap().fluidity, 50.0);
    // Optional Kolymbas fields take their defaults (1 Pa floor, 1000 sub-steps).
    let k: KolymbasParams =
        from_map(&[("c1", -208.2), ("c2", 7.450), ("c3", 233.1), ("c4", -671.8)]).unwrap();
    let k = k.build().unwrap();
    assert_eq!((k.floor_pressure, k.max_substeps), (1.0, 1000));
    let f: FillingParams = from_map(&[
        ("kappa", 0.02),
        ("poisson", 0.3),
        ("e0", 0.9),
        ("p0", 600.0),
        ("friction_angle", 30.0),
        ("bulk_viscosity", 1e4),
        ("fluidity", 1e4),
        ("exponent", 1.0),
        ("solid_density", 2850.0),
    ])
    .unwrap();
    assert_eq!(f.build().unwrap(), FillingParams::seed().build().unwrap());
}

#[test]
fn unphysical_values_are_refused_with_a_sentence_saying_what_to_change() {
    let cases: Vec<(ParamError, &str)> = vec![
        (
            DruckerPragerParams {
                young: 1e6,
                poisson: 0.3,
                friction_angle: 0.0,
            }
            .build()
            .unwrap_err(),
            "degrees",
        ),
        (
            DruckerPragerParams {
                young: -1.0,
                poisson: 0.3,
                friction_angle: 30.0,
            }
            .build()
            .unwrap_err(),
            "E > 0",
        ),
        (
            PerzynaParams {
                young: 1e6,
                poisson: 0.3,
                friction_angle: 30.0,
                fluidity: -1.0,
                exponent: 1.0,
            }
            .build()
            .unwrap_err(),
            "fluidity",
        ),
        (
            FillingParams {
                kappa: -0.1,
                ..FillingParams::seed()
            }
            .build()
            .unwrap_err(),
            "kappa",
        ),
        (
            KolymbasParams {
                c1: 208.2,
                c2: -7.45,
                ..KolymbasParams::seed()
            }
            .build()
            .unwrap_err(),
            "sign",
        ),
        (
            KolymbasParams {
                c3: f64::NAN,
                ..KolymbasParams::seed()
            }
            .build()
            .unwrap_err(),
            "c3",
        ),
    ];
    for (err, needle) in cases {
        let msg = err.to_string();
        assert!(msg.contains(needle), "{msg:?} should mention {needle:?}");
    }
}
