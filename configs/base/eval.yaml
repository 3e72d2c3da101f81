# What every evaluation config shares; a setting file sets what differs.
cast: {rollouts: 25000}  # the paper's CAST in 8x8: depth 2, 25,000 rollouts, uniform root choice
planner:
  samples: 100
  alpha: 3.0  # chosen on tuning trials (docs/results.md § Tuning trials)
  lambda: 0.1
  das: {return_weight: 0.0}  # most settings rank by gain or rollout (docs/experiments/shipped_planners.md)
eval: {trials: 100, stop_at_recovery: true}  # test trials (seed 0); choices were made on seed 1
