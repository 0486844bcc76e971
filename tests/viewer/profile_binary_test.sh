#!/usr/bin/env bash
# The real sss-explorer binary: exit status, stdout and stderr of `profile`.
set -u
bin=$1
fail() { echo "FAIL: $*"; exit 1; }

out=$("$bin" profile --material Potato --channel g --radius 10 --distances 0,1,2) ||
  fail "good profile exited $?"
grep -q '^distance_mm,exact,dipole' <<<"$out" || fail "header missing"
[ "$(grep -vc '^#' <<<"$out")" -eq 4 ] || fail "expected header + 3 rows"

out=$("$bin" profile --sigma-s 1 --sigma-a -2 --radius 10 --distances 1 2>/tmp/sss_err.$$)
status=$?
err=$(cat /tmp/sss_err.$$); rm -f /tmp/sss_err.$$
[ "$status" -eq 2 ] || fail "bad sigma_a exited $status, expected 2"
[ -z "$out" ] || fail "bad input printed to stdout: $out"
grep -q 'sigma_a = -2 mm^-1 is outside the valid range \[0, 10 mm^-1\]' <<<"$err" ||
  fail "message was: $err"

"$bin" profile --help | grep -q -- '--max-distance' || fail "--help lacks --max-distance"

# The exact solution's model: a bad name and the beam's s = 0 are bad input (status 2,
# nothing on stdout); the beam's default grid leaves s = 0 out.
out=$("$bin" profile --sigma-s 1 --sigma-a 0.01 --radius 10 --distances 1 --source laser \
      2>/tmp/sss_err.$$)
status=$?
err=$(cat /tmp/sss_err.$$); rm -f /tmp/sss_err.$$
[ "$status" -eq 2 ] && [ -z "$out" ] || fail "--source laser exited $status, printed: $out"
grep -q "^sss-explorer profile: --source: 'laser' is not one of point, beam" <<<"$err" ||
  fail "--source laser said: $err"
out=$("$bin" profile --sigma-s 1 --sigma-a 0.01 --radius 10 --distances 0,1 --source beam \
      --boundary robin 2>/tmp/sss_err.$$)
status=$?
err=$(cat /tmp/sss_err.$$); rm -f /tmp/sss_err.$$
[ "$status" -eq 2 ] && [ -z "$out" ] || fail "beam at s = 0 exited $status, printed: $out"
grep -q 'distance = 0 mm.*(--distances)' <<<"$err" || fail "beam at s = 0 said: $err"
out=$("$bin" profile --sigma-s 1 --sigma-a 0.01 --radius 10 --samples 3 --max-distance 2 \
      --source beam --boundary robin) || fail "beam grid exited $?"
grep -q '^# model: beam/robin (' <<<"$out" || fail "no '# model:' line for beam/robin"
[ "$(grep -v '^#' <<<"$out" | sed -n 2p | cut -d, -f1)" = 1 ] || fail "beam grid starts at s = 0"

# No OpenCL platform at all: the CPU path runs, and stderr says why.
out=$(OCL_ICD_VENDORS=/nonexistent "$bin" profile --sigma-s 1 --sigma-a 0.01 --radius 10 \
      --distances 0,1 --backend opencl 2>/tmp/sss_err.$$) || fail "fallback exited $?"
err=$(cat /tmp/sss_err.$$); rm -f /tmp/sss_err.$$
grep -q 'no OpenCL platform.*falling back to the CPU path' <<<"$err" || fail "fallback said: $err"
grep -q '^distance_mm,exact,dipole' <<<"$out" || fail "fallback printed no CSV"
"$bin" frobnicate >/dev/null 2>&1 && fail "unknown command accepted"
# render and screenshot with no display at all (OSMesa).
tmp=$(mktemp -d)
env -u DISPLAY -u WAYLAND_DISPLAY "$bin" render --material Skin1 --radius 10 --width 64 \
  --height 64 --out "$tmp/r.png" 2>/dev/null || fail "render without DISPLAY exited $?"
env -u DISPLAY -u WAYLAND_DISPLAY "$bin" screenshot --material Skin1 --radius 10 --width 640 \
  --height 400 --out "$tmp/s.png" 2>/dev/null || fail "screenshot without DISPLAY exited $?"
[ -s "$tmp/r.png" ] && [ -s "$tmp/s.png" ] || fail "render/screenshot wrote no file"
(cd "$tmp" && env -u DISPLAY -u WAYLAND_DISPLAY "$bin" 2>err.txt) || fail "main job exited $?"
grep -q 'wrote sss-explorer-screenshot.png' "$tmp/err.txt" || fail "main job did not say where"
rm -rf "$tmp"
echo "profile binary: 8 passed, 0 failed"
