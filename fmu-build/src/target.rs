//! The Rust targets an FMU binary is built for and their operating systems: what both the
//! build ([`crate::platform`]) and the binary checks ([`crate::exports`]) need to know of a
//! target, so that neither imports the other for it.

/// Operating system of a target: decides the linker, the export-list syntax and the checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Os {
    /// ELF shared object.
    Linux,
    /// PE DLL.
    Windows,
    /// Mach-O dylib.
    Darwin,
}

impl Os {
    /// File extension of a shared library.
    pub fn extension(self) -> &'static str {
        match self {
            Os::Linux => "so",
            Os::Windows => "dll",
            Os::Darwin => "dylib",
        }
    }

    /// Name in `FMU_PLATFORMS`.
    pub fn key(self) -> &'static str {
        match self {
            Os::Linux => "linux",
            Os::Windows => "windows",
            Os::Darwin => "darwin",
        }
    }
}

/// A Rust target an FMU binary is built for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Target {
    /// Rust target triple.
    pub triple: &'static str,
    /// Its operating system.
    pub os: Os,
    /// Mach-O architecture name (`llvm-lipo -archs`); empty elsewhere.
    pub macho_arch: &'static str,
    /// `MACOSX_DEPLOYMENT_TARGET`, the minimum macOS the binary claims; `None` elsewhere.
    pub min_macos: Option<&'static str>,
}

/// x86-64 Linux (glibc).
pub const X86_64_LINUX: Target = Target {
    triple: "x86_64-unknown-linux-gnu",
    os: Os::Linux,
    macho_arch: "",
    min_macos: None,
};
/// x86-64 Windows (mingw-w64).
pub const X86_64_WINDOWS: Target = Target {
    triple: "x86_64-pc-windows-gnu",
    os: Os::Windows,
    macho_arch: "",
    min_macos: None,
};
/// Intel macOS, 10.12 (Sierra) and later: the oldest release Rust's std still supports.
pub const X86_64_DARWIN: Target = Target {
    triple: "x86_64-apple-darwin",
    os: Os::Darwin,
    macho_arch: "x86_64",
    min_macos: Some("10.12"),
};
/// Apple-silicon macOS, 11.0 (Big Sur, the first release on arm64) and later.
pub const AARCH64_DARWIN: Target = Target {
    triple: "aarch64-apple-darwin",
    os: Os::Darwin,
    macho_arch: "arm64",
    min_macos: Some("11.0"),
};
