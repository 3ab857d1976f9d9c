#!/usr/bin/env bash
# Run every fuzz target (fuzz/, cargo-fuzz with libFuzzer) for a set time, one after the other, on
# one core at the lowest priority, and print each target's executions and coverage.
#
#   bench/fuzz.sh [SECONDS] [TARGET...]     (default: 600 s each, every target)
#
# The toolchain is stable: cargo-fuzz's nightly flags are allowed with RUSTC_BOOTSTRAP=1. The
# corpora grow in fuzz/corpus/<target>/ (not committed), crashes land in fuzz/artifacts/<target>/,
# the starting inputs in fuzz/seeds/ and each run's log in fuzz/logs/<target>.log. Needs `cargo install cargo-fuzz`.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs="${1:-600}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(parse_check grammar fmt world leaps curriculum lsp)
fi
export RUSTC_BOOTSTRAP=1
nice -n 19 cargo fuzz build >/dev/null
# The binaries as built now (a rebuild while the targets run does not change them).
built=target/x86_64-unknown-linux-gnu/release
bin=target/fuzz-run
rm -rf "$bin"
mkdir -p "$bin"
for t in "${targets[@]}" seeds; do cp "$built/$t" "$bin/"; done
# Starting inputs from the repository (programs, generated worlds, curricula), rewritten each time.
rm -rf seeds
nice -n 19 "$bin/seeds" .. seeds
mkdir -p logs
printf '%-12s %8s %12s %8s %8s %8s %8s %8s\n' target seconds execs exec/s cov ft corpus 'new crashes'
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "artifacts/$t"
    # Crashes of this run only: artifacts/ keeps the earlier runs' too.
    stamp=$(mktemp)
    seeds=()
    [ -d "seeds/$t" ] && seeds=("seeds/$t")
    # One process fuzzing at a time (libFuzzer's fork mode with one job: the parent only merges),
    # for SECONDS; a crash, timeout or OOM is saved to artifacts/<target>/ and the run goes on.
    nice -n 19 "$bin/$t" "corpus/$t" "${seeds[@]}" -artifact_prefix="artifacts/$t/" \
        -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
        -max_total_time="$secs" -timeout=10 -rss_limit_mb=4096 -max_len=8192 \
        >"logs/$t.log" 2>&1 || true
    # The last status line: `#EXECS: cov: N ft: N corp: N exec/s: N ... time: Ns`.
    last=$(grep -E '^#[0-9]+: cov' "logs/$t.log" | tail -1 || true)
    field() { echo "$last" | grep -oE "(^| )$1:? [0-9]+" | grep -oE '[0-9]+$' || echo '?'; }
    execs=$(echo "$last" | grep -oE '^#[0-9]+' | tr -d '#' || echo '?')
    eps=$(field 'exec/s')
    cov=$(field cov)
    ft=$(field ft)
    took=$(field time)
    corpus=$(find "corpus/$t" -type f | wc -l)
    crashes=$(find "artifacts/$t" -type f -newer "$stamp" | wc -l)
    rm -f "$stamp"
    printf '%-12s %8s %12s %8s %8s %8s %8s %8s\n' "$t" "$took" "$execs" "$eps" "$cov" "$ft" "$corpus" "$crashes"
done
