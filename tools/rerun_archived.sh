#!/usr/bin/env bash
# Rerun archived runs (reports/runs/<budget>/<paper>/<hash>/) with a binary and compare each new
# curve.csv with the archived one byte for byte: whether this machine and build compute what the
# machine that made the archive computed.
#   tools/rerun_archived.sh build/bin/rlrepro reports/runs/smoke/spac/*/
# Prints one line per run that differs and a summary; exits 1 when any differs. The runs go to a
# temporary folder, removed at the end.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 RLREPRO_BINARY RUN_DIR..." >&2
  exit 2
fi
bin=$1
shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
same=0
differ=0
for d in "$@"; do
  d=${d%/}
  [ -f "$d/config.json" ] || continue
  h=$(basename "$d")
  /usr/bin/python3 -c 'import json, sys; json.dump(json.load(open(sys.argv[1]))["spec"], open(sys.argv[2], "w"))' \
    "$d/config.json" "$work/$h.json"
  if ! "$bin" train --spec "$work/$h.json" --out "$work/$h" --quiet > "$work/$h.log" 2>&1; then
    echo "FAILED TO RUN: $d (see the log below)"
    tail -5 "$work/$h.log"
    differ=$((differ + 1))
    continue
  fi
  if cmp -s "$d/curve.csv" "$work/$h/curve.csv"; then
    same=$((same + 1))
  else
    differ=$((differ + 1))
    echo "DIFFERS: $d"
  fi
done
echo "same $same, differ $differ"
[ "$differ" -eq 0 ]
