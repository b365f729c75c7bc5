//! Link `Gearbox.so` with the FMI version script so that it exports exactly the FMI 2.0 functions.

fn main() {
    let map = concat!(env!("CARGO_MANIFEST_DIR"), "/crates/fmi-layer/fmi2.map");
    println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={map}");
    println!("cargo:rerun-if-changed={map}");
    println!("cargo:rerun-if-changed=build.rs");
}
