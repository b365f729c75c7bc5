//! `fmu-build`: builds each FMU crate's cdylib in release mode and writes
//! `target/fmu/<ModelIdentifier>.fmu` with `modelDescription.xml`, `documentation/index.html`
//! and `binaries/linux64/<ModelIdentifier>.so`, then reads the archive back and checks it.
//!
//! Usage: `cargo run -p fmu-build --release [-- [--only <crate>] [--check-committed | --update-committed]]`
//! - `--only <crate>`: package only that crate;
//! - `--check-committed`: fail when a committed `modelDescription.xml` differs from the table;
//! - `--update-committed`: rewrite the committed files from the table.
//!
//! After the FMUs it writes the co-simulation system of `src/system.rs` as
//! `target/fmu/OspSystemStructure.xml` (libcosim) and `target/fmu/Drivetrain.ssp` (SSP 1.0,
//! fmpy) and reads both back.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

mod resources;
mod system;

use fmi_layer::{check_table, documentation_html, guid, model_description_xml, Model};

/// One FMU to package.
struct Fmu {
    /// Cargo package name of the cdylib crate.
    crate_name: &'static str,
    /// `modelIdentifier`.
    model_identifier: fn() -> &'static str,
    /// `modelDescription.xml`.
    xml: fn() -> String,
    /// `documentation/index.html`.
    docs: fn() -> String,
    /// The GUID.
    guid: fn() -> String,
    /// Table consistency check.
    check: fn() -> std::result::Result<(), Vec<String>>,
    /// The FMI 3.0 `modelDescription.xml`.
    xml3: fn() -> String,
    /// The FMI 3.0 `documentation/index.html`.
    docs3: fn() -> String,
    /// The committed copy of `modelDescription.xml`, relative to the workspace root.
    committed_xml: Option<&'static str>,
    /// Files under `resources/` (paths inside the archive), given the workspace root.
    resources: fn(&Path) -> Result<Vec<resources::Entry>>,
}

/// What differs between the FMI versions an FMU is packaged for: everything else (the model,
/// its table, the checks) is the same.
struct Version {
    /// `2.0` or `3.0`, for messages.
    name: &'static str,
    /// Cargo features that make the cdylib export this version's functions.
    features: &'static [&'static str],
    /// The functions the binary must export, and nothing else.
    exports: &'static [&'static str],
    /// Platform directory of the Linux x86_64 binary under `binaries/`.
    linux_dir: &'static str,
    /// Subdirectory of `target/fmu/` for the archives ("" for the top level).
    out_subdir: &'static str,
    /// The attribute that carries the GUID / instantiation token in the XML.
    token_attribute: &'static str,
    /// The XML and the documentation of an FMU in this version.
    xml: fn(&Fmu) -> String,
    docs: fn(&Fmu) -> String,
}

/// FMI 2.0 (the archives in `target/fmu/`) and FMI 3.0 (`target/fmu/fmi3/`).
static VERSIONS: [Version; 2] = [
    Version {
        name: "2.0",
        features: &[],
        exports: &fmi_layer::fmi2::EXPORTED_FUNCTIONS,
        linux_dir: "linux64",
        out_subdir: "",
        token_attribute: "guid",
        xml: |f| (f.xml)(),
        docs: |f| (f.docs)(),
    },
    Version {
        name: "3.0",
        features: &["fmi3"],
        exports: &fmi_layer::fmi3::EXPORTED_FUNCTIONS,
        linux_dir: "x86_64-linux",
        out_subdir: "fmi3",
        token_attribute: "instantiationToken",
        xml: |f| (f.xml3)(),
        docs: |f| (f.docs3)(),
    },
];

fn identifier<M: Model>() -> &'static str {
    M::info().model_identifier
}

impl Fmu {
    fn of<M: Model>(crate_name: &'static str, committed_xml: Option<&'static str>) -> Fmu {
        Fmu {
            crate_name,
            model_identifier: identifier::<M>,
            xml: model_description_xml::<M>,
            docs: documentation_html::<M>,
            xml3: fmi_layer::fmi3::model_description_xml::<M>,
            docs3: fmi_layer::docs::documentation_html_fmi3::<M>,
            guid: guid::<M>,
            check: check_table::<M>,
            committed_xml,
            resources: resources::none,
        }
    }

    fn with_resources(mut self, resources: fn(&Path) -> Result<Vec<resources::Entry>>) -> Fmu {
        self.resources = resources;
        self
    }
}

/// The FMUs of the workspace.
fn fmus() -> Vec<Fmu> {
    vec![
        Fmu::of::<gearbox::fmi2::GearboxFmu>(
            "gearbox",
            Some("modelDescription/modelDescription.xml"),
        ),
        Fmu::of::<rotor::fmi2::RotorFmu>("rotor-fmu", None),
        Fmu::of::<generator::fmi2::GeneratorFmu>("generator-fmu", None),
        Fmu::of::<controller::fmi2::ControllerFmu>("controller-fmu", None)
            .with_resources(resources::controller),
    ]
}

type Result<T = ()> = std::result::Result<T, String>;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn build_cdylib(root: &Path, crate_name: &str, features: &[&str]) -> Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.current_dir(root)
        .args(["build", "--release", "-p", crate_name, "--lib"]);
    if !features.is_empty() {
        cmd.args(["--features", &features.join(",")]);
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {cargo}: {e}"))?;
    if !status.success() {
        return Err(format!(
            "cargo build --release -p {crate_name} --lib failed ({status})"
        ));
    }
    let so = target_dir(root)
        .join("release")
        .join(format!("lib{}.so", crate_name.replace('-', "_")));
    if !so.is_file() {
        return Err(format!("{} was not built", so.display()));
    }
    Ok(so)
}

/// The dynamic symbols a shared library defines (`nm -D --defined-only`).
fn exported_symbols(so: &Path) -> Result<Vec<String>> {
    let out = Command::new("nm")
        .args(["-D", "--defined-only", "--format=posix"])
        .arg(so)
        .output()
        .map_err(|e| format!("cannot run nm: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "nm failed on {}: {}",
            so.display(),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(|s| s.split('@').next().unwrap_or(s).to_string())
        .collect())
}

fn check_exports(so: &Path, exports: &[&str]) -> Result {
    let syms = exported_symbols(so)?;
    let missing: Vec<&str> = exports
        .iter()
        .copied()
        .filter(|f| !syms.iter().any(|s| s == f))
        .collect();
    let extra: Vec<&String> = syms
        .iter()
        .filter(|s| !exports.contains(&s.as_str()))
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "{} does not export {}",
            so.display(),
            missing.join(", ")
        ));
    }
    if !extra.is_empty() {
        return Err(format!(
            "{} exports symbols besides the FMI functions: {:?} (see crates/fmi-layer/fmi*.map)",
            so.display(),
            extra
        ));
    }
    Ok(())
}

fn write_fmu(
    path: &Path,
    dir: &str,
    id: &str,
    xml: &str,
    docs: &str,
    so: &[u8],
    extra: &[resources::Entry],
) -> Result {
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflate = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/{dir}/{id}.so"), so),
        ("documentation/index.html".into(), docs.as_bytes()),
    ];
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), deflate)
            .map_err(|e| format!("{}: {name}: {e}", path.display()))?;
        zip.write_all(bytes)
            .map_err(|e| format!("{}: {name}: {e}", path.display()))?;
    }
    for (name, bytes) in extra {
        zip.start_file(name.as_str(), deflate)
            .map_err(|e| format!("{}: {name}: {e}", path.display()))?;
        zip.write_all(bytes)
            .map_err(|e| format!("{}: {name}: {e}", path.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}

fn read_entry(archive: &mut zip::ZipArchive<std::fs::File>, name: &str) -> Result<Vec<u8>> {
    let mut f = archive
        .by_name(name)
        .map_err(|e| format!("entry {name} missing: {e}"))?;
    let mut v = Vec::new();
    f.read_to_end(&mut v)
        .map_err(|e| format!("entry {name}: {e}"))?;
    Ok(v)
}

/// Read the archive back: entries present, XML and docs equal to the table's, the GUID in the
/// XML equal to the binary's, every FMI function exported and nothing else.
fn verify_fmu(
    path: &Path,
    fmu: &Fmu,
    v: &Version,
    tmp: &Path,
    extra: &[resources::Entry],
) -> Result {
    let id = (fmu.model_identifier)();
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    let so_name = format!("binaries/{}/{id}.so", v.linux_dir);
    let mut names: Vec<String> = archive
        .file_names()
        .map(|n| {
            n.map(|n| n.to_string())
                .map_err(|e| format!("{}: {e}", path.display()))
        })
        .collect::<Result<_>>()?;
    names.sort();
    let mut expected = vec![
        "documentation/index.html".to_string(),
        "modelDescription.xml".to_string(),
        so_name.clone(),
    ];
    expected.extend(extra.iter().map(|(n, _)| n.clone()));
    expected.sort();
    if names != expected {
        return Err(format!(
            "{}: entries {names:?}, expected {expected:?}",
            path.display()
        ));
    }
    let xml = String::from_utf8(read_entry(&mut archive, "modelDescription.xml")?)
        .map_err(|_| "modelDescription.xml is not UTF-8".to_string())?;
    if xml != (v.xml)(fmu) {
        return Err(format!(
            "{}: modelDescription.xml differs from the table",
            path.display()
        ));
    }
    let guid = (fmu.guid)();
    if !xml.contains(&format!("{}=\"{guid}\"", v.token_attribute)) {
        return Err(format!(
            "{}: modelDescription.xml does not carry {} {guid}",
            path.display(),
            v.token_attribute
        ));
    }
    if read_entry(&mut archive, "documentation/index.html")? != (v.docs)(fmu).into_bytes() {
        return Err(format!(
            "{}: documentation/index.html differs",
            path.display()
        ));
    }
    for (name, bytes) in extra {
        if &read_entry(&mut archive, name)? != bytes {
            return Err(format!("{}: {name} differs", path.display()));
        }
    }
    let so = read_entry(&mut archive, &so_name)?;
    let extracted = tmp.join(format!("{id}.so"));
    std::fs::write(&extracted, &so).map_err(|e| format!("{}: {e}", extracted.display()))?;
    check_exports(&extracted, v.exports)?;
    Ok(())
}

fn committed(root: &Path, fmu: &Fmu, update: bool) -> Result {
    let Some(rel) = fmu.committed_xml else {
        return Ok(());
    };
    let path = root.join(rel);
    let xml = (fmu.xml)();
    if update {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(&path, xml).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
        return Ok(());
    }
    let on_disk = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    if on_disk != xml {
        return Err(format!(
            "{} differs from the table of {}; run `cargo run -p fmu-build --release -- --update-committed`",
            path.display(),
            fmu.crate_name
        ));
    }
    println!("{} matches the table", path.display());
    Ok(())
}

fn package(root: &Path, fmu: &Fmu, v: &Version) -> Result<PathBuf> {
    (fmu.check)().map_err(|p| {
        format!(
            "{}: inconsistent variable table:\n  {}",
            fmu.crate_name,
            p.join("\n  ")
        )
    })?;
    let id = (fmu.model_identifier)();
    let so_path = build_cdylib(root, fmu.crate_name, v.features)?;
    check_exports(&so_path, v.exports)
        .map_err(|e| format!("FMI {} binary of {}: {e}", v.name, fmu.crate_name))?;
    let so = std::fs::read(&so_path).map_err(|e| format!("{}: {e}", so_path.display()))?;
    let out_dir = target_dir(root).join("fmu").join(v.out_subdir);
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let fmu_path = out_dir.join(format!("{id}.fmu"));
    let extra = (fmu.resources)(root)?;
    write_fmu(
        &fmu_path,
        v.linux_dir,
        id,
        &(v.xml)(fmu),
        &(v.docs)(fmu),
        &so,
        &extra,
    )?;
    let tmp = out_dir.join(format!(".{id}.check"));
    std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let verified = verify_fmu(&fmu_path, fmu, v, &tmp, &extra);
    let _ = std::fs::remove_dir_all(&tmp);
    verified?;
    Ok(fmu_path)
}

fn run() -> Result {
    let mut only = None;
    let (mut check, mut update) = (false, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--only" => only = Some(args.next().ok_or("--only needs a crate name")?),
            "--check-committed" => check = true,
            "--update-committed" => update = true,
            "-h" | "--help" => {
                println!(
                    "usage: fmu-build [--only <crate>] [--check-committed | --update-committed]"
                );
                return Ok(());
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    let root = workspace_root();
    let all = fmus();
    let selected: Vec<&Fmu> = all
        .iter()
        .filter(|f| match only.as_deref() {
            Some(o) => o == f.crate_name,
            None => true,
        })
        .collect();
    if selected.is_empty() {
        return Err(format!("no FMU crate named {}", only.unwrap_or_default()));
    }
    for fmu in selected {
        if check || update {
            committed(&root, fmu, update)?;
            continue;
        }
        // FMI 3.0 first, so that the last build of each cdylib is the default (FMI 2.0) one
        // that the Rust tests load from target/release.
        for v in VERSIONS.iter().rev() {
            let path = package(&root, fmu, v)?;
            println!(
                "{} (FMI {}): {} ({})",
                fmu.crate_name,
                v.name,
                path.display(),
                (fmu.guid)()
            );
        }
    }
    if check || update {
        return system::SYSTEMS.iter().try_for_each(|s| s.check());
    }
    // The system files embed or reference every FMU: write them when all are packaged (with
    // `--only`, the others from an earlier run).
    let out_dir = target_dir(&root).join("fmu");
    for sys in system::SYSTEMS {
        let (osp, ssp) = system::package(sys, &out_dir)?;
        println!("system: {} and {}", osp.display(), ssp.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
