#!/usr/bin/env bash
# Set up a fresh machine and build every FMU into target/fmu/. Safe to run again.
#   - Debian packages: libclang (for fmi-sys' bindgen), valgrind, gcc, g++ (libFuzzer) and unzip
#   - cargo-fuzz (libFuzzer driver for the fuzz targets in fuzz/)
#   - Python venv .venv with the pinned test requirements (fmpy, libcosimpy, pytest, ...)
#   - cargo build of the workspace and the FMU archives by fmu-build
set -euo pipefail
cd "$(dirname "$0")/.."

sudo_if_needed() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

packages=()
# libclang-dev: fmi-sys runs bindgen, which loads libclang (libclang-cpp alone is not enough).
for pkg in libclang-dev valgrind gcc g++ unzip; do
  dpkg -s "$pkg" >/dev/null 2>&1 || packages+=("$pkg")
done
command -v python3 >/dev/null 2>&1 || packages+=(python3 python3-venv)
if [ ${#packages[@]} -gt 0 ]; then
  echo "setup: installing ${packages[*]}"
  sudo_if_needed apt-get update -qq
  sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${packages[@]}"
fi

./scripts/venv.sh

if ! command -v cargo-fuzz >/dev/null 2>&1; then
  cargo install cargo-fuzz --locked
fi

cargo build --release --workspace --all-targets
cargo run --release -p fmu-build
echo "setup: built $(cd target/fmu && ls | tr '\n' ' ')in target/fmu/"
