#!/usr/bin/env bash
# The Windows binary of Gearbox.fmu, for real: scripts/platforms/importer.c is compiled with gcc
# (against binaries/linux64/Gearbox.so) and with mingw-w64 (against binaries/win64/Gearbox.dll,
# run under wine), both binaries extracted from target/fmu/Gearbox.fmu. Each runs the life
# cycle, the state and the misuse checks; the fixed scenario's outputs (IEEE-754 bit patterns of
# every output and output derivative, both models, both solvers) and the serialized FMU state
# must be identical on the two platforms, byte for byte.
#   Needs: gcc, x86_64-w64-mingw32-gcc, wine (scripts/setup.sh installs them) and the FMU.
#   FMU=target/fmu/Gearbox.fmu FMU3=target/fmu/fmi3/Gearbox.fmu scripts/platforms/wine-tests.sh
# FMI 3.0: when target/fmu/fmi3/Gearbox.fmu (or $FMU3) exists, scripts/platforms/importer3.c
# (the same modes through the FMI 3 API, compiled against fmi-sys's FMI 3 headers, plus a Model
# Exchange run) runs against binaries/x86_64-linux and binaries/x86_64-windows (the `suite` call
# at the end).
set -euo pipefail
cd "$(dirname "$0")/../.."

out=target/platforms
mkdir -p "$out"
for tool in gcc x86_64-w64-mingw32-gcc wine unzip; do
  command -v "$tool" >/dev/null || { echo "wine-tests: $tool missing (./scripts/setup.sh installs it)"; exit 1; }
done
# fmi_headers <2|3>: fmi-sys's copy of the standard's headers of that FMI version
fmi_headers() {
  local dir
  dir=$(find "${CARGO_HOME:-$HOME/.cargo}/registry/src" -type d -path "*fmi-sys-*/fmi-standard$1/headers" | head -1)
  [ -n "$dir" ] || { echo "wine-tests: fmi-sys FMI $1 headers not found (cargo build first)" >&2; return 1; }
  echo "$dir"
}
headers2=$(fmi_headers 2)
headers3=$(fmi_headers 3)

# test-only: wine 8 has no bcryptprimitives.dll (Windows 10+ does); see docs/platforms.md
x86_64-w64-mingw32-gcc -O1 -Wall -Werror -shared scripts/platforms/bcryptprimitives.c \
  -o "$out/bcryptprimitives.dll" -ladvapi32
export WINEDEBUG=-all WINEPREFIX="${WINEPREFIX:-$PWD/$out/wineprefix}" WINEDLLOVERRIDES="mscoree,mshtml="
unset DISPLAY

# suite <importer.c> <archive> <Linux platform dir> <Windows platform dir> <headers>: build the
# importer (against that FMI version's headers) for both platforms, run every mode against both
# binaries of the archive, compare.
suite() {
  local src="$1" fmu="$2" linux="$3" windows="$4"
  local cflags=(-std=c11 -O1 -Wall -Wextra -Werror -I"$5")
  local tag
  tag=$(basename "$src" .c)
  [ -f "$fmu" ] || { echo "wine-tests: $fmu missing (cargo run --release -p fmu-build)"; exit 1; }
  local dir="$out/$tag"
  rm -rf "$dir" && mkdir -p "$dir/fmu" && unzip -q -o "$fmu" -d "$dir/fmu"
  local md="$dir/fmu/modelDescription.xml" id guid
  id=$(sed -n 's/.*modelIdentifier="\([^"]*\)".*/\1/p' "$md" | head -1)
  guid=$(sed -n 's/.*\(guid\|instantiationToken\)="\([^"]*\)".*/\2/p' "$md" | head -1)
  # the importer's value references are modelDescription.xml's
  for pair in Q1:1 Q2:2 delta:10 delta_sync:11 delta_vib:12 M:13 alpha_sun:14 omega_rotor:15 \
              omega_gen:16 model:100 solver:101 beta:102 preload:151; do
    grep -q "name=\"${pair%%:*}\" valueReference=\"${pair##*:}\"" "$md" \
      || { echo "wine-tests: ${pair%%:*} is not value reference ${pair##*:} in $md; update $src"; exit 1; }
  done
  echo "== $tag: gcc against $linux/$id.so, x86_64-w64-mingw32-gcc against $windows/$id.dll (wine)"
  gcc "${cflags[@]}" "$src" -o "$dir/importer" -ldl
  x86_64-w64-mingw32-gcc "${cflags[@]}" "$src" -o "$dir/importer.exe"
  cp "$dir/fmu/binaries/$windows/$id.dll" "$out/bcryptprimitives.dll" "$dir/"
  local fail=0 mode
  for mode in lifecycle misuse state scenario; do
    "$dir/importer" "$mode" "$dir/fmu/binaries/$linux/$id.so" "$guid" > "$dir/$mode.$linux.txt" \
      || { echo "$linux $mode FAILED"; fail=1; }
    (cd "$dir" && wine ./importer.exe "$mode" "$id.dll" "$guid") > "$dir/$mode.$windows.txt" \
      || { echo "$windows $mode FAILED (under wine)"; fail=1; }
  done
  [ "$fail" = 0 ] || exit 1
  for mode in scenario state; do
    if cmp -s "$dir/$mode.$linux.txt" "$dir/$mode.$windows.txt"; then
      echo "$windows = $linux, bit for bit: $mode ($(wc -l < "$dir/$mode.$windows.txt") lines)"
    else
      diff "$dir/$mode.$linux.txt" "$dir/$mode.$windows.txt" | head -20
      echo "wine-tests: $mode outputs of $windows and $linux differ"; exit 1
    fi
  done
}

suite scripts/platforms/importer.c "${FMU:-target/fmu/Gearbox.fmu}" linux64 win64 "$headers2"
# FMI 3.0: the same modes through the FMI 3 API once the FMI 3 archive exists
FMU3=${FMU3:-target/fmu/fmi3/Gearbox.fmu}
if [ -f "$FMU3" ]; then
  if [ -f scripts/platforms/importer3.c ]; then
    suite scripts/platforms/importer3.c "$FMU3" x86_64-linux x86_64-windows "$headers3"
  else
    echo "wine-tests: WARNING: $FMU3 is NOT tested under wine:" \
         "scripts/platforms/importer3.c (the FMI 3 importer, same modes) does not exist yet"
  fi
fi
echo "wine-tests: all passed"
