#!/usr/bin/env bash
# The instruction-count gate must pass on the committed budget and fail on a lowered one.
#   gate_test.sh PYTHON ICOUNT_PY HARNESS BUDGET WORK_DIR
set -euo pipefail
python=$1 icount=$2 harness=$3 budget=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
counts="$work/counts.tsv"

fail() { echo "gate test: $*" >&2; exit 1; }

"$python" "$icount" run "$harness" --out "$counts"

echo "--- 1. the committed budget passes"
"$python" "$icount" check "$counts" "$budget" || fail "the gate fails on the committed budget"

echo "--- 2. a budget lowered by 10 % on one case fails, naming that case"
# (one awk, not grep | head: under pipefail, head closing the pipe early can fail the line)
victim=$(awk -F'\t' '!/^#/ && NF { print $1; exit }' "$budget")
[ -n "$victim" ] || fail "no case in $budget"
awk -F'\t' -v OFS='\t' -v v="$victim" '$1 == v { $2 = $2 * 0.90 } { print }' "$budget" > "$work/lowered.tsv"
if "$python" "$icount" check "$counts" "$work/lowered.tsv" 2> "$work/lowered.err"; then
  fail "the gate passed on a budget lowered by 10 % for '$victim'"
fi
grep -qF "$victim" "$work/lowered.err" || fail "the gate failed without naming '$victim'"
cat "$work/lowered.err"

echo "--- 3. a figure 1.5 % over its budget is within the 2 % tolerance; 3 % over is not"
awk -F'\t' -v OFS='\t' '{ print $1, $4 / 1.015 }' "$counts" > "$work/tight.tsv"
"$python" "$icount" check "$counts" "$work/tight.tsv" > /dev/null || fail "1.5 % over budget was refused"
awk -F'\t' -v OFS='\t' '{ print $1, $4 / 1.03 }' "$counts" > "$work/over.tsv"
if "$python" "$icount" check "$counts" "$work/over.tsv" > /dev/null 2>&1; then fail "3 % over budget was accepted"; fi

echo "--- 4. a measured case without a budget fails"
grep -vF "$victim" "$budget" > "$work/missing.tsv"
if "$python" "$icount" check "$counts" "$work/missing.tsv" > /dev/null 2>&1; then
  fail "a case without a budget was accepted"
fi
echo "gate test: all four checks behave"
