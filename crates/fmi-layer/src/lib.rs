//! A strict, model-agnostic FMI layer: FMI 2.0 and FMI 3.0, Co-Simulation and Model Exchange,
//! from one variable table and one model.
//!
//! A model implements [`Model`] and describes its variables in a table ([`table::Variable`],
//! [`variable_table!`]) and its continuous states in [`table::ModelInfo`]. The layout makes the
//! version split visible:
//! - the version-independent core: [`table`], [`model`], [`state`] (the state machine of all
//!   four interfaces), [`status`], [`instance`] (an instance and its calls), [`structure`], [`boundary`] (the C boundary: panics, NULL, state masks,
//!   pointers), [`check`], [`guid`](mod@guid), [`docs`], [`bytes`], [`logging`], and the XML elements both
//!   versions share;
//! - [`fmi2`]: the FMI 2.0 C functions, [`export_fmi2!`] and the FMI 2.0 `modelDescription.xml`;
//! - [`fmi3`]: the FMI 3.0 C functions, [`export_fmi3!`] and the FMI 3.0 `modelDescription.xml`.
//!
//! # A cdylib FMU crate
//! ```ignore
//! // src/lib.rs: one binary per FMI version from the same model
//! #[cfg(not(feature = "fmi3"))]
//! fmi_layer::export_fmi2!(my_crate::MyModel);
//! #[cfg(feature = "fmi3")]
//! fmi_layer::export_fmi3!(my_crate::MyModel);
//! ```
//! `Cargo.toml` needs `crate-type = ["cdylib", "rlib"]` and a feature `fmi3 = []`. rustc exports
//! every `#[no_mangle]` function of every dependency from a cdylib (fmi-sys has one); `fmu-build`
//! links each binary, for each platform, with an export list made from [`fmi2::EXPORTED_FUNCTIONS`]
//! or [`fmi3::EXPORTED_FUNCTIONS`], and checks that the binary exports exactly those.

#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

pub mod boundary;
pub mod bytes;
pub mod check;
pub mod docs;
pub mod fmi2;
pub mod fmi3;
pub mod guid;
pub mod instance;
pub mod logging;
mod macros;
pub mod model;
pub mod resources;
pub mod state;
pub mod status;
pub mod structure;
pub mod table;
mod xml;

pub use check::check_table;
pub use docs::documentation_html;
pub use fmi2::{model_description_xml, EXPORTED_FUNCTIONS};
pub use guid::guid;
pub use model::{Model, ModelError, ModelResult, Severity};
