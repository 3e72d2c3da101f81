#!/usr/bin/env bash
# Trial for trial: the shipped planners with LibTorch's oneDNN convolution (CDAS_DIRECT_CONV=0) against
# cdas's direct convolution (CDAS_DIRECT_CONV=1), on the first TRIALS test trials of each config.
# Usage (from the repository root): experiments/direct_conv/same_trials.sh [TRIALS]
#   CDAS=build/bin/cdas-torch   the build to run; other variables (ONEDNN_MAX_CPU_ISA=AVX2) pass through
# Prints one markdown row per (config, policy): trials whose first recovery, recovery curve and cost
# agree, and the trials that differ.
set -euo pipefail
trials=${1:-20}
cdas=${CDAS:-build/bin/cdas-torch}
out=${OUT:-runs/direct_conv/same_trials}
configs=(configs/eval/8x8_sigma0.2.yaml configs/eval/8x8_J3k4_sigma0.35.yaml)
for c in "${configs[@]}"; do
  name=$(basename "$c" .yaml)
  for path in 0 1; do
    CDAS_DIRECT_CONV=$path "$cdas" evaluate -q -c "$c" --set eval.trials="$trials" --set "eval.policies=[das,cdas]" \
      --set eval.out_dir="$out/$name/$path" > /dev/null 2>&1
  done
done
/usr/bin/python3 - "$out" "${configs[@]}" <<'PY'
import json, os, sys
out, configs = sys.argv[1], sys.argv[2:]
print("| config | policy | trials | same first recovery, curve and cost | trials that differ |")
print("|---|---|---|---|---|")
for c in configs:
    name = os.path.basename(c)[:-5]
    runs = [json.load(open(f"{out}/{name}/{p}/results.json"))["policies"] for p in ("0", "1")]
    for policy in runs[0]:
        a, b = (r[policy]["trials"] for r in runs)
        key = lambda t: (t["first_recovery"], t["recovered"], round(t["cost_to_recovery_s"], 9))
        diff = [t["trial"] for t, u in zip(a, b) if key(t) != key(u)]
        print(f"| {name} | {policy} | {len(a)} | {len(a) - len(diff)} | {', '.join(map(str, diff)) or '—'} |")
PY
