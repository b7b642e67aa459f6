#!/usr/bin/env bash
# Runs the whole test suite of a PLUMBLINE_SANITIZE build (`make sanitize`): every test, GUI tests
# included, with AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer; any report fails
# its test. The ctest log is BUILD/sanitize-test.log.
#   scripts/sanitize-test.sh BUILD_DIR [JOBS]
set -uo pipefail
BUILD=${1:?build folder}
JOBS=${2:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
# detect_leaks: leaks fail the test too; abort_on_error off so the report reaches the log;
# fast_unwind_on_malloc=0: whole allocation stacks, so that a leak inside a library that calls
# through frames without frame pointers (libgphoto2 under OpenCV's VideoCapture) still matches
# its suppression (tests/sanitize/lsan.supp); it makes allocation-heavy tests about 2x slower.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:fast_unwind_on_malloc=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$ROOT/tests/sanitize/lsan.supp:print_suppressions=0"
cd "$BUILD" || exit 2
start=$(date +%s)
# Sanitized code runs 2-3x slower: a longer per-test limit than make test's.
ctest --output-on-failure -j"$JOBS" --timeout 3600 2>&1 | tee sanitize-test.log
rc=${PIPESTATUS[0]}
echo "sanitize: ctest exit $rc after $(( $(date +%s) - start )) s; log $BUILD/sanitize-test.log"
exit "$rc"
