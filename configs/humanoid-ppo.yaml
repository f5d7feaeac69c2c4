# PPO on dense Humanoid: the demonstrator for the sparse-Humanoid experiments. POfD's
# demonstrations (Kang et al. 2018) came from an expert trained on the dense reward;
# scripts/train_expert.sh trains this config over the cluster and snapshots it on every new best
# evaluation; a snapshot near POfD's demonstration return (2800) recorded with action noise on
# humanoid-sparse3 is to give the imperfect demonstration (none yet: demos/pofd/README.md):
#   SPARSE_TASK=humanoid-sparse3 scripts/train_expert.sh humanoid 3000000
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
