//! `fmu-build`: builds each FMU crate's cdylib for every platform in release mode and writes
//! `target/fmu/<ModelIdentifier>.fmu` with `modelDescription.xml`, `documentation/index.html`
//! and `binaries/{linux64,win64,darwin64}/<ModelIdentifier>.{so,dll,dylib}`, checks every
//! binary (exports, imports, Mach-O headers: `src/exports.rs`), then reads the archive back and
//! checks it again. Targets, FMI versions and their platform directories: `src/platform.rs`.
//!
//! Usage: `cargo run -p fmu-build --release [-- [--only <crate>] [--out-dir <dir>] [--check-committed | --update-committed]]`
//! - `--only <crate>`: package only that crate;
//! - `--out-dir <dir>`: write the archives there instead of `target/fmu/` (no system files
//!   with `--only`);
//! - `--check-committed`: fail when a committed `modelDescription.xml` differs from the table;
//! - `--update-committed`: rewrite the committed files from the table.
//!
//! `FMU_PLATFORMS=linux` (or `windows`, `darwin`, comma-separated) restricts a developer's build;
//! the archives then say so on the console. By default every platform is built, and a missing
//! tool is an error.
//!
//! After the FMUs it writes the co-simulation system of `src/system.rs` as
//! `target/fmu/OspSystemStructure.xml` (libcosim) and `target/fmu/Drivetrain.ssp` (SSP 1.0,
//! fmpy) and reads both back.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod exports;
mod platform;
mod resources;
mod system;
mod target;

use fmi_layer::{check_table, documentation_html, guid, model_description_xml, Model};
use platform::{FmiVersion, Toolchain, FMI2, FMI3};
use target::Os;

/// The description files of one FMI version of an FMU.
struct Variant {
    /// The FMI version: exports and platform directories.
    version: &'static FmiVersion,
    /// `modelDescription.xml`.
    xml: fn() -> String,
    /// `documentation/index.html`.
    docs: fn() -> String,
    /// The GUID (FMI 2) or instantiation token (FMI 3).
    guid: fn() -> String,
}

/// One FMU to package.
struct Fmu {
    /// Cargo package name of the cdylib crate.
    crate_name: &'static str,
    /// `modelIdentifier`.
    model_identifier: fn() -> &'static str,
    /// Table consistency check.
    check: fn() -> std::result::Result<(), Vec<String>>,
    /// The committed copy of the FMI 2.0 `modelDescription.xml`, relative to the workspace root.
    committed_xml: Option<&'static str>,
    /// Its FMI versions; the first is FMI 2.0.
    variants: Vec<Variant>,
    /// Files under `resources/` (paths inside the archive), given the workspace root.
    resources: fn(&Path) -> Result<Vec<resources::Entry>>,
    /// The operating systems it is built for (`None`: every one).
    only_oses: Option<&'static [Os]>,
}

fn identifier<M: Model>() -> &'static str {
    M::info().model_identifier
}

impl Fmu {
    fn of<M: Model>(crate_name: &'static str, committed_xml: Option<&'static str>) -> Fmu {
        Fmu {
            crate_name,
            model_identifier: identifier::<M>,
            check: check_table::<M>,
            committed_xml,
            variants: vec![
                Variant {
                    version: &FMI2,
                    xml: model_description_xml::<M>,
                    docs: documentation_html::<M>,
                    guid: guid::<M>,
                },
                Variant {
                    version: &FMI3,
                    xml: fmi_layer::fmi3::model_description_xml::<M>,
                    docs: fmi_layer::docs::documentation_html_fmi3::<M>,
                    guid: guid::<M>,
                },
            ],
            resources: resources::none,
            only_oses: None,
        }
    }

    fn with_resources(mut self, resources: fn(&Path) -> Result<Vec<resources::Entry>>) -> Fmu {
        self.resources = resources;
        self
    }

    fn only_on(mut self, oses: &'static [Os]) -> Fmu {
        self.only_oses = Some(oses);
        self
    }
}

/// The FMUs of the workspace.
fn fmus() -> Vec<Fmu> {
    vec![
        Fmu::of::<gearbox::fmu::GearboxFmu>(
            "gearbox-fmu",
            Some("modelDescription/modelDescription.xml"),
        ),
        Fmu::of::<rotor::fmu::RotorFmu>("rotor-fmu", None),
        Fmu::of::<generator::fmu::GeneratorFmu>("generator-fmu", None),
        // ROSCO's library comes from its Linux wheel, and the bridge finds its resources with the
        // POSIX loader (dladdr): Controller.fmu is a Linux FMU.
        Fmu::of::<controller::fmu::ControllerFmu>("controller-fmu", None)
            .with_resources(resources::controller)
            .only_on(&[Os::Linux]),
    ]
}

/// Errors are messages that name the file, the tool or the setting and the reason.
type Result<T = ()> = std::result::Result<T, String>;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// cargo's target directory (`CARGO_TARGET_DIR` or `<root>/target`).
pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn write_fmu(
    path: &Path,
    xml: &str,
    docs: &str,
    binaries: &[(String, Vec<u8>)],
    extra: &[resources::Entry],
) -> Result {
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflate = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut entries: Vec<(&str, &[u8])> = vec![("modelDescription.xml", xml.as_bytes())];
    entries.extend(binaries.iter().map(|(n, b)| (n.as_str(), b.as_slice())));
    entries.push(("documentation/index.html", docs.as_bytes()));
    entries.extend(extra.iter().map(|(n, b)| (n.as_str(), b.as_slice())));
    for (name, bytes) in entries {
        zip.start_file(name, deflate)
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

/// One binary of an archive: its entry name and what it is built from.
struct Entry {
    name: String,
    file_name: String,
    binary: &'static platform::Binary,
}

/// Read the archive back: entries present, XML and docs equal to the table's, the GUID in the
/// XML, every binary exporting every FMI function and nothing else (and the platform checks
/// of [`exports::check_binary`]).
fn verify_fmu(
    path: &Path,
    variant: &Variant,
    binaries: &[Entry],
    extra: &[resources::Entry],
    tools: &exports::Tools,
    tmp: &Path,
) -> Result {
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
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
    ];
    expected.extend(binaries.iter().map(|b| b.name.clone()));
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
    if xml != (variant.xml)() {
        return Err(format!(
            "{}: modelDescription.xml differs from the table",
            path.display()
        ));
    }
    let guid = (variant.guid)();
    if !xml.contains(&format!("\"{guid}\"")) {
        return Err(format!(
            "{}: modelDescription.xml does not carry GUID {guid}",
            path.display()
        ));
    }
    if read_entry(&mut archive, "documentation/index.html")? != (variant.docs)().into_bytes() {
        return Err(format!(
            "{}: documentation/index.html differs",
            path.display()
        ));
    }
    for (name, bytes) in extra {
        if read_entry(&mut archive, name)? != *bytes {
            return Err(format!("{}: {name} differs", path.display()));
        }
    }
    for b in binaries {
        let bytes = read_entry(&mut archive, &b.name)?;
        let dir = tmp.join(b.binary.dir);
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let extracted = dir.join(&b.file_name);
        std::fs::write(&extracted, &bytes).map_err(|e| format!("{}: {e}", extracted.display()))?;
        exports::check_binary(
            tools,
            &extracted,
            &b.file_name,
            b.binary.targets,
            variant.version.exports,
        )
        .map_err(|e| format!("{}: {}: {e}", path.display(), b.name))?;
    }
    Ok(())
}

fn committed(root: &Path, fmu: &Fmu, update: bool) -> Result {
    let Some(rel) = fmu.committed_xml else {
        return Ok(());
    };
    let path = root.join(rel);
    let xml = (fmu.variants[0].xml)();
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

/// Builds the binaries of one FMI version of `fmu` for the selected operating systems, checks
/// each, writes the archive and reads it back. Returns the archive and its binaries' entries.
fn package_variant(
    root: &Path,
    out_root: &Path,
    fmu: &Fmu,
    variant: &Variant,
    toolchain: &Toolchain,
    oses: &[Os],
) -> Result<(PathBuf, Vec<String>)> {
    let id = (fmu.model_identifier)();
    let version = variant.version;
    let work = target_dir(root)
        .join("fmu-build")
        .join(fmu.crate_name)
        .join(version.version);
    let mut binaries = Vec::new();
    let mut entries = Vec::new();
    let mut left_out = Vec::new();
    for binary in version.binaries {
        if !oses.contains(&binary.os()) || fmu.only_oses.is_some_and(|o| !o.contains(&binary.os()))
        {
            left_out.push(binary.dir);
            continue;
        }
        let file_name = format!("{id}.{}", binary.os().extension());
        let mut thin = Vec::new();
        for target in binary.targets {
            thin.push(toolchain.build(root, &work, fmu.crate_name, target, version, &file_name)?);
        }
        let merged = work.join(binary.dir).join(&file_name);
        std::fs::create_dir_all(work.join(binary.dir))
            .map_err(|e| format!("{}: {e}", work.display()))?;
        if thin.len() == 1 {
            std::fs::copy(&thin[0], &merged)
                .map_err(|e| format!("cannot copy {}: {e}", thin[0].display()))?;
        } else {
            toolchain.lipo(&thin, &merged)?;
        }
        exports::check_binary(
            &toolchain.tools,
            &merged,
            &file_name,
            binary.targets,
            version.exports,
        )?;
        let bytes = std::fs::read(&merged).map_err(|e| format!("{}: {e}", merged.display()))?;
        let name = format!("binaries/{}/{file_name}", binary.dir);
        binaries.push((name.clone(), bytes));
        entries.push(Entry {
            name,
            file_name,
            binary,
        });
    }
    let out_dir = out_root.join(version.archive_dir);
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let fmu_path = out_dir.join(format!("{id}.fmu"));
    let extra = (fmu.resources)(root)?;
    write_fmu(
        &fmu_path,
        &(variant.xml)(),
        &(variant.docs)(),
        &binaries,
        &extra,
    )?;
    let tmp = out_dir.join(format!(".{id}.check"));
    std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let verified = verify_fmu(&fmu_path, variant, &entries, &extra, &toolchain.tools, &tmp);
    let _ = std::fs::remove_dir_all(&tmp);
    verified?;
    if !left_out.is_empty() && fmu.only_oses.is_none() {
        eprintln!(
            "fmu-build: WARNING: {} lacks {} (FMU_PLATFORMS restricts the build; not for distribution)",
            fmu_path.display(),
            left_out.join(", ")
        );
    }
    Ok((fmu_path, entries.into_iter().map(|e| e.name).collect()))
}

fn package(root: &Path, out_root: &Path, fmu: &Fmu, toolchain: &Toolchain, oses: &[Os]) -> Result {
    (fmu.check)().map_err(|p| {
        format!(
            "{}: inconsistent variable table:\n  {}",
            fmu.crate_name,
            p.join("\n  ")
        )
    })?;
    for variant in &fmu.variants {
        let (path, binaries) = package_variant(root, out_root, fmu, variant, toolchain, oses)?;
        let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        println!(
            "{}: {} (FMI {}, {}, {:.1} MiB, {})",
            fmu.crate_name,
            path.display(),
            variant.version.version,
            binaries.join(" "),
            size as f64 / (1024.0 * 1024.0),
            (variant.guid)()
        );
    }
    Ok(())
}

fn run() -> Result {
    let mut only = None;
    let mut out_dir_arg = None;
    let (mut check, mut update) = (false, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--only" => only = Some(args.next().ok_or("--only needs a crate name")?),
            "--out-dir" => {
                out_dir_arg = Some(PathBuf::from(
                    args.next().ok_or("--out-dir needs a directory")?,
                ))
            }
            "--check-committed" => check = true,
            "--update-committed" => update = true,
            "-h" | "--help" => {
                println!(
                    "usage: fmu-build [--only <crate>] [--out-dir <dir>] [--check-committed | --update-committed]\n\
                     environment: FMU_PLATFORMS=linux,windows,darwin restricts the platforms (default: all)"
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
    if check || update {
        for fmu in selected {
            committed(&root, fmu, update)?;
        }
        return system::SYSTEMS.iter().try_for_each(|s| s.check());
    }
    let oses = platform::selected_oses(std::env::var("FMU_PLATFORMS").ok().as_deref())?;
    let toolchain = Toolchain::find(&root)?;
    for os in &oses {
        if let Some(m) = toolchain.missing(*os) {
            return Err(format!("cannot build the {} binaries: {m}", os.key()));
        }
    }
    let out_dir = out_dir_arg
        .clone()
        .unwrap_or_else(|| target_dir(&root).join("fmu"));
    for fmu in selected {
        package(&root, &out_dir, fmu, &toolchain, &oses)?;
    }
    if only.is_some() && out_dir_arg.is_some() {
        return Ok(());
    }
    // The system files embed or reference every FMU: write them when all are packaged (with
    // `--only`, the others from an earlier run).
    for sys in system::SYSTEMS {
        let (osp, ssp) = system::package(sys, &out_dir)?;
        println!("system: {} and {}", osp.display(), ssp.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    // rustc runs fmu-build as the linker of the FMU binaries (see exports.rs)
    if let Some(code) = exports::link_main() {
        return code;
    }
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
