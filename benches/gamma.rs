//! `gamma/<system>/…`: one evaluation of Γ (Eq. 9) per system.
//!
//! - `value`: Γ on `f64` as the system provides it (a closed-form fast path where the system has
//!   one: all of them, hand-written for the planar systems, generated for the 3D ones).
//! - `derived-value`: Γ on `f64` derived by the core's statically sized AD engine
//!   (`derived_gamma`), whatever the system overrides.
//! - `jacobian`: Γ together with its exact Jacobian with respect to `(q_s, q̇_s, q̈_s)`
//!   (3 n_s forward-mode directions), which is what the planner's Levenberg–Marquardt needs.
//! - `dynamic-value`: the same algorithm with run-time dimensions (heap `DMatrix`/`DVector`
//!   storage, one `Dual64` pass per derivative direction, since num-dual's dynamic-width
//!   duals are not `Copy` and allocate on every operation). It exists only to measure the
//!   static-vs-dynamic decision recorded in docs/ARCHITECTURE.md.
//!
//! Run: `cargo bench --bench gamma`.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector, SVector, Vector3};
use num_dual::{Dual2_64, Dual64};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::{gamma_jacobian, state};
use shapeplan_cart_pole::CartPole;
use shapeplan_core::{Body, Mechanism, ShapeAcceleratedSystem, derived_gamma, vee};
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_two_wheeled::TwoWheeled;
use std::hint::black_box;

fn bench_system<Sys, const NX: usize, const NS: usize, const N: usize, const D: usize>(
    c: &mut Criterion,
    sys: &Sys,
) where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let [qs, qsd, qsdd] = state::<NS>();
    let name = sys.name();
    let mut g = c.benchmark_group(format!("gamma/{name}"));
    g.bench_function("value", |b| {
        b.iter(|| {
            sys.gamma(black_box(&qs), black_box(&qsd), black_box(&qsdd))
                .unwrap()
        })
    });
    g.bench_function("derived-value", |b| {
        b.iter(|| derived_gamma(sys, black_box(&qs), black_box(&qsd), black_box(&qsdd)).unwrap())
    });
    g.bench_function("jacobian", |b| {
        b.iter(|| gamma_jacobian::<Sys, NX, NS, N, D>(sys, black_box(&[qs, qsd, qsdd])))
    });
    let (qs_d, qsd_d, qsdd_d) = (
        DVector::from_column_slice(qs.as_slice()),
        DVector::from_column_slice(qsd.as_slice()),
        DVector::from_column_slice(qsdd.as_slice()),
    );
    // The dynamic variant must agree with the static one before it is timed.
    let want = derived_gamma(sys, &qs, &qsd, &qsdd).unwrap();
    let got = dynamic::gamma(sys, NX, &qs_d, &qsd_d, &qsdd_d);
    assert!(
        (got - DVector::from_column_slice(want.as_slice())).amax() < 1e-9 * want.amax().max(1.0)
    );
    g.bench_function("dynamic-value", |b| {
        b.iter(|| dynamic::gamma(sys, NX, black_box(&qs_d), &qsd_d, &qsdd_d))
    });
    g.finish();
}

mod dynamic {
    //! Γ with run-time dimensions (see the file's doc comment).
    use super::*;

    pub fn gamma<M: Mechanism<N>, const N: usize>(
        mech: &M,
        nx: usize,
        qs: &DVector<f64>,
        qsd: &DVector<f64>,
        qsdd: &DVector<f64>,
    ) -> DVector<f64> {
        let n = nx + qs.len();
        let full =
            |v: &DVector<f64>| DVector::from_fn(n, |i, _| if i < nx { 0.0 } else { v[i - nx] });
        let (q, qd, qdd) = (full(qs), full(qsd), full(qsdd));
        let gz = Vector3::new(0.0, 0.0, mech.gravity());
        // Pass 1: loads m(p̈ + g ẑ) and I ω̇ + ω × I ω along the time jet.
        let jet = SVector::<Dual2_64, N>::from_fn(|i, _| Dual2_64::new(q[i], qd[i], qdd[i]));
        let mut loads: Vec<(Vector3<f64>, Vector3<f64>)> = Vec::new();
        mech.for_each_body(&jet, |body| {
            let acc = |p: &Vector3<Dual2_64>| p.map(|x| x.v2);
            loads.push(match body {
                Body::Point { mass, position } => ((acc(&position) + gz) * mass, Vector3::zeros()),
                Body::Rigid {
                    mass,
                    inertia,
                    position,
                    rotation,
                } => {
                    let (r, rd, rdd) = (
                        rotation.map(|x| x.re),
                        rotation.map(|x| x.v1),
                        rotation.map(|x| x.v2),
                    );
                    let w = vee(&(r.transpose() * rd));
                    let wd = vee(&(rd.transpose() * rd + r.transpose() * rdd));
                    (
                        (acc(&position) + gz) * mass,
                        inertia * wd + w.cross(&(inertia * w)),
                    )
                }
                Body::RollingBall {
                    mass,
                    inertia,
                    radius,
                    center,
                } => {
                    let a = acc(&center);
                    let k = inertia / (radius * radius);
                    (
                        (a + gz) * mass + Vector3::new(a.x * k, a.y * k, 0.0),
                        Vector3::zeros(),
                    )
                }
            });
        });
        // Pass 2: one Dual64 pass per direction gives column i of every body's Jacobians.
        let nb = loads.len();
        let mut jv = vec![DMatrix::<f64>::zeros(3, n); nb];
        let mut jw = vec![DMatrix::<f64>::zeros(3, n); nb];
        let mut dm: Vec<(DMatrix<f64>, DMatrix<f64>)> = Vec::new();
        for i in 0..n {
            let seeded = SVector::<Dual64, N>::from_fn(|j, _| {
                Dual64::new(q[j], if i == j { 1.0 } else { 0.0 })
            });
            let mut k = 0;
            mech.for_each_body(&seeded, |body| {
                let (p, w, lin, rot) = match body {
                    Body::Point { mass, position } => (
                        position,
                        None,
                        DMatrix::from_diagonal_element(3, 3, mass),
                        DMatrix::zeros(3, 3),
                    ),
                    Body::Rigid {
                        mass,
                        inertia,
                        position,
                        rotation,
                    } => {
                        let w =
                            vee(&(rotation.map(|x| x.re).transpose() * rotation.map(|x| x.eps)));
                        (
                            position,
                            Some(w),
                            DMatrix::from_diagonal_element(3, 3, mass),
                            DMatrix::from_column_slice(3, 3, inertia.as_slice()),
                        )
                    }
                    Body::RollingBall {
                        mass,
                        inertia,
                        radius,
                        center,
                    } => {
                        let k = inertia / (radius * radius);
                        (
                            center,
                            None,
                            DMatrix::from_diagonal(&DVector::from_vec(vec![
                                mass + k,
                                mass + k,
                                mass,
                            ])),
                            DMatrix::zeros(3, 3),
                        )
                    }
                };
                jv[k].set_column(i, &p.map(|x| x.eps));
                if let Some(w) = w {
                    jw[k].set_column(i, &w);
                }
                if i == 0 {
                    dm.push((lin, rot));
                }
                k += 1;
            });
        }
        let mut m = DMatrix::<f64>::zeros(n, n);
        let mut r = DVector::<f64>::zeros(n);
        for b in 0..nb {
            let (lin, rot) = &dm[b];
            m += jv[b].transpose() * lin * &jv[b] + jw[b].transpose() * rot * &jw[b];
            r += jv[b].transpose() * DVector::from_column_slice(loads[b].0.as_slice())
                + jw[b].transpose() * DVector::from_column_slice(loads[b].1.as_slice());
        }
        let su = n - nx;
        let m_sux = m.view((su, 0), (nx, nx)).into_owned();
        let rhs = -r.rows(su, nx).into_owned();
        m_sux
            .lu()
            .solve(&rhs)
            .expect("M_sux invertible near the origin")
    }
}

fn gamma(c: &mut Criterion) {
    bench_system::<_, 1, 1, 2, 3>(c, &CartPole::default());
    bench_system::<_, 1, 1, 2, 3>(c, &PlanarBallbot::default());
    bench_system::<_, 2, 2, 4, 6>(c, &Ballbot::default());
    bench_system::<_, 2, 6, 8, 18>(c, &BallbotArms::default());
    bench_system::<_, 1, 1, 2, 3>(c, &TwoWheeled::default());
}

criterion_group!(benches, gamma);
criterion_main!(benches);
