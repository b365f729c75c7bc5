//! Platforms: the Rust targets, the FMI platform directories of each FMI version, and how one
//! FMU crate is built for each target (linker, export list, SDK) and merged into the binary an
//! archive carries (one thin binary, or a universal macOS binary from two).
//!
//! Build routes (see `docs/platforms.md`):
//! - Linux: the host `cc`;
//! - Windows: Debian's mingw-w64 (`x86_64-w64-mingw32-gcc`; libgcc linked statically);
//! - macOS: `cargo zigbuild` (zig compiles the C parts of dependencies), linked by the
//!   toolchain's `rust-lld` against zig's `libSystem.tbd`; zig's own Mach-O linker ignores
//!   `-exported_symbols_list`, lld honours it. `llvm-lipo` makes the universal binary.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::exports::{self, Tools};
use crate::target::{Os, Target, AARCH64_DARWIN, X86_64_DARWIN, X86_64_LINUX, X86_64_WINDOWS};
use crate::Result;

/// One binary in an archive: its `binaries/<dir>/` and the targets it is made of (two for a
/// universal macOS binary).
#[derive(Debug)]
pub struct Binary {
    /// Platform directory under `binaries/`, as the FMI standard names it.
    pub dir: &'static str,
    /// Targets merged into this binary; all of one [`Os`].
    pub targets: &'static [Target],
}

impl Binary {
    /// The operating system of the binary.
    pub fn os(&self) -> Os {
        self.targets[0].os
    }
}

/// What an FMI version asks of the packager: the cargo features that select its exports, the
/// functions the binaries must export, where the archives go and which binaries they carry.
#[derive(Debug)]
pub struct FmiVersion {
    /// `fmiVersion` ("2.0", "3.0").
    pub version: &'static str,
    /// Cargo features of the FMU crates that export this version's functions.
    pub features: &'static [&'static str],
    /// The functions every binary exports, nothing else.
    pub exports: &'static [&'static str],
    /// Directory of the archives under `target/fmu/` ("" for `target/fmu/` itself).
    pub archive_dir: &'static str,
    /// The binaries of an archive.
    pub binaries: &'static [Binary],
}

/// FMI 2.0: platform directories of the FMI 2.0 standard, section 2.3; `darwin64` is one
/// universal x86_64 + arm64 binary so that Apple-silicon hosts load it too.
pub const FMI2: FmiVersion = FmiVersion {
    version: "2.0",
    features: &[],
    exports: &fmi_layer::fmi2::EXPORTED_FUNCTIONS,
    archive_dir: "",
    binaries: &[
        Binary {
            dir: "linux64",
            targets: &[X86_64_LINUX],
        },
        Binary {
            dir: "win64",
            targets: &[X86_64_WINDOWS],
        },
        Binary {
            dir: "darwin64",
            targets: &[X86_64_DARWIN, AARCH64_DARWIN],
        },
    ],
};

/// FMI 3.0: platform tuples of the FMI 3.0 standard, section 2.5.1.4.
pub const FMI3: FmiVersion = FmiVersion {
    version: "3.0",
    features: &["fmi3"],
    exports: &fmi_layer::fmi3::EXPORTED_FUNCTIONS,
    archive_dir: "fmi3",
    binaries: &[
        Binary {
            dir: "x86_64-linux",
            targets: &[X86_64_LINUX],
        },
        Binary {
            dir: "x86_64-windows",
            targets: &[X86_64_WINDOWS],
        },
        Binary {
            dir: "x86_64-darwin",
            targets: &[X86_64_DARWIN],
        },
        Binary {
            dir: "aarch64-darwin",
            targets: &[AARCH64_DARWIN],
        },
    ],
};

/// The operating systems to build for: all, or those `FMU_PLATFORMS` names (comma-separated
/// `linux`, `windows`, `darwin`; FMI 2.0 names `linux64`, `win64`, `darwin64` too).
pub fn selected_oses(var: Option<&str>) -> Result<Vec<Os>> {
    let all = [Os::Linux, Os::Windows, Os::Darwin];
    let Some(var) = var.map(str::trim).filter(|v| !v.is_empty()) else {
        return Ok(all.to_vec());
    };
    let mut oses = Vec::new();
    for word in var.split(',').map(str::trim) {
        let os = match word {
            "linux" | "linux64" => Os::Linux,
            "windows" | "win64" => Os::Windows,
            "darwin" | "darwin64" | "macos" => Os::Darwin,
            "all" => return Ok(all.to_vec()),
            other => {
                return Err(format!(
                    "FMU_PLATFORMS: unknown platform {other:?} (expected linux, windows, darwin or all)"
                ))
            }
        };
        if !oses.contains(&os) {
            oses.push(os);
        }
    }
    Ok(oses)
}

/// The host tools and paths the builds need, found once.
pub struct Toolchain {
    /// The checks' tools.
    pub tools: Tools,
    /// cargo.
    cargo: String,
    /// `fmu-build` itself, the linker rustc runs (see [`exports::link_main`]).
    self_exe: PathBuf,
    /// Directory of `cargo-zigbuild` and a Python with `ziglang` (the tools venv), put first on
    /// PATH for macOS builds.
    zig_bin: Option<PathBuf>,
    /// Clang's builtin headers (`stddef.h`) for bindgen, which fmi-sys runs for every target.
    clang_include: Option<PathBuf>,
}

/// `name` on PATH, or the first `name-NN` (versioned Debian LLVM tools), or under
/// `llvm-config --bindir`.
fn find_tool(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    let dirs: Vec<PathBuf> = std::env::split_paths(&path).collect();
    for d in &dirs {
        let p = d.join(name);
        if p.is_file() {
            return Some(p);
        }
    }
    if name.starts_with("llvm-") {
        if let Ok(out) = Command::new("llvm-config").arg("--bindir").output() {
            let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
            if dir.join(name).is_file() {
                return Some(dir.join(name));
            }
        }
        for v in (14..=30).rev() {
            for d in &dirs {
                let p = d.join(format!("{name}-{v}"));
                if p.is_file() {
                    return Some(p);
                }
            }
        }
    }
    None
}

/// The include directory of clang's builtin headers matching the libclang bindgen loads
/// (`$(llvm-config --libdir)/clang/<version>/include`).
fn clang_builtin_include() -> Option<PathBuf> {
    let out = Command::new("llvm-config").arg("--libdir").output().ok()?;
    let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()).join("clang");
    let mut versions: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path().join("include")))
        .filter(|p| p.join("stddef.h").is_file())
        .collect();
    versions.sort();
    versions.pop()
}

impl Toolchain {
    /// Finds the tools; `root` is the workspace root (the tools venv is `<root>/.tools-venv`).
    pub fn find(root: &Path) -> Result<Toolchain> {
        let venv_bin = std::env::var_os("FMU_TOOLS_BIN")
            .map(PathBuf::from)
            .unwrap_or_else(|| root.join(".tools-venv/bin"));
        let zig_bin = if venv_bin.join("cargo-zigbuild").is_file() {
            Some(venv_bin)
        } else {
            find_tool("cargo-zigbuild").and_then(|p| p.parent().map(Path::to_path_buf))
        };
        Ok(Toolchain {
            tools: Tools {
                nm: find_tool("nm").unwrap_or_else(|| PathBuf::from("nm")),
                pe_objdump: find_tool("x86_64-w64-mingw32-objdump"),
                llvm_nm: find_tool("llvm-nm"),
                llvm_objdump: find_tool("llvm-objdump"),
                llvm_lipo: find_tool("llvm-lipo"),
            },
            cargo: std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()),
            self_exe: std::env::current_exe()
                .map_err(|e| format!("cannot locate the fmu-build executable: {e}"))?,
            zig_bin,
            clang_include: clang_builtin_include(),
        })
    }

    /// What is missing to build for `os`, as a message saying what to install.
    pub fn missing(&self, os: Os) -> Option<String> {
        let setup = "run ./scripts/setup.sh, or restrict the build with FMU_PLATFORMS=linux";
        match os {
            Os::Linux => None,
            Os::Windows if find_tool("x86_64-w64-mingw32-gcc").is_none() => Some(format!(
                "x86_64-w64-mingw32-gcc not found (Debian gcc-mingw-w64-x86-64); {setup}"
            )),
            Os::Windows if self.tools.pe_objdump.is_none() => Some(format!(
                "x86_64-w64-mingw32-objdump not found (Debian binutils-mingw-w64-x86-64); {setup}"
            )),
            Os::Darwin if self.zig_bin.is_none() => Some(format!(
                "cargo-zigbuild not found (PyPI cargo-zigbuild and ziglang in .tools-venv); {setup}"
            )),
            Os::Darwin if self.tools.llvm_lipo.is_none() || self.tools.llvm_objdump.is_none() => {
                Some(format!(
                    "llvm-lipo / llvm-objdump not found (Debian llvm); {setup}"
                ))
            }
            _ if os != Os::Linux && self.clang_include.is_none() => Some(format!(
                "clang's builtin headers not found under $(llvm-config --libdir)/clang (Debian libclang-dev); {setup}"
            )),
            _ => None,
        }
    }

    /// The `rust-lld` of the active toolchain.
    fn rust_lld(&self) -> Result<PathBuf> {
        let out = Command::new("rustc")
            .args(["--print", "sysroot"])
            .output()
            .map_err(|e| format!("cannot run rustc --print sysroot: {e}"))?;
        let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
        let host = Command::new("rustc")
            .args(["-vV"])
            .output()
            .map_err(|e| format!("cannot run rustc -vV: {e}"))?;
        let host = String::from_utf8_lossy(&host.stdout)
            .lines()
            .find_map(|l| l.strip_prefix("host: ").map(str::to_string))
            .ok_or("rustc -vV names no host")?;
        let lld = sysroot.join(format!("lib/rustlib/{host}/bin/rust-lld"));
        if lld.is_file() {
            Ok(lld)
        } else {
            Err(format!(
                "{} not found (rustup component rust-lld ships with every toolchain)",
                lld.display()
            ))
        }
    }

    /// A macOS SDK stub for lld under `dir`: zig's `libSystem.tbd` with the architecture lists
    /// lld understands (see [`sanitize_tbd`]), and `libc`/`libm` as aliases of it as in Apple's
    /// SDK. Returns the SDK root and zig's macOS C headers (for bindgen).
    fn macos_sdk(&self, dir: &Path) -> Result<(PathBuf, PathBuf)> {
        let zig_bin = self.zig_bin.as_deref().ok_or("cargo-zigbuild not found")?;
        let python = zig_bin.join("python3");
        let python = if python.is_file() {
            python
        } else {
            PathBuf::from("python3")
        };
        let out = Command::new(&python)
            .args([
                "-c",
                "import os, ziglang; print(os.path.dirname(ziglang.__file__))",
            ])
            .output()
            .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
        if !out.status.success() {
            return Err(format!(
                "{} cannot import ziglang (pip install ziglang): {}",
                python.display(),
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
        let zig = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
        let tbd = zig.join("lib/libc/darwin/libSystem.tbd");
        let text = std::fs::read_to_string(&tbd).map_err(|e| format!("{}: {e}", tbd.display()))?;
        let sdk = dir.join("MacOSX.sdk");
        let lib = sdk.join("usr/lib");
        std::fs::create_dir_all(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        let fixed = sanitize_tbd(&text);
        for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
            let p = lib.join(name);
            if std::fs::read_to_string(&p).ok().as_deref() != Some(fixed.as_str()) {
                std::fs::write(&p, &fixed).map_err(|e| format!("{}: {e}", p.display()))?;
            }
        }
        let include = zig.join("lib/libc/include/any-darwin-any");
        if !include.join("stdlib.h").is_file() {
            return Err(format!("{} has no stdlib.h", include.display()));
        }
        Ok((sdk, include))
    }

    /// Builds the cdylib of `crate_name` for `target` with the features of `version`, linked so
    /// that it exports exactly the version's functions, and returns the path of the built
    /// library. `install_name` is the Mach-O install name's file part.
    pub fn build(
        &self,
        root: &Path,
        work: &Path,
        crate_name: &str,
        target: &Target,
        version: &FmiVersion,
        install_name: &str,
    ) -> Result<PathBuf> {
        let (features, functions) = (version.features, version.exports);
        if let Some(m) = self.missing(target.os) {
            return Err(format!("cannot build for {}: {m}", target.triple));
        }
        std::fs::create_dir_all(work).map_err(|e| format!("{}: {e}", work.display()))?;
        let list = work.join(format!(
            "exports-{}-{}.txt",
            target.os.key(),
            functions.first().copied().unwrap_or("none")
        ));
        std::fs::write(&list, exports::export_file(target.os, functions))
            .map_err(|e| format!("{}: {e}", list.display()))?;

        // macOS: `cargo-zigbuild rustc`, which sets zig up as the C compiler of the target
        let mut cmd = match (target.os, self.zig_bin.as_deref()) {
            (Os::Darwin, Some(zig_bin)) => Command::new(zig_bin.join("cargo-zigbuild")),
            (Os::Darwin, None) => return Err("cargo-zigbuild not found".into()),
            _ => Command::new(&self.cargo),
        };
        cmd.current_dir(root);
        if let (Os::Darwin, Some(zig_bin)) = (target.os, self.zig_bin.as_deref()) {
            let path = std::env::var_os("PATH").unwrap_or_default();
            let mut dirs = vec![zig_bin.to_path_buf()];
            dirs.extend(std::env::split_paths(&path));
            cmd.env(
                "PATH",
                std::env::join_paths(dirs).map_err(|e| format!("PATH: {e}"))?,
            );
        }
        cmd.args(["rustc", "--release", "--lib", "-p", crate_name])
            .args(["--target", target.triple, "--crate-type", "cdylib"]);
        if !features.is_empty() {
            cmd.args(["--features", &features.join(",")]);
        }
        cmd.arg("--");
        cmd.arg(format!("-Clinker={}", self.self_exe.display()));
        cmd.env(exports::EXPORTS_ENV, &list);
        let bindgen_key = format!("BINDGEN_EXTRA_CLANG_ARGS_{}", target.triple);
        let clang_include = self
            .clang_include
            .as_deref()
            .map(|p| format!("-isystem {}", p.display()))
            .unwrap_or_default();
        match target.os {
            Os::Linux => {
                cmd.env(exports::LINKER_ENV, "cc");
            }
            Os::Windows => {
                // the COFF symbol table is half the DLL and of no use to an importer
                cmd.arg("-Cstrip=symbols");
                cmd.env(exports::LINKER_ENV, "x86_64-w64-mingw32-gcc");
                cmd.env(&bindgen_key, &clang_include);
            }
            Os::Darwin => {
                // one SDK for every crate: its path is in fmi-sys' build-script environment
                // (SDKROOT, BINDGEN_EXTRA_CLANG_ARGS_*), and a new path would rebuild fmi-sys
                let sdk_dir = crate::target_dir(root).join("fmu-build").join("macos-sdk");
                let (sdk, darwin_include) = self.macos_sdk(&sdk_dir)?;
                cmd.arg("-Clinker-flavor=ld64.lld")
                    .arg("-Clink-arg=-install_name")
                    .arg(format!("-Clink-arg=@rpath/{install_name}"));
                cmd.env(exports::LINKER_ENV, self.rust_lld()?)
                    .env("SDKROOT", &sdk)
                    .env(
                        "MACOSX_DEPLOYMENT_TARGET",
                        target.min_macos.unwrap_or_default(),
                    )
                    .env(
                        &bindgen_key,
                        format!("{clang_include} -isystem {}", darwin_include.display()),
                    );
            }
        }
        let shown = format!(
            "cargo rustc --release -p {crate_name} --target {}{}",
            target.triple,
            if features.is_empty() {
                String::new()
            } else {
                format!(" --features {}", features.join(","))
            }
        );
        println!("fmu-build: {shown}");
        let status = cmd
            .status()
            .map_err(|e| format!("cannot run {}: {e}", self.cargo))?;
        if !status.success() {
            return Err(format!("{shown} failed ({status})"));
        }
        let stem = crate_name.replace('-', "_");
        let file = match target.os {
            Os::Windows => format!("{stem}.dll"),
            os => format!("lib{stem}.{}", os.extension()),
        };
        let built = crate::target_dir(root)
            .join(target.triple)
            .join("release")
            .join(file);
        if !built.is_file() {
            return Err(format!("{} was not built", built.display()));
        }
        Ok(built)
    }

    /// Merges thin macOS binaries into one universal binary at `out` (`llvm-lipo -create`).
    pub fn lipo(&self, thin: &[PathBuf], out: &Path) -> Result {
        let lipo = self
            .tools
            .llvm_lipo
            .as_deref()
            .ok_or("llvm-lipo not found (Debian llvm)")?;
        let o = Command::new(lipo)
            .arg("-create")
            .args(thin)
            .arg("-output")
            .arg(out)
            .output()
            .map_err(|e| format!("cannot run {}: {e}", lipo.display()))?;
        if !o.status.success() {
            return Err(format!(
                "llvm-lipo -create {thin:?} failed: {}",
                String::from_utf8_lossy(&o.stderr).trim()
            ));
        }
        Ok(())
    }
}

/// zig's `libSystem.tbd` for lld: zig lists its arm64 symbols under `arm64e` and the
/// `arm64e.x1` sub-architecture, which lld's TAPI reader rejects; each target list gets
/// `arm64-macos` beside `arm64e-macos`, and the `arm64e.x1` entries are dropped. The symbol
/// lists themselves are untouched.
pub fn sanitize_tbd(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 50);
    let mut rest = text;
    while let Some(open) = rest.find('[') {
        out.push_str(&rest[..open]);
        let Some(close) = rest[open..].find(']') else {
            out.push_str(&rest[open..]);
            return out;
        };
        let inner = &rest[open + 1..open + close];
        let mut items = Vec::new();
        for item in inner.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            if item.starts_with("arm64e.x1") {
                continue;
            }
            if item == "arm64e-macos" {
                items.push("arm64-macos");
            }
            items.push(item);
        }
        out.push_str("[ ");
        out.push_str(&items.join(", "));
        out.push_str(" ]");
        rest = &rest[open + close + 1..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn platform_directories_are_the_standards() {
        // FMI 2.0 section 2.3 and FMI 3.0 section 2.5.1.4
        let dirs = |v: &FmiVersion| v.binaries.iter().map(|b| b.dir).collect::<Vec<_>>();
        assert_eq!(dirs(&FMI2), ["linux64", "win64", "darwin64"]);
        assert_eq!(
            dirs(&FMI3),
            [
                "x86_64-linux",
                "x86_64-windows",
                "x86_64-darwin",
                "aarch64-darwin"
            ]
        );
        for v in [&FMI2, &FMI3] {
            for b in v.binaries {
                assert!(b.targets.iter().all(|t| t.os == b.os()), "{}", b.dir);
            }
        }
        assert!(FMI2.exports.iter().all(|f| f.starts_with("fmi2")));
        assert!(FMI3.exports.iter().all(|f| f.starts_with("fmi3")));
    }

    #[test]
    fn platform_selection() {
        let all = [Os::Linux, Os::Windows, Os::Darwin];
        assert_eq!(selected_oses(None).unwrap(), all);
        assert_eq!(selected_oses(Some("")).unwrap(), all);
        assert_eq!(selected_oses(Some("linux64")).unwrap(), [Os::Linux]);
        assert_eq!(
            selected_oses(Some("win64, linux")).unwrap(),
            [Os::Windows, Os::Linux]
        );
        let e = selected_oses(Some("solaris")).unwrap_err();
        assert!(e.contains("solaris"), "{e}");
    }

    #[test]
    fn tbd_gets_arm64_and_loses_arm64e_x1() {
        let t = "targets:  [ x86_64-macos, arm64e-macos, \n   arm64e.x1-macos, arm64e.x1-maccatalyst ]\n\
                 symbols: [ _malloc, _free ]\n";
        assert_eq!(
            sanitize_tbd(t),
            "targets:  [ x86_64-macos, arm64-macos, arm64e-macos ]\nsymbols: [ _malloc, _free ]\n"
        );
    }
}
