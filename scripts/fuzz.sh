#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang 14 (-fsanitize=fuzzer,address,undefined)
# and runs each for a bounded time from its committed seed corpus; any crash, sanitizer report
# or violated output limit fails the run. The seeds stay as they are: what the fuzzer finds
# goes to build/fuzz/<target>/corpus.
#   scripts/fuzz.sh [SECONDS per target, default 60]
# Prints per target the executions, the time and the corpus size, and writes them to
# build/fuzz/summary.tsv.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
scripts/install-deps.sh --ci
out=build/fuzz
mkdir -p "$out"
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
       -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror -Iinclude -Itests -isystem /usr/include/eigen3)
printf 'target\texecutions\tseconds\tcorpus_files\tcorpus_bytes\tseed_files\n' > "$out/summary.tsv"
for target in controller_step map_reader; do
  echo "== $target"
  clang++-14 "${flags[@]}" "tests/fuzz/${target}_fuzz.cpp" -o "$out/${target}_fuzz"
  mkdir -p "$out/$target/corpus" "$out/$target/artifacts"
  log="$out/$target/fuzz.log"
  # -max_len: the seeds' largest input and room beyond it; one process, bounded time
  if ! "$out/${target}_fuzz" -max_total_time="$seconds" -max_len=16384 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$out/$target/artifacts/" "$out/$target/corpus" "tests/fuzz/corpus/$target" > "$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $target found a failure; the input is in $out/$target/artifacts" >&2
    exit 1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  time_s=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -n 1)
  files=$(find "$out/$target/corpus" -type f | wc -l)
  bytes=$(find "$out/$target/corpus" -type f -printf '%s\n' | awk '{s += $1} END {print s + 0}')
  seeds=$(find "tests/fuzz/corpus/$target" -type f | wc -l)
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$target" "$runs" "$time_s" "$files" "$bytes" "$seeds" >> "$out/summary.tsv"
  grep -E '^#[0-9]+[[:space:]]+DONE' "$log" || true
done
column -t "$out/summary.tsv"
