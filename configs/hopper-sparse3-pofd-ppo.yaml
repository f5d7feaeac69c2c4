# POfD with PPO on sparse Hopper (TYPE3, +1 per unit of torso x) from one demonstration
# (POfD's table: demonstration 793.86, POfD 3652.23 on the dense return).
run: {name: hopper-sparse3-pofd-ppo, seed: 1}
dds: {domain: 0}
task: {name: hopper-sparse3}
algorithm: pofd-ppo
demos: {path: demos/hopper-sparse3.h5, episodes: 1}
actor: {envs: 8, chunk_length: 64}
evaluator: {episodes: 5}
learner:
  batch_steps: 2048
  max_policy_lag: 1
  gamma: 0.995
  gae_lambda: 0.97
  lambda2: 0.0
  # λ1 = 0.01: the sparse reward pays ~0.02 a step (+1 per unit of x); at λ1 = 0.1 the bonus
  # (~0.05 a step) outweighs it and the policy copies the demonstrator, fall included
  # (results/pofd/NOTES.md has the λ1 sweep).
  shaping: {lambda1: 0.01}
  ppo: {clip: 0.2, epochs: 10, minibatch: 64, learning_rate: 3.0e-4}
discriminator: {hidden: [100, 100], batch_size: 256, round_steps: 2048, updates_per_round: 10, window_steps: 8192}
budget: {env_steps: 1000000, wall_s: 7200}
