//! Statistics for pdstudy's summary and comparison tables (SPEC §4, §5).
//!
//! Pure functions on slices of `f64` returning plain structs with `Option<f64>` wherever a
//! value is undefined: nothing here returns NaN or ±∞, and nothing panics. Callers drop
//! nulls first ([`clean_options`], [`complete_pairs`]); non-finite values that slip
//! through are ignored. Distributions come from `statrs`.
//!
//! Beyond the summary tables (SPEC §5 revision 2): one-sample comparisons against an exact
//! value ([`one_sample_t`], [`wilcoxon_signed_rank`]), Stein's two-stage seed count
//! ([`stein_plan`]), regressions on design parameters ([`ols()`], [`logistic()`] with
//! thresholds), space-filling designs ([`sobol_points`], [`latin_hypercube`]) and
//! variance-based sensitivity indices of a Saltelli sample ([`sobol_indices()`]). The fits
//! return `Result` with a typed [`FitError`] / [`DesignError`] where no answer exists.
//!
//! Sign convention for two-group comparisons: differences and effect sizes are
//! **b − a** (second argument minus first). Mann–Whitney reports U of sample a.

pub mod bounded;
pub mod describe;
pub mod design_matrix;
pub mod dist;
pub mod effect;
pub mod logistic;
pub mod mc_error;
pub mod moving_mean;
pub mod multiple;
pub mod ols;
pub mod proportion;
pub mod rank;
pub mod sampling;
mod separation;
pub mod signed_rank;
pub mod sobol_indices;
pub mod stein;
pub mod ttest;

pub use bounded::bounded_mean_ci;
pub use describe::{
    Cleaned, DEFAULT_LEVEL, Describe, clean, clean_options, complete_pairs, describe, describe_at,
};
pub use design_matrix::FitError;
pub use dist::{
    normal_quantile, normal_sf, normal_two_sided_p, t_critical, t_quantile, t_two_sided_p,
    valid_level, z_critical,
};
pub use effect::{HedgesG, hedges_g, hedges_j};
pub use logistic::{DEFAULT_THRESHOLD_P, Logistic, LogitFit, Separation, Threshold, logistic};
pub use mc_error::{McError, McPoint, half_width_series, mc_error, seeds_for_half_width};
pub use moving_mean::{dominant_period, moving_mean};
pub use multiple::holm;
pub use ols::{Coefficient, Ols, ols};
pub use proportion::{Proportion, proportion_of, wilson};
pub use rank::{
    MannWhitney, MwMethod, Spearman, average_ranks, mann_whitney, mann_whitney_with, spearman,
};
pub use sampling::{
    DesignError, SOBOL_MAX_DIMS, SOBOL_MAX_POINTS, latin_hypercube, sobol_point, sobol_points,
    to_ranges,
};
pub use separation::SeparationKind;
pub use signed_rank::{SignedRank, SignedRankOptions, SrMethod, ZeroMethod, wilcoxon_signed_rank};
pub use sobol_indices::{
    DEFAULT_BOOTSTRAP, IndexEstimate, SaltelliOutputs, SobolError, SobolIndices, sobol_indices,
};
pub use stein::{SteinInterval, SteinPlan, stein_half_width, stein_interval, stein_plan};
pub use ttest::{OneSampleT, Paired, Welch, one_sample_t, paired, welch};
