# POfD with PPO on sparse Walker2d (TYPE3, +1 per unit of torso x) from one demonstration (POfD's
# table, Kang et al. 2018: demonstration 1701.13, POfD 7687.47 on the dense return).
run: {name: walker2d-sparse3-pofd-ppo, seed: 1}
dds: {domain: 0}
task: {name: walker2d-sparse3}
algorithm: pofd-ppo
demos: {path: demos/pofd/walker2d-sparse3.h5, episodes: 1}
actor: {envs: 8, chunk_length: 64}
evaluator: {episodes: 5}
learner:
  batch_steps: 2048
  max_policy_lag: 1
  gamma: 0.995
  gae_lambda: 0.97
  lambda2: 0.0
  # λ1 = 0.3: on Walker2d the bonus's survival term is what teaches it to stand and walk; at 0.1
  # half the seeds stay below the demonstrator, at 1 the sparse reward's spikes slow it down
  # (results/pofd/NOTES.md has the λ1 sweep).
  shaping: {lambda1: 0.3}
  ppo: {clip: 0.2, epochs: 10, minibatch: 64, learning_rate: 3.0e-4}
discriminator: {hidden: [100, 100], batch_size: 256, round_steps: 2048, updates_per_round: 10, window_steps: 8192}
budget: {env_steps: 1000000, wall_s: 7200}
