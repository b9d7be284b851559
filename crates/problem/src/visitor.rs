//! Running generic code on a system chosen at run time (Drake's `SystemVisitor`): the registry
//! builds the concrete, statically sized system and hands it to the visitor, so every command
//! is written once, generic over [`ShapeAcceleratedSystem`], and works on every system.

use shapeplan_core::ShapeAcceleratedSystem;

/// Code to run on one system, whichever the user chose. The registry calls
/// [`SystemVisitor::visit`] with the concrete system type, so the body is ordinary generic
/// code (monomorphised per system, fixed-size inside) and no system name is matched on.
///
/// ```
/// use shapeplan_core::ShapeAcceleratedSystem;
/// use shapeplan_problem::{SystemVisitor, registry};
///
/// /// The number of shape variables of a system.
/// struct ShapeCount;
/// impl SystemVisitor for ShapeCount {
///     type Output = usize;
///     fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, _: &S) -> usize
///     where
///         S: ShapeAcceleratedSystem<NX, NS, N>,
///     {
///         NS
///     }
/// }
/// assert_eq!(registry::BALLBOT_ARMS.visit(None, &[], ShapeCount).unwrap(), 6);
/// ```
pub trait SystemVisitor {
    /// What the visit returns.
    type Output;

    /// Runs on `sys`, a system with `n_x = NX`, `n_s = NS`, `n = N`.
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>;
}
