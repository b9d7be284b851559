//! The one integration-test binary of the `shapeplan` package (ripgrep style): the CLI as a
//! user runs it, and checks across system crates (which may not depend on each other).

mod animation;
mod appearance;
mod bad_input;
mod cli;
mod cross_system;
mod docs_commands;
mod document;
mod golden;
mod interrupt;
mod montecarlo;
mod moving;
mod navigation;
mod plot;
mod replan;
mod settings;
mod stability;
mod sweep;
mod tidy;
mod tutorial;
mod two_wheeled;
