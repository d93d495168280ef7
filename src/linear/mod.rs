//! Linear analysis: the course's linearized model (handout Section IV.A), its eigenmodes,
//! closed-form approximations and handling qualities, the modal report, and the cross-check of
//! all of it against the nonlinear simulator (numerical Jacobian, perturbation flights fitted by
//! the matrix pencil). Depends on [`crate::model`] and [`crate::sim`].

pub(crate) mod analysis;
pub(crate) mod approximations;
pub(crate) mod crosscheck;
pub(crate) mod handling;
pub(crate) mod identification;
pub(crate) mod jacobian;
pub(crate) mod model;
pub(crate) mod modes;

pub use analysis::{analyze, GroupReport, ModalAnalysis, ModeReport, ModesOptions};
pub use approximations::{
    approximations, dutch_roll_roots, phugoid_roots, quadratic_roots, roll_root,
    short_period_roots, spiral_root, Approximation, PercentError,
};
pub use crosscheck::{crosscheck, render_text, Crosscheck, CrosscheckOptions};

pub(crate) use crosscheck::as_flight;
pub use handling::{assess, Cap, Criterion, HandlingQuality};
pub use identification::matrix_pencil;
pub use model::{
    analysis_density, generalized_eigen, relative_residual, Cm0Convention, DensitySource,
    Derivatives, Eigenpair, LinearModel, Ratios, Reference,
};
pub use modes::{lateral, longitudinal, Character, GroupModes, Mode, ModeName, Root};
