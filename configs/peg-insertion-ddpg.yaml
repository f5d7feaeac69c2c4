# DDPG baseline on sparse peg insertion: no demonstrations, uniform replay, 1-step targets.
run:
  name: peg-insertion-ddpg
  seed: 1
dds: {domain: 0}
task:
  name: peg-insertion
algorithm: ddpg
policy:
  hidden: [256, 256]
  activation: relu
  normalise_observations: true
actor:
  envs: 8
  chunk_length: 25
  initial: random
  noise: {type: gaussian, scale: 0.1, spread: 2}
evaluator: {episodes: 10}
replay:
  obs_dim: 26
  act_dim: 7
  task: peg-insertion
  checkpoint: {every_s: 30}
  tables:
    prioritized: {enabled: false}
    uniform:
      enabled: true
      capacity: 500000
      min_size_to_sample: 2500
      samples_per_insert: 1024
      error_buffer: 30000
      max_chunk_steps: 25
      max_batch_size: 512
      max_sequence_length: 2
learner:
  batch_size: 256
  n_step: 1
  gamma: 0.98
  actor_lr: 1.0e-4
  critic_lr: 1.0e-3
  tau: 0.005
  critic: {hidden: [256, 256]}
  table: uniform
  updates_per_env_step: 4
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 150000, wall_s: 3600}
