//! The aircraft model: mass properties, reference geometry and the aerodynamic
//! model of one glider, as read from its input file.

use std::path::PathBuf;

use nalgebra::{Matrix3, Vector3};

use crate::model::aerodynamics::AeroModel;

/// Mass properties about the centre of gravity, body axes.
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    /// Weight W [lbf].
    pub weight: f64,
    /// Moments of inertia Ixx, Iyy, Izz [slug ft^2].
    pub ixx: f64,
    pub iyy: f64,
    pub izz: f64,
    /// Products of inertia, Ixy = integral of x y dm (so -Ixy sits in the matrix) [slug ft^2].
    pub ixy: f64,
    pub ixz: f64,
    pub iyz: f64,
    /// Angular momentum of spinning rotors, body axes [slug ft^2/s].
    pub h: [f64; 3],
}

impl MassProperties {
    /// The inertia matrix [I] = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]].
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.ixx, -self.ixy, -self.ixz, //
            -self.ixy, self.iyy, -self.iyz, //
            -self.ixz, -self.iyz, self.izz,
        )
    }

    /// Rotor angular momentum vector h [slug ft^2/s].
    pub fn rotor_momentum(&self) -> Vector3<f64> {
        Vector3::from(self.h)
    }

    /// Mass m = W/g [slug].
    pub fn mass(&self, gravity: f64) -> f64 {
        self.weight / gravity
    }

    /// Sylvester's criterion on the leading minors of [I].
    pub fn check_positive_definite(&self) -> Result<(), String> {
        let i = self.inertia_matrix();
        let m1 = i[(0, 0)];
        let m2 = i[(0, 0)] * i[(1, 1)] - i[(0, 1)] * i[(1, 0)];
        let m3 = i.determinant();
        let scale = self.ixx.abs().max(self.iyy.abs()).max(self.izz.abs());
        if !(m1 > 0.0 && m2 > 0.0 && m3 > 1e-12 * scale.powi(3)) {
            return Err(format!(
                "inertia tensor is not positive definite (leading minors {m1:.6e}, {m2:.6e}, {m3:.6e})"
            ));
        }
        // A physical body also satisfies the triangle inequalities of its principal moments.
        let e = i.symmetric_eigenvalues();
        let (a, b, c) = (e[0], e[1], e[2]);
        let tol = 1e-12 * scale;
        if a + b < c - tol || a + c < b - tol || b + c < a - tol {
            return Err(format!(
                "principal moments {a:.6e}, {b:.6e}, {c:.6e} violate the triangle inequality, no rigid body has them"
            ));
        }
        Ok(())
    }
}

/// Settings of the `simulation` block.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    /// Fixed time step suggested by the file [s].
    pub time_step: Option<f64>,
    /// Time limit of a flight [s].
    pub total_time: Option<f64>,
    /// Hold density constant instead of following the standard atmosphere.
    pub constant_density: bool,
    /// Ground altitude above sea level [ft] (0 when the file gives none).
    pub ground_altitude: f64,
    /// Whether the file gave `ground_altitude[ft]`.
    pub ground_altitude_given: bool,
}

/// The file's own `initial` block, angles in radians, rates in rad/s.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialState {
    /// Airspeed [ft/s].
    pub airspeed: f64,
    /// Altitude above sea level [ft].
    pub altitude: f64,
    pub heading: f64,
    pub elevation: f64,
    pub bank: f64,
    pub alpha: f64,
    pub beta: f64,
    pub p: f64,
    pub q: f64,
    pub r: f64,
}

impl InitialState {
    /// A symmetric, non-rotating start: wings level, heading 0, no sideslip, no rates.
    pub fn symmetric(airspeed: f64, altitude: f64, alpha: f64, elevation: f64) -> Self {
        InitialState {
            airspeed,
            altitude,
            heading: 0.0,
            elevation,
            bank: 0.0,
            alpha,
            beta: 0.0,
            p: 0.0,
            q: 0.0,
            r: 0.0,
        }
    }
}

/// One glider as described by its input file.
#[derive(Debug, Clone)]
pub struct Glider {
    /// `aircraft.name`, or the file stem.
    pub name: String,
    /// Where it was read from.
    pub file: PathBuf,
    /// What it was read from, kept so that logs can carry it.
    pub source: GliderSource,
    /// Reference area S [ft^2].
    pub wing_area: f64,
    /// Reference span b [ft].
    pub wing_span: f64,
    pub mass: MassProperties,
    pub aero: AeroModel,
    pub simulation: SimulationSettings,
    pub initial: Option<InitialState>,
    /// `analysis.density[slugs/ft^3]`, used by the linear analysis.
    pub analysis_density: Option<f64>,
    /// `aircraft.launch_kinetic_energy[ft-lbf]`.
    pub launch_energy: Option<f64>,
    /// Control derivatives (JSON path, value): not flown (no controls), checked by the rules.
    pub control_derivatives: Vec<(String, f64)>,
    /// Things in the file that do not stop it being flown but may not be what its author
    /// meant (an unknown key in a known block, with the closest known key). Each names the
    /// file; the CLI prints them to stderr. They never change a result.
    pub warnings: Vec<String>,
}

/// Where a [`Glider`] came from: a course file's text as read, or a course file built in
/// memory (a designed glider), which is written out only when a log asks for it.
#[derive(Debug, Clone)]
pub enum GliderSource {
    Text(String),
    Course(Box<crate::model::course_file::CourseFile>),
}

impl Glider {
    /// The course file behind this glider as JSON text: the file's own bytes when it was read
    /// from one, else the built layout (pretty-printed, keys sorted as `design` writes them).
    pub fn source_json(&self) -> std::borrow::Cow<'_, str> {
        match &self.source {
            GliderSource::Text(t) => std::borrow::Cow::Borrowed(t),
            GliderSource::Course(c) => std::borrow::Cow::Owned(c.to_json_text()),
        }
    }

    /// Mean chord c = S/b [ft].
    pub fn mean_chord(&self) -> f64 {
        self.wing_area / self.wing_span
    }

    /// Aspect ratio b^2/S.
    pub fn aspect_ratio(&self) -> f64 {
        self.wing_span * self.wing_span / self.wing_area
    }
}
