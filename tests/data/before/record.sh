#!/usr/bin/env bash
# Re-record the numbers of this folder: record.sh OUT_FOLDER (then copy).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); top=$(cd "$here/../../.." && pwd)
out=$1; mkdir -p "$out"; cd "$out"
W="$top/.venv/bin/wmr-asmc"
for s in line eight payload eight-realistic; do
  for c in smc asmc; do "$W" simulate --scenario "$s" --controller "$c" --out "sim_$s" --quiet >/dev/null; done
done
"$W" table1 --quiet --out t1_paper >/dev/null
"$W" table1 --preset realistic --quiet --out t1_realistic >/dev/null
"$W" check --json > check.json
"$W" sweep --config "$top/bench/sweep_eight.toml" --runs 40 --seed 7 --out sweep40 --quiet >/dev/null
"$top/.venv/bin/python" "$here/record.py" "$out" "$here"
