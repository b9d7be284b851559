//! The kit's structural checks can fail: a toy cart-pole with one fact misdeclared at a time.

use nalgebra::{Matrix3, SVector, Vector3};
use shapeplan_conformance::{
    KitSettings, check_all, check_appearance, check_gamma_jacobian, check_lean_body,
    check_structure, check_world_position,
};
use shapeplan_core::{
    Body, Coordinate, Mechanism, ModelError, Role, Scalar, ShapeAcceleratedSystem, ShapeSet,
    body_set, lit, rot_y,
};

shapeplan_core::parameters! {
    /// The toy's one parameter.
    pub struct P for "toy" {
        m_p: "kg", "pole mass", Positive, BodyMass;
    }
    presets {
        default "default" => P { m_p: 1.0 },
    }
}

/// Bodies: 0 the cart (a point), 1 a wheel on it (turns with x and φ), 2 the pole (turns with φ),
/// 3 a massless rotor in the pole. What is misdeclared is chosen by the fields.
#[derive(Clone, Debug)]
struct Toy {
    params: P,
    lean: usize,
    /// The cart sways by `sway · sin φ` (world_position follows it, so it is not linear).
    sway: f64,
    at_rest_gain: f64,
    actuated_body: bool,
    wrong_role: bool,
    /// Which shapes `appearance` drops (by body index), and a size to put on the pole's.
    hide: Option<usize>,
    pole_radius: Option<f64>,
    /// Added to `gamma_directional`'s `∂Γ/∂q̇_s` (a wrong closed-form Jacobian).
    jacobian_error: f64,
}

impl Default for Toy {
    fn default() -> Self {
        Self {
            params: P { m_p: 1.0 },
            lean: 2,
            sway: 0.0,
            at_rest_gain: 1.0,
            actuated_body: false,
            wrong_role: false,
            hide: None,
            pole_radius: None,
            jacobian_error: 0.0,
        }
    }
}

impl Mechanism<2> for Toy {
    fn gravity(&self) -> f64 {
        shapeplan_core::G
    }
    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 2>, mut visit: F) {
        let z = S::zero();
        let cart = Vector3::new(q[0] + q[1].sin() * lit::<S>(self.sway), z, z);
        visit(Body::Point {
            mass: 1.0,
            position: cart,
        });
        let inertia = Matrix3::from_diagonal_element(0.01);
        visit(Body::Rigid {
            mass: 0.5,
            inertia,
            position: cart,
            rotation: rot_y(q[0] * lit::<S>(10.0) + q[1]),
        });
        let r = rot_y(q[1]);
        let pole = cart + r * Vector3::new(z, z, lit(0.5));
        visit(Body::Rigid {
            mass: self.params.m_p,
            inertia,
            position: pole,
            rotation: r,
        });
        visit(Body::Rigid {
            mass: 0.0,
            inertia,
            position: pole,
            rotation: r,
        });
    }
}

impl ShapeAcceleratedSystem<1, 1, 2> for Toy {
    type Params = P;
    const COORDINATES: [(&'static str, &'static str); 2] = [("x", "m"), ("phi", "rad")];

    fn coordinates(&self) -> [Coordinate; 2] {
        let mut c = shapeplan_core::with_roles::<1, 2>(Self::COORDINATES);
        if self.wrong_role {
            c[1].role = Role::ActuatedShape;
        }
        c
    }
    fn shape_sets(&self) -> &'static [ShapeSet] {
        if self.actuated_body {
            &[ShapeSet {
                name: "body",
                indices: &[0],
                actuated: true,
            }]
        } else {
            body_set::<1, 1>()
        }
    }
    fn params(&self) -> &P {
        &self.params
    }
    fn from_params(params: P) -> Result<Self, ModelError> {
        Ok(Self {
            params,
            ..Self::default()
        })
    }
    fn lean_body(&self) -> usize {
        self.lean
    }
    fn appearance(&self) -> shapeplan_core::Appearance {
        let mut look = shapeplan_core::derive_appearance(self);
        look.visuals.retain(|v| Some(v.body) != self.hide);
        for v in &mut look.visuals {
            if let (shapeplan_core::Shape::Link { radius, .. }, Some(r)) =
                (&mut v.shape, self.pole_radius)
            {
                *radius = r;
            }
        }
        look
    }
    fn world_position(&self, qx: &SVector<f64, 1>, qs: &SVector<f64, 1>) -> SVector<f64, 1> {
        qx + qs.map(f64::sin) * self.sway
    }
    fn position_at_rest(&self, p: &SVector<f64, 1>) -> SVector<f64, 1> {
        p * self.at_rest_gain
    }
    fn gamma_directional(
        &self,
        x: &[SVector<f64, 1>; 3],
        directions: &[[SVector<f64, 1>; 3]],
        out: &mut [SVector<f64, 1>],
    ) -> Result<SVector<f64, 1>, ModelError> {
        let value = shapeplan_core::gamma_directional_ad(self, x, directions, out)?;
        for (o, d) in out.iter_mut().zip(directions) {
            o[0] += self.jacobian_error * d[1][0];
        }
        Ok(value)
    }
}

fn fails(outcome: Result<(), String>, says: &str) {
    let e = outcome.expect_err("the check should fail");
    assert!(e.contains(says), "`{e}` does not say `{says}`");
}

#[test]
fn the_toy_passes_every_check() {
    let s = KitSettings {
        cases: 8,
        ..KitSettings::default()
    };
    for (name, outcome) in check_all(&Toy::default(), &s) {
        assert!(outcome.is_ok(), "{name}: {outcome:?}");
    }
}

#[test]
fn lean_body_must_exist_have_mass_and_lean() {
    let with = |lean| Toy {
        lean,
        ..Toy::default()
    };
    fails(check_lean_body(&with(4)), "visits 4 bodies");
    fails(check_lean_body(&with(0)), "not a Body::Rigid");
    fails(
        check_lean_body(&with(1)),
        "turns with the position variable",
    );
    fails(check_lean_body(&with(3)), "has mass 0");
}

#[test]
fn roles_and_shape_sets_must_follow_the_partition() {
    let role = Toy {
        wrong_role: true,
        ..Toy::default()
    };
    fails(check_structure(&role), "makes it UnactuatedShape");
    let set = Toy {
        actuated_body: true,
        ..Toy::default()
    };
    fails(check_structure(&set), "says actuated = true");
}

#[test]
fn world_maps_must_be_linear_and_inverse() {
    let s = KitSettings {
        cases: 16,
        ..KitSettings::default()
    };
    let sway = Toy {
        sway: 0.3,
        ..Toy::default()
    };
    fails(check_world_position(&sway, &s), "not linear");
    let gain = Toy {
        at_rest_gain: 2.0,
        ..Toy::default()
    };
    fails(check_world_position(&gain, &s), "does not invert");
}

#[test]
fn appearance_must_draw_every_massive_body_with_real_sizes() {
    let with = |hide, pole_radius| Toy {
        hide,
        pole_radius,
        ..Toy::default()
    };
    fails(check_appearance(&with(Some(2), None)), "body 2 has mass");
    fails(check_appearance(&with(Some(0), None)), "body 0 has mass");
    fails(
        check_appearance(&with(None, Some(f64::NAN))),
        "has a size NaN",
    );
    fails(check_appearance(&with(None, Some(-0.1))), "has a size -0.1");
}

#[test]
fn a_closed_form_jacobian_must_equal_ad() {
    let s = KitSettings {
        cases: 8,
        ..KitSettings::default()
    };
    let wrong = Toy {
        jacobian_error: 1e-6,
        ..Toy::default()
    };
    fails(check_gamma_jacobian(&wrong, &s), "∂Γ/∂q̇_s column 0");
}
