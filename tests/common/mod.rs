//! What the importer-side tests share: the FMU archives under test, packaged from the current
//! sources by the packager itself, once per test binary: `fmu-build --only gearbox-fmu` with
//! `FMU_PLATFORMS=linux` into `target/fmu-tests/` (the host's binary only; `target/fmu/` keeps the
//! full archives), with every check the packager makes of a distributed archive. So a plain
//! `cargo test` in a fresh clone needs nothing built first.

use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

/// The folder holding `Gearbox.fmu` (FMI 2.0) and `fmi3/Gearbox.fmu` (FMI 3.0) under test.
pub fn archives() -> PathBuf {
    static BUILT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    BUILT
        .get_or_init(|| {
            let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
            let target = std::env::var_os("CARGO_TARGET_DIR")
                .map(PathBuf::from)
                .unwrap_or_else(|| root.join("target"));
            let out = target.join("fmu-tests");
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let status = Command::new(&cargo)
                .current_dir(&root)
                .args(["run", "--release", "-q", "-p", "fmu-build", "--"])
                .args(["--only", "gearbox-fmu", "--out-dir"])
                .arg(&out)
                .env("FMU_PLATFORMS", "linux")
                .status()
                .map_err(|e| format!("cannot run {cargo}: {e}"))?;
            if !status.success() {
                return Err(format!(
                    "FMU_PLATFORMS=linux cargo run --release -p fmu-build -- --only gearbox-fmu \
                     --out-dir {} failed ({status})",
                    out.display()
                ));
            }
            Ok(out)
        })
        .clone()
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The FMI 2.0 archive under test.
#[allow(dead_code)]
pub fn fmi2_archive() -> PathBuf {
    archives().join("Gearbox.fmu")
}

/// The FMI 3.0 archive under test.
#[allow(dead_code)]
pub fn fmi3_archive() -> PathBuf {
    archives().join("fmi3").join("Gearbox.fmu")
}
