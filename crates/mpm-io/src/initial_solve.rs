//! What the quasi-static solve of the initial state did, as the build
//! reports it and `summary.json` keeps it (`mpm_core::QuasiStaticReport`
//! without the wall forces).

/// What the quasi-static solve of the initial state did.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct InitialSolve {
    /// The saved state solved instead of the bodies' fills (`mpm init
    /// --from`), if any.
    #[serde(default)]
    pub from: Option<SavedStateUse>,
    pub unknowns: usize,
    pub nonzeros: usize,
    pub seconds: f64,
    pub increments: Vec<InitialIncrement>,
}

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct InitialIncrement {
    /// The share of gravity reached.
    pub load: f64,
    pub iterations: u32,
    /// The relative residual it converged to.
    pub residual: f64,
    /// Particles on their yield surface (or at the apex) when converged.
    pub plastic: u64,
    pub slipping: usize,
    pub open: usize,
    pub halvings: u32,
}

impl From<&mpm_core::QuasiStaticReport> for InitialSolve {
    fn from(r: &mpm_core::QuasiStaticReport) -> Self {
        InitialSolve {
            from: None,
            unknowns: r.unknowns,
            nonzeros: r.nonzeros,
            seconds: r.seconds,
            increments: r
                .increments
                .iter()
                .map(|i| InitialIncrement {
                    load: i.load,
                    iterations: i.iterations,
                    residual: i.residuals.last().copied().unwrap_or(0.0),
                    plastic: i.counts.plastic + i.counts.apex,
                    slipping: i.slipping,
                    open: i.open,
                    halvings: i.halvings,
                })
                .collect(),
        }
    }
}

impl InitialSolve {
    /// `5 increments, 100+68+62+51+53 iterations, 0.09 s`.
    pub fn describe(&self) -> String {
        let its: Vec<String> = self
            .increments
            .iter()
            .map(|i| i.iterations.to_string())
            .collect();
        let halved: u32 = self.increments.iter().map(|i| i.halvings).sum();
        let from = self.from.as_ref().map_or_else(String::new, |f| {
            format!(
                " of the saved state {} ({} particles, {} below the mouth left out)",
                f.file, f.particles, f.below_mouth
            )
        });
        format!(
            "quasi-static FEM{from}: {} unknowns, {} increments ({} halvings), {} iterations, {:.2} s",
            self.unknowns,
            self.increments.len(),
            halved,
            its.join("+"),
            self.seconds
        )
    }
}

/// Which saved state was solved, and what of it was left out.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SavedStateUse {
    pub file: String,
    /// The particles solved.
    pub particles: usize,
    /// Particles below the silo's outlet mouth (in the outlet, falling
    /// from it): left out, as the solve closes the mouth.
    pub below_mouth: usize,
}
