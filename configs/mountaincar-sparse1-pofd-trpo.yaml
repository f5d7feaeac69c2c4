# POfD with TRPO on sparse MountainCar (TYPE1), one demonstration; the policy, batch and
# discriminator settings of mountaincar-sparse1-pofd-ppo.yaml, TRPO as in POfD (Kang et al. 2018).
run: {name: mountaincar-sparse1-pofd-trpo, seed: 1}
dds: {domain: 0}
task: {name: mountaincar-sparse1}
algorithm: pofd-trpo
demos: {path: demos/pofd/mountaincar-sparse1.h5, episodes: 1}
policy: {hidden: [64, 64], activation: tanh}
actor: {envs: 8, chunk_length: 64}
evaluator: {episodes: 5}
learner:
  batch_steps: 2048
  max_policy_lag: 1
  gamma: 0.99
  gae_lambda: 0.97
  lambda2: 0.0
  # λ1 = 0.001: the occupancy bonus −λ1·log D is paid on every step and ends with the episode,
  # while the task pays +1 once, at the goal; at λ1 = 0.01 or 0.1 the bonus of a 200-step
  # episode outweighs the goal and the policy learns to keep going (results/pofd/NOTES.md).
  shaping: {lambda1: 0.001}
  trpo: {max_kl: 0.01, cg_iters: 10, cg_damping: 0.1}
discriminator: {hidden: [100, 100], batch_size: 256, round_steps: 2048, updates_per_round: 10, window_steps: 4096}
budget: {env_steps: 200000, wall_s: 600}
