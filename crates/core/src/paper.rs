//! Parameter values published in the papers, kept in one place.

/// Gravitational acceleration used throughout, m/s².
pub const G: f64 = 9.81;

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
