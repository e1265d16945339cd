#!/bin/sh
# Packs bench/kit.sh's folder from a build and runs it with one GPU test and two benchmarks (the
# submit latency, and record mode, which checks its rows against evaluate()):
# every result file is written and the tools run from the folder alone.
#   sh cmake/check_kit.sh <build folder> <source folder> <scratch folder>
set -eu
build=$1 source=$2 scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch"
sh "$source/bench/kit.sh" "$scratch/kit" "$build" >/dev/null
GTEST_FILTER='Submit.ATicketGivesWhatTheCpuReferenceGives' BENCH_FILTER='^(submit_1000|catmull_rom_3d/gpu_recorded)/' \
  "$scratch/kit/run.sh" "$scratch/results" >"$scratch/run.txt" 2>&1 || { cat "$scratch/run.txt"; exit 1; }
fail() { echo "kit: $1" >&2; cat "$scratch/run.txt"; exit 1; }
grep -q '^gpu:0' "$scratch/results/devices.txt" || fail "no device listed"
grep -q 'agreement: .*: ok' "$scratch/results/demo.txt" || fail "the demo did not agree"
grep -q 'tests="1" failures="0"' "$scratch/results/gpu_tests.xml" || fail "the GPU test did not pass"
for name in submit_1000/gpu catmull_rom_3d/gpu_recorded; do
  grep -q "\"name\": \"$name" "$scratch/results/bench.json" || fail "no $name result"
done
# A benchmark that failed (record mode's rows differing from evaluate()'s, say) says so there.
if grep -q '"error_occurred": true' "$scratch/results/bench.json"; then fail "a benchmark failed"; fi
rm -rf "$scratch"
echo "kit: ok"
