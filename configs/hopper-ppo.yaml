# PPO on dense Hopper: the demonstrator for the sparse-Hopper experiments. POfD's Hopper
# demonstrations came from an expert trained on the dense reward; scripts/train_expert.sh trains
# this config over the cluster and records a few imperfect episodes of it on hopper-sparse3:
#   scripts/train_expert.sh hopper 600000    (SPARSE_TASK=hopper-sparse3 for the shipped file)
run: {name: hopper-ppo, seed: 1}
dds: {domain: 0}
task: {name: hopper}
algorithm: ppo
actor: {envs: 8, chunk_length: 64}
evaluator: {episodes: 5}
learner:
  batch_steps: 2048
  max_policy_lag: 1
  gamma: 0.99
  gae_lambda: 0.95
  lambda2: 0.0
  ppo: {clip: 0.2, epochs: 10, minibatch: 64, learning_rate: 3.0e-4}
budget: {env_steps: 1000000, wall_s: 7200}
