//! Link `Gearbox.so` with a version script so that it exports exactly the FMI 2.0 functions.

fn main() {
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let path = std::path::Path::new(&out).join("fmi2.map");
    // The value of fmi2_slave::VERSION_SCRIPT (a build script cannot use the crate it builds for).
    std::fs::write(&path, "{\n  global:\n    fmi2*;\n  local:\n    *;\n};\n")
        .expect("write the version script");
    println!(
        "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
        path.display()
    );
    println!("cargo:rerun-if-changed=build.rs");
}
