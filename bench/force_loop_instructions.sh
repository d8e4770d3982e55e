#!/usr/bin/env bash
# Instruction counts (valgrind callgrind, Ir) of the DEM contact force loop — the inclusive
# cost of the force loop's compute(Particles&, LeesEdwardsBox const&, PairListView const&,
# double), whatever its class is called — for spheres, spheroids and rods, in the golden
# dem cases of tests/golden/test_golden.cpp on one thread (250 grains, α = 1.5, insertion at
# φ 0.4 with overlaps pushed apart, then 600 shear steps at constant volume). With two
# binaries it prints both and the ratio NEW/BASE per shape (target: within 1 %).
#   bench/force_loop_instructions.sh [NEW_BINARY [BASE_BINARY]]   (default build/granlc)
# About 6 minutes per binary (the rod case dominates).
set -euo pipefail
new=${1:-build/granlc}
base=${2:-}
command -v valgrind > /dev/null || { echo "force_loop_instructions.sh: valgrind not found (apt-get install valgrind)" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
args=(--alpha 1.5 --grains 250 --mode volume --phi 0.4 --phi-insert 0.4 --shear-steps 600 --snapshots 5
      --strain-stats 0 --threads 1 --seed 3 --quiet)
loop_ir() {  # binary shape -> Ir of the force loop
  valgrind --tool=callgrind --callgrind-out-file="$dir/cg" "$1" dem --shape "$2" "${args[@]}" --out "$dir/o.h5" \
    > /dev/null 2> "$dir/log"
  rm -f "$dir/o.h5"
  callgrind_annotate --inclusive=yes "$dir/cg" 2> /dev/null |
    grep -F 'compute(granlc::dem::Particles&, granlc::dem::LeesEdwardsBox const&, granlc::dem::PairListView const&, double) [' |
    head -1 | awk '{gsub(",", "", $1); print $1}'
}
printf "%-9s %16s" shape "Ir ($(basename "$new"))"
[[ -n "$base" ]] && printf " %16s %9s" "Ir (base)" ratio
printf "\n"
for shape in sphere spheroid rod; do
  n=$(loop_ir "$new" "$shape")
  printf "%-9s %16s" "$shape" "$n"
  if [[ -n "$base" ]]; then
    b=$(loop_ir "$base" "$shape")
    printf " %16s %9.4f" "$b" "$(awk -v n="$n" -v b="$b" 'BEGIN { print n / b }')"
  fi
  printf "\n"
done
