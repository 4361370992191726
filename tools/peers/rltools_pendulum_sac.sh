#!/usr/bin/env bash
# Peer benchmark: RLtools' SAC Pendulum-v1 benchmark (10k env steps, 64-64, batch 100) against
# `rlrepro train` with the same protocol, run alternately, single-threaded, wall time per process.
#
#   tools/peers/rltools_pendulum_sac.sh RLREPRO_BINARY RLTOOLS_SOURCE [ROUNDS]
#
# RLTOOLS_SOURCE: a checkout of github.com/rl-tools/rl-tools (measured at commit 9acdf5c8, 2026-02-08).
# Its example src/rl/environments/pendulum/sac/cpu/training.cpp, built with -DBENCHMARK, is the CMake
# target rl_environments_pendulum_sac_benchmark. It is compiled here directly, with the flags that
# target gets (Release, RLtools' -ffast-math -march=native -Ofast) and the OpenBLAS backend, because
# RLtools' CMake configure step downloads dependencies. Needs Debian's libopenblas-dev.
#
# RLtools' protocol (training.h and the library defaults): 10,000 steps, one environment, the first
# 100 steps uniformly random, then one critic, actor, temperature and target update per step (9,900
# updates), replay capacity 10,000, batch 100, actor and critic 64-64 ReLU, Adam lr 1e-3 everywhere,
# gamma 0.99, tau 0.005, learned temperature starting at 0.5, target entropy -1, no evaluation in
# benchmark mode. rlrepro is given the same settings (its one deterministic evaluation episode of
# 200 steps at the end cannot be switched off). Adam's epsilon differs (RLtools 1e-7, ours 1e-8),
# which does not change the work.
#
# OpenBLAS: these machines set OPENBLAS_CORETYPE=Haswell (and OPENBLAS_L2_SIZE) because older
# OpenBLAS builds misbehave on their processor; the comparison is against OpenBLAS's native
# kernel, so the two variables are unset for the RLtools process only (with them RLtools takes about
# twice as long on the AVX-512 machine). OPENBLAS_NUM_THREADS=1.
#
# Prints each round's two times, then the best of each and best(RLtools) / best(rlrepro).
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 RLREPRO_BINARY RLTOOLS_SOURCE [ROUNDS]" >&2
  exit 2
fi
bin=$(realpath "$1")
src=$(realpath "$2")
rounds=${3:-6}
example=$src/src/rl/environments/pendulum/sac/cpu/training.cpp
[ -x "$bin" ] || { echo "not an executable: $bin" >&2; exit 2; }
[ -f "$example" ] || { echo "no RLtools Pendulum SAC example at $example" >&2; exit 2; }
blas=/usr/lib/x86_64-linux-gnu/openblas-pthread
[ -e "$blas/libopenblas.so" ] || { echo "OpenBLAS not found in $blas (apt-get install libopenblas-dev)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "building RLtools' benchmark ..." >&2
g++ -std=gnu++17 -O3 -DNDEBUG -ffast-math -march=native -Ofast \
  -DBENCHMARK -DRL_TOOLS_BACKEND_ENABLE_BLAS -DRL_TOOLS_BACKEND_ENABLE_OPENBLAS \
  -DRL_TOOLS_DISABLE_HDF5 -DRL_TOOLS_DISABLE_TENSORBOARD -I "$src/include" "$example" \
  -o "$work/rltools_pendulum_sac" -L"$blas" -Wl,-rpath,"$blas" -lopenblas -lpthread

now() { date +%s.%N; }
seconds() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
smaller() { awk -v a="$1" -v b="$2" 'BEGIN { print (a < b ? a : b) }'; }
best_theirs=1000000
best_ours=1000000
ratios=""
for r in $(seq 1 "$rounds"); do
  t0=$(now)
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 "$work/rltools_pendulum_sac" > "$work/rltools.log" 2>&1
  t1=$(now)
  rm -rf "$work/run"
  "$bin" train --algo sac --env Pendulum-v1 --steps 10000 --eval-every 100000 --eval-episodes 1 \
    --set hidden=64,64 --set batch_size=100 --set start_steps=100 --set update_after=100 \
    --set buffer_size=10000 --set lr=1e-3 --set alpha_lr=1e-3 --set initial_alpha=0.5 \
    --out "$work/run" --quiet > "$work/rlrepro.log" 2>&1
  t2=$(now)
  theirs=$(seconds "$t0" "$t1")
  ours=$(seconds "$t1" "$t2")
  ratio=$(awk -v t="$theirs" -v o="$ours" 'BEGIN { printf "%.3f", t / o }')
  ratios="$ratios $ratio"
  echo "round $r: RLtools $theirs s, rlrepro $ours s, RLtools / rlrepro = $ratio"
  best_theirs=$(smaller "$theirs" "$best_theirs")
  best_ours=$(smaller "$ours" "$best_ours")
done
awk -v r="$rounds" -v t="$best_theirs" -v o="$best_ours" \
  'BEGIN { printf "best of %d: RLtools %.3f s, rlrepro %.3f s, RLtools / rlrepro = %.2f\n", r, t, o, t / o }'
# The two programs run one after the other, so a shared machine's load can favour either in a
# round; the median of the rounds' own ratios is the second figure.
echo "$ratios" | tr ' ' '\n' | sed '/^$/d' | sort -g |
  awk '{ v[NR] = $1 } END { m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2;
         printf "median of the %d rounds\x27 RLtools / rlrepro: %.2f (min %.2f, max %.2f)\n", NR, m, v[1], v[NR] }'
