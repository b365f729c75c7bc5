//! Files an FMU carries in its `resources/` folder besides its binary.
//!
//! `Controller.fmu` bundles NREL's ROSCO as its default controller: `libdiscon.so` and the
//! runtime libraries of ROSCO's PyPI wheel (`rosco.libs/`, found by the library's
//! `RPATH $ORIGIN/../../rosco.libs`, so the wheel's layout is kept), ROSCO's licence, and the
//! `DISCON.IN` and `Cp_Ct_Cq.txt` that `controller/tune.py` wrote for this turbine. The wheel
//! is taken from the project venv (`./scripts/venv.sh` installs it), or from the
//! `site-packages` folder named by `ROSCO_SITE_PACKAGES`.

use std::path::{Path, PathBuf};

type Result<T = ()> = std::result::Result<T, String>;

/// `(path inside the archive, bytes)`.
pub type Entry = (String, Vec<u8>);

/// No resources.
pub fn none(_root: &Path) -> Result<Vec<Entry>> {
    Ok(Vec::new())
}

/// The `site-packages` folder that holds the `rosco` wheel.
fn rosco_site_packages(root: &Path) -> Result<PathBuf> {
    if let Some(p) = std::env::var_os("ROSCO_SITE_PACKAGES") {
        return Ok(PathBuf::from(p));
    }
    let lib = root.join(".venv/lib");
    let found = std::fs::read_dir(&lib).ok().and_then(|d| {
        d.flatten()
            .map(|e| e.path().join("site-packages"))
            .find(|p| p.join(controller::fmu::BUNDLED_LIBRARY).is_file())
    });
    found.ok_or_else(|| {
        format!(
            "Controller.fmu bundles ROSCO's libdiscon.so from the rosco package, not found under {}/python*/site-packages: run ./scripts/venv.sh (or set ROSCO_SITE_PACKAGES)",
            lib.display()
        )
    })
}

fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// The resources of `Controller.fmu`.
pub fn controller(root: &Path) -> Result<Vec<Entry>> {
    let site = rosco_site_packages(root)?;
    let mut out = vec![(
        format!("resources/{}", controller::fmu::BUNDLED_LIBRARY),
        read(&site.join(controller::fmu::BUNDLED_LIBRARY))?,
    )];
    let libs = site.join("rosco.libs");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&libs)
        .map_err(|e| format!("{}: {e}", libs.display()))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file())
        .collect();
    names.sort();
    for p in names {
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        out.push((format!("resources/rosco.libs/{name}"), read(&p)?));
    }
    let licence = std::fs::read_dir(&site)
        .map_err(|e| format!("{}: {e}", site.display()))?
        .flatten()
        .map(|e| e.path())
        .find(|p| {
            p.file_name().is_some_and(|n| {
                n.to_string_lossy().starts_with("rosco-")
                    && n.to_string_lossy().ends_with(".dist-info")
            })
        })
        .map(|d| d.join("licenses/LICENSE"))
        .filter(|p| p.is_file())
        .ok_or_else(|| {
            format!(
                "ROSCO's licence (rosco-*.dist-info/licenses/LICENSE) not found in {}",
                site.display()
            )
        })?;
    out.push(("resources/rosco/LICENSE".into(), read(&licence)?));
    for f in [controller::fmu::BUNDLED_INFILE, "Cp_Ct_Cq.txt"] {
        out.push((
            format!("resources/{f}"),
            read(&root.join("controller").join(f))?,
        ));
    }
    Ok(out)
}
