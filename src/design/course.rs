//! A design's course file, built as typed data: the layout of [`crate::model::CourseFile`]
//! filled from the mass properties and the lifting line's derivatives, and the [`Glider`] it
//! describes, validated like a file that was read (no JSON text in between).

use crate::design::derive::{derive, DerivativeSet, DesignReport};
use crate::design::file::Design;
use crate::error::Result;
use crate::model::course_file::{
    Aerodynamics, Aircraft, Analysis, CourseFile, Drag, GroundEffectBlock, Initial,
    InitialAttitude, Lift, Pitch, Roll, Side, Simulation, StallBlock, Yaw,
};
use crate::model::Glider;

/// The course files' stall blending factor M (baseline.json).
pub(crate) const BLENDING_FACTOR: f64 = 40.0;
/// The course files' gust magnitude (used by `montecarlo` only) [ft/s].
pub(crate) const GUST_MAGNITUDE: f64 = 2.0;

/// What the course file needs besides the derivatives.
pub(crate) struct CourseInputs<'a> {
    pub design: &'a Design,
    pub total: &'a crate::design::mass::PartMass,
    /// Weight [lbf].
    pub weight: f64,
    /// Reference area S [ft^2] and span b [ft].
    pub area: f64,
    pub span: f64,
    /// Launch airspeed of the course file: the design airspeed [ft/s].
    pub airspeed: f64,
    /// Density of the analysis [slug/ft^3].
    pub density: f64,
    /// Main wing tip chord over root chord (the ground-effect model's taper).
    pub taper: f64,
}

/// The course file of a design: mass properties in the course's sign convention (products of
/// inertia as the handout's Eq. 10 writes them), the launch from the platform at the design
/// airspeed, level and unrotated, and the derivative set `x`.
pub(crate) fn course_file(c: &CourseInputs, x: &DerivativeSet) -> CourseFile {
    let d = c.design;
    let t = c.total;
    CourseFile {
        tag: Some(serde_json::json!({
            "generated_by": format!("glidersim {} design", env!("CARGO_PKG_VERSION"))
        })),
        simulation: Simulation {
            time_step: None,
            total_time: None,
            constant_density: false,
            ground_altitude: Some(d.ground_altitude),
        },
        aircraft: Aircraft {
            name: Some(d.name.clone()),
            wing_area: c.area,
            wing_span: c.span,
            weight: c.weight,
            ixx: t.ixx(),
            iyy: t.iyy(),
            izz: t.izz(),
            ixy: t.ixy(),
            ixz: t.ixz(),
            iyz: t.iyz(),
            hx: 0.0,
            hy: 0.0,
            hz: 0.0,
            launch_kinetic_energy: d.launch_energy,
        },
        initial: Some(Initial {
            airspeed: c.airspeed,
            altitude: d.ground_altitude + crate::model::PLATFORM_HEIGHT,
            heading: 0.0,
            kind: Some("state".into()),
            state: InitialAttitude::default(),
        }),
        analysis: Some(Analysis {
            density: Some(c.density),
        }),
        aerodynamics: aerodynamics(c.taper, x),
    }
}

fn aerodynamics(taper: f64, x: &DerivativeSet) -> Aerodynamics {
    Aerodynamics {
        ground_effect: GroundEffectBlock {
            use_ground_effect: true,
            taper_ratio: Some(taper),
        },
        gust_magnitude: GUST_MAGNITUDE,
        stall: StallBlock {
            use_stall_model: true,
            alpha_blend: Some(x.alpha_blend_deg),
            blending_factor: Some(BLENDING_FACTOR),
        },
        cl: Lift {
            zero: x.cl0,
            alpha: x.cl_alpha,
            alpha_hat: x.cl_alpha_hat,
            qbar: x.cl_qbar,
            de: None,
        },
        cs: Side {
            beta: x.cs_beta,
            pbar: x.cs_pbar,
            lpbar: x.cs_lpbar,
            rbar: x.cs_rbar,
            da: None,
            dr: None,
        },
        cd: Drag {
            l0: x.cd_l0,
            l: x.cd_l,
            l2: x.cd_l2,
            s2: x.cd_s2,
            qbar: x.cd_qbar,
            lqbar: x.cd_lqbar,
            l2qbar: x.cd_l2qbar,
            de: None,
            lde: None,
            de2: None,
        },
        roll: Roll {
            beta: x.croll_beta,
            pbar: x.croll_pbar,
            rbar: x.croll_rbar,
            lrbar: x.croll_lrbar,
            da: None,
            dr: None,
        },
        cm: Pitch {
            zero: x.cm0,
            alpha: x.cm_alpha,
            alpha_hat: x.cm_alpha_hat,
            qbar: x.cm_qbar,
            de: None,
        },
        cn: Yaw {
            beta: x.cn_beta,
            pbar: x.cn_pbar,
            lpbar: x.cn_lpbar,
            rbar: x.cn_rbar,
            da: None,
            lda: None,
            dr: None,
        },
    }
}

impl DesignReport {
    /// The glider this report's course file describes, validated as a read file would be;
    /// `file` names it in messages and logs.
    pub fn glider(&self, file: &std::path::Path) -> Result<Glider> {
        crate::model::from_course(&self.course, file)
    }
}

/// The glider a design describes: [`derive`], then [`DesignReport::glider`].
pub fn to_glider(d: &Design) -> Result<Glider> {
    derive(d)?.glider(&d.file)
}
