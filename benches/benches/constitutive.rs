//! One stress update per law, in an elastic and in a yielding state
//! (ns per update). Strain increments are MPM-sized (1e-5), stresses at silo
//! scale (100 kPa), E = 1e6 Pa, ν = 0.3, φ = 29.38° (docs/scenarios.md).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use mpm_constitutive::*;

const DT: f64 = 1.25e-4;

fn bench_law<M: Material>(
    c: &mut Criterion,
    law: &M,
    label: &str,
    state: M::State,
    stress: Sym3,
    de: Sym3,
) {
    c.bench_function(&format!("{}/{label}", law.name()), |b| {
        b.iter(|| {
            let mut st = state.clone();
            let mut s = stress;
            let u = law.update(&mut st, &mut s, black_box(&de), black_box(DT));
            black_box((s, u))
        })
    });
}

fn constitutive(c: &mut Criterion) {
    let iso = Sym3::isotropic(-1e5);
    let compress = Sym3::isotropic(-1e-5);
    let shear = Sym3::new(1e-5, -1e-5, 0.0, 1e-5);
    let dp = DruckerPragerParams {
        young: 1e6,
        poisson: 0.3,
        friction_angle: 29.38,
    }
    .build()
    .unwrap();
    // On the cone: a triaxial-compression state with q = m p.
    let m = dp.m;
    let p = 1e5;
    let on_cone = Sym3::new(
        -(p - m * p / 3.0),
        -(p + 2.0 * m * p / 3.0),
        -(p - m * p / 3.0),
        0.0,
    );

    bench_law(
        c,
        &LinearElastic::new(1e6, 0.3).unwrap(),
        "elastic",
        (),
        iso,
        shear,
    );
    bench_law(c, &dp, "elastic", (), iso, compress);
    bench_law(c, &dp, "yielding", (), on_cone, shear);
    for (n, name) in [(1.0, "n1"), (2.5, "n2.5")] {
        let pz = PerzynaParams {
            young: 1e6,
            poisson: 0.3,
            friction_angle: 29.38,
            fluidity: 50.0,
            exponent: n,
        }
        .build()
        .unwrap();
        bench_law(c, &pz, &format!("{name}/elastic"), (), iso, compress);
        bench_law(c, &pz, &format!("{name}/yielding"), (), on_cone, shear);
    }
    // Kolymbas has no elastic range: "elastic" = isotropic compression
    // (one sub-step), "yielding" = shearing at the steady triaxial ratio.
    let k = KolymbasParams::seed().build().unwrap();
    let steady = Sym3::new(-1e5, -2.92647e5, -1e5, 0.0);
    bench_law(c, &k, "elastic", (), iso, compress);
    bench_law(c, &k, "yielding", (), steady, shear);
    // Filling model at ε_vol = −0.01 (p = 1544 Pa): inside and on the cone.
    let f = FillingParams::seed().build().unwrap();
    let st = FillingState { eps_vol: -0.01 };
    let pf = f.elastic_pressure(-0.01);
    let fm = f.m;
    let f_cone = Sym3::new(
        -(pf - fm * pf / 3.0),
        -(pf + 2.0 * fm * pf / 3.0),
        -(pf - fm * pf / 3.0),
        0.0,
    );
    bench_law(c, &f, "elastic", st, Sym3::isotropic(-pf), compress);
    bench_law(c, &f, "yielding", st, f_cone, shear);
}

criterion_group!(benches, constitutive);
criterion_main!(benches);
