# PPO on dense Humanoid, trained by scripts/train_expert.sh as a would-be demonstrator for the
# sparse-Humanoid experiments (POfD's demonstrations, Kang et al. 2018, came from an expert trained
# on the dense reward):
#   SPARSE_TASK=humanoid-sparse3 scripts/train_expert.sh humanoid 3000000
# It reached an evaluation return of 621 by 1.23M env steps, short of POfD's demonstration (2800),
# so demos/pofd/humanoid-sparse3.h5 comes from the balance LQR instead (demos/pofd/README.md).
run: {name: humanoid-ppo, seed: 1}
dds: {domain: 0}
task: {name: humanoid}
algorithm: ppo
actor: {envs: 8, chunk_length: 64}
evaluator: {episodes: 5, every_env_steps: 20000}   # snapshots for train_expert.sh at this cadence
learner:
  batch_steps: 2048
  max_policy_lag: 1
  gamma: 0.99
  gae_lambda: 0.95
  lambda2: 0.0
  ppo: {clip: 0.2, epochs: 10, minibatch: 64, learning_rate: 3.0e-4}
budget: {env_steps: 3000000, wall_s: 7200}
