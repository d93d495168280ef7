//! Numerical aerodynamics of lifting surfaces, independent of any glider file: the surface
//! geometry and the Phillips-Snyder numerical lifting line (with a ground-plane image
//! system). Depends on nothing else in the crate; [`crate::model`] uses it for ground effect
//! and [`crate::design`] for the derivatives of a design.

pub(crate) mod discretize;
pub mod geometry;
pub mod lifting_line;
pub(crate) mod near_wake;
