#!/usr/bin/env bash
# Every command that may touch OpenCL, with a fake ICD that aborts (mode abort) or hangs
# (mode hang) in its platform query: each must exit normally (no signal), print its usual
# output, and say on stderr why OpenCL is unavailable.
# Usage: broken_driver_test.sh abort|hang VENDORS_DIR sss-explorer sss-bench sss-opencl-tests sss-tests
set -u
mode=$1 vendors=$2 explorer=$3 bench=$4 opencl_tests=$5 unit_tests=$6
export OCL_ICD_VENDORS=$vendors SSS_FAKE_ICD_MODE=$mode
unset SSS_OPENCL_PROBE SSS_REQUIRE_OPENCL
if [ "$mode" = hang ]; then
  export SSS_OPENCL_PROBE_TIMEOUT_S=1  # the smallest whole second: the test stays short
  why='timed out after 1 s'
else
  unset SSS_OPENCL_PROBE_TIMEOUT_S
  why='died with signal 6 (SIGABRT'
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0

# check NAME WANT_STATUS STDOUT_REGEX -- COMMAND...: the status, stdout matching the regex
# (empty: not checked) and stderr naming why; stderr is printed for the log.
check() {
  local name=$1 want=$2 pattern=$3
  shift 4
  local start=$SECONDS
  "$@" >"$tmp/out" 2>"$tmp/err"
  local status=$?
  local problems=""
  [ "$status" -ge 128 ] && problems+=" killed by signal $((status - 128));"
  [ "$status" -ne "$want" ] && problems+=" exit status $status, expected $want;"
  if [ -n "$pattern" ] && ! grep -Eq -- "$pattern" "$tmp/out"; then
    problems+=" stdout lacks /$pattern/;"
  fi
  grep -Fq -- "$why" "$tmp/err" || problems+=" stderr does not say '$why';"
  echo "--- $name ($mode, $((SECONDS - start)) s): stderr:"
  grep -v '^$' "$tmp/err" | grep -v '^\[' | head -n 8
  if [ -z "$problems" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $name:$problems"
  fi
}

check "profile --backend opencl" 0 '^distance_mm,exact,dipole' -- \
  "$explorer" profile --sigma-s 1 --sigma-a 0.01 --radius 10 --distances 0,1 --backend opencl
check "devices" 1 '' -- "$explorer" devices
[ -s "$tmp/out" ] && { failed=$((failed + 1)); echo "FAIL: devices printed: $(cat "$tmp/out")"; }

check "screenshot --backend opencl (the headless window)" 0 '' -- \
  "$explorer" screenshot --material Skin1 --radius 10 --width 320 --height 240 \
  --backend opencl --out "$tmp/window.png"
[ -s "$tmp/window.png" ] || { failed=$((failed + 1)); echo "FAIL: screenshot wrote no PNG"; }

# The window (its worker, the automatic backend) draws its first frame while the probe runs.
check "window's first frame (sss-tests)" 0 'All tests passed' -- \
  "$unit_tests" "the window's first frame*"

# The rest once, with the aborting driver (the time limit is the same code for all).
if [ "$mode" = abort ]; then
  check "mc --backend opencl" 0 '^distance_mm,' -- \
    "$explorer" mc --sigma-s 1 --sigma-a 0.01 --radius 10 --photons 2000 --samples 4 \
    --max-distance 4 --backend opencl
  # The window's automatic backend: the status line names the CPU and the probe's reason.
  check "window's automatic backend (sss-tests)" 0 'All tests passed' -- \
    "$unit_tests" "the status line names the backend*"
  check "sss-bench --first-call double" 1 '' -- "$bench" --first-call double
  check "sss-explorer bench (OpenCL rows)" 0 '' -- \
    "$explorer" bench --cases paper_R10 --runs 1 --out "$tmp/bench"
  grep -q 'OpenCL double.*unavailable' "$tmp/bench/bench.md" ||
    { failed=$((failed + 1)); echo "FAIL: bench.md has no OpenCL unavailable row"; }
  check "sss-opencl-tests (skipped)" 77 '' -- "$opencl_tests"
fi

echo "broken driver ($mode): $passed passed, $failed failed"
[ "$failed" -eq 0 ]
