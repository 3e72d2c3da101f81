#!/usr/bin/env bash
# The speed record of the direct convolution (docs/experiments/cpu_isa.md): the 8x8 D-AS decision
# and the rho-theta training step against the PyTorch-eager peers, on this host's ISA and with AVX2
# emulated, then `make demo` after the build on both.
# Usage (from the repository root, the machine otherwise idle):
#   CDAS_AVX2=build-v3/bin/cdas-torch experiments/direct_conv/speed.sh PEERS_DIR
#   PEERS_DIR holds peer_sampler.py and peer_train.py; CDAS_AVX2 is a -DCDAS_KERNEL_ISA=x86-64-v3 build.
set -euo pipefail
peers=${1:?usage: experiments/direct_conv/speed.sh PEERS_DIR}
cdas=${CDAS:-build/bin/cdas-torch}
cdas_avx2=${CDAS_AVX2:?set CDAS_AVX2 to an x86-64-v3 build of cdas-torch}
out=${OUT:-runs/direct_conv/speed}
mkdir -p "$out"

echo "## decision"
CDAS=$cdas CDAS_AVX2=$cdas_avx2 OUT=$out/decision scripts/bench_vs_peer.sh "$peers/peer_sampler.py" 3

echo "## training (samples/s; CDAS_DIRECT_CONV=0 is LibTorch's convolution, 1 the direct one)"
echo "| ISA | round | cdas, oneDNN convolution | cdas, direct convolution | PyTorch eager | oneDNN / peer | direct / peer |"
echo "|---|---|---|---|---|---|---|"
train_rate() {  # env... binary -> samples/s of `cdas bench --tests train`
  env "$@" bench -q --tests train --grid 8x8 --reps 20 -t 1 -o json |
    /usr/bin/python3 -c "import json,sys; r=[r for r in json.load(sys.stdin)['rows'] if r['test']=='train'][0]; print(round(r['samples/s'], 1))"
}
for isa in native avx2; do
  bin=$cdas cap=()
  if [ "$isa" = avx2 ]; then bin=$cdas_avx2 cap=(ONEDNN_MAX_CPU_ISA=AVX2); fi
  for r in 1 2; do
    a=$(train_rate "${cap[@]}" CDAS_DIRECT_CONV=0 "$bin")
    b=$(train_rate "${cap[@]}" CDAS_DIRECT_CONV=1 "$bin")
    p=$(env "${cap[@]}" /usr/bin/python3 "$peers/peer_train.py" --rows 8 --cols 8 --horizon 10 --batch 128 --width 32 \
          --mult 1,2 --steps 60 --threads 1 | tail -1 | /usr/bin/python3 -c "import json,sys; print(round(json.load(sys.stdin)['samples_per_s'], 1))")
    /usr/bin/python3 -c "a,b,p=$a,$b,$p; print(f'| $isa | $r | {a:.0f} | {b:.0f} | {p:.0f} | {a/p:.2f}x | {b/p:.2f}x |')"
  done
done

echo "## make demo after the build (seconds)"
for isa in native avx2; do
  dir=$(dirname "$(dirname "$cdas")") cap=()
  if [ "$isa" = avx2 ]; then dir=$(dirname "$(dirname "$cdas_avx2")") cap=(ONEDNN_MAX_CPU_ISA=AVX2); fi
  start=$(date +%s.%N)
  env "${cap[@]}" make -s -o build demo BUILD_DIR="$dir" > "$out/demo_$isa.log" 2>&1
  echo "| $isa | $(/usr/bin/python3 -c "import time; print(round(time.time() - $start))") |"
done
