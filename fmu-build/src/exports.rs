//! What an FMU binary exports and imports: the export-list files the linker is given on each
//! platform, the link step that substitutes them for rustc's own list, and the checks that read
//! a built binary back (export table, imported libraries, Mach-O load commands).
//!
//! Why the packager substitutes rustc's list instead of adding a second one: for a `cdylib`,
//! rustc hands the linker its own export list naming every `#[no_mangle]` function of every
//! dependency, including fmi-sys's logging trampoline `callback_log`. GNU ld merges a second
//! `.def` file into rustc's on Windows and ld64/lld merge a second `-exported_symbols_list` on
//! macOS (and refuse an unexport list beside an export list), so no added argument can take a
//! name away. The packager therefore runs rustc with itself as the linker ([`link_main`]): it
//! overwrites rustc's list file with the FMI list of [`export_file`] and runs the real linker
//! with the arguments unchanged.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use crate::target::{Os, Target};
use crate::Result;

/// Environment variable that puts `fmu-build` in linker mode: the real linker to run.
pub const LINKER_ENV: &str = "FMU_BUILD_REAL_LINKER";
/// Environment variable naming the export-list file that replaces rustc's.
pub const EXPORTS_ENV: &str = "FMU_BUILD_EXPORT_LIST";

/// The export-list file for `os` that exports exactly `functions`:
/// - Linux: a GNU ld version script, every other symbol local;
/// - Windows: a module-definition (`.def`) file;
/// - macOS: an `-exported_symbols_list` file (Mach-O C symbols carry a leading underscore).
pub fn export_file(os: Os, functions: &[&str]) -> String {
    match os {
        Os::Linux => {
            let mut s = String::from("{\n  global:\n");
            for f in functions {
                s.push_str(&format!("    {f};\n"));
            }
            s.push_str("  local:\n    *;\n};\n");
            s
        }
        Os::Windows => {
            let mut s = String::from("EXPORTS\n");
            for f in functions {
                s.push_str(&format!("    {f}\n"));
            }
            s
        }
        Os::Darwin => functions.iter().map(|f| format!("_{f}\n")).collect(),
    }
}

/// rustc's export-list file among the linker arguments: a file named `list` or `list.def` in a
/// rustc temporary directory (`rustcXXXXXX`), given bare, after `-exported_symbols_list`, as
/// `-Wl,<path>` or as `-Wl,--version-script=<path>`.
fn rustc_export_list(args: &[String]) -> Option<PathBuf> {
    args.iter().find_map(|a| {
        let path = a.rsplit([',', '=']).next().unwrap_or(a);
        let p = Path::new(path);
        let name = p.file_name()?.to_str()?;
        let dir = p.parent()?.file_name()?.to_str()?;
        (matches!(name, "list" | "list.def") && dir.starts_with("rustc")).then(|| p.to_path_buf())
    })
}

/// Linker mode: when [`LINKER_ENV`] is set, `fmu-build` was started by rustc as the linker.
/// Replaces rustc's export list with the file named by [`EXPORTS_ENV`], runs the real linker
/// and returns its exit code; returns `None` when not in linker mode.
pub fn link_main() -> Option<ExitCode> {
    let real = std::env::var_os(LINKER_ENV)?;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = (|| -> Result<ExitCode> {
        let ours = std::env::var_os(EXPORTS_ENV)
            .ok_or_else(|| format!("{EXPORTS_ENV} is not set beside {LINKER_ENV}"))?;
        let theirs = rustc_export_list(&args).ok_or_else(|| {
            format!("no rustc export list (rustc*/list or list.def) among the linker arguments {args:?}")
        })?;
        std::fs::copy(&ours, &theirs).map_err(|e| {
            format!(
                "cannot copy {} over {}: {e}",
                Path::new(&ours).display(),
                theirs.display()
            )
        })?;
        let status = Command::new(&real)
            .args(&args)
            .status()
            .map_err(|e| format!("cannot run the linker {}: {e}", real.to_string_lossy()))?;
        Ok(match status.code() {
            Some(0) => ExitCode::SUCCESS,
            Some(c) => ExitCode::from(u8::try_from(c).unwrap_or(1)),
            None => ExitCode::FAILURE,
        })
    })();
    Some(result.unwrap_or_else(|e| {
        eprintln!("fmu-build (linker): {e}");
        ExitCode::FAILURE
    }))
}

/// Runs a tool and returns its standard output, or an error naming the tool, the file and the
/// tool's complaint.
fn tool_output(tool: &Path, args: &[&str], file: &Path) -> Result<String> {
    let out = Command::new(tool)
        .args(args)
        .arg(file)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", tool.display()))?;
    if !out.status.success() {
        return Err(format!(
            "{} {} {} failed: {}",
            tool.display(),
            args.join(" "),
            file.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// ELF: the defined dynamic symbols (`nm -D --defined-only --format=posix`), version suffixes
/// removed.
pub fn parse_nm_posix(out: &str) -> Vec<String> {
    out.lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(|s| s.split('@').next().unwrap_or(s).to_string())
        .collect()
}

/// PE: the export names and the imported DLLs from `x86_64-w64-mingw32-objdump -p`.
pub fn parse_objdump_pe(out: &str) -> (Vec<String>, Vec<String>) {
    let mut exports = Vec::new();
    let mut imports = Vec::new();
    let mut in_names = false;
    for line in out.lines() {
        let t = line.trim();
        if t.starts_with("[Ordinal/Name Pointer] Table") {
            in_names = true;
            continue;
        }
        if in_names {
            // "[   0] fmi2CancelStep" (binutils 2.40; newer versions put "+base[   1] 0000" between)
            match t.strip_prefix('[') {
                Some(rest) => {
                    if let Some(name) = rest.split_whitespace().last() {
                        exports.push(name.to_string());
                    }
                }
                None => in_names = false,
            }
        }
        if let Some(dll) = t.strip_prefix("DLL Name:") {
            imports.push(dll.trim().to_string());
        }
    }
    (exports, imports)
}

/// What the Mach-O load commands of one architecture say (`llvm-objdump --macho --private-headers`).
#[derive(Debug, Default, PartialEq)]
pub struct MachO {
    /// `LC_ID_DYLIB` name: the install name.
    pub install_name: Option<String>,
    /// Minimum macOS: `minos` of `LC_BUILD_VERSION` or `version` of `LC_VERSION_MIN_MACOSX`.
    pub min_os: Option<String>,
    /// `LC_LOAD_DYLIB` (and weak/re-export/lazy variants) names: the linked libraries.
    pub libraries: Vec<String>,
    /// An `LC_CODE_SIGNATURE` is present.
    pub signed: bool,
}

/// Parses `llvm-objdump --macho --private-headers` of one architecture.
pub fn parse_macho_headers(out: &str) -> MachO {
    let mut m = MachO::default();
    let mut cmd = "";
    for line in out.lines() {
        let t = line.trim();
        let mut words = t.split_whitespace();
        let (Some(key), value) = (words.next(), words.next()) else {
            continue;
        };
        match (key, value) {
            ("cmd", Some(c)) => {
                cmd = match c {
                    "LC_ID_DYLIB" | "LC_BUILD_VERSION" | "LC_VERSION_MIN_MACOSX" => c,
                    "LC_LOAD_DYLIB"
                    | "LC_LOAD_WEAK_DYLIB"
                    | "LC_REEXPORT_DYLIB"
                    | "LC_LAZY_LOAD_DYLIB"
                    | "LC_LOAD_UPWARD_DYLIB" => "LC_LOAD_DYLIB",
                    "LC_CODE_SIGNATURE" => {
                        m.signed = true;
                        ""
                    }
                    _ => "",
                };
            }
            ("name", Some(n)) if cmd == "LC_ID_DYLIB" => m.install_name = Some(n.to_string()),
            ("name", Some(n)) if cmd == "LC_LOAD_DYLIB" => m.libraries.push(n.to_string()),
            ("minos", Some(v)) if cmd == "LC_BUILD_VERSION" => m.min_os = Some(v.to_string()),
            ("version", Some(v)) if cmd == "LC_VERSION_MIN_MACOSX" => {
                m.min_os = Some(v.to_string())
            }
            _ => {}
        }
    }
    m
}

/// The tools the checks run, found once.
pub struct Tools {
    /// `nm` (ELF dynamic symbols).
    pub nm: PathBuf,
    /// `x86_64-w64-mingw32-objdump` (PE exports and imports).
    pub pe_objdump: Option<PathBuf>,
    /// `llvm-nm` (Mach-O symbols).
    pub llvm_nm: Option<PathBuf>,
    /// `llvm-objdump` (Mach-O load commands).
    pub llvm_objdump: Option<PathBuf>,
    /// `llvm-lipo` (universal binaries).
    pub llvm_lipo: Option<PathBuf>,
}

/// Compares the exported names with the FMI list: every function present, nothing else.
fn compare(binary: &Path, exported: &[String], functions: &[&str]) -> Result {
    let missing: Vec<&str> = functions
        .iter()
        .copied()
        .filter(|f| !exported.iter().any(|s| s == f))
        .collect();
    let extra: Vec<&String> = exported
        .iter()
        .filter(|s| !functions.contains(&s.as_str()))
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "{} does not export {}",
            binary.display(),
            missing.join(", ")
        ));
    }
    if !extra.is_empty() {
        return Err(format!(
            "{} exports symbols besides the FMI functions: {extra:?}",
            binary.display()
        ));
    }
    Ok(())
}

/// Windows system DLLs a Rust `cdylib` built with mingw-w64 may import: kernel and C runtime
/// (`msvcrt`), the API set Rust's std uses for `WaitOnAddress`, and `bcryptprimitives.dll`
/// (`ProcessPrng`, std's random source for hash-map seeds; Windows 10 and later). Matched
/// without regard to case.
pub const SYSTEM_DLLS: [&str; 9] = [
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "userenv.dll",
    "ws2_32.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
];

/// The one library a macOS FMU binary may link.
pub const LIBSYSTEM: &str = "/usr/lib/libSystem.B.dylib";

/// Checks one built binary of `target`: exactly `functions` exported; on Windows only
/// [`SYSTEM_DLLS`] imported; on macOS the architecture slices of `targets` (one thin binary or a
/// universal one), for each the install name `@rpath/<file name>`, the minimum macOS of the
/// target table, only [`LIBSYSTEM`] linked and, on arm64, a code signature.
pub fn check_binary(
    tools: &Tools,
    binary: &Path,
    install_name: &str,
    targets: &[Target],
    functions: &[&str],
) -> Result {
    let os = targets.first().map(|t| t.os).ok_or("no target")?;
    match os {
        Os::Linux => {
            let out = tool_output(
                &tools.nm,
                &["-D", "--defined-only", "--format=posix"],
                binary,
            )?;
            compare(binary, &parse_nm_posix(&out), functions)
        }
        Os::Windows => {
            let objdump = tools
                .pe_objdump
                .as_deref()
                .ok_or("x86_64-w64-mingw32-objdump not found (Debian binutils-mingw-w64-x86-64)")?;
            let (exports, imports) = parse_objdump_pe(&tool_output(objdump, &["-p"], binary)?);
            compare(binary, &exports, functions)?;
            let foreign: Vec<&String> = imports
                .iter()
                .filter(|d| !SYSTEM_DLLS.iter().any(|s| s.eq_ignore_ascii_case(d)))
                .collect();
            if !foreign.is_empty() {
                return Err(format!(
                    "{} imports DLLs that are not Windows system DLLs: {foreign:?}",
                    binary.display()
                ));
            }
            Ok(())
        }
        Os::Darwin => {
            let missing_tool = "not found (Debian llvm)";
            let lipo = tools
                .llvm_lipo
                .as_deref()
                .ok_or(format!("llvm-lipo {missing_tool}"))?;
            let nm = tools
                .llvm_nm
                .as_deref()
                .ok_or(format!("llvm-nm {missing_tool}"))?;
            let objdump = tools
                .llvm_objdump
                .as_deref()
                .ok_or(format!("llvm-objdump {missing_tool}"))?;
            let mut archs: Vec<String> = tool_output(lipo, &["-archs"], binary)?
                .split_whitespace()
                .map(String::from)
                .collect();
            archs.sort();
            let mut expected: Vec<String> =
                targets.iter().map(|t| t.macho_arch.to_string()).collect();
            expected.sort();
            if archs != expected {
                return Err(format!(
                    "{} has the architectures {archs:?}, expected {expected:?}",
                    binary.display()
                ));
            }
            for t in targets {
                let arch = format!("--arch={}", t.macho_arch);
                let syms = tool_output(nm, &["-g", "--defined-only", "-j", &arch], binary)?;
                let names: Vec<String> = syms
                    .lines()
                    .map(|s| s.trim().strip_prefix('_').unwrap_or(s.trim()).to_string())
                    .filter(|s| !s.is_empty())
                    .collect();
                compare(binary, &names, functions)
                    .map_err(|e| format!("{e} (slice {})", t.macho_arch))?;
                let h = parse_macho_headers(&tool_output(
                    objdump,
                    &["--macho", "--private-headers", &arch],
                    binary,
                )?);
                let ctx = format!("{} (slice {})", binary.display(), t.macho_arch);
                let want_name = format!("@rpath/{install_name}");
                if h.install_name.as_deref() != Some(want_name.as_str()) {
                    return Err(format!(
                        "{ctx}: install name {:?}, expected {want_name}",
                        h.install_name
                    ));
                }
                if h.min_os.as_deref() != t.min_macos {
                    return Err(format!(
                        "{ctx}: minimum macOS {:?}, expected {:?} (MACOSX_DEPLOYMENT_TARGET)",
                        h.min_os, t.min_macos
                    ));
                }
                if h.libraries != [LIBSYSTEM] {
                    return Err(format!(
                        "{ctx}: links {:?}, expected only {LIBSYSTEM}",
                        h.libraries
                    ));
                }
                if t.macho_arch == "arm64" && !h.signed {
                    return Err(format!(
                        "{ctx}: no code signature (arm64 macOS loads only signed code)"
                    ));
                }
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const F: [&str; 2] = ["fmi2DoStep", "fmi2GetReal"];

    #[test]
    fn export_files_name_each_function_in_the_linker_syntax() {
        let v = export_file(Os::Linux, &F);
        assert!(v.contains("global:\n    fmi2DoStep;\n    fmi2GetReal;\n"));
        assert!(v.contains("local:\n    *;"));
        assert_eq!(
            export_file(Os::Windows, &F),
            "EXPORTS\n    fmi2DoStep\n    fmi2GetReal\n"
        );
        assert_eq!(export_file(Os::Darwin, &F), "_fmi2DoStep\n_fmi2GetReal\n");
    }

    #[test]
    fn finds_rustcs_list_in_each_linker_syntax() {
        let args = |a: &str| vec!["-o".to_string(), "x".into(), a.to_string()];
        for (arg, path) in [
            ("-Wl,--version-script=/t/rustcAb1/list", "/t/rustcAb1/list"),
            ("-Wl,/t/rustcAb1/list.def", "/t/rustcAb1/list.def"),
            ("/t/rustcAb1/list", "/t/rustcAb1/list"),
        ] {
            assert_eq!(rustc_export_list(&args(arg)), Some(PathBuf::from(path)));
        }
        assert_eq!(rustc_export_list(&args("/t/other/list")), None);
        assert_eq!(rustc_export_list(&args("/t/rustcAb1/lib.rlib")), None);
    }

    #[test]
    fn pe_exports_and_imports_from_objdump() {
        let out = "\
There is an import table in .idata at 0x1000
\tDLL Name: KERNEL32.dll
\tvma:     Hint/Ord Member-Name Bound-To
\tDLL Name: bcryptprimitives.dll

[Ordinal/Name Pointer] Table
\t[   0] fmi2DoStep
\t[   1] fmi2GetReal

The Function Table (interpreted .pdata section contents)
";
        let (e, i) = parse_objdump_pe(out);
        assert_eq!(e, ["fmi2DoStep", "fmi2GetReal"]);
        assert_eq!(i, ["KERNEL32.dll", "bcryptprimitives.dll"]);
    }

    #[test]
    fn macho_load_commands() {
        let out = "\
Load command 3
          cmd LC_ID_DYLIB
      cmdsize 48
         name @rpath/Gearbox.dylib (offset 24)
Load command 9
       cmd LC_BUILD_VERSION
  platform macos
       sdk 15.0
     minos 11.0
Load command 10
      cmd LC_VERSION_MIN_MACOSX
  version 10.12
      sdk n/a
Load command 12
          cmd LC_LOAD_DYLIB
         name /usr/lib/libSystem.B.dylib (offset 24)
Load command 15
      cmd LC_CODE_SIGNATURE
  cmdsize 16
";
        let m = parse_macho_headers(out);
        assert_eq!(m.install_name.as_deref(), Some("@rpath/Gearbox.dylib"));
        assert_eq!(m.min_os.as_deref(), Some("10.12"));
        assert_eq!(m.libraries, [LIBSYSTEM]);
        assert!(m.signed);
    }

    #[test]
    fn export_comparison_names_missing_and_extra_symbols() {
        let p = Path::new("x.dll");
        assert!(compare(p, &["fmi2GetReal".into(), "fmi2DoStep".into()], &F).is_ok());
        let e = compare(p, &["fmi2DoStep".into()], &F).unwrap_err();
        assert!(e.contains("does not export fmi2GetReal"), "{e}");
        let e = compare(
            p,
            &[
                "fmi2DoStep".into(),
                "fmi2GetReal".into(),
                "callback_log".into(),
            ],
            &F,
        )
        .unwrap_err();
        assert!(e.contains("callback_log"), "{e}");
    }

    /// Builds a shared library of two C functions with `compiler` and returns it.
    fn c_library(compiler: &str, name: &str, flags: &[&str]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("fmu-build-exports-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let src = dir.join(format!("{name}.c"));
        std::fs::write(
            &src,
            "int fmi2DoStep(void) { return 0; }\nint fmi2GetReal(void) { return 1; }\nint helper(void) { return 2; }\n",
        )
        .unwrap();
        let lib = dir.join(name);
        let status = Command::new(compiler)
            .args(["-shared", "-o"])
            .arg(&lib)
            .arg(&src)
            .args(flags)
            .status()
            .unwrap_or_else(|e| panic!("{compiler}: {e} (./scripts/setup.sh installs it)"));
        assert!(status.success(), "{compiler} failed");
        lib
    }

    fn tools() -> Tools {
        Tools {
            nm: PathBuf::from("nm"),
            pe_objdump: Some(PathBuf::from("x86_64-w64-mingw32-objdump")),
            llvm_nm: None,
            llvm_objdump: None,
            llvm_lipo: None,
        }
    }

    #[test]
    fn elf_check_rejects_an_extra_export_and_accepts_the_version_script() {
        let open = c_library("cc", "open.so", &["-fPIC"]);
        let e = check_binary(&tools(), &open, "", &[crate::target::X86_64_LINUX], &F).unwrap_err();
        assert!(e.contains("helper"), "{e}");
        let dir = open.parent().unwrap();
        let script = dir.join("exports.map");
        std::fs::write(&script, export_file(Os::Linux, &F)).unwrap();
        let arg = format!("-Wl,--version-script={}", script.display());
        let closed = c_library("cc", "closed.so", &["-fPIC", &arg]);
        check_binary(&tools(), &closed, "", &[crate::target::X86_64_LINUX], &F).unwrap();
    }

    #[test]
    fn pe_check_rejects_an_extra_export_and_accepts_the_def_file() {
        let gcc = "x86_64-w64-mingw32-gcc";
        if Command::new(gcc).arg("--version").output().is_err() {
            eprintln!("SKIP: {gcc} not installed (./scripts/setup.sh installs it)");
            return;
        }
        let open = c_library(gcc, "open.dll", &[]);
        let t = [crate::target::X86_64_WINDOWS];
        let e = check_binary(&tools(), &open, "", &t, &F).unwrap_err();
        assert!(e.contains("helper"), "{e}");
        let dir = open.parent().unwrap();
        let def = dir.join("exports.def");
        std::fs::write(&def, export_file(Os::Windows, &F)).unwrap();
        let closed = c_library(gcc, "closed.dll", &[def.to_str().unwrap()]);
        check_binary(&tools(), &closed, "", &t, &F).unwrap();
    }
}
