#!/usr/bin/env bash
# The coaching's table: every shipped exercise the README's coaching section names, done by the
# virtual people 2..6 correctly and with the exercise's mistake, on the virtual Kinects' skeletons
# and (with --depth) through the body tracker. One `tandem demo --fast` at a time (they are run
# one after another: each uses a core), drawn off-screen at --size (default 320x180: the cues and
# the scores do not depend on it). Prints one tab-separated row per run: source, exercise,
# person, correct/mistake, score, the session cost, the cost above the source's floor and the
# routine's yardstick (core/coaching/session_score.hpp), the cues given ("t_s text" joined by
# " | ") and the advice.
#
#   toolchain/coaching-table.sh [--tandem build/dev/firmware/tandem] [--out DIR] [--depth|--skeleton|--both]
#                               [--people "2 3 4 5 6"] [--exercises "bar-curl marching ..."]
#                               [--runs "correct mistake"] [--size WxH] [--routines DIR]
# --routines DIR grades against DIR/<exercise>.routine (e.g. routines remade by `tandem routines
# make`, before they replace the shipped ones) instead of the shipped routine.
set -euo pipefail

tandem=build/dev/firmware/tandem
out=${TMPDIR:-/tmp}/tandem-coaching-table
sources="skeleton depth"
people="2 3 4 5 6"
exercises="bar-curl marching vertical-press horse-stance"
runs="correct mistake"
size=320x180
routines=
while [ $# -gt 0 ]; do
  case "$1" in
    --tandem) tandem=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --depth) sources=depth; shift ;;
    --skeleton) sources=skeleton; shift ;;
    --both) sources="skeleton depth"; shift ;;
    --people) people=$2; shift 2 ;;
    --exercises) exercises=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --routines) routines=$2; shift 2 ;;
    -h|--help) sed -n 2,15p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "coaching-table: unknown option $1" >&2; exit 2 ;;
  esac
done

mkdir -p "$out"
printf 'source\texercise\tperson\trun\tscore\tcost\tabove_floor\tyardstick\tcues\tadvice\n'
for source in $sources; do
  for exercise in $exercises; do
    for person in $people; do
      for run in $runs; do
        dir="$out/$source-$exercise-$person-$run"
        args=(demo --fast --offscreen --every 10000 --size "$size" --exercise "$exercise" --person "$person" --out "$dir")
        [ "$source" = depth ] && args+=(--depth)
        [ "$run" = mistake ] && args+=(--mistake)
        [ -n "$routines" ] && args+=(--routine "$routines/$exercise.routine")
        if ! "$tandem" "${args[@]}" >"$dir.log" 2>&1; then
          printf '%s\t%s\t%s\t%s\tFAILED\t\t\t\t(see %s)\t\n' "$source" "$exercise" "$person" "$run" "$dir.log"
          continue
        fi
        python3 - "$dir/summary.json" "$source" "$exercise" "$person" "$run" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
cues = " | ".join(f"{c['t_s']:.1f} {c['text']}" for c in s["cues"])
costs = [f"{s[k]:.3f}" for k in ("session_cost", "cost_above_floor", "still_cost")]
print("\t".join(sys.argv[2:6] + [str(s["score"])] + costs + [cues, s.get("advice", "")]))
PY
      done
    done
  done
done
