# shellcheck shell=bash
# Sourced by the scripts that reproduce Algorithm 1 runs (the paper's method): the keys that undo what
# the configs ship beyond it. D-AS: its own steps and ranker (planner.das, docs/experiments/shipped_planners.md § The shipped
# D-AS); CD-AS: the ranker and lambda of the c_s = 50 configs of the teams (J3 k4 sigma 0.35 and 0.5 rank by the
# rollout, since 2026-12-20) and of 8x8 sigma 0.35 (planner.cdas, planner.lambda).
# shellcheck disable=SC2034  # used by the scripts that source this file
DAS_ALGORITHM1=(--set planner.das.steps=0 --set planner.das.return_weight=1 --set planner.das.gain_weight=0
                --set planner.das.rollout_weight=0)
CDAS_ALGORITHM1=(--set planner.cdas.return_weight=1 --set planner.cdas.gain_weight=0 --set planner.cdas.rollout_weight=0
                 --set planner.lambda=0.1)
