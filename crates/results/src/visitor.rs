//! Running generic code on a system chosen at run time (Drake's `SystemVisitor`): the registry
//! builds the concrete, statically sized system and hands it to the visitor, so every command
//! is written once, generic over [`ShapeAcceleratedSystem`], and works on every system. The
//! trait names no system; the registry (`shapeplan_problem::registry`), which depends on every
//! system, does the visiting.

use shapeplan_core::ShapeAcceleratedSystem;

/// Code to run on one system, whichever the user chose. The registry calls
/// [`SystemVisitor::visit`] with the concrete system type, so the body is ordinary generic
/// code (monomorphised per system, fixed-size inside) and no system name is matched on.
///
/// ```
/// use shapeplan_core::ShapeAcceleratedSystem;
/// use shapeplan_results::SystemVisitor;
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
/// // The registry runs it on the system a user chose (`shapeplan_problem::Visit`):
/// // `registry::BALLBOT_ARMS.visit(None, &[], ShapeCount)` is 6.
/// ```
pub trait SystemVisitor {
    /// What the visit returns.
    type Output;

    /// Runs on `sys`, a system with `n_x = NX`, `n_s = NS`, `n = N`.
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>;
}
