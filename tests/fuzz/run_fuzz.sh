#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 (-fsanitize=fuzzer,address,undefined; dal_core
# instrumented with fuzzer-no-link) and runs each for N seconds (default 60), seeded from
# scenes/, resources/robots/ (JSON and URDF), tests/data/ (scene fixtures, URDFs) and
# tests/data/trajectories/ (if present) plus exporter output written by make_trajectory_seeds
# and deep-nesting seeds, with the dictionaries json.dict / trajectory.dict. Seeds are copied into a
# temporary corpus directory; nothing is written into the source tree.
#
#   tests/fuzz/run_fuzz.sh [seconds] [build dir]     (build dir default: build/rel-fuzz)
#   DAL_FUZZ_RUNS=1000000 DAL_FUZZ_JOBS=2 tests/fuzz/run_fuzz.sh 7200 build/asan   (the long runs)
#
# Prints per target: executions, corpus size, crashes (and where the crash inputs are).
# Exit status 1 if any target crashed.
set -euo pipefail
SECONDS_PER_TARGET=${1:-60}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${2:-$SRC/build/rel-fuzz}
JOBS=${JOBS:-2}
# Only the fuzz targets are built, so the GUI setting costs nothing but the configure; it is
# ON by default because the tree's widgets/CMakeLists.txt may not configure with it OFF.
GUI=${DAL_FUZZ_GUI:-ON}

cmake -S "$SRC" -B "$BUILD" -G Ninja \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" \
  -DDAL_BUILD_FUZZ=ON -DDAL_SANITIZE=ON -DDAL_BUILD_GUI="$GUI" -DDAL_BUILD_TESTS=OFF >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target fuzz_scene fuzz_robot fuzz_trajectory fuzz_urdf make_trajectory_seeds

WORK=$(mktemp -d "${TMPDIR:-/tmp}/dal-fuzz.XXXXXX")
echo "corpora and logs in $WORK"
mkdir -p "$WORK"/{scene,robot,trajectory,urdf}/{corpus,crashes}
cp "$SRC"/scenes/*.json "$WORK/scene/corpus/"
cp "$SRC"/tests/data/scene_good.json "$WORK/scene/corpus/" 2>/dev/null || true
for f in "$SRC"/tests/data/scenes_bad/*.json; do cp "$f" "$WORK/scene/corpus/bad_$(basename "$f")"; done 2>/dev/null || true
cp "$SRC"/resources/robots/*.json "$WORK/robot/corpus/"
cp "$SRC"/resources/robots/*.urdf "$WORK/urdf/corpus/"
for f in "$SRC"/tests/data/urdf/*.urdf "$SRC"/tests/data/urdf_bad/*.urdf; do cp "$f" "$WORK/urdf/corpus/$(basename "$(dirname "$f")")_$(basename "$f")"; done 2>/dev/null || true
"$BUILD"/tests/fuzz/make_trajectory_seeds "$WORK/trajectory/corpus"
if [ -d "$SRC/tests/data/trajectories" ]; then
  # Prefix each file with the format byte fuzz_trajectory expects.
  for f in "$SRC"/tests/data/trajectories/*; do
    [ -f "$f" ] || continue
    case "$f" in
      *.yaml|*.yml) b='\x01' ;;
      *.src|*.krl) b='\x02' ;;
      *.csv) if head -c 8 "$f" | grep -q '^time,lef'; then b='\x00'; else b='\x03'; fi ;;
      *) continue ;;
    esac
    { printf "$b"; cat "$f"; } > "$WORK/trajectory/corpus/seed_$(basename "$f")"
  done
fi

# Deep-structure seeds: nesting one level inside and one past the readers' bound (200),
# and far past it (the 200 000-deep scene that once overflowed the stack, cut to fit max_len).
rep() { local i; for ((i = 0; i < $1; i++)); do printf '%s' "$2"; done; }  # $2, $1 times
deep() { rep "$1" "$2"; printf '%s' "$3"; rep "$1" "$4"; }
for n in 200 201 10000; do
  deep $n '[' '' ']' > "$WORK/scene/corpus/deep_array_$n.json"
  deep $n '{"a":' '1' '}' > "$WORK/scene/corpus/deep_object_$n.json"
  cp "$WORK/scene/corpus/deep_array_$n.json" "$WORK/robot/corpus/"
  { printf '\x01joint_names: [q1]\npoints:\n  - positions: '; deep $n '[' '0' ']'; printf '\n'; } \
    > "$WORK/trajectory/corpus/deep_flow_$n"
  { printf '\x01joint_names: [q1]\npoints:\n  - '; deep $n '- ' 'x' ''; printf '\n'; } \
    > "$WORK/trajectory/corpus/deep_block_$n"
done

# A fixed seed and run count make the short run in the test command repeatable: CI replays
# the sequence that passed here (a slower machine stops early at max_total_time, on a
# prefix of it). DAL_FUZZ_RUNS=-1 lifts the count for long runs.
runs_for() {
  if [ -n "${DAL_FUZZ_RUNS:-}" ]; then echo "$DAL_FUZZ_RUNS"; return; fi
  case "$1" in scene) echo 60000 ;; robot) echo 400000 ;; urdf) echo 20000 ;; *) echo 20000 ;; esac
}

# One target: runs it, then writes its result row to $dir/row (and 1 to $dir/failed on a crash).
fuzz_one() {
  local t=$1 dir="$WORK/$1" seeds rc execs crashes corpus note
  seeds=$(ls "$dir/corpus" | wc -l)
  set +e
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 LSAN_OPTIONS=suppressions="$SRC/tests/lsan.supp" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$BUILD/tests/fuzz/fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=4096 \
      -seed="${DAL_FUZZ_SEED:-1}" -runs="$(runs_for "$t")" \
      -timeout=20 -max_len=65536 -print_final_stats=1 -artifact_prefix="$dir/crashes/" \
      -dict="$SRC/tests/fuzz/$(case $t in trajectory) echo trajectory ;; *) echo json ;; esac).dict" \
      "$dir/corpus" >"$dir/log.txt" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/log.txt" | grep -o '[0-9]*$' || echo "?")
  crashes=$(ls "$dir/crashes" | wc -l)
  corpus=$(ls "$dir/corpus" | wc -l)
  note="seeds $seeds, rc $rc"
  if [ "$crashes" -gt 0 ] || [ "$rc" -ne 0 ]; then
    echo 1 > "$dir/failed"
    note="$note; see $dir/log.txt: $(grep -m1 -E 'ERROR|runtime error|abort|SUMMARY' "$dir/log.txt" || true)"
  fi
  printf '%-16s %12s %8s %8s %s\n' "fuzz_$t" "$execs" "$corpus" "$crashes" "$note" > "$dir/row"
}

# DAL_FUZZ_JOBS=N runs N targets at a time (the long runs: one per core); default one.
jobs_max=${DAL_FUZZ_JOBS:-1}
for t in scene robot trajectory urdf; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do sleep 1; done
  fuzz_one "$t" &
done
wait
status=0
printf '\n%-16s %12s %8s %8s %s\n' target executions corpus crashes notes
for t in scene robot trajectory urdf; do
  cat "$WORK/$t/row"
  [ -f "$WORK/$t/failed" ] && status=1
done
exit $status
