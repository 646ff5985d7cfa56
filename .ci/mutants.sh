#!/usr/bin/env bash
# Mutation testing of the physics and numerics rooms (.cargo/mutants.toml): by hand or in a weekly
# job, not in every CI run: 5,103 mutants, about a day on 2 cores. `bash .ci/mutants.sh [FILE...]`
# examines only the files named (e.g. src/gravity.rs); the results land in mutants.out/
# (caught.txt, missed.txt, timeout.txt, unviable.txt) and the score is caught / (caught + missed +
# timeout).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo-mutants >/dev/null || cargo install cargo-mutants --locked
args=()
for f in "$@"; do args+=(--re "^${f//./\\.}:"); done
cargo mutants --no-shuffle "${args[@]}" || true
out=mutants.out
caught=$(wc -l < "$out/caught.txt")
missed=$(wc -l < "$out/missed.txt")
timeout=$(wc -l < "$out/timeout.txt")
unviable=$(wc -l < "$out/unviable.txt")
viable=$((caught + missed + timeout))
echo "mutants: $caught caught, $missed missed, $timeout timed out, $unviable unviable"
if [ "$viable" -gt 0 ]; then
    echo "score: $((100 * caught / viable)) % of $viable viable mutants caught"
fi
