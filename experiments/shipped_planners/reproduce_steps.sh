#!/usr/bin/env bash
# Regenerates docs/experiments/shipped_planners.md § Every shipped 8x8 planner within 0.5 s: the tuning trials
# (seed 1) that chose CD-AS's sampling steps in the sigma 0.35 / 0.5 configs, the D-AS variants
# tried at 8x8 sigma 0.2, CD-AS's ranker at 8x8 sigma 0.35 c_s = 50 and its lambda at 8x8 sigma 1/16,
# each paired (cdas compare) against the config's 32-step or shipped planner on the same trials;
# then the test trials (seed 0) of what the configs now ship. Since 2026-12-20 also docs/experiments/shipped_planners.md § c_s = 50 in every one-agent
# setting and in J3 k4 sigma 0.35 and 0.5 (the 2026-12-20 blocks below), and since 2026-12-20 docs/experiments/travel_aware_greedy.md § A greedy that pays for travel,
# and CD-AS trained on it (the 2026-12-20 blocks), and since 2026-12-20 docs/experiments/travel_aware_greedy.md § CD-AS whose proposals see the agent (the 2026-12-20
# blocks). The shipped checkpoints are used as they are.
# Usage: experiments/shipped_planners/reproduce_steps.sh [run ...]   (default: every run below; names as in the list)
#        TRIALS=n overrides every run's trial count (a smoke run); OUT=dir (default runs/steps).
# Times on the 2-core development machine, one thread each, two to four runs sharing it: one agent
# 3-25 min a run, J3 k4 6-35 min (40 tuning trials), J3 k4 test runs 30-70 min (100 trials). The 2026-12-20
# machine ran the same planner about twice as fast: one agent 1-11 min, J3 k4 5 min (40) to 19 min (100).
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
OUT=${OUT:-runs/steps}
TUNE='--set seed=1'
# name | config | extra keys | the planner it times | the run it is paired against ("-": none; "eig", "eig_bernoulli": that policy of its own run)
runs=(
  "cd32_8x8_s035|8x8_sigma0.35|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.steps=32|cdas|-"
  "cd8_8x8_s035|8x8_sigma0.35|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.steps=8|cdas|cd32_8x8_s035"
  "cd32_8x8_s05_50|8x8_sigma0.5|$TUNE --set eval.trials=50 --set eval.policies=[cdas]|cdas|-"
  "cd8_8x8_s05_50|8x8_sigma0.5|$TUNE --set eval.trials=50 --set eval.policies=[cdas] --set planner.cdas.steps=8|cdas|cd32_8x8_s05_50"
  "cd16_8x8_s05_50|8x8_sigma0.5|$TUNE --set eval.trials=50 --set eval.policies=[cdas] --set planner.cdas.steps=16|cdas|cd32_8x8_s05_50"
  # sigma 0.5's 8 steps read 1.4 SE over 32 in cost on 50 trials: the same two on 100 (this record ran the 32-step one as two shards)
  "cd32_8x8_s05|8x8_sigma0.5|$TUNE --set eval.trials=100 --set eval.policies=[cdas]|cdas|-"
  "cd8_8x8_s05|8x8_sigma0.5|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.steps=8|cdas|cd32_8x8_s05"
  "cd32_J3k4_s035|8x8_J3k4_sigma0.35|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.steps=32|cdas|-"
  "cd8_J3k4_s035|8x8_J3k4_sigma0.35|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.steps=8|cdas|cd32_J3k4_s035"
  "cd16_J3k4_s035|8x8_J3k4_sigma0.35|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.steps=16|cdas|cd32_J3k4_s035"
  "cd32_J3k4_s05|8x8_J3k4_sigma0.5|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.steps=32|cdas|-"
  "cd8_J3k4_s05|8x8_J3k4_sigma0.5|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.steps=8|cdas|cd32_J3k4_s05"
  "d32_8x8_s02|8x8_sigma0.2|$TUNE --set eval.trials=100 --set eval.policies=[das]|das|-"
  "d16_8x8_s02|8x8_sigma0.2|$TUNE --set eval.trials=100 --set eval.policies=[das] --set planner.das.steps=16|das|d32_8x8_s02"
  "dN50_8x8_s02|8x8_sigma0.2|$TUNE --set eval.trials=100 --set eval.policies=[das] --set planner.samples=50|das|d32_8x8_s02"
  "dgain8_8x8_s02|8x8_sigma0.2|$TUNE --set eval.trials=100 --set eval.policies=[das] --set planner.das.steps=8 --set planner.das.return_weight=0 --set planner.das.gain_weight=1|das|d32_8x8_s02"
  "cdnu_8x8_s035_cs50|8x8_sigma0.35_cs50|$TUNE --set eval.trials=100 --set eval.policies=[cdas,eig] --set planner.cdas.return_weight=1 --set planner.cdas.gain_weight=0 --set planner.cdas.gain_discount=-1 --set planner.lambda=0.1|cdas|eig"
  "cdgain_8x8_s035_cs50|8x8_sigma0.35_cs50|$TUNE --set eval.trials=100 --set eval.policies=[cdas,eig] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.cdas.gain_discount=0.5 --set planner.lambda=0.02|cdas|cdnu_8x8_s035_cs50"
  "lambda0.1_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.lambda=0.1|cdas|-"
  "lambda0.5_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.lambda=0.5|cdas|lambda0.1_8x8_s0625"
  # 2026-12-20: D-AS at sigma 0.2 with 24 ancestral or 16 DDIM steps (planner.das.sampler), against d32_8x8_s02
  "d24_8x8_s02|8x8_sigma0.2|$TUNE --set eval.trials=100 --set eval.policies=[das] --set planner.das.steps=24|das|d32_8x8_s02"
  "dddim16_8x8_s02|8x8_sigma0.2|$TUNE --set eval.trials=100 --set eval.policies=[das] --set planner.das.steps=16 --set planner.das.sampler=ddim|das|d32_8x8_s02"
  # 2026-12-20: CD-AS ranked by gain - 0.02 * travel in the other one-agent c_s = 50 configs, against the shipped
  # nu - 0.1 * travel on tuning trials, then on fresh seed-2 trials where the two read level
  "cdnu_8x8_s0625_cs50|8x8_sigma0.0625_cs50|$TUNE --set eval.trials=100 --set eval.policies=[cdas,eig]|cdas|eig"
  "cdgain_8x8_s0625_cs50|8x8_sigma0.0625_cs50|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.02|cdas|cdnu_8x8_s0625_cs50"
  "cdnu_8x8_s02_cs50|8x8_sigma0.2_cs50|$TUNE --set eval.trials=100 --set eval.policies=[cdas,eig]|cdas|eig"
  "cdgain_8x8_s02_cs50|8x8_sigma0.2_cs50|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.02|cdas|cdnu_8x8_s02_cs50"
  "cdnu_8x8_s02_cs50_seed2|8x8_sigma0.2_cs50|--set seed=2 --set eval.trials=100 --set eval.policies=[cdas,eig]|cdas|eig"
  "cdgain_8x8_s02_cs50_seed2|8x8_sigma0.2_cs50|--set seed=2 --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.02|cdas|cdnu_8x8_s02_cs50_seed2"
  "cdnu_1x16_s0625_cs50|1x16_sigma0.0625_cs50|$TUNE --set eval.policies=[cdas,eig]|cdas|eig"
  "cdgain_1x16_s0625_cs50|1x16_sigma0.0625_cs50|$TUNE --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.02|cdas|cdnu_1x16_s0625_cs50"
  "cdnu_1x16_s0625_cs50_seed2|1x16_sigma0.0625_cs50|--set seed=2 --set eval.policies=[cdas,eig]|cdas|eig"
  "cdgain_1x16_s0625_cs50_seed2|1x16_sigma0.0625_cs50|--set seed=2 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.02|cdas|cdnu_1x16_s0625_cs50_seed2"
  "cdnu_1x16_s02_cs50|1x16_sigma0.2_cs50|$TUNE --set eval.policies=[cdas,eig]|cdas|eig"
  "cdgain_1x16_s02_cs50|1x16_sigma0.2_cs50|$TUNE --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.02|cdas|cdnu_1x16_s02_cs50"
  "cdnu_1x16_s02_cs50_seed2|1x16_sigma0.2_cs50|--set seed=2 --set eval.policies=[cdas,eig]|cdas|eig"
  "cdgain_1x16_s02_cs50_seed2|1x16_sigma0.2_cs50|--set seed=2 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.02|cdas|cdnu_1x16_s02_cs50_seed2"
  # 2026-12-20: CD-AS ranked by gain - lambda * travel at c_s = 0, where CAST costs less (against lambda0.1_8x8_s0625 / cd8_8x8_s05)
  "cdgain0.1_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.1|cdas|lambda0.1_8x8_s0625"
  "cdgain0.3_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.3|cdas|lambda0.1_8x8_s0625"
  "cdgain1_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=1|cdas|lambda0.1_8x8_s0625"
  "cdgain0.1_8x8_s05|8x8_sigma0.5|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.1|cdas|cd8_8x8_s05"
  "cdgain0.3_8x8_s05|8x8_sigma0.5|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=0.3|cdas|cd8_8x8_s05"
  "cdgain1_8x8_s05|8x8_sigma0.5|$TUNE --set eval.trials=100 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.lambda=1|cdas|cd8_8x8_s05"
  # 2026-12-20: the lossy team's D-AS at 8 steps (shipped) and 32 on 150 tuning trials (2026-12-18 chose 8 on the first 50)
  "d8_lossy_150|8x8_J3k4_sigma0.0625_lossy|$TUNE --set eval.trials=150 --set eval.policies=[das,eig]|das|eig"
  "d32_lossy_150|8x8_J3k4_sigma0.0625_lossy|$TUNE --set eval.trials=150 --set eval.policies=[das] --set planner.das.steps=0|das|d8_lossy_150"
  # 2026-12-20: J3 k4 sigma 0.35 at c_s = 50 (new config): CD-AS's ranker on tuning trials
  "cdnu_J3k4_s035_cs50|8x8_J3k4_sigma0.35_cs50|$TUNE --set eval.trials=40 --set eval.policies=[cdas,eig,eig_bernoulli]|cdas|eig"
  "cdgain_J3k4_s035_cs50|8x8_J3k4_sigma0.35_cs50|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.cdas.gain_discount=0.5 --set planner.lambda=0.02|cdas|cdnu_J3k4_s035_cs50"
  "cdroll_J3k4_s035_cs50|8x8_J3k4_sigma0.35_cs50|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.rollout_weight=1 --set planner.lambda=0.02|cdas|cdnu_J3k4_s035_cs50"
  # 2026-12-20: J3 k4 sigma 0.5 at c_s = 50 (new config): CD-AS's ranker on tuning trials
  "cdnu_J3k4_s05_cs50|8x8_J3k4_sigma0.5_cs50|$TUNE --set eval.trials=40 --set eval.policies=[cdas,eig,eig_bernoulli]|cdas|eig"
  "cdgain_J3k4_s05_cs50|8x8_J3k4_sigma0.5_cs50|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.gain_weight=1 --set planner.cdas.gain_discount=0.5 --set planner.lambda=0.02|cdas|cdnu_J3k4_s05_cs50"
  "cdroll_J3k4_s05_cs50|8x8_J3k4_sigma0.5_cs50|$TUNE --set eval.trials=40 --set eval.policies=[cdas] --set planner.cdas.return_weight=0 --set planner.cdas.rollout_weight=1 --set planner.lambda=0.02|cdas|cdnu_J3k4_s05_cs50"
  # 2026-12-20: D-AS's steps again where it misses "not worse than EIG": 8x8 sigma 1/16 (its 8 steps were chosen with nu, before
  # the gain ranker) and the lossy team, each on 300 tuning trials (the first 150 of the lossy pair are d8/d32_lossy_150's)
  "d8_8x8_s0625_300|8x8_sigma0.0625|$TUNE --set eval.trials=300 --set eval.policies=[das,eig,eig_bernoulli]|das|eig"
  "d32_8x8_s0625_300|8x8_sigma0.0625|$TUNE --set eval.trials=300 --set eval.policies=[das] --set planner.das.steps=32|das|d8_8x8_s0625_300"
  "d8_lossy_300|8x8_J3k4_sigma0.0625_lossy|$TUNE --set eval.trials=300 --set eval.policies=[das,eig,eig_bernoulli]|das|eig"
  "d32_lossy_300|8x8_J3k4_sigma0.0625_lossy|$TUNE --set eval.trials=300 --set eval.policies=[das] --set planner.das.steps=0|das|d8_lossy_300"
  # 2026-12-20: eig_travel's weight on tuning trials, in the five c_s = 0 settings where CAST cost less than CD-AS (the
  # configs ship the largest weight whose measurements stay within one paired SE of the greedy EIG it extends)
  "et0.1_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.1|eig_travel|eig"
  "et0.2_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.2|eig_travel|eig"
  "et0.3_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.3|eig_travel|eig"
  "et0.5_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.5|eig_travel|eig"
  "et1_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=1|eig_travel|eig"
  "et0.02_1x16_s0625|1x16_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.02|eig_travel|eig"
  "et0.05_1x16_s0625|1x16_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.05|eig_travel|eig"
  "et0.1_1x16_s0625|1x16_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.1|eig_travel|eig"
  "et0.1_J3k4_s0625|8x8_J3k4_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.1|eig_travel|eig"
  "et0.2_J3k4_s0625|8x8_J3k4_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.2|eig_travel|eig"
  "et0.3_J3k4_s0625|8x8_J3k4_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.3|eig_travel|eig"
  "et0.5_J3k4_s0625|8x8_J3k4_sigma0.0625|$TUNE --set eval.policies=[eig,eig_travel] --set eig.travel_weight=0.5|eig_travel|eig"
  "et0.005_8x8_s05|8x8_sigma0.5|$TUNE --set eval.policies=[eig_bernoulli,eig_travel] --set eig.travel_weight=0.005|eig_travel|eig_bernoulli"
  "et0.01_8x8_s05|8x8_sigma0.5|$TUNE --set eval.policies=[eig_bernoulli,eig_travel] --set eig.travel_weight=0.01|eig_travel|eig_bernoulli"
  "et0.02_8x8_s05|8x8_sigma0.5|$TUNE --set eval.policies=[eig_bernoulli,eig_travel] --set eig.travel_weight=0.02|eig_travel|eig_bernoulli"
  "et0.05_8x8_s05|8x8_sigma0.5|$TUNE --set eval.policies=[eig_bernoulli,eig_travel] --set eig.travel_weight=0.05|eig_travel|eig_bernoulli"
  "et0.005_J3k4_s05|8x8_J3k4_sigma0.5|$TUNE --set eval.policies=[eig_bernoulli,eig_travel] --set eig.travel_weight=0.005|eig_travel|eig_bernoulli"
  "et0.01_J3k4_s05|8x8_J3k4_sigma0.5|$TUNE --set eval.policies=[eig_bernoulli,eig_travel] --set eig.travel_weight=0.01|eig_travel|eig_bernoulli"
  "et0.02_J3k4_s05|8x8_J3k4_sigma0.5|$TUNE --set eval.policies=[eig_bernoulli,eig_travel] --set eig.travel_weight=0.02|eig_travel|eig_bernoulli"
  # 2026-12-20: CD-AS with the models trained on eig_travel episodes (8x8_sigma0.0625_travel, 1x16_sigma0.0625_travel;
  # scripts/train_checkpoints.sh _travel_ retrains them): lambda on tuning trials, against the shipped CD-AS on the same trials
  "cd_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.policies=[cdas,cast]|cdas|-"
  "cdtr0.1_8x8_s0625|8x8_sigma0.0625_travel|$TUNE --set eval.policies=[cdas,eig] --set planner.lambda=0.1 --set planner.samples=100|cdas|cd_8x8_s0625"
  "cdtr0.3_8x8_s0625|8x8_sigma0.0625_travel|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.3 --set planner.samples=100|cdas|cd_8x8_s0625"
  "cdtr1_8x8_s0625|8x8_sigma0.0625_travel|$TUNE --set eval.policies=[cdas] --set planner.lambda=1 --set planner.samples=100|cdas|cd_8x8_s0625"
  "cdtr3_8x8_s0625|8x8_sigma0.0625_travel|$TUNE --set eval.policies=[cdas] --set planner.lambda=3 --set planner.samples=100|cdas|cd_8x8_s0625"
  "cdtr10_8x8_s0625|8x8_sigma0.0625_travel|$TUNE --set eval.policies=[cdas] --set planner.lambda=10 --set planner.samples=100|cdas|cd_8x8_s0625"
  # then N at lambda 1 (the config as shipped: N 200), and the two that read level on fresh trials
  "cdtrN200_8x8_s0625|8x8_sigma0.0625_travel|$TUNE --set eval.policies=[cdas]|cdas|cdtr1_8x8_s0625"
  "cdtrN400_8x8_s0625|8x8_sigma0.0625_travel|$TUNE --set eval.policies=[cdas] --set planner.samples=400|cdas|cdtrN200_8x8_s0625"
  "cdtrN200_8x8_s0625_seed2|8x8_sigma0.0625_travel|--set seed=2 --set eval.policies=[cdas,cast]|cdas|-"
  "cdtrN400_8x8_s0625_seed2|8x8_sigma0.0625_travel|--set seed=2 --set eval.policies=[cdas] --set planner.samples=400|cdas|cdtrN200_8x8_s0625_seed2"
  "cdl1_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.policies=[cdas] --set planner.lambda=1|cdas|cd_8x8_s0625"
  "cdl3_8x8_s0625|8x8_sigma0.0625|$TUNE --set eval.policies=[cdas] --set planner.lambda=3|cdas|cd_8x8_s0625"
  "cd_1x16_s0625|1x16_sigma0.0625|$TUNE --set eval.policies=[cdas,cast]|cdas|-"
  "cdtr0.1_1x16_s0625|1x16_sigma0.0625_travel|$TUNE --set eval.policies=[cdas,eig] --set planner.lambda=0.1|cdas|cd_1x16_s0625"
  "cdtr1_1x16_s0625|1x16_sigma0.0625_travel|$TUNE --set eval.policies=[cdas] --set planner.lambda=1|cdas|cd_1x16_s0625"
  "cdtr3_1x16_s0625|1x16_sigma0.0625_travel|$TUNE --set eval.policies=[cdas] --set planner.lambda=3|cdas|cd_1x16_s0625"
  # the test trials (seed 0, 100) of the configs as they now ship
  "test_cdas_8x8_s035|8x8_sigma0.35|--set eval.policies=[cdas,eig,eig_bernoulli]|cdas|eig"
  "test_cdas_8x8_s035_cs50|8x8_sigma0.35_cs50|--set eval.policies=[cdas,eig,eig_bernoulli]|cdas|eig"
  "test_cdas_J3k4_s035|8x8_J3k4_sigma0.35|--set eval.policies=[cdas,eig,eig_bernoulli]|cdas|eig"
  "test_cdas_J3k4_s05|8x8_J3k4_sigma0.5|--set eval.policies=[cdas,eig,eig_bernoulli]|cdas|eig"
  "test_cdas_8x8_s05|8x8_sigma0.5|--set eval.policies=[cdas,eig,eig_bernoulli]|cdas|eig"
  # 2026-12-20: the two c_s = 50 settings the table lacked (CAST's run is the longest: 17 min for J3 k4 sharing the cores)
  "test_8x8_s0625_cs50|8x8_sigma0.0625_cs50|--set eval.policies=[cdas,eig,eig_bernoulli,cast]|cdas|eig"
  "test_J3k4_s035_cs50|8x8_J3k4_sigma0.35_cs50|--set eval.policies=[das,cdas,eig,eig_bernoulli,ts]|cdas|eig"
  "test_cast_J3k4_s035_cs50|8x8_J3k4_sigma0.35_cs50|--set eval.policies=[cast,eig]|cast|eig"
  "fresh_das_J3k4_s035_cs50|8x8_J3k4_sigma0.35_cs50|--set seed=2 --set eval.policies=[das,eig,eig_bernoulli]|das|eig"
  "test_das_J3k4_s05_cs50|8x8_J3k4_sigma0.5_cs50|--set eval.policies=[das,eig,eig_bernoulli,ts]|das|eig"
  "test_cdas_J3k4_s05_cs50|8x8_J3k4_sigma0.5_cs50|--set eval.policies=[cdas,eig]|cdas|eig"
  "test_cast_J3k4_s05_cs50|8x8_J3k4_sigma0.5_cs50|--set eval.policies=[cast,eig]|cast|eig"
  # 2026-12-20: eig_travel on the test trials of its five settings, and the travel-trained CD-AS beside CAST
  "test_et_8x8_s0625|8x8_sigma0.0625|--set eval.policies=[eig,eig_bernoulli,eig_travel]|eig_travel|eig"
  "test_et_1x16_s0625|1x16_sigma0.0625|--set eval.policies=[eig,eig_bernoulli,eig_travel]|eig_travel|eig"
  "test_et_J3k4_s0625|8x8_J3k4_sigma0.0625|--set eval.policies=[eig,eig_bernoulli,eig_travel]|eig_travel|eig"
  "test_et_8x8_s05|8x8_sigma0.5|--set eval.policies=[eig,eig_bernoulli,eig_travel]|eig_travel|eig"
  "test_et_J3k4_s05|8x8_J3k4_sigma0.5|--set eval.policies=[eig,eig_bernoulli,eig_travel]|eig_travel|eig"
  "test_cd_8x8_s0625|8x8_sigma0.0625|--set eval.policies=[cdas]|cdas|-"
  "test_travel_8x8_s0625|8x8_sigma0.0625_travel||cdas|test_cd_8x8_s0625"
  "test_travelN100_8x8_s0625|8x8_sigma0.0625_travel|--set eval.policies=[cdas,das] --set planner.samples=100|cdas|test_cd_8x8_s0625"
  "test_cd_1x16_s0625|1x16_sigma0.0625|--set eval.policies=[cdas]|cdas|-"
  "test_travel_1x16_s0625|1x16_sigma0.0625_travel||cdas|test_cd_1x16_s0625"
  # 2026-12-20: CD-AS whose rho also sees the agent's cell (model.state: belief_position; *_travel_position configs;
  # scripts/train_checkpoints.sh _travel_ retrains them): lambda on tuning trials, against the travel config's CD-AS
  "cdtrN200_8x8_s0625_cast|8x8_sigma0.0625_travel|$TUNE --set eval.policies=[cdas,cast]|cdas|-"
  "cdpos0.1_8x8_s0625|8x8_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.1|cdas|cdtrN200_8x8_s0625_cast"
  "cdpos0.3_8x8_s0625|8x8_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.3|cdas|cdtrN200_8x8_s0625_cast"
  "cdpos1_8x8_s0625|8x8_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=1|cdas|cdtrN200_8x8_s0625_cast"
  "cdpos3_8x8_s0625|8x8_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=3|cdas|cdtrN200_8x8_s0625_cast"
  "cdtr3_1x16_s0625_cast|1x16_sigma0.0625_travel|$TUNE --set eval.policies=[cdas,cast]|cdas|-"
  "cdpos0.3_1x16_s0625|1x16_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.3|cdas|cdtr3_1x16_s0625_cast"
  "cdpos1_1x16_s0625|1x16_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=1|cdas|cdtr3_1x16_s0625_cast"
  "cdpos3_1x16_s0625|1x16_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=3|cdas|cdtr3_1x16_s0625_cast"
  "cdpos10_1x16_s0625|1x16_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=10|cdas|cdtr3_1x16_s0625_cast"
  "cd_8x8_s05_cast|8x8_sigma0.5|$TUNE --set eval.policies=[cdas,eig_travel,cast]|cdas|-"
  "cdpos0.1_8x8_s05|8x8_sigma0.5_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.1|cdas|cd_8x8_s05_cast"
  "cdpos0.3_8x8_s05|8x8_sigma0.5_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.3|cdas|cd_8x8_s05_cast"
  "cdpos1_8x8_s05|8x8_sigma0.5_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=1|cdas|cd_8x8_s05_cast"
  "cdpos3_8x8_s05|8x8_sigma0.5_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=3|cdas|cd_8x8_s05_cast"
  "cd_J3k4_s0625_cast|8x8_J3k4_sigma0.0625|$TUNE --set eval.policies=[cdas,eig_travel,cast]|cdas|-"
  "cdpos0.1_J3k4_s0625|8x8_J3k4_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.1|cdas|cd_J3k4_s0625_cast"
  "cdpos0.3_J3k4_s0625|8x8_J3k4_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.3|cdas|cd_J3k4_s0625_cast"
  "cdpos1_J3k4_s0625|8x8_J3k4_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=1|cdas|cd_J3k4_s0625_cast"
  "cdpos3_J3k4_s0625|8x8_J3k4_sigma0.0625_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=3|cdas|cd_J3k4_s0625_cast"
  "cdpos0.1_J3k4_s05|8x8_J3k4_sigma0.5_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.1|cdas|-"
  "cdpos0.3_J3k4_s05|8x8_J3k4_sigma0.5_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=0.3|cdas|cdpos0.1_J3k4_s05"
  "cdpos1_J3k4_s05|8x8_J3k4_sigma0.5_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=1|cdas|cdpos0.1_J3k4_s05"
  "cdpos3_J3k4_s05|8x8_J3k4_sigma0.5_travel_position|$TUNE --set eval.policies=[cdas] --set planner.lambda=3|cdas|cdpos0.1_J3k4_s05"
  # the test trials of the five configs as they ship (J3 k4 sigma 0.5's ran on 2026-12-20, beside the shipped CD-AS)
  "test_cd_J3k4_s05|8x8_J3k4_sigma0.5|--set eval.policies=[cdas]|cdas|-"
  "test_pos_J3k4_s05|8x8_J3k4_sigma0.5_travel_position||cdas|test_cd_J3k4_s05"
  "fresh_pos_J3k4_s05|8x8_J3k4_sigma0.5_travel_position|--set seed=2 --set eval.policies=[cdas,eig_bernoulli,eig_travel,cast]|cdas|eig_bernoulli"
  "test_pos_8x8_s0625|8x8_sigma0.0625_travel_position||cdas|test_travel_8x8_s0625"
  "test_pos_1x16_s0625|1x16_sigma0.0625_travel_position||cdas|test_travel_1x16_s0625"
  "test_pos_8x8_s05|8x8_sigma0.5_travel_position||cdas|eig_bernoulli"
  "test_pos_J3k4_s0625|8x8_J3k4_sigma0.0625_travel_position||cdas|eig"
)
wanted=("$@")
TIMED_TAG=steps
# shellcheck source=scripts/common.sh
source scripts/common.sh
for r in "${runs[@]}"; do
  IFS='|' read -r name cfg keys policy against <<< "$r"
  is_wanted "$name" "${wanted[@]}" || continue
  # shellcheck disable=SC2086  # the keys are words on purpose
  timed "$name" "$CDAS" evaluate -q --config "configs/eval/$cfg.yaml" $keys ${TRIALS:+--set eval.trials=$TRIALS} \
    --set threads=1 --set eval.plots=false --set eval.out_dir="$OUT/$name"
  if [ "$against" = "eig" ] || [ "$against" = "eig_bernoulli" ]; then
    "$CDAS" compare "$OUT/$name:$against" "$OUT/$name:$policy" | tail -1
  elif [ "$against" != "-" ] && [ -f "$OUT/$against/results.json" ]; then
    "$CDAS" compare "$OUT/$against:$policy" "$OUT/$name:$policy" | tail -1
  fi
done
# The figure of docs/experiments/shipped_planners.md § c_s = 50 in every one-agent setting and in J3 k4 sigma 0.35 and 0.5.
rows=()
for r in "J3k4 σ0.35 c_s=50, D-AS, test|test_J3k4_s035_cs50:eig_bernoulli|test_J3k4_s035_cs50:das" \
         "J3k4 σ0.35 c_s=50, D-AS, fresh|fresh_das_J3k4_s035_cs50:eig_bernoulli|fresh_das_J3k4_s035_cs50:das" \
         "J3k4 σ0.35 c_s=50, CD-AS, test|test_J3k4_s035_cs50:eig_bernoulli|test_J3k4_s035_cs50:cdas" \
         "J3k4 σ0.5 c_s=50, D-AS, test|test_das_J3k4_s05_cs50:eig_bernoulli|test_das_J3k4_s05_cs50:das" \
         "J3k4 σ0.5 c_s=50, CD-AS, test|test_das_J3k4_s05_cs50:eig_bernoulli|test_cdas_J3k4_s05_cs50:cdas"; do
  IFS='|' read -r label base other <<< "$r"
  [ -f "$OUT/${base%%:*}/results.json" ] && [ -f "$OUT/${other%%:*}/results.json" ] && rows+=("$label|$OUT/$base|$OUT/$other")
done
plot_paired_rows "J3 k4, c_s = 50, against eig_bernoulli" "$OUT/cs50_J3k4_vs_eig_bernoulli.png" "${rows[@]}"
# The table and figures of docs/experiments/travel_aware_greedy.md § Recovery within a cost budget, at c_s = 0: the test runs of the
# travel_position configs, at the budgets of that table (CAST's censored cost on those trials, and round numbers).
for r in "test_pos_1x16_s0625|2 5.03 10 20" "test_pos_8x8_s0625|2.86" "test_pos_8x8_s05|19.14" \
         "test_pos_J3k4_s0625|3.23 10 20" "test_pos_J3k4_s05|41.76"; do
  IFS='|' read -r name budgets <<< "$r"
  [ -f "$OUT/$name/results.json" ] || continue
  for b in $budgets; do
    /usr/bin/python3 scripts/recovery_by_cost.py "$OUT/$name/results.json" "$b" cast
  done
  /usr/bin/python3 scripts/recovery_by_cost.py "$OUT/$name/results.json" 0 cast --plot "$OUT/$name/recovery_by_cost.png" > /dev/null
done
