//! Link the cdylib with a version script so that it exports exactly the FMI 2.0 functions
//! (see `fmi_layer::VERSION_SCRIPT`).

fn main() {
    let map = concat!(env!("CARGO_MANIFEST_DIR"), "/../fmi-layer/fmi2.map");
    println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={map}");
    println!("cargo:rerun-if-changed={map}");
}
