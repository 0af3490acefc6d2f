//! What the checks and the claims need to know about a sampler beyond its pdf, kept with its
//! catalog entry so that no check keys a rule on a sampler's name: whether it pushes uniforms
//! through an equal-area map, whether it rejects (from what, with what exact acceptance), how the
//! precision sweep treats it. Adding a sampler is its file plus one catalog entry that states
//! these facts; `tests/catalog_recipe.rs` checks that every layer picks a new entry up.

/// How the precision sweep (`hatbox precision`) treats a sampler.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepRole {
    /// Held to the sweep's bounds: a sampler believed correct in both float types.
    #[default]
    Gated,
    /// Correct in exact arithmetic but known to lose its digits in f32, so measured and
    /// shown, not gated. `f32_collapse_below`: the cone half-angle (radians) below which its
    /// f32 form is known to collapse onto the axis (CLAIMS.md: `cos theta_max` rounds to 1),
    /// which the sweep must reproduce to be trusted (for an entry in the cone table); for a
    /// naive lobe sampler, the lobe's median polar angle below which its f32 `cos theta`
    /// rounds to 1 for most samples (stated, not swept: the lobe is swept at its listing
    /// parameter only); 0 for a sampler that loses digits in f32 without collapsing onto the
    /// axis (`ggx-visible-heitz`, at the rim of its disk).
    Shown {
        /// The collapse angle, radians, as above.
        f32_collapse_below: f64,
    },
}

/// Where a rejection sampler draws its trial points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrialDomain {
    /// A point in [-1, 1]^3, kept inside the unit ball: the rejection method the note argues
    /// against (CLAIMS.md C5 compares the equal-area map with it).
    Cube,
    /// A point in [-1, 1]^2, kept inside the unit disk (Marsaglia 1972).
    Square,
}

/// A rejection sampler's trials.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Rejection {
    pub(crate) trials_in: TrialDomain,
    /// The exact probability that one trial is accepted: pi/6 for the cube, pi/4 for the
    /// square.
    pub acceptance: f64,
}

/// The facts of one sampler (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct SamplerFacts {
    /// Uniform (u, v) through an equal-area map, the note's method (CLAIMS.md C5 compares
    /// these against rejection). Must agree with `SamplerInfo::map` and that map's
    /// `is_equal_area` (tested).
    pub equal_area: bool,
    /// A rejection sampler: where its trial points come from and the exact probability that
    /// one is accepted. Its `Sampler::sample_trials` counts the trials.
    pub rejection: Option<Rejection>,
    /// Has no warp form, but its f32 form draws the f64 form's random numbers, rounded, so the
    /// precision sweep can compare the two from one generator state (rand_distr makes its f32
    /// standard normal by rounding the f64 one).
    pub paired_streams: bool,
    /// Whether the precision sweep gates it or only shows it.
    pub sweep: SweepRole,
    /// In the precision sweep's table of tiny cones (`theta_max` down to 1e-8).
    pub cone_table: bool,
}
