# DDPGfD on sparse InvertedPendulum (TYPE2: +1 once the pole has stayed up for 200
# consecutive steps; core/envs 'inverted-pendulum-sparse2'). Demonstrations:
# demos/inverted-pendulum-sparse2.h5.
run:
  name: inverted-pendulum-sparse-ddpgfd
  seed: 1
dds: {domain: 0}
task:
  name: inverted-pendulum-sparse2
  sparse_steps: 200
algorithm: ddpgfd
demos:
  path: demos/inverted-pendulum-sparse2.h5
policy:
  hidden: [256, 256]
  activation: relu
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
  demos: demos/inverted-pendulum-sparse2.h5
  checkpoint: {every_s: 30}
  tables:
    prioritized:
      capacity: 500000
      alpha: 0.6
      beta0: 0.4
      demo_bonus: 1.0
      min_size_to_sample: 2000
      samples_per_insert: 512        # batch 256 × 2 updates per env step
      error_buffer: 20000
      max_chunk_steps: 32
      max_batch_size: 512
      max_sequence_length: 11
learner:
  batch_size: 256
  n_step: 10
  gamma: 0.99
  lambda_n: 1.0
  critic_l2: 1.0e-5
  lambda_grad: 1.0
  priority_epsilon: 1.0e-3
  actor_lr: 1.0e-4
  critic_lr: 1.0e-3
  critic: {hidden: [256, 256]}
  table: prioritized
  updates_per_env_step: 2
  min_demo_fraction: 0.1
  pretrain: {steps: 3000, actor: true}
  bc: {weight: 0.5, q_filter: true}
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 200000, wall_s: 3600}
