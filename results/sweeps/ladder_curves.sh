#!/bin/bash
# The task ladder's learning curves (docs/ladder.md): the success of each run's periodic evaluation, the mean
# over its seeds with a bootstrap band. Run from the checkout: bash results/sweeps/ladder_curves.sh
set -e
cd "$(dirname "$0")/../.."
jenga-curves --output results/sweeps/ladder_curves.png --title "From scratch on the task ladder (v1): 3 seeds each, unless said" \
  "TQC + HER, JengaPlace-v1=results/sweeps/tqc_place_v1/tqc/JengaPlace-v1_*" \
  "SAC + HER, JengaPlace-v1=results/sweeps/sac_place_v1/sac/JengaPlace-v1_*" \
  "PPO, JengaPlaceDense-v1=results/sweeps/ppo_place_dense_v1/ppo/JengaPlaceDense-v1_*" \
  "PPO tuned (Optuna), JengaPlaceDense-v1=results/sweeps/ppo_place_dense_v1_tuned/ppo/JengaPlaceDense-v1_*" \
  "TQC + HER, JengaPlace-v1, end_when_released (one seed)=results/experiments/tqc_place_v1_end_when_released/tqc/JengaPlace-v1_*" \
  "TQC + HER, JengaPickAndPlace-v1=results/sweeps/tqc_pickandplace_v1/tqc/JengaPickAndPlace-v1_*" \
  "TQC + HER, JengaLayer-v1=results/sweeps/tqc_layer_v1/tqc/JengaLayer-v1_*"
jenga-curves --output results/sweeps/ladder_curves_v0.png --title "From scratch on the ladder's first version (v0)" \
  "TQC + HER, JengaPlace-v0 (2 seeds)=results/sweeps/tqc_place/tqc/JengaPlace-v0_*" \
  "SAC + HER, JengaPlace-v0=results/sweeps/sac_place/sac/JengaPlace-v0_*" \
  "PPO, JengaPlaceDense-v0 (2 seeds)=results/sweeps/ppo_place_dense/ppo/JengaPlaceDense-v0_*"
