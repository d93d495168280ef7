//! The alpha-dependent aerodynamic model of the course handout (Eqs. 11-17, Section V),
//! the stall blend toward a flat plate, ground effect, and body-axis forces and moments.

/// Lift: CL = CL0 + CL_alpha alpha + CL_qbar qbar + CL_alphahat alpha_hat (Eqs. 11-12).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LiftCoefficients {
    pub cl0: f64,
    pub alpha: f64,
    pub alpha_hat: f64,
    pub qbar: f64,
}

/// Side force: CS = CS_beta beta + (CS_Lpbar CL1 + CS_pbar) pbar + CS_rbar rbar (Eq. 13).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SideCoefficients {
    pub beta: f64,
    pub pbar: f64,
    pub lpbar: f64,
    pub rbar: f64,
}

/// Drag: CD = CD_L0 + CD_L CL1 + CD_L2 CL1^2 + CD_S2 CS^2
/// + (CD_L2qbar CL1^2 + CD_Lqbar CL1 + CD_qbar) qbar (Eq. 14).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DragCoefficients {
    pub l0: f64,
    pub l: f64,
    pub l2: f64,
    pub s2: f64,
    pub qbar: f64,
    pub lqbar: f64,
    pub l2qbar: f64,
}

impl DragCoefficients {
    /// The drag polar of Eq. 14 without sideslip and rates: CD = CD_L0 + CD_L CL + CD_L2 CL^2.
    #[inline]
    pub fn at_lift(&self, cl: f64) -> f64 {
        self.l0 + self.l * cl + self.l2 * cl * cl
    }
}

/// Rolling moment: Cl = Cl_beta beta + Cl_pbar pbar + (Cl_Lrbar CL1 + Cl_rbar) rbar (Eq. 15).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RollCoefficients {
    pub beta: f64,
    pub pbar: f64,
    pub rbar: f64,
    pub lrbar: f64,
}

/// Pitching moment: Cm = Cm0 + Cm_alpha alpha + Cm_qbar qbar + Cm_alphahat alpha_hat (Eq. 16).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PitchCoefficients {
    pub cm0: f64,
    pub alpha: f64,
    pub alpha_hat: f64,
    pub qbar: f64,
}

impl PitchCoefficients {
    /// Angle of attack of zero pitching moment of the linear model, alpha = -Cm0 / Cm_alpha
    /// [rad] (rates and alpha_hat zero); none when Cm_alpha is zero.
    #[inline]
    pub fn trim_alpha(&self) -> Option<f64> {
        (self.alpha != 0.0).then(|| -self.cm0 / self.alpha)
    }
}

/// Yawing moment: Cn = Cn_beta beta + (Cn_Lpbar CL1 + Cn_pbar) pbar + Cn_rbar rbar (Eq. 17).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct YawCoefficients {
    pub beta: f64,
    pub pbar: f64,
    pub lpbar: f64,
    pub rbar: f64,
}

/// Parameters of the sigmoid stall blend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stall {
    /// Blend angle alpha_b [rad].
    pub alpha_blend: f64,
    /// Blending factor M [1/rad].
    pub blending_factor: f64,
    /// e^(-2 M alpha_b), cached: see [`Stall::attached_weight`].
    product: f64,
}

impl Stall {
    /// The blend at angle alpha_b [rad] with factor M [1/rad].
    pub fn new(alpha_blend: f64, blending_factor: f64) -> Self {
        Stall {
            alpha_blend,
            blending_factor,
            product: (-2.0 * blending_factor * alpha_blend).exp(),
        }
    }

    /// Weight of the attached-flow model, 1 - sigma, with
    /// sigma = (1 + e^(-M(a-ab)) + e^(M(a+ab))) / ((1 + e^(-M(a-ab))) (1 + e^(M(a+ab)))).
    ///
    /// Written as 1/(1 + e^(M(a-ab)) + e^(-M(a+ab)) + e^(-2 M ab)), which is the same
    /// expression divided through by e^(-M(a-ab)) e^(M(a+ab)), and factored: the last term is
    /// the product of the two before it, so the denominator is (1 + e^(M(a-ab)))
    /// (1 + e^(-M(a+ab))); and since that product is the constant e^(-2 M ab), the second
    /// exponential is the cached constant over the first: one exponential an evaluation
    /// (the blend runs at every evaluation of the equations of motion). An overflowing
    /// exponential gives exactly 0 (1/inf) instead of inf/inf, so it is safe at any alpha;
    /// where the first exponential or the constant is subnormal or zero (a steep blend,
    /// M ab > 354), both exponentials are taken.
    #[inline]
    pub fn attached_weight(&self, alpha: f64) -> f64 {
        let m = self.blending_factor;
        let ab = self.alpha_blend;
        let e1 = (m * (alpha - ab)).exp();
        // The quotient only where both are normal numbers: a subnormal e1 or constant has
        // few significant bits (M ab > 354), and 0/0 is not a number.
        let e2 = if e1 >= f64::MIN_POSITIVE && self.product >= f64::MIN_POSITIVE {
            self.product / e1
        } else {
            (-m * (alpha + ab)).exp()
        };
        1.0 / ((1.0 + e1) * (1.0 + e2))
    }
}

/// Flat-plate coefficients the stall blend tends to: (CL, CD, Cm) =
/// (2 sign(a) sin^2(a) cos(a), 2 sin(|a|)^1.5, -0.8 sin(a)).
#[inline]
pub fn flat_plate(alpha: f64) -> (f64, f64, f64) {
    let (s, c) = alpha.sin_cos();
    flat_plate_of(alpha, s, c)
}

/// [`flat_plate`] from sin(alpha) `s` and cos(alpha) `c` (the equations of motion have them
/// from the velocity, w/sqrt(u^2 + w^2) and u/sqrt(u^2 + w^2), without trigonometry).
#[inline]
pub fn flat_plate_of(alpha: f64, s: f64, c: f64) -> (f64, f64, f64) {
    // |s|^1.5 as |s| sqrt|s|: the same to rounding, without a pow.
    let a = s.abs();
    (
        2.0 * alpha.signum() * s * s * c,
        2.0 * a * a.sqrt(),
        -0.8 * s,
    )
}

/// Ground-effect parameters from the file.
#[derive(Debug, Clone)]
pub struct GroundEffect {
    /// Wing taper ratio (tip over root chord).
    pub taper_ratio: f64,
    /// Wing aspect ratio b^2/S.
    pub aspect_ratio: f64,
    /// The lifting-line ratios of this wing, tabulated when a flight first asks for them.
    table: crate::model::ground_effect::LazyTable,
}

impl PartialEq for GroundEffect {
    /// The same wing (the table is a function of it).
    fn eq(&self, other: &Self) -> bool {
        (self.taper_ratio, self.aspect_ratio) == (other.taper_ratio, other.aspect_ratio)
    }
}

impl GroundEffect {
    /// The ground effect of a wing of `aspect_ratio` b^2/S and `taper_ratio`, not yet tabulated.
    pub fn new(aspect_ratio: f64, taper_ratio: f64) -> Self {
        GroundEffect {
            taper_ratio,
            aspect_ratio,
            table: Default::default(),
        }
    }

    /// The same with its table given (a direct solution, say, for comparisons).
    pub fn with_table(
        aspect_ratio: f64,
        taper_ratio: f64,
        table: crate::model::GroundEffectTable,
    ) -> Self {
        GroundEffect {
            taper_ratio,
            aspect_ratio,
            table: crate::model::ground_effect::LazyTable::with(table),
        }
    }

    /// The lifting-line table of this wing, tabulated on the first call (microseconds inside
    /// the universal table's grid, tens of ms of lifting-line solves outside it).
    pub fn table(&self) -> Result<&crate::model::GroundEffectTable, &str> {
        self.table.get(self.aspect_ratio, self.taper_ratio)
    }

    /// Whether [`GroundEffect::table`] has been built (by this value or a clone).
    pub fn is_tabulated(&self) -> bool {
        self.table.is_built()
    }

    /// The lifting-line ratios (CL(h)/CL(inf), CDi(h)/CDi(inf)) at `h_over_b` and `alpha`.
    /// Panics if the table cannot be built: flights check [`GroundEffect::table`] first.
    #[inline]
    pub fn ratios(&self, h_over_b: f64, alpha: f64) -> (f64, f64) {
        match self.table() {
            Ok(t) => t.ratios(h_over_b, alpha),
            Err(e) => panic!("ground-effect table: {e}"),
        }
    }
}

/// Which ground-effect model a flight uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GroundEffectModel {
    /// glidersim's lifting line with a ground-plane image: lift and induced drag.
    LiftingLine,
    /// McCormick's induced-drag factor only.
    McCormick,
}

impl GroundEffectModel {
    /// The model and its source, printed with every flight that uses it.
    pub fn describe(self) -> &'static str {
        match self {
            GroundEffectModel::LiftingLine => LIFTING_LINE_GROUND_EFFECT_SOURCE,
            GroundEffectModel::McCormick => GROUND_EFFECT_SOURCE,
        }
    }
}

/// Source of the lifting-line ground-effect model.
pub const LIFTING_LINE_GROUND_EFFECT_SOURCE: &str = "lifting line with a ground-plane image \
(Phillips-Snyder, the file's span, area and taper ratio, straight wing, h = CG height): \
CL1 = CL0 + CL_alpha alpha scaled by CL(h)/CL(inf), and the CD_L2 CL^2 term by \
CDi(h)/CDi(inf) at that CL";

/// Source of McCormick's ground-effect model.
pub const GROUND_EFFECT_SOURCE: &str = "McCormick induced-drag factor phi = (16h/b)^2/(1+(16h/b)^2) \
(B. W. McCormick, Aerodynamics, Aeronautics, and Flight Mechanics, Wiley, 1979), applied to the CD_L2 CL1^2 \
term; lift is not changed and the taper ratio is not used";

/// McCormick's ground-effect factor on induced drag, phi = (16 h/b)^2 / (1 + (16 h/b)^2),
/// with h the wing height above ground (taken at the CG) and b the span.
#[inline]
pub fn ground_effect_factor(height_over_span: f64) -> f64 {
    let x = 16.0 * height_over_span.max(0.0);
    let x2 = x * x;
    x2 / (1.0 + x2)
}

/// The complete aerodynamic model of one glider.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroModel {
    pub lift: LiftCoefficients,
    pub side: SideCoefficients,
    pub drag: DragCoefficients,
    pub roll: RollCoefficients,
    pub pitch: PitchCoefficients,
    pub yaw: YawCoefficients,
    /// Stall blend parameters, when the file gives them.
    pub stall: Option<Stall>,
    /// Whether the file asks for the stall model (`use_stall_model`).
    pub use_stall: bool,
    /// Ground-effect parameters, when the file asks for ground effect.
    pub ground_effect: Option<GroundEffect>,
    /// `gust_magnitude[ft/s]`.
    pub gust_magnitude: f64,
}

/// Dimensionless flow state seen by the aerodynamic model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Flow {
    /// Angle of attack alpha = atan2(w, u) [rad].
    pub alpha: f64,
    /// Sideslip beta = asin(v/V) [rad].
    pub beta: f64,
    /// pbar = p b/(2V).
    pub pbar: f64,
    /// qbar = q c/(2V).
    pub qbar: f64,
    /// rbar = r b/(2V).
    pub rbar: f64,
    /// Wing height above ground over span, h/b (infinite out of ground effect).
    pub height_over_span: f64,
}

/// Aerodynamic coefficients in the wind-axis convention of the handout.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients {
    pub cl: f64,
    pub cs: f64,
    pub cd: f64,
    /// Rolling moment Cl.
    pub croll: f64,
    pub cm: f64,
    pub cn: f64,
}

/// Coefficients at alpha_hat = 0 with their (exact, linear) sensitivity to alpha_hat.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoefficientsWithAlphaHat {
    /// Coefficients with alpha_hat = 0.
    pub base: Coefficients,
    /// dCL/d(alpha_hat), including the stall blend weight.
    pub dcl_dalpha_hat: f64,
    /// dCm/d(alpha_hat), including the stall blend weight.
    pub dcm_dalpha_hat: f64,
    /// CL1 = CL0 + CL_alpha alpha.
    pub cl1: f64,
}

impl CoefficientsWithAlphaHat {
    /// The coefficients at a given alpha_hat.
    #[inline]
    pub fn at(&self, alpha_hat: f64) -> Coefficients {
        Coefficients {
            cl: self.base.cl + self.dcl_dalpha_hat * alpha_hat,
            cm: self.base.cm + self.dcm_dalpha_hat * alpha_hat,
            ..self.base
        }
    }
}

/// Run-time switches on top of what the file asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroSwitches {
    pub stall: bool,
    pub ground_effect: bool,
    pub ground_model: GroundEffectModel,
}

impl AeroModel {
    /// Evaluate Eqs. 11-17 at alpha_hat = 0 and return the alpha_hat sensitivities.
    ///
    /// Stall (when on): C = (1 - sigma) C_model + sigma C_plate for CL, CD and Cm.
    /// Ground effect (when on), at h/b of the flow: with the lifting-line model,
    /// CL = r_L CL1 + CL_qbar qbar and the induced term r_D CD_L2 (r_L CL1)^2, the ratios r_L,
    /// r_D of [`crate::model::GroundEffectTable`]; with McCormick's, the CD_L2 CL1^2 term times
    /// [`ground_effect_factor`]. CD_L2 CL^2 is taken as the induced drag: it is the part of the
    /// polar that grows with the square of lift (the CD_L CL term and CD_L0 are profile drag).
    #[inline]
    pub fn coefficients(&self, f: &Flow, switches: AeroSwitches) -> CoefficientsWithAlphaHat {
        self.coefficients_of(f, f.alpha.sin_cos(), switches)
    }

    /// [`AeroModel::coefficients`] given (sin(alpha), cos(alpha)) of the flow (only the stall
    /// blend's flat plate uses them).
    #[inline]
    pub fn coefficients_of(
        &self,
        f: &Flow,
        (sin_alpha, cos_alpha): (f64, f64),
        switches: AeroSwitches,
    ) -> CoefficientsWithAlphaHat {
        let l = &self.lift;
        let cl1 = l.cl0 + l.alpha * f.alpha;
        let (r_lift, r_drag) = match (switches.ground_effect, &self.ground_effect) {
            (true, Some(g)) => match switches.ground_model {
                GroundEffectModel::LiftingLine => g.ratios(f.height_over_span, f.alpha),
                GroundEffectModel::McCormick => (1.0, ground_effect_factor(f.height_over_span)),
            },
            _ => (1.0, 1.0),
        };
        let cl_wing = r_lift * cl1;
        let cl = cl_wing + l.qbar * f.qbar;
        let s = &self.side;
        let cs = s.beta * f.beta + (s.lpbar * cl1 + s.pbar) * f.pbar + s.rbar * f.rbar;
        let d = &self.drag;
        let cd = d.l0
            + d.l * cl1
            + r_drag * d.l2 * cl_wing * cl_wing
            + d.s2 * cs * cs
            + (d.l2qbar * cl1 * cl1 + d.lqbar * cl1 + d.qbar) * f.qbar;
        let r = &self.roll;
        let croll = r.beta * f.beta + r.pbar * f.pbar + (r.lrbar * cl1 + r.rbar) * f.rbar;
        let p = &self.pitch;
        let cm = p.cm0 + p.alpha * f.alpha + p.qbar * f.qbar;
        let y = &self.yaw;
        let cn = y.beta * f.beta + (y.lpbar * cl1 + y.pbar) * f.pbar + y.rbar * f.rbar;

        let mut out = CoefficientsWithAlphaHat {
            base: Coefficients {
                cl,
                cs,
                cd,
                croll,
                cm,
                cn,
            },
            dcl_dalpha_hat: l.alpha_hat,
            dcm_dalpha_hat: p.alpha_hat,
            cl1,
        };
        if let (true, Some(stall)) = (switches.stall && self.use_stall, self.stall) {
            let w = stall.attached_weight(f.alpha);
            let (clp, cdp, cmp) = flat_plate_of(f.alpha, sin_alpha, cos_alpha);
            let b = &mut out.base;
            b.cl = w * b.cl + (1.0 - w) * clp;
            b.cd = w * b.cd + (1.0 - w) * cdp;
            b.cm = w * b.cm + (1.0 - w) * cmp;
            out.dcl_dalpha_hat *= w;
            out.dcm_dalpha_hat *= w;
        }
        out
    }
}

/// Body-axis aerodynamic force [lbf] and moment [ft lbf].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    pub force: [f64; 3],
    pub moment: [f64; 3],
}

/// Body-axis force per unit dynamic-pressure-area, for coefficients at (alpha, beta):
/// Fx/qS = CL sin(a) - CS cos(a) sin(b) - CD cos(a) cos(b),
/// Fy/qS = CS cos(b) - CD sin(b),
/// Fz/qS = -CL cos(a) - CS sin(a) sin(b) - CD sin(a) cos(b).
#[inline]
pub fn force_coefficients(c: &Coefficients, alpha: f64, beta: f64) -> [f64; 3] {
    force_coefficients_of(c, &FlowDirection::from_angles(alpha, beta))
}

/// Sines and cosines of alpha and beta. The equations of motion have them from the
/// velocity components directly (sin(alpha) = w/sqrt(u^2 + w^2), ...), without trigonometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowDirection {
    pub sin_alpha: f64,
    pub cos_alpha: f64,
    pub sin_beta: f64,
    pub cos_beta: f64,
}

impl FlowDirection {
    pub fn from_angles(alpha: f64, beta: f64) -> Self {
        let (sin_alpha, cos_alpha) = alpha.sin_cos();
        let (sin_beta, cos_beta) = beta.sin_cos();
        FlowDirection {
            sin_alpha,
            cos_alpha,
            sin_beta,
            cos_beta,
        }
    }
}

/// [`force_coefficients`] from the sines and cosines of the flow angles.
#[inline]
pub fn force_coefficients_of(c: &Coefficients, d: &FlowDirection) -> [f64; 3] {
    let (sa, ca, sb, cb) = (d.sin_alpha, d.cos_alpha, d.sin_beta, d.cos_beta);
    [
        c.cl * sa - c.cs * ca * sb - c.cd * ca * cb,
        c.cs * cb - c.cd * sb,
        -c.cl * ca - c.cs * sa * sb - c.cd * sa * cb,
    ]
}

/// Forces and moments: F = qS (force coefficients), Mx = qS b Cl, My = qS c Cm, Mz = qS b Cn,
/// with qS = 0.5 rho V^2 S.
#[inline]
pub fn loads(c: &Coefficients, d: &FlowDirection, q_s: f64, span: f64, chord: f64) -> Loads {
    let f = force_coefficients_of(c, d);
    Loads {
        force: [q_s * f[0], q_s * f[1], q_s * f[2]],
        moment: [q_s * span * c.croll, q_s * chord * c.cm, q_s * span * c.cn],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sigma_direct(stall: &Stall, a: f64) -> f64 {
        let m = stall.blending_factor;
        let ab = stall.alpha_blend;
        let e1 = (-m * (a - ab)).exp();
        let e2 = (m * (a + ab)).exp();
        (1.0 + e1 + e2) / ((1.0 + e1) * (1.0 + e2))
    }

    #[test]
    fn stall_weight_matches_the_handout_form_and_is_safe() {
        let st = Stall::new(12.7f64.to_radians(), 40.0);
        for i in -40..=40 {
            let a = i as f64 * 0.02;
            let direct = 1.0 - sigma_direct(&st, a);
            assert!((st.attached_weight(a) - direct).abs() < 1e-12, "alpha {a}");
        }
        // A steep blend whose cached e^(-2 M ab) underflows to 0: the quotient form is 0/0
        // at large negative alpha and must fall back, not return NaN.
        let steep = Stall::new(1.0, 1000.0);
        for st in [st, steep] {
            for a in [-1e6, -100.0, -10.0, 10.0, 100.0, 1e6, f64::MAX, f64::MIN] {
                let w = st.attached_weight(a);
                assert!(
                    w.is_finite() && (0.0..=1e-12).contains(&w),
                    "M {}, alpha {a}: {w}",
                    st.blending_factor
                );
            }
        }
        assert!((steep.attached_weight(0.0) - 1.0).abs() < 1e-15);
        // Near alpha = -ab of a blend with M ab = 370 the constant is subnormal: the weight
        // must still be the handout form's, not a quotient of few-bit numbers. There
        // e^(-M(a-ab)) overflows, so the reference is the handout form with numerator and
        // denominator divided by it (exponents added before exponentiating).
        let subnormal = Stall::new(0.37, 1000.0);
        let sigma_scaled = |a: f64| {
            let (m, ab) = (1000.0, 0.37);
            let t = (m * (a - ab)).exp();
            (t + 1.0 + (2.0 * m * a).exp()) / ((t + 1.0) * (1.0 + (m * (a + ab)).exp()))
        };
        for k in -20..=20 {
            let a = -0.37 + k as f64 * 1e-4;
            let direct = 1.0 - sigma_scaled(a);
            assert!(
                (subnormal.attached_weight(a) - direct).abs() < 1e-12,
                "alpha {a}"
            );
        }
    }

    #[test]
    fn flat_plate_limits() {
        let (cl, cd, cm) = flat_plate(std::f64::consts::FRAC_PI_2);
        assert!(cl.abs() < 1e-15 && (cd - 2.0).abs() < 1e-15 && (cm + 0.8).abs() < 1e-15);
        let (cl, _, _) = flat_plate(-0.3);
        assert!(cl < 0.0);
    }

    #[test]
    fn drag_opposes_velocity_and_lift_is_normal_to_it() {
        for &(alpha, beta) in &[(0.0, 0.0), (0.3, -0.2), (-1.0, 0.7), (2.5, 1.2)] {
            let (sa, ca) = f64::sin_cos(alpha);
            let (sb, cb) = f64::sin_cos(beta);
            let v_hat = [ca * cb, sb, sa * cb];
            let drag_only = Coefficients {
                cd: 0.5,
                ..Default::default()
            };
            let f = force_coefficients(&drag_only, alpha, beta);
            for i in 0..3 {
                assert!((f[i] + 0.5 * v_hat[i]).abs() < 1e-15);
            }
            let lift_only = Coefficients {
                cl: 0.9,
                ..Default::default()
            };
            let f = force_coefficients(&lift_only, alpha, beta);
            let dot: f64 = (0..3).map(|i| f[i] * v_hat[i]).sum();
            assert!(dot.abs() < 1e-15);
            assert!(f[1] == 0.0, "lift stays in the body x-z plane");
        }
    }

    #[test]
    fn ground_effect_factor_limits() {
        assert!(ground_effect_factor(0.0) == 0.0);
        assert!((ground_effect_factor(1.0 / 16.0) - 0.5).abs() < 1e-15);
        assert!(1.0 - ground_effect_factor(50.0 / 9.0) < 1e-3);
    }
}
