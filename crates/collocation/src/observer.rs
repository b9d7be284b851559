//! Progress of a solve, argmin-style: the driver tells an [`Observer`] of each accepted step
//! and the caller decides what to do with it (the CLI prints a line per step on a terminal).
//! The crate itself writes nothing: [`crate::collocate`] observes with `()`, which does
//! nothing.

use crate::Iteration;

/// Hears of a solve's progress. Every method has a no-op default, so an observer implements
/// what it needs only.
pub trait Observer {
    /// After each accepted SQP step, with its log entry (the same value that ends up in
    /// [`crate::Solution::history`]).
    fn iteration(&mut self, it: &Iteration) {
        let _ = it;
    }
}

/// Observes nothing.
impl Observer for () {}

/// Any `FnMut(&Iteration)` observes each step.
impl<F: FnMut(&Iteration)> Observer for F {
    fn iteration(&mut self, it: &Iteration) {
        self(it)
    }
}

#[cfg(test)]
mod tests {
    use crate::{
        CollocationSettings, Iteration, collocate, collocate_observed, guess::InitialGuess,
    };
    use nalgebra::Vector2;
    use shapeplan_cart_pole::CartPole;
    use shapeplan_trajectory::Trajectory;

    /// The observer hears of every accepted step, in order, as the history records it, and
    /// observing changes nothing in the result.
    #[test]
    fn the_observer_hears_every_accepted_step() {
        let line = Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 0.0), 4.0).unwrap();
        let st = CollocationSettings::default().with_points(21).unwrap();
        let sys = CartPole::default();
        let mut heard: Vec<Iteration> = Vec::new();
        let sol = collocate_observed(
            &sys,
            &line,
            &InitialGuess::Zero,
            &st,
            &mut |it: &Iteration| heard.push(*it),
        )
        .unwrap();
        assert!(!heard.is_empty());
        assert_eq!(heard, sol.history);
        let quiet = collocate(&sys, &line, &InitialGuess::Zero, &st).unwrap();
        assert_eq!(quiet.iterations, sol.iterations);
        assert_eq!(quiet.objective.to_bits(), sol.objective.to_bits());
        assert_eq!(quiet.q, sol.q);
    }
}
