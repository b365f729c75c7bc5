//! The FMI 3.0 front: the C ABI of FMI 3.0 (Model Exchange and Co-Simulation in one binary),
//! its export macro and its `modelDescription.xml`. Everything here is FMI-3-specific types,
//! names and schema; the behaviour lives in the version-independent core ([`crate::instance`]).

pub mod abi;
mod export;
pub mod xml;

pub use export::EXPORTED_FUNCTIONS;
pub use xml::model_description_xml;
