#!/usr/bin/env bash
# Runs the whole test suite of a PLUMBLINE_SANITIZE build (`make sanitize`): every test, GUI tests
# included, with AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer; any report fails
# its test. The ctest log is BUILD/sanitize-test.log.
#   scripts/sanitize-test.sh BUILD_DIR [JOBS]
set -uo pipefail
BUILD=${1:?build folder}
JOBS=${2:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
# detect_leaks: leaks fail the test too; abort_on_error off so the report reaches the log.
# The fast unwinder on malloc (ASan's default): the slow one (fast_unwind_on_malloc=0) deadlocked
# the window's tests inside libgcc's unwinder, re-entered from a malloc while llvmpipe's JIT
# registered its frames (seen 2026-12-24). The one leak that needed whole stacks to match its
# suppression was libgphoto2's, reached through OpenCV's VideoCapture probing its gPhoto2 camera
# backend for every video file; plumbline never reads a camera, so that backend is switched off.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
export OPENCV_VIDEOIO_PRIORITY_GPHOTO2=0
# The window's process unloads Mesa's GL driver (glfwTerminate closes the display, which dlcloses
# swrast_dri.so) before LeakSanitizer looks: what only the driver's globals pointed to then shows
# as 240 bytes "leaked" from an unknown module. Preloaded, the driver stays mapped and its globals
# are seen (checked 2026-12-24: no report left). ASan then need not come first in the load order.
DRI=/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so
if [ -f "$DRI" ]; then
  export LD_PRELOAD="$DRI${LD_PRELOAD:+:$LD_PRELOAD}"
  ASAN_OPTIONS="$ASAN_OPTIONS:verify_asan_link_order=0"
fi
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$ROOT/tests/sanitize/lsan.supp:print_suppressions=0"
cd "$BUILD" || exit 2
start=$(date +%s)
# Sanitized code runs 2-3x slower: a longer per-test limit than make test's.
ctest --output-on-failure -j"$JOBS" --timeout 3600 2>&1 | tee sanitize-test.log
rc=${PIPESTATUS[0]}
echo "sanitize: ctest exit $rc after $(( $(date +%s) - start )) s; log $BUILD/sanitize-test.log"
exit "$rc"
