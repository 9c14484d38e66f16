#!/usr/bin/env bash
# fuzz.sh - builds the libFuzzer targets of fuzz/ (one per parser: INI
# params, study files, grid specs, sweep CSV for --resume / merge / verify)
# with clang, AddressSanitizer and UndefinedBehaviorSanitizer, and runs
# each from its seed corpus (fuzz/corpus/TARGET, read only) for a fixed
# budget: FUZZ_SECONDS per target (default 45), or FUZZ_RUNS executions
# (the long run of fuzz/README.md: FUZZ_RUNS=1000000). A crash, a leak, a
# timeout (10 s) or an input that takes 2 GB fails the script; the input
# is kept in BUILD/findings/TARGET/ with the log.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${FUZZ_BUILD_DIR:-build-fuzz}
if [ ! -f "$B/build.ninja" ]; then
    CC=clang CXX=clang++ meson setup "$B" -Db_sanitize=address,undefined -Db_lundef=false \
        -Dc_args=-fsanitize=fuzzer-no-link -Dpython=disabled >/dev/null
fi
targets=(ini study grid csv)
meson compile -C "$B" "${targets[@]/#/fuzz_}" >/dev/null
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
if [ -n "${FUZZ_RUNS:-}" ]; then budget=(-runs="$FUZZ_RUNS"); else budget=(-max_total_time="${FUZZ_SECONDS:-45}"); fi
status=0
for t in "${targets[@]}"; do
    w="$B/findings/$t"
    rm -rf "$w"
    mkdir -p "$w/new"
    # new inputs go to $w/new; the repository's corpus is only read.
    # close_fd_mask=2: the study target prints the command's error messages
    if "$B/src/cli/fuzz_$t" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -close_fd_mask=2 \
        -artifact_prefix="$w/" -print_final_stats=1 "$w/new" "fuzz/corpus/$t" >"$w/log" 2>&1; then
        echo "fuzz_$t: $(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$w/log"), $(grep -o 'cov: [0-9]*' "$w/log" | tail -1), no crash"
    else
        echo "fuzz_$t FAILED:"
        tail -40 "$w/log"
        status=1
    fi
done
exit $status
