//! The designed loops checked before they run (issue 23, item 4; `shapeplan_sim::stability`):
//! a robot with a heavy torso on an actuated hip (a test-only system, the parameters of the
//! robot a user added by following docs/adding-a-system.md), whose hip, held as an arm, made
//! the 500 Hz loop unstable; a rate too low refused; every registered system's default loop is
//! checked over the registry in the root package's `tests/stability.rs`.

use nalgebra::{DMatrix, Matrix3, SVector, Vector2, Vector3};
use shapeplan_core::{
    Body, Mechanism, ModelError, ParameterSet, Scalar, ShapeAcceleratedSystem, ShapeSet, lit, rot_y,
};
use shapeplan_planner::{Request, plan};
use shapeplan_sim::stability::{
    closed_loop_radius, fast_mode_correction, needed_rate, require_stable, resolve_rate,
};
use shapeplan_sim::{ControlSettings, LoopSettings, PlanReference, PlantOptions, Push, SimError};
use shapeplan_trajectory::Trajectory;

shapeplan_core::parameters! {
    /// The heavy-torso robot's parameters (SI units).
    pub struct Params for "heavy-torso" {
        r_w:   "m",      "wheel radius",                          Positive,    Other;
        m_w:   "kg",     "mass of each wheel",                    Positive,    Other;
        I_w:   "kg m^2", "axle inertia of each wheel",            NonNegative, Other;
        m_b:   "kg",     "lower body mass",                       Positive,    BodyMass;
        l_b:   "m",      "lower body CoM height above the axle",  Positive,    BodyComHeight;
        Iyy_b: "kg m^2", "lower body pitch inertia about its CoM", NonNegative, BodyInertia;
        h_b:   "m",      "hip height above the axle",             Positive,    Other;
        m_t:   "kg",     "torso mass",                            Positive,    Other;
        l_t:   "m",      "torso CoM height above the hip",        Positive,    Other;
        Iyy_t: "kg m^2", "torso pitch inertia about its CoM",     NonNegative, Other;
        g:     "m/s^2",  "gravity",                               Positive,    Other;
    }
    presets {
        default "note" => NOTE,
    }
}

/// The note's robot: wheels of 0.1 m and 1 kg (uniform discs), a 10 kg lower body (a uniform
/// 0.6 m rod), an 8 kg torso (a uniform 0.5 m rod) on the hip at its top.
const NOTE: Params = Params {
    r_w: 0.1,
    m_w: 1.0,
    I_w: 0.005,
    m_b: 10.0,
    l_b: 0.3,
    Iyy_b: 0.3,
    h_b: 0.6,
    m_t: 8.0,
    l_t: 0.25,
    Iyy_t: 1.0 / 6.0,
    g: 9.81,
};

/// `q = [θ, ψ, φ]`: the wheels' angle relative to the lower body (position), the hip angle
/// (actuated shape, the torso relative to the lower body) and the lower body's lean
/// (unactuated). `hip_is_arm`: the hip held by its own computed-torque loop and locked in the
/// balancing design, as every actuated shape used to be.
#[derive(Clone, Debug)]
struct HeavyTorso {
    params: Params,
    hip_is_arm: bool,
}

impl HeavyTorso {
    fn new(hip_is_arm: bool) -> Self {
        Self {
            params: NOTE,
            hip_is_arm,
        }
    }
}

impl Mechanism<3> for HeavyTorso {
    fn gravity(&self) -> f64 {
        self.params.g
    }

    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 3>, mut visit: F) {
        let p = &self.params;
        let (theta, hip, phi) = (q[0], q[1], q[2]);
        let wheel = theta + phi;
        let axle = Vector3::new(wheel * lit::<S>(p.r_w), S::zero(), S::zero());
        let about_y = |i: f64| Matrix3::from_diagonal(&Vector3::new(0.0, i, 0.0));
        for _side in 0..2 {
            visit(Body::Rigid {
                mass: p.m_w,
                inertia: about_y(p.I_w),
                position: axle,
                rotation: rot_y(wheel),
            });
        }
        let r = rot_y(phi);
        visit(Body::Rigid {
            mass: p.m_b,
            inertia: about_y(p.Iyy_b),
            position: axle + r * Vector3::new(S::zero(), S::zero(), lit(p.l_b)),
            rotation: r,
        });
        let hip_at = axle + r * Vector3::new(S::zero(), S::zero(), lit(p.h_b));
        let rt = rot_y(phi + hip);
        visit(Body::Rigid {
            mass: p.m_t,
            inertia: about_y(p.Iyy_t),
            position: hip_at + rt * Vector3::new(S::zero(), S::zero(), lit(p.l_t)),
            rotation: rt,
        });
    }
}

impl ShapeAcceleratedSystem<1, 2, 3> for HeavyTorso {
    type Params = Params;
    const COORDINATES: [(&'static str, &'static str); 3] =
        [("theta", "rad"), ("psi", "rad"), ("phi", "rad")];

    fn shape_sets(&self) -> &'static [ShapeSet] {
        &[
            ShapeSet {
                name: "torso",
                indices: &[0],
                actuated: true,
            },
            ShapeSet {
                name: "body",
                indices: &[1],
                actuated: false,
            },
        ]
    }
    fn arm_shapes(&self) -> &'static [usize] {
        if self.hip_is_arm { &[0] } else { &[] }
    }
    fn params(&self) -> &Params {
        &self.params
    }
    fn from_params(params: Params) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(Self {
            params,
            hip_is_arm: false,
        })
    }
    /// Wheel, wheel, lower body, torso.
    fn lean_body(&self) -> usize {
        2
    }
    fn world_position(&self, qx: &SVector<f64, 1>, qs: &SVector<f64, 2>) -> SVector<f64, 1> {
        SVector::<f64, 1>::new((qx[0] + qs[1]) * self.params.r_w)
    }
    fn position_at_rest(&self, p: &SVector<f64, 1>) -> SVector<f64, 1> {
        p / self.params.r_w
    }
}

/// The model is the note's: its hand-derived K⁰_qs.
#[test]
fn heavy_torso_is_the_note_s_robot() {
    let k0 = HeavyTorso::new(false).k0_qs().unwrap();
    assert!((k0[(0, 0)] - 16.487395).abs() < 1e-5, "{k0}");
    assert!((k0[(0, 1)] - 80.788235).abs() < 1e-5, "{k0}");
}

fn line(sys: &HeavyTorso) -> (Trajectory, PlanReference<1, 2, 3>) {
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap();
    let p = plan(sys, &line, &Request::default()).unwrap();
    (line, PlanReference::from_plan(&p).unwrap())
}

/// With the hip held as an arm, the 500 Hz loop is unstable (the note's fall 0.1 s into an
/// undisturbed run); the check says so before any tick and names the rate that works; with the
/// hip in the balancing design the default rate holds, undisturbed and pushed.
#[test]
fn heavy_torso_the_check_catches_the_500_hz_failure() {
    let locked = HeavyTorso::new(true);
    let at = |hz: f64| ControlSettings {
        control_hz: hz,
        ..ControlSettings::default()
    };
    let r500 = closed_loop_radius::<_, 1, 2, 3>(&locked, &at(500.0)).unwrap();
    let r2000 = closed_loop_radius::<_, 1, 2, 3>(&locked, &at(2000.0)).unwrap();
    eprintln!("hip held as an arm: spectral radius {r500:.4} at 500 Hz, {r2000:.6} at 2 kHz");
    assert!(r500 > 1.0, "{r500}");
    assert!(r2000 < 1.0, "{r2000}");
    let settings = LoopSettings::default();
    let needed = needed_rate::<_, 1, 2, 3>(&locked, &settings).unwrap();
    eprintln!("needed {needed:?}");
    assert!(needed.0 > 500.0 && needed.0 <= 2000.0 && needed.1 < 1.0);
    match require_stable::<_, 1, 2, 3>(&locked, &settings) {
        Err(SimError::Unstable {
            control_hz, needed, ..
        }) => {
            assert_eq!(control_hz, 500.0);
            assert_eq!(
                needed,
                Some(needed_rate::<_, 1, 2, 3>(&locked, &settings).unwrap().0)
            );
        }
        other => panic!("{other:?}"),
    }
    // Simulating refuses it, a typed error naming control_hz, before any tick.
    let (desired, reference) = line(&locked);
    let e = shapeplan_sim::simulate(
        &locked,
        &locked,
        &reference,
        &PlantOptions::default(),
        &settings,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("setting `control_hz`"), "{e}");
    // The default rate is replaced by the one the model needs, and that run holds.
    let (chosen, choice) = resolve_rate::<_, 1, 2, 3>(&locked, &settings).unwrap();
    let choice = choice.unwrap();
    assert_eq!(choice.control_hz, needed.0);
    assert_eq!(choice.default_hz, 500.0);
    let run = shapeplan_sim::simulate(
        &locked,
        &locked,
        &reference,
        &PlantOptions::default(),
        &chosen,
    )
    .unwrap();
    assert_eq!(run.status.as_str(), "completed", "{:?}", run.status);
    // A rate other than the default is the user's: not replaced, refused.
    let mut given = settings.clone();
    given.control.control_hz = 400.0;
    assert!(matches!(
        resolve_rate::<_, 1, 2, 3>(&locked, &given),
        Err(SimError::Unstable { control_hz: 400.0, needed: Some(hz), .. }) if hz == needed.0
    ));
    // No stable rate up to the integration rate: the default is refused too, naming the rate
    // needed and asking for integration_hz with it.
    let mut slow = settings.clone();
    slow.integration_hz = 500.0;
    let e = resolve_rate::<_, 1, 2, 3>(&locked, &slow).unwrap_err();
    let text = e.to_string();
    eprintln!("{text}");
    match e {
        SimError::Unstable {
            needed: Some(hz), ..
        } => assert!(hz > 500.0, "{hz}"),
        other => panic!("{other:?}"),
    }
    assert!(
        text.starts_with("setting `control_hz`")
            && text.contains("no rate up to integration_hz (500 Hz) is stable"),
        "{text}"
    );

    // The hip in the balancing design: stable at 500 Hz, undisturbed and pushed.
    let sys = HeavyTorso::new(false);
    let r = closed_loop_radius::<_, 1, 2, 3>(&sys, &at(500.0)).unwrap();
    eprintln!("hip in the design: spectral radius {r:.6} at 500 Hz");
    assert!(r < 1.0, "{r}");
    let (_, reference) = line(&sys);
    let ideal =
        shapeplan_sim::simulate(&sys, &sys, &reference, &PlantOptions::default(), &settings)
            .unwrap();
    assert_eq!(ideal.status.as_str(), "completed", "{:?}", ideal.status);
    assert!(ideal.metrics.final_error < 1e-3, "{:?}", ideal.metrics);
    let pushed = PlantOptions {
        push: Some(Push {
            // 5 % of the robot's weight (20 kg), for 0.5 s.
            force: [0.05 * 20.0 * 9.81, 0.0],
            start: 1.0,
            duration: 0.5,
        }),
        ..Default::default()
    };
    let run = shapeplan_sim::simulate(&sys, &sys, &reference, &pushed, &settings).unwrap();
    eprintln!("pushed: {:?}", run.metrics);
    assert_eq!(run.status.as_str(), "completed", "{:?}", run.status);
    assert!(run.metrics.final_error < 0.05, "{:?}", run.metrics);
    let _ = desired;
}

/// A rate too low for the arms' loops (ω_a = 20 rad/s computed torque, at 25 Hz) is refused
/// on the ballbot with arms, with the rate that works; its default 500 Hz is stable.
#[test]
fn a_rate_too_low_is_refused() {
    let sys = shapeplan_ballbot_arms::BallbotArms::default();
    let settings = LoopSettings {
        control: ControlSettings {
            control_hz: 25.0,
            ..ControlSettings::default()
        },
        ..LoopSettings::default()
    };
    match resolve_rate::<_, 2, 6, 8>(&sys, &settings) {
        Err(SimError::Unstable {
            control_hz,
            radius,
            needed: Some(hz),
            ..
        }) => {
            eprintln!("25 Hz: radius {radius:.4}, needs {hz} Hz");
            assert_eq!(control_hz, 25.0);
            assert!(radius > 1.0 && hz > 25.0 && hz <= 500.0);
        }
        other => panic!("{other:?}"),
    }
    let r = require_stable::<_, 2, 6, 8>(&sys, &LoopSettings::default()).unwrap();
    assert!(r < 1.0);
}

/// `V · blocks · V⁻¹` in a basis `V` that is not orthogonal.
fn similar(blocks: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let v = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.0, 0.5, 0.2, -0.1, 0.3, 1.0, -0.4, 0.2, -0.2, 0.7, 1.0, 0.3, 0.1, -0.3, 0.6, 1.0,
        ],
    );
    let vi = v.clone().try_inverse().unwrap();
    (&v * blocks * vi, v)
}

/// [`fast_mode_correction`], the replanning default's prediction (docs/replanning.md,
/// "Predicting the modes that settle"): on a transition with a fast complex pair and two slow
/// modes, in a basis that is not orthogonal, a deviation on a fast mode is carried through the
/// loop and one on a slow mode is held; no fast mode gives none (the held error), every mode
/// fast the closed loop's whole transition.
#[test]
fn the_fast_modes_are_carried_through_the_loop_and_the_slow_ones_held() {
    // A fast complex pair (|μ| = 0.01) and two slow modes, 0.6 and 0.95.
    let (c, s) = (0.01 * 0.7_f64.cos(), 0.01 * 0.7_f64.sin());
    let blocks = DMatrix::from_row_slice(
        4,
        4,
        &[
            c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 0.6, 0.0, 0.0, 0.0, 0.0, 0.95,
        ],
    );
    let (phi, v) = similar(&blocks);
    let g = fast_mode_correction(&phi).unwrap();
    for j in 0..4 {
        let z = v.column(j).into_owned();
        let predicted = &z + &g * &z;
        let want = if j < 2 { &phi * &z } else { z.clone() };
        assert!(
            (&predicted - &want).norm() < 1e-12,
            "mode {j}: {predicted} against {want}"
        );
    }
    // No fast mode: none (the held error, bit for bit); every mode fast: the closed loop.
    let (slow, _) = similar(&DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        0.3, 0.6, 0.9, 1.0,
    ])));
    assert!(fast_mode_correction(&slow).is_none());
    let (quick, _) = similar(&DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        1e-3, 2e-3, 0.0, 1e-6,
    ])));
    let all = fast_mode_correction(&quick).unwrap();
    let ident = DMatrix::<f64>::identity(4, 4);
    assert!((all - (&quick - ident)).norm() < 1e-15);
}
