#!/usr/bin/env bash
# Set up a fresh machine and build every FMU into target/fmu/. Safe to run again.
#   - Debian packages: libclang (for fmi-sys' bindgen), valgrind, gcc, g++ (libFuzzer) and unzip;
#     for the Windows and macOS binaries mingw-w64, llvm (llvm-lipo, llvm-objdump) and wine
#   - rustup targets x86_64-pc-windows-gnu, x86_64-apple-darwin, aarch64-apple-darwin
#   - cargo-zigbuild and ziglang (PyPI, pinned in scripts/platforms/requirements.txt) in .tools-venv
#   - cargo-fuzz (libFuzzer driver for the fuzz targets in fuzz/)
#   - Python venv .venv with the pinned test requirements (fmpy, libcosimpy, pytest, ...)
#   - cargo build of the workspace and the FMU archives by fmu-build
set -euo pipefail
cd "$(dirname "$0")/.."

sudo_if_needed() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

packages=()
# libclang-dev: fmi-sys runs bindgen, which loads libclang (libclang-cpp alone is not enough).
# gcc-mingw-w64-x86-64, llvm, wine, wine64: the win64 and darwin64 binaries and their tests
# (docs/platforms.md).
for pkg in libclang-dev valgrind gcc g++ unzip gcc-mingw-w64-x86-64 llvm wine wine64; do
  dpkg -s "$pkg" >/dev/null 2>&1 || packages+=("$pkg")
done
command -v python3 >/dev/null 2>&1 || packages+=(python3 python3-venv)
if [ ${#packages[@]} -gt 0 ]; then
  echo "setup: installing ${packages[*]}"
  sudo_if_needed apt-get update -qq
  sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${packages[@]}"
fi

./scripts/venv.sh

# Cross targets: rustup's standard libraries for Windows (mingw) and both macOS architectures.
targets=(x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin)
command -v rustup >/dev/null 2>&1 || {
  echo "setup: rustup not found: the win64 and darwin64 binaries need rustup's targets ${targets[*]}" \
       "(install rustup, or build linux64 only with FMU_PLATFORMS=linux; docs/platforms.md)"; exit 1; }
missing=()
for t in "${targets[@]}"; do
  rustup target list --installed | grep -qx "$t" || missing+=("$t")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: rustup target add ${missing[*]}"
  rustup target add "${missing[@]}" || {
    echo "setup: rustup cannot add ${missing[*]}; the Windows and macOS binaries cannot be built" \
         "(docs/platforms.md names the Debian rustc-web fallback; FMU_PLATFORMS=linux builds linux64 only)"; exit 1; }
fi
echo "setup: cross targets via rustup: ${targets[*]}"

# cargo-zigbuild + zig for the macOS binaries, in their own venv (.tools-venv)
if [ ! -x .tools-venv/bin/python ]; then
  python3 -m venv .tools-venv
fi
if ! cmp -s scripts/platforms/requirements.txt .tools-venv/.requirements; then
  .tools-venv/bin/pip install -q --disable-pip-version-check -r scripts/platforms/requirements.txt
  cp scripts/platforms/requirements.txt .tools-venv/.requirements
fi
echo "setup: macOS linking via $(.tools-venv/bin/cargo-zigbuild --version) and zig $(.tools-venv/bin/python -m ziglang version) (.tools-venv), rust-lld, llvm-lipo"

if ! command -v cargo-fuzz >/dev/null 2>&1; then
  cargo install cargo-fuzz --locked
fi

cargo build --release --workspace --all-targets
cargo run --release -p fmu-build
echo "setup: built $(cd target/fmu && ls | tr '\n' ' ')in target/fmu/"
