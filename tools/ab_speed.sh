#!/usr/bin/env bash
# Speed of one rlrepro build over another on the same benchmark, measured side by side: each round
# runs both binaries at the same time, one per core (taskset), and swaps the cores every round, so
# that load from other tenants of a shared machine falls on both alike. The benchmark is any
# `rlrepro bench ...` command line whose last output line has key=value figures.
#
#   tools/ab_speed.sh OLD_BINARY NEW_BINARY ROUNDS KEY -- bench train --algo d3qn --env MinAtar-Breakout-v0 ...
#
# KEY is the figure compared: seconds_per_100k_steps (bench train; smaller is faster) or
# updates_per_s (bench update; larger is faster). Prints each round's two figures and the
# speed-up of NEW over OLD, then the median speed-up over the rounds and the ratio of each binary's
# fastest round. Needs 2 cores.
set -euo pipefail
if [ $# -lt 6 ] || [ "$5" != "--" ]; then
  echo "usage: $0 OLD_BINARY NEW_BINARY ROUNDS KEY -- BENCH_ARGS..." >&2
  exit 2
fi
old=$1 new=$2 rounds=$3 key=$4
shift 5
for b in "$old" "$new"; do [ -x "$b" ] || { echo "not an executable: $b" >&2; exit 2; }; done
case "$key" in
  seconds_per_100k_steps) faster_is=smaller ;;
  updates_per_s) faster_is=larger ;;
  *) echo "KEY must be seconds_per_100k_steps or updates_per_s, got $key" >&2; exit 2 ;;
esac
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
figure() { tail -1 "$1" | tr ' ' '\n' | sed -n "s/^$key=//p"; }
ratios=()
olds=()
news=()
for r in $(seq 1 "$rounds"); do
  if [ $((r % 2)) = 1 ]; then co=0 cn=1; else co=1 cn=0; fi
  taskset -c $co "$old" "$@" > "$work/old.$r" 2>&1 &
  po=$!
  taskset -c $cn "$new" "$@" > "$work/new.$r" 2>&1 &
  pn=$!
  wait $po || { echo "OLD failed:"; tail -5 "$work/old.$r"; exit 1; }
  wait $pn || { echo "NEW failed:"; tail -5 "$work/new.$r"; exit 1; }
  fo=$(figure "$work/old.$r") fn=$(figure "$work/new.$r")
  [ -n "$fo" ] && [ -n "$fn" ] || { echo "no $key= in the output of round $r" >&2; exit 1; }
  s=$(awk -v o="$fo" -v n="$fn" -v w="$faster_is" 'BEGIN { printf "%.4f", (w == "smaller") ? o / n : n / o }')
  ratios+=("$s")
  olds+=("$fo")
  news+=("$fn")
  echo "round $r: old $key=$fo (core $co), new $key=$fn (core $cn), new/old speed $s"
done
printf '%s\n' "${ratios[@]}" | sort -g | awk '{ v[NR] = $1 } END { m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2;
  printf "median speed-up of new over old, %d rounds: %.3f (min %.3f, max %.3f)\n", NR, m, v[1], v[NR] }'
# Load from other tenants only ever slows a process down, so each binary's fastest round is the
# figure least disturbed by it; their ratio is the second estimate.
best() { printf '%s\n' "$@" | sort -g | if [ "$faster_is" = smaller ]; then head -1; else tail -1; fi; }
bo=$(best "${olds[@]}") bn=$(best "${news[@]}")
awk -v o="$bo" -v n="$bn" -v w="$faster_is" -v k="$key" 'BEGIN {
  printf "fastest round of each: old %s=%s, new %s=%s, new/old speed %.3f\n", k, o, k, n, (w == "smaller") ? o / n : n / o }'
