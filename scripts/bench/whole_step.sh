#!/usr/bin/env bash
# Instructions of fmi2DoStep alone and of the whole communication step (set 2 inputs, DoStep,
# get 7 outputs) through the C ABI of target/fmu/Gearbox.fmu, counted by callgrind (repeatable on
# a loaded machine, unlike times). Run after fmu-build.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
unzip -q -o target/fmu/Gearbox.fmu binaries/linux64/Gearbox.so modelDescription.xml -d "$work"
guid=$(grep -o 'guid="[^"]*"' "$work/modelDescription.xml" | head -1 | cut -d'"' -f2)
headers=$(dirname "$(find ~/.cargo/registry/src -path '*fmi-sys*' -name fmi2Functions.h | head -1)")
cc -O2 -I"$headers" scripts/bench/whole_step.c -o "$work/whole_step" -ldl
instructions() { # case N model
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$work/whole_step" \
    "$work/binaries/linux64/Gearbox.so" "$guid" "$1" "$2" "$3" >/dev/null 2>"$work/cg.log"
  grep -o 'Collected : [0-9]*' "$work/cg.log" | grep -o '[0-9]*'
}
n=20000
for model in 2 1; do
  base=$(instructions step 0 "$model")
  step=$(( ($(instructions step $n "$model") - base) / n ))
  whole=$(( ($(instructions whole $n "$model") - base) / n ))
  name=$([ "$model" = 2 ] && echo "full model" || echo "two-mass")
  awk -v m="$name" -v s="$step" -v w="$whole" 'BEGIN {
    printf "%-10s fmi2DoStep %5d instructions; set 2 + DoStep + get 7: %5d (%.2fx)\n", m, s, w, w / s }'
done
