//! Parameter sets published in the papers, with their CLI names and constraints, kept in one
//! place so that every ballbot system reads the same table.

use crate::params::{Constraint, ParamSpec};

/// Gravitational acceleration used throughout, m/s².
pub const G: f64 = 9.81;

/// Specs of the parameters shared by the ballbot systems, by their CLI names.
pub mod specs {
    use super::*;

    const fn spec(
        name: &'static str,
        unit: &'static str,
        doc: &'static str,
        constraint: Constraint,
    ) -> ParamSpec {
        ParamSpec {
            name,
            unit,
            doc,
            constraint,
        }
    }
    /// `r_w`.
    pub const R_W: ParamSpec = spec("r_w", "m", "ball radius", Constraint::Positive);
    /// `m_w`.
    pub const M_W: ParamSpec = spec("m_w", "kg", "ball mass", Constraint::Positive);
    /// `I_w`.
    pub const I_W: ParamSpec = spec(
        "I_w",
        "kg m^2",
        "ball moment of inertia",
        Constraint::NonNegative,
    );
    /// `m_b`.
    pub const M_B: ParamSpec = spec("m_b", "kg", "body mass", Constraint::Positive);
    /// `l_b`.
    pub const L_B: ParamSpec = spec(
        "l_b",
        "m",
        "body CoM height above the ball centre",
        Constraint::Positive,
    );
    /// `Ixx_b`.
    pub const IXX_B: ParamSpec = spec(
        "Ixx_b",
        "kg m^2",
        "body roll inertia about its CoM",
        Constraint::NonNegative,
    );
    /// `Iyy_b`.
    pub const IYY_B: ParamSpec = spec(
        "Iyy_b",
        "kg m^2",
        "body pitch inertia about its CoM",
        Constraint::NonNegative,
    );
    /// `Izz_b`.
    pub const IZZ_B: ParamSpec = spec(
        "Izz_b",
        "kg m^2",
        "body yaw inertia about its CoM",
        Constraint::NonNegative,
    );
    /// `m_a`.
    pub const M_A: ParamSpec = spec("m_a", "kg", "arm mass (each arm)", Constraint::Positive);
    /// `l_a`.
    pub const L_A: ParamSpec = spec("l_a", "m", "arm length", Constraint::Positive);
    /// `d_ay`.
    pub const D_AY: ParamSpec = spec(
        "d_ay",
        "m",
        "arm joint offset along body y",
        Constraint::NonNegative,
    );
    /// `d_az`.
    pub const D_AZ: ParamSpec = spec(
        "d_az",
        "m",
        "arm joint height above the ball centre",
        Constraint::Positive,
    );
    /// `Ixx_a`.
    pub const IXX_A: ParamSpec = spec(
        "Ixx_a",
        "kg m^2",
        "arm roll inertia about its CoM",
        Constraint::NonNegative,
    );
    /// `Iyy_a`.
    pub const IYY_A: ParamSpec = spec(
        "Iyy_a",
        "kg m^2",
        "arm pitch inertia about its CoM",
        Constraint::NonNegative,
    );
    /// `Izz_a`.
    pub const IZZ_A: ParamSpec = spec(
        "Izz_a",
        "kg m^2",
        "arm yaw inertia about its CoM",
        Constraint::NonNegative,
    );
    /// `g`.
    pub const G: ParamSpec = spec("g", "m/s^2", "gravity", Constraint::Positive);
}

/// Ball and body parameters of a ballbot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallbotBody {
    /// Ball radius `r_w`, m.
    pub r_w: f64,
    /// Ball mass `m_w`, kg.
    pub m_w: f64,
    /// Ball moment of inertia `I_w`, kg·m².
    pub i_w: f64,
    /// Body mass `m_b`, kg.
    pub m_b: f64,
    /// Body CoM height above the ball centre `ℓ_b`, m.
    pub l_b: f64,
    /// Body roll inertia about its CoM `I^b_xx`, kg·m².
    pub ixx_b: f64,
    /// Body pitch inertia about its CoM `I^b_yy`, kg·m².
    pub iyy_b: f64,
    /// Body yaw inertia about its CoM `I^b_zz`, kg·m².
    pub izz_b: f64,
}

/// Arm parameters (each of the two 2-DOF arms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallbotArms {
    /// Arm (end) mass `m_a`, kg.
    pub m_a: f64,
    /// Arm length `ℓ_a`, m.
    pub l_a: f64,
    /// Joint offset along body y `d^y_a`, m.
    pub d_ay: f64,
    /// Joint height above the ball centre `d^z_a`, m.
    pub d_az: f64,
    /// Arm roll inertia about its CoM, kg·m².
    pub ixx_a: f64,
    /// Arm pitch inertia about its CoM, kg·m².
    pub iyy_a: f64,
    /// Arm yaw inertia about its CoM, kg·m².
    pub izz_a: f64,
}

impl BallbotBody {
    /// A field by CLI name (`r_w, m_w, I_w, m_b, l_b, Ixx_b, Iyy_b, Izz_b`).
    pub fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "r_w" => &mut self.r_w,
            "m_w" => &mut self.m_w,
            "I_w" => &mut self.i_w,
            "m_b" => &mut self.m_b,
            "l_b" => &mut self.l_b,
            "Ixx_b" => &mut self.ixx_b,
            "Iyy_b" => &mut self.iyy_b,
            "Izz_b" => &mut self.izz_b,
            _ => return None,
        })
    }
}

impl BallbotArms {
    /// A field by CLI name (`m_a, l_a, d_ay, d_az, Ixx_a, Iyy_a, Izz_a`).
    pub fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "m_a" => &mut self.m_a,
            "l_a" => &mut self.l_a,
            "d_ay" => &mut self.d_ay,
            "d_az" => &mut self.d_az,
            "Ixx_a" => &mut self.ixx_a,
            "Iyy_a" => &mut self.iyy_a,
            "Izz_a" => &mut self.izz_a,
            _ => return None,
        })
    }
}

/// Table I of Nagarajan & Hollis, IJRR 2013: the ballbot with arms (body values).
pub const IJRR2013_BODY: BallbotBody = BallbotBody {
    r_w: 0.1058,
    m_w: 2.44,
    i_w: 0.0174,
    m_b: 70.3,
    l_b: 0.87,
    ixx_b: 12.59,
    iyy_b: 12.48,
    izz_b: 0.66,
};

/// Table I of IJRR 2013: the arms.
pub const IJRR2013_ARMS: BallbotArms = BallbotArms {
    m_a: 1.0,
    l_a: 0.55,
    d_ay: 0.18415,
    d_az: 1.3,
    ixx_a: 0.0016,
    iyy_a: 0.0016,
    izz_a: 0.0010,
};

/// The arm-less ballbot of Nagarajan et al., IJRR 2014: same ball, `m_b` 51.66 kg,
/// `ℓ_b` 0.69 m, body inertias as Table I.
pub const IJRR2014_BODY: BallbotBody = BallbotBody {
    m_b: 51.66,
    l_b: 0.69,
    ..IJRR2013_BODY
};

/// Preset names for ballbot systems.
pub const BALLBOT_PRESETS: &[&str] = &["ijrr2013", "ijrr2014"];

/// The ball and body of a named ballbot preset (`ijrr2013` or `ijrr2014`).
pub fn ballbot_body(preset: &str) -> Option<BallbotBody> {
    match preset {
        "ijrr2013" => Some(IJRR2013_BODY),
        "ijrr2014" => Some(IJRR2014_BODY),
        _ => None,
    }
}
