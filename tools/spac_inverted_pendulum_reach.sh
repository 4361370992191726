#!/usr/bin/env bash
# The seed study behind SPAC's InvertedPendulum learning test (tests/learning_spac): for each seed,
# the first step at which a run of `rlrepro train` with the test's settings (spac defaults,
# 5,000 random steps, 10 deterministic evaluation episodes every 1,000 steps) reaches a mean
# evaluation return of 950, and how many seeds reach it within 30,000 steps. Rerun it whenever a
# change moves SPAC's curves, and check the test's stated per-seed rate against it.
#   tools/spac_inverted_pendulum_reach.sh build/bin/rlrepro 0 29 /tmp/spac-ip [JOBS]
# Runs FIRST..LAST to 40,000 steps (about 2 min each on one core), JOBS side by side (default 2),
# into OUT/s<seed>/ (a run folder already finished is reused), then prints one line per seed and
# the summary. Runs that end early or fail are reported, not counted.
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: $0 RLREPRO_BINARY FIRST_SEED LAST_SEED OUT_DIR [JOBS]" >&2
  exit 2
fi
bin=$(realpath "$1")
first=$2
last=$3
out=$4
jobs=${5:-2}
mkdir -p "$out"
seq "$first" "$last" | xargs -P "$jobs" -I{} sh -c '
  [ -f "$2/s$1/final.json" ] && exit 0
  "$0" train --algo spac --env InvertedPendulum-v4 --seed "$1" --steps 40000 --eval-every 1000 \
    --eval-episodes 10 --set start_steps=5000 --out "$2/s$1" --resume --quiet > "$2/s$1.log" 2>&1 ||
    echo "seed $1: rlrepro train failed (see $2/s$1.log)"' "$bin" {} "$out"
for s in $(seq "$first" "$last"); do
  f="$out/s$s/curve.csv"
  [ -f "$out/s$s/final.json" ] || { echo "seed $s: no final.json, not counted"; continue; }
  # curve.csv's first two columns: env_step, eval_return_mean; the first evaluation past step 0 at >= 950.
  awk -F, -v s="$s" 'NR > 1 && $1 > 0 && $2 >= 950 { print "seed " s ": 950 first at " $1; found = 1; exit }
                      END { if (!found) print "seed " s ": 950 not reached within 40000" }' "$f"
done | tee "$out/reach.txt"
awk '/first at/ { n++; if ($6 <= 30000) k++ } /not reached/ { n++ }
     END { printf "%d of %d seeds reach 950 within 30000 steps\n", k, n }' "$out/reach.txt"
