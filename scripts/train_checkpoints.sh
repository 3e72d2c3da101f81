#!/usr/bin/env bash
# Trains every shipped checkpoint from scratch: generates each dataset when it is missing, then
# one `cdas train` per model. Usage: scripts/train_checkpoints.sh [name-filter]
set -euo pipefail
cd "$(dirname "$0")/.."
CDAS=${CDAS:-build/bin/cdas}
filter=${1:-}
for cfg in configs/train/*.yaml; do
  name=$(basename "$cfg" .yaml)
  [[ -n "$filter" && "$name" != *"$filter"* ]] && continue
  data=$(sed -n 's/^  data: //p' "$cfg")
  setting=$(basename "$data" .h5)
  if [ ! -f "$data" ]; then "$CDAS" generate -q --config "configs/data/$setting.yaml"; fi
  echo "== $name"
  /usr/bin/time -f "$name: %e s wall" "$CDAS" train --overwrite --config "$cfg"
done
