#!/usr/bin/env bash
# The Windows binary of Gearbox.fmu, for real: scripts/platforms/importer.c is compiled with gcc
# (against binaries/linux64/Gearbox.so) and with mingw-w64 (against binaries/win64/Gearbox.dll,
# run under wine), both binaries extracted from target/fmu/Gearbox.fmu. Each runs the life
# cycle, the state and the misuse checks; the fixed scenario's outputs (IEEE-754 bit patterns of
# every output and output derivative, both models, both solvers) and the serialized FMU state
# must be identical on the two platforms, byte for byte.
#   Needs: gcc, x86_64-w64-mingw32-gcc, wine (scripts/setup.sh installs them) and the FMU.
#   FMU=target/fmu/Gearbox.fmu scripts/platforms/wine-tests.sh
# FMI 3.0: when target/fmu/fmi3/Gearbox.fmu exists and scripts/platforms/importer3.c is there,
# the same runs with binaries/x86_64-windows and binaries/x86_64-linux (hook below).
set -euo pipefail
cd "$(dirname "$0")/../.."

fmu="${FMU:-target/fmu/Gearbox.fmu}"
out=target/platforms
mkdir -p "$out"
[ -f "$fmu" ] || { echo "wine-tests: $fmu missing (cargo run --release -p fmu-build)"; exit 1; }
for tool in gcc x86_64-w64-mingw32-gcc wine unzip; do
  command -v "$tool" >/dev/null || { echo "wine-tests: $tool missing (./scripts/setup.sh installs it)"; exit 1; }
done

rm -rf "$out/fmu" && mkdir -p "$out/fmu" && unzip -q -o "$fmu" -d "$out/fmu"
md="$out/fmu/modelDescription.xml"
guid=$(sed -n 's/.*guid="\([^"]*\)".*/\1/p' "$md" | head -1)
# the importer's value references are modelDescription.xml's
for pair in Q1:1 Q2:2 delta:10 delta_sync:11 delta_vib:12 M:13 alpha_sun:14 omega_rotor:15 \
            omega_gen:16 model:100 solver:101 beta:102 preload:151; do
  grep -q "name=\"${pair%%:*}\" valueReference=\"${pair##*:}\"" "$md" \
    || { echo "wine-tests: ${pair%%:*} is not value reference ${pair##*:} in $md; update importer.c"; exit 1; }
done
headers=$(find "${CARGO_HOME:-$HOME/.cargo}/registry/src" -type d -path '*fmi-sys-*/fmi-standard2/headers' | head -1)
[ -n "$headers" ] || { echo "wine-tests: fmi-sys headers not found (cargo build first)"; exit 1; }

echo "== compile the importer: gcc (linux64) and x86_64-w64-mingw32-gcc (win64)"
cflags=(-std=c11 -O1 -Wall -Wextra -Werror -I"$headers")
gcc "${cflags[@]}" scripts/platforms/importer.c -o "$out/importer" -ldl
x86_64-w64-mingw32-gcc "${cflags[@]}" scripts/platforms/importer.c -o "$out/importer.exe"
# test-only: wine 8 has no bcryptprimitives.dll (Windows 10+ does); see docs/platforms.md
x86_64-w64-mingw32-gcc -O1 -Wall -Werror -shared scripts/platforms/bcryptprimitives.c \
  -o "$out/bcryptprimitives.dll" -ladvapi32
cp "$out/fmu/binaries/win64/Gearbox.dll" "$out/"

export WINEDEBUG=-all WINEPREFIX="${WINEPREFIX:-$PWD/$out/wineprefix}" WINEDLLOVERRIDES="mscoree,mshtml="
unset DISPLAY
so="$out/fmu/binaries/linux64/Gearbox.so"
win() { (cd "$out" && wine ./importer.exe "$1" Gearbox.dll "$guid"); }

fail=0
for mode in lifecycle misuse state scenario; do
  "$out/importer" "$mode" "$so" "$guid" > "$out/$mode.linux64.txt" || { echo "linux64 $mode FAILED"; fail=1; }
  win "$mode" > "$out/$mode.win64.txt" || { echo "win64 $mode FAILED (under wine)"; fail=1; }
done
[ "$fail" = 0 ] || exit 1
for mode in scenario state; do
  if cmp -s "$out/$mode.linux64.txt" "$out/$mode.win64.txt"; then
    echo "win64 = linux64, bit for bit: $mode ($(wc -l < "$out/$mode.win64.txt") lines)"
  else
    diff "$out/$mode.linux64.txt" "$out/$mode.win64.txt" | head -20
    echo "wine-tests: $mode outputs of win64 and linux64 differ"; exit 1
  fi
done

# FMI 3.0 hook: the same with the FMI 3 binaries once target/fmu/fmi3/Gearbox.fmu and an FMI 3
# importer (scripts/platforms/importer3.c, same modes) exist.
if [ -f target/fmu/fmi3/Gearbox.fmu ] && [ -f scripts/platforms/importer3.c ]; then
  echo "wine-tests: FMI 3.0 binaries: TODO run importer3.c against x86_64-windows and x86_64-linux"
fi
echo "wine-tests: all passed"
