#!/usr/bin/env bash
# Decision time of every shipped 8x8 planner: `cdas bench --from-config` on each configs/eval/8x8_*.yaml,
# D-AS and CD-AS at the models, N, steps and ranker the config ships, REPS timed decisions after a
# warm-up, 2 threads. Prints one markdown table (config, policy, setting, mean ± std ms, within 0.25 s).
# Run it on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
REPS=${REPS:-5}
echo "| config | policy | setting | ms per decision | within 0.25 s |"
echo "|---|---|---|---|---|"
for c in configs/eval/8x8_*.yaml; do
  "$CDAS" bench -q -c "$c" --from-config --tests decision -p das,cdas -t 2 -r "$REPS" -o json |
    /usr/bin/python3 -c '
import json, sys
name = sys.argv[1]
for r in json.load(sys.stdin)["rows"]:
    if r["test"] == "decision":
        ok = "yes" if r["ms_mean"] <= 250 else "**no**"
        print("| %s | %s | %s | %.1f ± %.1f | %s |" % (name, r["policy"], r["setting"], r["ms_mean"], r["ms_std"], ok))
' "$(basename "$c" .yaml)"
done
