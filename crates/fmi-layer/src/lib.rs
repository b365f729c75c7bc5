//! A strict, model-agnostic FMI 2.0 Co-Simulation layer.
//!
//! A model implements [`Model`] and describes its variables in a table ([`table::Variable`]);
//! [`export_fmi2!`] then expands to the `extern "C"` functions of the standard, and
//! [`model_description_xml`] / [`documentation_html`] write the files of the FMU archive.
//!
//! # A cdylib FMU crate
//! ```ignore
//! // src/lib.rs
//! fmi_layer::export_fmi2!(my_crate::MyModel);
//! ```
//! `Cargo.toml` needs `crate-type = ["cdylib", "rlib"]`. rustc exports only `#[no_mangle]`
//! functions from a cdylib, but that includes those of dependencies (fmi-sys has one); to
//! export exactly the FMI functions, the crate's `build.rs` passes the version script
//! `crates/fmi-layer/fmi2.map` (also [`VERSION_SCRIPT`]) to the linker:
//! ```ignore
//! fn main() {
//!     let map = concat!(env!("CARGO_MANIFEST_DIR"), "/crates/fmi-layer/fmi2.map");
//!     println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={map}");
//!     println!("cargo:rerun-if-changed={map}");
//! }
//! ```
//! (adjust the path to where the crate lives relative to `crates/fmi-layer`). `fmu-build`
//! checks the exported symbols of every packaged binary.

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
pub mod structure;
pub mod table;

pub use check::check_table;
pub use docs::documentation_html;
pub use fmi2::{model_description_xml, EXPORTED_FUNCTIONS, VERSION_SCRIPT};
pub use guid::guid;
pub use model::{Model, ModelError, ModelResult, Severity};
