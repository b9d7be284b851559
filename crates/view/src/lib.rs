//! # shapeplan-view
//!
//! A plan or a simulation as one self-contained HTML page that shows the robot move: a side
//! view (x, z) and a top view (x, y) on a canvas, the floor, the desired, planned and
//! simulated paths as trails, play/pause, speed, a time slider, a `#t=SECONDS` fragment, and
//! readouts of time, position, lean and arm angles against their linear-region bounds
//! (Sec. IV-E) and the floor-contact lean, and for simulations the compensation shapes and
//! inputs. No network, no CDN: the script and the data are inline.
//!
//! The robot is drawn from its own body description: the motion's system (its
//! [`SystemChoice`](shapeplan_results::SystemChoice)) places the shapes of its
//! [`appearance`](shapeplan_core::ShapeAcceleratedSystem::appearance) at every sample
//! ([`SystemChoice::place`](shapeplan_results::SystemChoice::place)), so no system has drawing
//! code, and this crate depends on no system (the registry's list of systems is given to the
//! readers and constructors that find a system by name). docs/animation.md.
//!
//! ```
//! use shapeplan_problem::{Problem, registry};
//! use shapeplan_view::{Motion, animation};
//!
//! let planned = Problem::default().plan().unwrap(); // Table II on the ballbot
//! let motion = Motion::from_planned(&planned, "table2", registry::SYSTEMS).unwrap();
//! let file = animation(&motion).unwrap();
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

/// The scene of a motion, computed on its system (built from the motion's
/// [`SystemChoice`](shapeplan_results::SystemChoice), its appearance placed at every sample).
pub fn scene(motion: &Motion) -> Result<Scene, ViewError> {
    html::check(motion)?;
    // The system is built first (an unknown preset or parameter is its own error), then the
    // motion's arrays are checked against its sizes, then every sample is placed.
    let entry = motion.system.entry;
    motion.system.info()?;
    scene::check(motion, entry.name, entry.dims)?;
    Ok(scene::scene_of(motion, motion.system.place(&motion.q)?))
}

/// The page of a motion, as [`FILE_NAME`].
pub fn animation(motion: &Motion) -> Result<File, ViewError> {
    let scene = scene(motion)?;
    Ok(File::new(FILE_NAME, html::page(motion, &scene)))
}
