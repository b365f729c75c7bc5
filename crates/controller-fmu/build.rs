//! Link the cdylib with a version script so that it exports exactly the FMI 2.0 functions
//! (see `fmi_layer::VERSION_SCRIPT`).

fn main() {
    // The FMI 3.0 build (`--features fmi3`) exports the fmi3* functions instead.
    let map = if std::env::var_os("CARGO_FEATURE_FMI3").is_some() {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../fmi-layer/fmi3.map")
    } else {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../fmi-layer/fmi2.map")
    };
    println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={map}");
    println!("cargo:rerun-if-changed={map}");
}
