#!/usr/bin/env bash
# Generates a data config's episodes as N resumable shards, then merges them.
#
#   [JOBS=J] scripts/generate_shards.sh CONFIG N [cdas generate options, e.g. --set threads=1]
#
# Shard i is written to <data.out>.shard<i>of<N>.h5 by `cdas generate --shard i/N`; a shard whose
# file exists is complete (every write is atomic) and is skipped, so a killed run restarts where it
# stopped. JOBS shards run at once (default 1; with --set threads=1, JOBS=2 uses two cores). When
# every shard is there, they are merged into data.out. Run it under nohup for long jobs.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { sed -n 2,9p "$0"; exit 2; }
config=$1 n=$2
shift 2
CDAS=${CDAS:-build/bin/cdas}
out=$("$CDAS" config --config "$config" "$@" --key data.out)
stem=${out%.h5}
jobs=${JOBS:-1}
shards=() running=()
wait_running() { for p in "${running[@]}"; do wait "$p"; done; running=(); }
for ((i = 0; i < n; ++i)); do
  shard="$stem.shard${i}of$n.h5"
  shards+=("$shard")
  if [ -f "$shard" ]; then
    echo "generate_shards: $shard exists, skipped"
    continue
  fi
  echo "generate_shards: shard $i/$n -> $shard ($(date -u +%H:%M:%S))"
  "$CDAS" generate -q --config "$config" "$@" --shard "$i/$n" -o "$shard" &
  running+=($!)
  [ ${#running[@]} -lt "$jobs" ] || wait_running
done
wait_running
if [ -f "$out" ]; then
  echo "generate_shards: $out exists; not merged again"
else
  "$CDAS" merge "${shards[@]}" -o "$out"
  echo "generate_shards: merged $n shards into $out"
fi
