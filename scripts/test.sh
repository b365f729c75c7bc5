#!/usr/bin/env bash
# Run every check: formatting, lints, the Rust tests, the Python tests against the built FMUs,
# the Windows binary under wine, the paper figures on a short horizon, and the robustness checks
# (valgrind, RSS, short fuzz runs).
# Run scripts/setup.sh first (system packages, cargo-fuzz); the FMUs and the venv are brought up
# to date here too.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== fmu-build (the FMUs under test are the current sources)"
./scripts/venv.sh  # Controller.fmu bundles ROSCO's libdiscon.so from the venv's rosco wheel
cargo run --release -q -p fmu-build
echo "== cargo test"
cargo test --workspace --release
echo "== pytest"
./scripts/venv.sh
.venv/bin/python -m pytest tests/python -q
echo "== python/ (study package): ruff format, ruff check, pytest"
.venv/bin/ruff format --check python
.venv/bin/ruff check python
.venv/bin/python -m pytest python/tests -q
echo "== win64 binary under wine: life cycle, scenario and state bit for bit against linux64, misuse"
./scripts/platforms/wine-tests.sh
echo "== paper figures on a short horizon"
figs=$(mktemp -d)
.venv/bin/python examples/paper_figures.py --stop-time 0.2 --out "$figs"
rm -rf "$figs"
echo "== robustness: valgrind, instantiate/free cycles, fuzzing"
./scripts/robustness.sh
