//! The README documents the scenario keys a new user meets in the shipped
//! scenarios and the code's defaults (issue 10): each appears with what it
//! means.

const README: &str = include_str!("../../../README.md");

#[test]
fn the_readme_documents_the_keys_new_users_meet() {
    for (key, meaning) in [
        ("gravity_ramp", "gravity grows linearly from zero"),
        ("particles: false", "writes no particles_NNNN.vtu"),
        ("`c_t`", "tangential penalty stiffness per wall node"),
        ("`slip_velocity`", "which tangential velocity drives"),
        ("`k0`", "lateral pressure ratio"),
        ("`friction_angle`", "Jaky's `K = 1 − sin φ`"),
        ("`wall_friction_angle`", "`μ = tan φ_w`"),
        ("`hydraulic_radius`", "the half-width in plane strain"),
        ("`centre`", "the bin's centre line"),
        ("`min_angle`", "values above 30 are clamped to 30"),
        ("runs/<file stem>/", "runs/plane-discharge-dp/"),
        ("--max-cells", "`--max-cells` triangles (default 2e6"),
    ] {
        assert!(README.contains(key), "README lacks {key}");
        assert!(
            README.contains(meaning),
            "README lacks what {key} means: {meaning}"
        );
    }
    assert!(!README.contains("runs/<scenario name>/"));
}
