#!/usr/bin/env bash
# The sanitizer half of CI: the whole test suite built with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer, then a short libFuzzer run
# on the front end. FUZZ_SECONDS (default 60) sets the fuzzing time.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/setup.sh
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-19 -DCMAKE_CXX_COMPILER=clang++-19 \
  -DSHADERJIT_SANITIZE=ON -DSHADERJIT_LIBFUZZER=ON
cmake --build build-asan

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_odr_violation=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp
# The embedding example links an uninstrumented program against the
# instrumented library; it runs in the plain build.
# The differential fuzz test runs in the plain build; here it would take
# several times as long.
ctest --test-dir build-asan --output-on-failure -j2 -E 'EmbeddingExample' -LE fuzz

# Fuzz the front end from the invalid-shader corpus and the shipped shaders.
corpus=$(mktemp -d)
cp unittests/Frontend/invalid/*.c shaders/*.c "$corpus/"
build-asan/tools/frontend-fuzzer/shaderjit-frontend-fuzzer "$corpus" \
  -max_total_time="${FUZZ_SECONDS:-60}" -timeout=10 -rss_limit_mb=4096 \
  -artifact_prefix=build-asan/ -print_final_stats=1
rm -rf "$corpus"
