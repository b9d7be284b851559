//! Simulator tests: integrator accuracy, energy, LQR design, plant options, robustness.

use nalgebra::{DMatrix, SVector};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_core::{ParameterSet, ShapeAcceleratedSystem};
use shapeplan_sim::control::{design_balance, dlqr};
use shapeplan_sim::dynamics::{body_jacobian, energy, forward_dynamics};
use shapeplan_sim::plant::{add_friction, declared_friction};
use shapeplan_sim::{
    Friction, Integrator, LoopSettings, LqrWeights, Mismatch, PlantFriction, PlantOptions, Push,
    Rng, SimError,
};

fn passive<const N: usize>(
    sys: &BallbotArms,
    q0: SVector<f64, N>,
    v0: SVector<f64, N>,
    method: Integrator,
    hz: f64,
    duration: f64,
) -> (SVector<f64, N>, f64)
where
    BallbotArms: shapeplan_core::ShapeAcceleratedSystem<2, 6, N>,
{
    let (mut q, mut v) = (q0, v0);
    let e0 = energy::<_, 2, 6, N>(sys, &q, &v);
    let mut drift: f64 = 0.0;
    let steps = (duration * hz).round() as usize;
    for _ in 0..steps {
        method
            .step(&mut q, &mut v, 1.0 / hz, |q, v| {
                forward_dynamics::<_, 2, 6, N>(sys, q, v, &SVector::zeros())
            })
            .unwrap();
        drift = drift.max((energy::<_, 2, 6, N>(sys, &q, &v) - e0).abs());
    }
    (q, drift)
}

fn start() -> (SVector<f64, 8>, SVector<f64, 8>) {
    let q = SVector::<f64, 8>::from_column_slice(&[0.0, 0.0, 0.1, -0.3, -0.2, 0.2, 0.02, -0.03]);
    let v = SVector::<f64, 8>::from_column_slice(&[0.5, -0.3, 1.0, -1.0, 0.5, 1.5, 0.1, 0.2]);
    (q, v)
}

/// The integrator choice: RK4 at 2 kHz against a 32 kHz RK4 reference on the passive ballbot
/// with arms (0.5 s from a perturbed state), its order, and semi-implicit Euler at 2 kHz.
#[test]
fn integrator_accuracy() {
    let sys = BallbotArms::default();
    let (q0, v0) = start();
    let t = 0.5;
    let (reference, _) = passive(&sys, q0, v0, Integrator::Rk4, 32000.0, t);
    let err = |m, hz| (passive(&sys, q0, v0, m, hz, t).0 - reference).amax();
    let rk4_2k = err(Integrator::Rk4, 2000.0);
    let rk4_1k = err(Integrator::Rk4, 1000.0);
    let euler_2k = err(Integrator::SemiImplicitEuler, 2000.0);
    eprintln!(
        "max |q - q_ref| after {t} s: RK4 2 kHz {rk4_2k:.3e}, RK4 1 kHz {rk4_1k:.3e}, semi-implicit Euler 2 kHz {euler_2k:.3e}"
    );
    assert!(rk4_2k < 1e-9, "{rk4_2k}");
    let order = (rk4_1k / rk4_2k).log2();
    assert!((3.5..4.6).contains(&order), "observed order {order}");
    assert!(euler_2k > 1e4 * rk4_2k, "{euler_2k} vs {rk4_2k}");
}

/// Passive energy conservation of the simulator at its default rate.
#[test]
fn passive_energy_is_conserved() {
    let sys = BallbotArms::default();
    let (q0, v0) = start();
    let e0 = energy::<_, 2, 6, 8>(&sys, &q0, &v0);
    let (_, drift) = passive(&sys, q0, v0, Integrator::Rk4, 2000.0, 1.0);
    let kinetic = e0 - energy::<_, 2, 6, 8>(&sys, &q0, &SVector::zeros());
    eprintln!("RK4 2 kHz, 1 s passive: max |E - E0| = {drift:.3e} J (T0 = {kinetic:.3} J)");
    assert!(drift < 1e-7 * kinetic.max(1.0), "{drift}");
    let (_, euler) = passive(&sys, q0, v0, Integrator::SemiImplicitEuler, 2000.0, 1.0);
    assert!(
        euler > 1e3 * drift,
        "the test can fail: Euler drifts {euler}"
    );
}

#[test]
fn dlqr_matches_the_scalar_riccati_closed_form() {
    let (a, b, q, r) = (1.2, 0.5, 2.0, 0.3);
    let m = |x: f64| DMatrix::from_element(1, 1, x);
    let (k, p) = dlqr(&m(a), &m(b), &m(q), &m(r)).unwrap();
    // P = q + a²P − a²b²P²/(r + b²P)  ⇔  b²P² + (r − a²r − q b²)P − q r = 0.
    let (qa, qb, qc) = (b * b, r - a * a * r - q * b * b, -q * r);
    let p_exact = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    let k_exact = b * p_exact * a / (r + b * b * p_exact);
    assert!(
        (p[(0, 0)] - p_exact).abs() < 1e-10 * p_exact,
        "{p} vs {p_exact}"
    );
    assert!((k[(0, 0)] - k_exact).abs() < 1e-10 * k_exact);
    assert!((a - b * k[(0, 0)]).abs() < 1.0);
}

#[test]
fn balance_design_is_stable_and_one_per_plane() {
    let sys = Ballbot::default();
    let g = design_balance::<_, 2, 2, 4>(&sys, 1.0 / 500.0, &LqrWeights::default()).unwrap();
    eprintln!("{g:?}");
    assert!(g.closed_loop_radius < 1.0, "{}", g.closed_loop_radius);
    // θx pairs with φy and θy with φx (Fig. 3): the gains are block-diagonal per plane.
    for k in [g.k_theta, g.k_theta_dot] {
        assert!(k[(0, 1)].abs() < 1e-9 * k[(0, 0)].abs());
        assert!(k[(1, 0)].abs() < 1e-9 * k[(1, 1)].abs());
    }
    for k in [g.k_phi, g.k_phi_dot] {
        assert!(k[(0, 0)].abs() < 1e-9 * k[(0, 1)].abs());
        assert!(k[(1, 1)].abs() < 1e-9 * k[(1, 0)].abs());
    }
}

#[test]
fn push_jacobian_matches_finite_differences() {
    let sys = BallbotArms::default();
    let (q, _) = start();
    let j = body_jacobian::<_, 2, 6, 8>(&sys, &q, 1).unwrap();
    let pos = |q: &SVector<f64, 8>| {
        let mut out = None;
        let mut k = 0;
        use shapeplan_core::Mechanism;
        sys.for_each_body(q, |b| {
            if k == 1
                && let shapeplan_core::Body::Rigid { position, .. } = b
            {
                out = Some(position);
            }
            k += 1;
        });
        out.unwrap()
    };
    for c in 0..8 {
        let mut d = SVector::<f64, 8>::zeros();
        d[c] = 1e-6;
        let fd = (pos(&(q + d)) - pos(&(q - d))) / 2e-6;
        assert!((fd - j.column(c)).amax() < 1e-8, "column {c}");
    }
    assert!(body_jacobian::<_, 2, 6, 8>(&sys, &q, 99).is_none());
}

#[test]
fn rng_is_seeded_and_standard_normal() {
    let mut a = Rng::new(7);
    let mut b = Rng::new(7);
    let n = 100_000;
    let xs: Vec<f64> = (0..n).map(|_| a.normal()).collect();
    assert!(xs.iter().all(|x| *x == b.normal()));
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    assert!(
        mean.abs() < 0.01 && (var - 1.0).abs() < 0.02,
        "{mean} {var}"
    );
    assert_ne!(Rng::new(8).normal(), xs[0]);
}

/// Friction is the plant system's own: the CMU ball-drive values on the ballbot's `θ` (N·m),
/// the cart-pole's on its cart (N) and pivot, nothing when off; applied to those coordinates
/// only.
#[test]
fn friction_is_the_system_s_own() {
    let on = PlantOptions {
        friction: PlantFriction::Own,
        ..Default::default()
    };
    let b = declared_friction(&Ballbot::default(), &on).unwrap();
    assert_eq!(
        b,
        [
            Some(shapeplan_ballbot::CMU_FRICTION),
            Some(shapeplan_ballbot::CMU_FRICTION),
            None,
            None
        ]
    );
    let f = b[0].unwrap();
    assert!((f.force(10.0) + 3.82 + 36.8).abs() < 1e-6);
    assert_eq!(f.force(0.0), 0.0);
    assert!(f.force(-1.0) > 0.0);
    let off = declared_friction(&Ballbot::default(), &PlantOptions::default()).unwrap();
    assert_eq!(off, [None; 4]);
    let mut tau = SVector::<f64, 4>::zeros();
    add_friction(&b, &SVector::from([1.0, -2.0, 3.0, 4.0]), &mut tau);
    assert_eq!(tau[2], 0.0);
    assert_eq!(tau[3], 0.0);
    assert_eq!(tau[0], f.force(1.0));
    assert_eq!(tau[1], f.force(-2.0));
    // The cart-pole's cart: Coulomb μ_c (m_c + m_p) g newtons on x, far below the ball's
    // 3.82 N·m (which is what it used to get).
    let cp = shapeplan_cart_pole::CartPole::default();
    let c = declared_friction(&cp, &on).unwrap();
    let cart = c[0].unwrap();
    assert!(
        (cart.coulomb - 0.0005 * 2.0 * shapeplan_core::G).abs() < 1e-15,
        "{cart:?}"
    );
    assert_eq!(cart.viscous, 0.0);
    assert_eq!(c[1].unwrap().viscous, 2e-6);
    let units = shapeplan_core::FrictionUnits::of(cp.coordinates()[0].unit).unwrap();
    assert_eq!((units.coulomb, units.viscous), ("N", "N·s/m"));
    let bad = Friction {
        coulomb: -1.0,
        ..shapeplan_ballbot::CMU_FRICTION
    };
    assert!(
        bad.validate()
            .unwrap_err()
            .to_string()
            .contains("friction.coulomb")
    );
}

/// Given values go on the position coordinates only, in their units, with the system's own
/// smoothing there (the ballbot's θ: CMU's 0.05 rad/s) or the default (the planar ballbot's
/// θ declares CMU's too; the cart-pole's x its own 5 mm/s); bad values are refused.
#[test]
fn given_friction_is_on_the_position_coordinates() {
    let given = PlantOptions {
        friction: PlantFriction::Position {
            coulomb: 1.5,
            viscous: 0.25,
        },
        ..Default::default()
    };
    let b = declared_friction(&Ballbot::default(), &given).unwrap();
    let theta = Friction {
        coulomb: 1.5,
        viscous: 0.25,
        smoothing: 0.05,
    };
    assert_eq!(b, [Some(theta), Some(theta), None, None]);
    let c = declared_friction(&shapeplan_cart_pole::CartPole::default(), &given).unwrap();
    assert_eq!(
        c,
        [
            Some(Friction {
                smoothing: 0.005,
                ..theta
            }),
            None
        ]
    );
    let bad = PlantOptions {
        friction: PlantFriction::Position {
            coulomb: f64::NAN,
            viscous: 0.0,
        },
        ..Default::default()
    };
    let e = declared_friction(&Ballbot::default(), &bad).unwrap_err();
    assert!(e.to_string().contains("friction.coulomb"), "{e}");
}

#[test]
fn friction_and_bad_settings() {
    let bad = LoopSettings {
        integration_hz: 1234.0,
        ..Default::default()
    };
    assert!(matches!(
        bad.validate(),
        Err(SimError::Setting {
            field: "integration_hz",
            ..
        })
    ));
    let push = PlantOptions {
        push: Some(Push {
            force: [20.0, 0.0],
            start: 1.0,
            duration: -0.5,
        }),
        ..Default::default()
    };
    assert!(matches!(
        push.validate(),
        Err(SimError::Setting {
            field: "push.duration",
            ..
        })
    ));
    let m = Mismatch {
        mass: -1.0,
        ..Mismatch::default()
    };
    assert!(matches!(
        m.plant(&Ballbot::default()),
        Err(SimError::Setting {
            field: "mismatch.mass",
            ..
        })
    ));
}

/// The plant of a mismatch scales exactly the parameters the system marks as its body's mass,
/// centre-of-mass height and inertias, and nothing else, on any system.
#[test]
fn mismatch_scales_the_body_parameters_only() {
    let m = Mismatch {
        mass: 0.1,
        com_height: -0.2,
        inertia: 0.5,
    };
    let model = Ballbot::default();
    let plant = m.plant(&model).unwrap();
    for (name, v) in model.params().values() {
        let got = plant.params().get(name).unwrap();
        let want = match name {
            "m_b" => v * 1.1,
            "l_b" => v * 0.8,
            "Ixx_b" | "Iyy_b" | "Izz_b" => v * 1.5,
            _ => v,
        };
        assert_eq!(got, want, "{name}");
    }
    let cart = shapeplan_cart_pole::CartPole::default();
    let plant = m.plant(&cart).unwrap();
    assert_eq!(plant.params().get("m_p"), Some(1.1));
    assert_eq!(plant.params().get("m_c"), cart.params().get("m_c"));
}
