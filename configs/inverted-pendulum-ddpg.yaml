# DDPG on dense InvertedPendulum: the smallest complete loop (the cluster test runs this shape
# with smaller budgets). Learns to ~1000 within a few tens of thousands of env steps.
run:
  name: inverted-pendulum-ddpg
  seed: 1
dds: {domain: 0}
task:
  name: inverted-pendulum
algorithm: ddpg
policy:
  hidden: [64, 64]
actor:
  envs: 4
  chunk_length: 16
  initial: random
  noise: {type: gaussian, scale: 0.1}
evaluator: {episodes: 3}
replay:
  obs_dim: 4
  act_dim: 1
  task: inverted-pendulum
  checkpoint: {every_s: 30}
  tables:
    prioritized: {enabled: false}
    uniform:
      enabled: true
      capacity: 200000
      min_size_to_sample: 1000
      samples_per_insert: 128        # batch 128 × 1 update per env step
      error_buffer: 4000
      max_chunk_steps: 16
      max_batch_size: 256
      max_sequence_length: 2
learner:
  batch_size: 128
  actor_lr: 1.0e-4
  critic_lr: 1.0e-3
  critic: {hidden: [64, 64]}
  table: uniform
  updates_per_env_step: 1
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 50000, wall_s: 600}
