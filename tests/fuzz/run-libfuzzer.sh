#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded time (SPEC §12: every decoder fuzzed), starting from
# its committed corpus in tests/fuzz/corpus/<target>/ (read only; new inputs go to a scratch
# folder, so the repository's corpus changes only when someone copies a finding in).
#   tests/fuzz/run-libfuzzer.sh [SECONDS_PER_TARGET]     (default 20)
# Builds the `fuzz` preset (clang-19 with libFuzzer, ASan and UBSan). Fails on a crash, a
# sanitizer report or a leak; prints each target's executions and coverage.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${1:-20}"
targets=(skeleton_text routine_file session_row bundle_manifest config)
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT
status=0
for t in "${targets[@]}"; do
  mkdir -p "${scratch}/${t}"
  log="${scratch}/${t}.log"
  if ! "build/fuzz/tests/fuzz/fuzz_${t}" -max_total_time="${seconds}" -print_final_stats=1 \
      -max_len=65536 -rss_limit_mb=2048 -artifact_prefix="${scratch}/${t}-" \
      "${scratch}/${t}" "tests/fuzz/corpus/${t}" >"${log}" 2>&1; then
    echo "fuzz_${t}: FAILED" >&2
    tail -n 40 "${log}" >&2
    status=1
    continue
  fi
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "${log}")"
  cov="$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "${log}" | tail -n 1)"
  corpus="$(grep -Eo 'corp: [0-9]+/[0-9]+[a-zA-Z]*' "${log}" | tail -n 1)"
  echo "fuzz_${t}: ${execs} executions in ${seconds} s, ${cov}, ${corpus}, no crash"
done
exit "${status}"
