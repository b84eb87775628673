#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Runs every fuzz target of build dir $1 for $2 seconds (default 60), starting from its
# regression corpus tests/fuzz/data/<name>/ (read only). New inputs go to $1/corpus/<name>/,
# failures to $1/artifacts/; copy the interesting ones into tests/fuzz/data/<name>/ so that
# tomp_fuzz_tests replays them in every normal test run.
set -eu
build="$1"
seconds="${2:-60}"
root="$(cd "$(dirname "$0")/.." && pwd)"
status=0
for name in slsqp expression loader; do
  mkdir -p "$build/corpus/$name" "$build/artifacts"
  echo "== fuzzing $name for $seconds s"
  "$build/${name}_fuzz" -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$name-" \
    "$build/corpus/$name" "$root/tests/fuzz/data/$name" || status=1
done
exit $status
