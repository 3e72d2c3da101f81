# Shared by the search-value experiments (sourced): evaluate_once NAME CONFIG [cdas evaluate options]
# runs one evaluation into $OUT/NAME on the trials of $SEED unless its results.json is there, and
# baseline_rows J adds J's eig_bernoulli, shipped rollout-ranked D-AS and shipped search-value
# Algorithm 1 to the array `rows`, evaluating them first where missing.
evaluate_once() {
  local name=$1 config=$2; shift 2
  [ -f "$OUT/$name/results.json" ] ||
    "$CDAS" evaluate -q --config "$config" --set seed="$SEED" --set eval.plots=false --set eval.out_dir="$OUT/$name" "$@" > /dev/null
}
baseline_rows() {
  local j=$1
  evaluate_once "${j}_seed$SEED" configs/eval/${j}_gain.yaml --set "eval.policies=[eig_bernoulli,das]"
  evaluate_once "alg1_${j}_shipped_seed$SEED" configs/eval/${j}_search_nu.yaml --set "eval.policies=[das]"
  rows+=("$OUT/${j}_seed$SEED:eig_bernoulli" "$OUT/${j}_seed$SEED:das" "$OUT/alg1_${j}_shipped_seed$SEED:das")
}
