#!/usr/bin/env bash
# The sss-explorer binary starts without GL: the commands that only compute never load
# OSMesa, GL, GLFW, ImGui or LLVM; the rendering commands load lib/sss-explorer-gl.so on
# demand, and a missing module is a message, not a crash.
set -u
bin=$1
fail() { echo "FAIL: $*"; exit 1; }
gl_libs='libOSMesa|libGL|libglfw|libimgui|libLLVM|libgallium'

needed=$(readelf -d "$bin" | grep NEEDED) || fail "readelf failed"
grep -Eq "$gl_libs" <<<"$needed" && fail "the binary links GL: $needed"

loaded() { LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -o 'file=[^ ]*' | sort -u; }
libs=$(loaded "$bin" profile --material Skin1 --radius 10 --samples 8 --max-distance 5)
grep -Eq "$gl_libs" <<<"$libs" && fail "profile loaded GL: $libs"
libs=$(loaded "$bin" --help)
grep -Eq "$gl_libs|sss-explorer-gl" <<<"$libs" && fail "--help loaded GL: $libs"
libs=$(loaded "$bin" help render)
grep -q 'sss-explorer-gl.so' <<<"$libs" || fail "help render did not load the module: $libs"
"$bin" help render | grep -q 'sss-explorer render' || fail "help render printed no manual"

err=$(SSS_GL_MODULE=/nonexistent/sss-explorer-gl.so "$bin" render --material Skin1 \
      --radius 10 --width 8 --height 8 --out /dev/null 2>&1 >/dev/null)
status=$?
[ "$status" -eq 1 ] || fail "render without its module exited $status"
grep -q '^sss-explorer render: cannot load the rendering module: /nonexistent/sss-explorer-gl.so' \
  <<<"$err" || fail "render without its module said: $err"
SSS_GL_MODULE=/nonexistent "$bin" profile --material Skin1 --radius 10 --distances 1 \
  >/dev/null || fail "profile needs the module"
echo "fast start: 7 passed, 0 failed"
