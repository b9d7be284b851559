//! # shapeplan-view
//!
//! A plan or a simulation as one self-contained HTML page that shows the robot move: a side
//! view (x, z) and a top view (x, y) on a canvas, the floor, the desired, planned and
//! simulated paths as trails, play/pause, speed, a time slider, a `#t=SECONDS` fragment, and
//! readouts of time, position, lean and arm angles against their linear-region bounds
//! (Sec. IV-E) and the floor-contact lean, and for simulations the compensation shapes and
//! inputs. No network, no CDN: the script and the data are inline.
//!
//! The robot is drawn from its own body description: the registry builds the motion's system
//! and [`SceneOf`] (a [`SystemVisitor`](shapeplan_problem::SystemVisitor)) places the shapes of
//! its [`appearance`](shapeplan_core::ShapeAcceleratedSystem::appearance) at every sample, so
//! no system has drawing code. docs/animation.md.
//!
//! ```
//! use shapeplan_problem::Problem;
//! use shapeplan_view::{Motion, animation};
//!
//! let planned = Problem::default().plan().unwrap(); // Table II on the ballbot
//! let file = animation(&Motion::from_planned(&planned, "table2").unwrap()).unwrap();
//! assert_eq!(file.name, "animation.html");
//! assert!(file.contents.starts_with("<!DOCTYPE html>"));
//! // Self-contained: nothing is fetched from anywhere.
//! assert!(!file.contents.contains("src=\"http") && !file.contents.contains("<link"));
//! ```

#![warn(missing_docs)]

pub mod error;
pub mod html;
pub mod motion;
pub mod read;
pub mod scene;

pub use error::ViewError;
pub use motion::{Kind, Motion};
pub use scene::{Scene, SceneOf};

use shapeplan_report::File;

/// The file name the commands write.
pub const FILE_NAME: &str = "animation.html";

/// The scene of a motion, computed on its system (which the registry builds from the motion's
/// [`SystemChoice`](shapeplan_problem::SystemChoice)).
pub fn scene(motion: &Motion) -> Result<Scene, ViewError> {
    html::check(motion)?;
    motion.system.visit(SceneOf(motion))?
}

/// The page of a motion, as [`FILE_NAME`].
pub fn animation(motion: &Motion) -> Result<File, ViewError> {
    let scene = scene(motion)?;
    Ok(File::new(FILE_NAME, html::page(motion, &scene)))
}
