#!/usr/bin/env bash
# Robustness checks of Gearbox.fmu beyond `cargo test` (tests/conformance.rs, tests/robustness.rs):
#   1. a bare C importer (scripts/robustness/lifecycle.c, gcc) dlopens the built binary and runs a
#      full life cycle under valgrind memcheck (--error-exitcode=1 --leak-check=full), then
#      natively with 10,000 instantiate/free cycles and an RSS-growth limit; the Rotor and
#      Generator binaries loaded, instantiated, freed and unloaded under valgrind;
#   2. each cargo-fuzz target for FUZZ_SECONDS (default 20) from its corpus.
# Needs: gcc, valgrind, cargo-fuzz (cargo install cargo-fuzz --locked); uses RUSTC_BOOTSTRAP=1
# because cargo-fuzz passes nightly-only flags. Run scripts/setup.sh (or cargo build --release) first.
#   FUZZ_SECONDS=300 scripts/robustness.sh      # a longer fuzz run
#   SKIP_FUZZ=1 scripts/robustness.sh           # valgrind and RSS only
set -euo pipefail
cd "$(dirname "$0")/.."

FUZZ_SECONDS="${FUZZ_SECONDS:-20}"
out=target/robustness
mkdir -p "$out"

echo "== build the FMU binary"
cargo build --release -q -p gearbox-fmu
so=target/release/libgearbox_fmu.so
# the binary inside the packaged FMU when there is one (what importers load)
if [ -f target/fmu/Gearbox.fmu ] && command -v unzip >/dev/null; then
  unzip -o -q -j target/fmu/Gearbox.fmu binaries/linux64/Gearbox.so -d "$out" && so="$out/Gearbox.so"
  unzip -o -q -j target/fmu/Gearbox.fmu modelDescription.xml -d "$out"
  md="$out/modelDescription.xml"
else
  md=modelDescription/modelDescription.xml
fi
guid=$(sed -n 's/.*guid="\([^"]*\)".*/\1/p' "$md" | head -1)
headers=$(find "${CARGO_HOME:-$HOME/.cargo}/registry/src" -type d -path '*fmi-sys-*/fmi-standard2/headers' | head -1)
[ -n "$headers" ] || { echo "fmi-sys headers not found (cargo build first)"; exit 1; }

echo "== C importer: gcc"
gcc -std=c11 -O1 -g -Wall -Wextra -Werror -I"$headers" scripts/robustness/lifecycle.c -o "$out/lifecycle" -ldl

echo "== valgrind memcheck: full life cycle + 100 cycles through $so"
valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,possible \
  --log-file="$out/valgrind.log" "$out/lifecycle" "$so" "$guid" 100 1000000 \
  || { cat "$out/valgrind.log"; exit 1; }
grep -E "ERROR SUMMARY|definitely|indirectly|possibly|still reachable|in use at exit" "$out/valgrind.log" | sed 's/^==[0-9]*== */valgrind: /'


echo "== 10,000 instantiate/free cycles natively, RSS growth < 2048 KiB"
# One instance is tens of KiB (model, discretisation cache, a snapshot): a leak of one instance
# per cycle would be hundreds of MiB, of 200 bytes per cycle 2 MiB.
"$out/lifecycle" "$so" "$guid" 10000 2048

echo "== valgrind memcheck: load, instantiate, free, unload, 3 times, for Rotor and Generator"
# Heap that a binary keeps only from static memory is lost at each dlclose.
gcc -std=c11 -O1 -g -Wall -Wextra -Werror -I"$headers" scripts/robustness/reload.c -o "$out/reload" -ldl
for m in Rotor Generator; do
  crate=$(echo "$m" | tr 'A-Z' 'a-z')
  if [ -f "target/fmu/$m.fmu" ] && command -v unzip >/dev/null; then
    unzip -o -q -j "target/fmu/$m.fmu" "binaries/linux64/$m.so" -d "$out" && lib="$out/$m.so"
    mguid=$(unzip -p "target/fmu/$m.fmu" modelDescription.xml | sed -n 's/.*guid="\([^"]*\)".*/\1/p' | head -1)
  else
    cargo build --release -q -p "$crate-fmu"
    lib="target/release/lib${crate}_fmu.so"
    # the binary names its GUID when it refuses another one
    mguid=$("$out/reload" "$lib" "{}" 1 2>&1 | sed -n 's/.*this binary has \({[^}]*}\).*/\1/p' | head -1)
  fi
  valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,possible \
    --log-file="$out/valgrind-reload-$m.log" "$out/reload" "$lib" "$mguid" 3 \
    || { cat "$out/valgrind-reload-$m.log"; exit 1; }
  grep -E "definitely|in use at exit" "$out/valgrind-reload-$m.log" | sed "s/^==[0-9]*== */valgrind $m: /"
done

if [ -n "${SKIP_FUZZ:-}" ]; then exit 0; fi
command -v cargo-fuzz >/dev/null || { echo "cargo-fuzz missing: cargo install cargo-fuzz --locked"; exit 1; }
echo "== fuzz: ${FUZZ_SECONDS}s per target"
export RUSTC_BOOTSTRAP=1
cargo fuzz build -O
for t in calls deserialize params; do
  mkdir -p "fuzz/corpus/$t"
  cargo fuzz run -O "$t" "fuzz/corpus/$t" fuzz/seeds/"$t" fuzz/regressions/"$t" -- \
    -max_total_time="$FUZZ_SECONDS" -seed="${FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    > "$out/fuzz-$t.log" 2>&1 || { tail -60 "$out/fuzz-$t.log"; echo "fuzz target $t FAILED"; exit 1; }
  echo "fuzz $t: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/fuzz-$t.log" | grep -o '[0-9]*$') executions, no crash"
done
# FMI 3.0 front: call sequences on CS/ME instances and state blobs (fuzz/common/fmi3.rs)
for t in fmi3_calls fmi3_state_blobs; do
  mkdir -p "fuzz/corpus/$t" "fuzz/regressions/$t"
  cargo fuzz run -O "$t" "fuzz/corpus/$t" fuzz/seeds/"$t" fuzz/regressions/"$t" -- \
    -max_total_time="${FMI3_FUZZ_SECONDS:-10}" -seed="${FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    > "$out/fuzz-$t.log" 2>&1 || { tail -60 "$out/fuzz-$t.log"; echo "fuzz target $t FAILED"; exit 1; }
  echo "fuzz $t: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/fuzz-$t.log" | grep -o '[0-9]*$') executions, no crash"
done
echo "robustness: all passed"
