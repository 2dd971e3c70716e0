#!/usr/bin/env bash
# Command (2) of the README: install what is missing, then
#   1. build in Release with warnings as errors into build/ ($BUILD_DIR) and run every
#      test (unit, integration, benchmark, style);
#   2. build every target with clang, AddressSanitizer and UndefinedBehaviorSanitizer
#      (the `sanitize` preset, fuzz target included) into build/sanitize
#      ($SANITIZE_BUILD_DIR) and run the tests there, except the three slow ones
#      listed at SANITIZE_EXCLUDE below; SANITIZE=0 skips the stage;
#   3. fuzz the scene reader with that build for FUZZ_SECONDS seconds (default 60; 0
#      skips), seeded with the repository's scenes (scripts/fuzz_scene_reader.sh).
# Each stage prints its wall time; any failure stops the script with its exit code.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
jobs="${JOBS:-$(nproc)}"
stage_start=-1
stage() {
  [ "$stage_start" -lt 0 ] || echo "run_tests: stage took $((SECONDS - stage_start)) s"
  stage_start=$SECONDS
  [ $# -eq 0 ] || echo "run_tests: == $* =="
}

"$root/scripts/install_dependencies.sh"

stage "1/3 Release build (-Werror) and every test"
"$root/scripts/build.sh" -DBEAMCONTACT_WERROR=ON
(cd "$build" && ctest --output-on-failure -j "$jobs")

# Tests left out of the sanitizer run (a regular expression for ctest -E; set
# SANITIZE_EXCLUDE= to run them all). The Release stage runs them all. Each is slow
# under the sanitizers because of its size, not because it reaches code that the
# other tests do not (times on a loaded 2-core machine, ASan + UBSan, -O1):
#   PaperRegressionTest (4 cases, 143 s), PaperScreen and PaperConvergence (the same
#     scenes again with the capsule screen off and with the paper's convergence
#     test): the paper's scenes to convergence with pinned Newton counts; same solver
#     and MS-MS code as the validation, characterization and contact tests, which stay;
#   NtsCrossingCantileversTest.ForceReachesTheRigidLimit (61 s): a convergence
#     study in the number of slave points; the other node-to-surface tests stay;
#   PtpLocalProblemTest.CurvedCenterlineMatchesDenseSampling (51 s): the time is
#     the dense-sampling oracle; the other point-to-point tests stay;
#   MsmsPoseSweepTest.EverySolveAgreesWithTheExactGapOrExplainsWhy (350 s): 30 000
#     local solves, the same kernels as the MS-MS local-problem and pair-kernel tests,
#     which stay. Run once under this stage's build (clang 14, -O1): every crossing-axes
#     solve agreed with the exact gap, 42 of 48 fallback calls recovered, and 27 parallel
#     solves kept the known limitation against GCC's 23 (the test's ceiling is 30).
SANITIZE_EXCLUDE="${SANITIZE_EXCLUDE-PaperRegressionTest|PaperScreen|PaperConvergence|NtsCrossingCantileversTest.ForceReachesTheRigidLimit|PtpLocalProblemTest.CurvedCenterlineMatchesDenseSampling|MsmsPoseSweepTest.EverySolveAgreesWithTheExactGapOrExplainsWhy}"
sanitize="${SANITIZE_BUILD_DIR:-$root/build/sanitize}"
if [ "${SANITIZE:-1}" != 0 ]; then
  stage "2/3 AddressSanitizer + UndefinedBehaviorSanitizer build of every target and the tests"
  cmake -S "$root" --preset sanitize -B "$sanitize"
  cmake --build "$sanitize" -j "$jobs"
  exclude=()
  [ -z "$SANITIZE_EXCLUDE" ] || exclude=(-E "$SANITIZE_EXCLUDE")
  (cd "$sanitize" &&
    ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    ctest --output-on-failure -j "$jobs" "${exclude[@]}")
fi

if [ "${FUZZ_SECONDS:-60}" != 0 ] && [ "${SANITIZE:-1}" != 0 ]; then
  stage "3/3 fuzzing the scene reader for ${FUZZ_SECONDS:-60} s"
  FUZZ_BUILD_DIR="$sanitize" "$root/scripts/fuzz_scene_reader.sh" "${FUZZ_SECONDS:-60}"
fi
stage
echo "run_tests: all stages passed in ${SECONDS} s"
