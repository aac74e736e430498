#!/usr/bin/env bash
# Bounded libFuzzer runs of the fuzz targets in fuzz/ (ASan, coverage-guided),
# on the stable toolchain with RUSTC_BOOTSTRAP=1 (-Zsanitizer and c_variadic
# are nightly features). The same flags as `cargo fuzz build`, without needing
# cargo-fuzz installed.
#
#   scripts/fuzz.sh                  every target for FUZZ_SECONDS (default 60) each
#   scripts/fuzz.sh values           one target
#   FUZZ_UPDATE_CORPUS=1 scripts/fuzz.sh   also merge new finds into fuzz/corpus/
#
# The committed corpus fuzz/corpus/<target> seeds each run; new inputs go to
# fuzz/corpus-run/<target> (ignored). A crash leaves its input in
# fuzz/artifacts/<target>/ and fails the script. Counts go to
# target/robustness/fuzz-summary.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
SECONDS_EACH=${FUZZ_SECONDS:-60}
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(deserialize_state call_sequence values)
HOST=$(rustc -vV | sed -n 's/^host: //p')

export RUSTC_BOOTSTRAP=1
# The library's build.rs packages the FMU with a nested cargo build; not needed here.
export FMU_NESTED_BUILD=1
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing -Zsanitizer=address \
-Cdebug-assertions -Coverflow-checks -Cforce-frame-pointers"
# --target keeps the sanitizer off build scripts and proc macros (as cargo fuzz does).
(cd fuzz && cargo build --release --target "$HOST" --bins)
BIN=fuzz/target/$HOST/release

mkdir -p target/robustness
SUMMARY=target/robustness/fuzz-summary.txt
: > "$SUMMARY"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
status=0
for t in "${TARGETS[@]}"; do
    work=fuzz/corpus-run/$t
    art=fuzz/artifacts/$t
    rm -rf "$work"
    mkdir -p "$work" "$art" "fuzz/corpus/$t"
    counts=target/robustness/fuzz-$t.calls
    rm -f "$counts"
    log=target/robustness/fuzz-$t.log
    echo "== fuzz $t for ${SECONDS_EACH}s"
    if VSHP_FUZZ_COUNTS=$counts "$BIN/$t" -max_total_time="$SECONDS_EACH" -timeout=30 \
        -rss_limit_mb=4096 -max_len=8192 -print_final_stats=1 -artifact_prefix="$art/" \
        "$work" "fuzz/corpus/$t" >"$log" 2>&1; then
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
        calls=$(cat "$counts" 2>/dev/null || echo 0)
        cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
        echo "$t: ${SECONDS_EACH}s, $runs inputs, >= $calls checked FMI calls, $cov, 0 crashes" | tee -a "$SUMMARY"
        if [ "${FUZZ_UPDATE_CORPUS:-0}" = 1 ]; then
            "$BIN/$t" -merge=1 -max_len=8192 "fuzz/corpus/$t" "$work" >/dev/null 2>&1
            echo "   corpus fuzz/corpus/$t: $(ls "fuzz/corpus/$t" | wc -l) files"
        fi
    else
        echo "FAIL: fuzz target $t crashed; input in $art/, log $log:" | tee -a "$SUMMARY"
        grep -E 'panicked|ERROR: AddressSanitizer|ERROR: LeakSanitizer|SUMMARY|Test unit written' "$log" | head -20
        status=1
    fi
done
exit $status
