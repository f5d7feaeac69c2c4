# TRPO baseline (λ1 = 0) on sparse HalfCheetah (TYPE3, +1 per 15 units of torso x), for POfD's
# comparison (Kang et al. 2018).
run: {name: halfcheetah-sparse3-trpo, seed: 1}
dds: {domain: 0}
task: {name: halfcheetah-sparse3}
algorithm: trpo
actor: {envs: 8, chunk_length: 64}
evaluator: {episodes: 5}
learner:
  batch_steps: 2048
  max_policy_lag: 1
  gamma: 0.995
  gae_lambda: 0.97
  lambda2: 0.0
  trpo: {max_kl: 0.01, cg_iters: 10, cg_damping: 0.1}
budget: {env_steps: 1000000, wall_s: 7200}
