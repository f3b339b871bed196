#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, tests/fuzz) and runs each for a fixed time
# (docs/design.md §Errors: never a crash). CI: `tools/fuzz.sh 20`.
# A longer run: `tools/fuzz.sh 3600 [name...]`.
# New inputs go to build-fuzz/corpus/<name> (not the committed corpus); a crash leaves its
# input in build-fuzz/artifacts/ and fails the script: copy it to tests/fuzz/corpus/<name>/
# as a regression input once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-20}
shift || true
NAMES=("$@")
[ ${#NAMES[@]} -eq 0 ] && NAMES=(contour_file image campaign_file)
BUILD=${FUZZ_BUILD_DIR:-build-fuzz}
JOBS=${JOBS:-$(nproc)}

CC=clang CXX=clang++ cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DGRIPSIM_FUZZ=ON \
  -DGRIPSIM_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target "${NAMES[@]/#/fuzz_}"
mkdir -p "$BUILD/artifacts"
status=0
for n in "${NAMES[@]}"; do
  mkdir -p "$BUILD/corpus/$n"
  dict=()
  [ -f "tests/fuzz/$n.dict" ] && dict=(-dict="tests/fuzz/$n.dict")
  echo "fuzz: $n for ${SECONDS_EACH}s"
  # ASan's leak check is left on; -rss_limit_mb keeps a runaway allocation a finding, not an OOM.
  if ! "$BUILD/tests/fuzz/fuzz_$n" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$BUILD/artifacts/$n-" -print_final_stats=1 "${dict[@]}" \
      "$BUILD/corpus/$n" "tests/fuzz/corpus/$n" > "$BUILD/fuzz_$n.log" 2>&1; then
    echo "fuzz: $n FOUND A PROBLEM (see $BUILD/fuzz_$n.log and $BUILD/artifacts/)" >&2
    tail -40 "$BUILD/fuzz_$n.log" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$BUILD/fuzz_$n.log" | sed "s/^/fuzz: $n: /" || true
done
exit $status
