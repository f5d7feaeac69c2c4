# DDPG baseline on sparse Hopper (TYPE3, k = 1): no demonstrations, uniform replay, 1-step
# targets. Same networks, seed and budget as hopper-sparse3-ddpgfd.yaml for comparison.
run:
  name: hopper-sparse3-ddpg
  seed: 1
dds: {domain: 0}
task:
  name: hopper-sparse3
  sparse_k: 1.0
algorithm: ddpg
policy:
  hidden: [256, 256]
  activation: relu
actor:
  envs: 8
  chunk_length: 32
  initial: random
  noise: {type: gaussian, scale: 0.1, spread: 2}
evaluator: {episodes: 5}
replay:
  obs_dim: 11
  act_dim: 3
  task: hopper-sparse3
  checkpoint: {every_s: 30}
  tables:
    prioritized: {enabled: false}
    uniform:
      enabled: true
      capacity: 1000000
      min_size_to_sample: 5000
      samples_per_insert: 1024       # batch 256 × 4 updates per env step
      error_buffer: 40000
      max_chunk_steps: 32
      max_batch_size: 512
      max_sequence_length: 2
learner:
  batch_size: 256
  n_step: 1
  gamma: 0.99
  actor_lr: 1.0e-4
  critic_lr: 1.0e-3
  tau: 0.005
  critic: {hidden: [256, 256]}
  table: uniform
  updates_per_env_step: 4
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 200000, wall_s: 3600}
