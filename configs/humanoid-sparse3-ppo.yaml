# PPO baseline (λ1 = 0: no discriminator, no demonstrations) on sparse Humanoid (TYPE3, +1 per unit
# of torso x), for POfD's comparison (Kang et al. 2018).
run: {name: humanoid-sparse3-ppo, seed: 1}
dds: {domain: 0}
task: {name: humanoid-sparse3}
algorithm: ppo
actor: {envs: 8, chunk_length: 64}
evaluator: {episodes: 5}
learner:
  batch_steps: 2048
  max_policy_lag: 1
  gamma: 0.995
  gae_lambda: 0.97
  lambda2: 0.0
  ppo: {clip: 0.2, epochs: 10, minibatch: 64, learning_rate: 3.0e-4}
budget: {env_steps: 3000000, wall_s: 7200}
