# DDPG baseline on sparse InvertedPendulum (TYPE2: +1 once the pole has stayed up for 200
# consecutive steps; core/envs 'inverted-pendulum-sparse2'). No demonstrations, uniform replay,
# 1-step targets.
run:
  name: inverted-pendulum-sparse-ddpg
  seed: 1
dds: {domain: 0}
task:
  name: inverted-pendulum-sparse2
  sparse_steps: 200
algorithm: ddpg
policy:
  hidden: [256, 256]
actor:
  envs: 8
  chunk_length: 32
  initial: random
  noise: {type: gaussian, scale: 0.1}
evaluator: {episodes: 5}
replay:
  obs_dim: 4
  act_dim: 1
  task: inverted-pendulum-sparse2
  checkpoint: {every_s: 30}
  tables:
    prioritized: {enabled: false}
    uniform:
      enabled: true
      capacity: 500000
      min_size_to_sample: 2000
      samples_per_insert: 512
      error_buffer: 20000
      max_chunk_steps: 32
      max_batch_size: 512
      max_sequence_length: 2
learner:
  batch_size: 256
  n_step: 1
  gamma: 0.99
  actor_lr: 1.0e-4
  critic_lr: 1.0e-3
  critic: {hidden: [256, 256]}
  table: uniform
  updates_per_env_step: 2
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 200000, wall_s: 3600}
