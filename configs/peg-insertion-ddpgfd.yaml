# DDPGfD on the 7-DoF arm peg insertion (a task of Večerík et al. 2017): reward 1 on insertion only.
# Demonstrations: demos/peg-insertion.h5 (scripted IK demonstrator, demos/README.md).
run:
  name: peg-insertion-ddpgfd
  seed: 1
dds: {domain: 0}
task:
  name: peg-insertion
algorithm: ddpgfd
demos:
  path: demos/peg-insertion.h5
policy:
  hidden: [256, 256]
  activation: relu
  normalise_observations: true   # joint velocities and positions differ by orders of magnitude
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
  demos: demos/peg-insertion.h5
  checkpoint: {every_s: 30}
  tables:
    prioritized:
      capacity: 500000
      alpha: 0.3
      beta0: 0.4
      beta_anneal_batches: 100000
      demo_bonus: 1.0
      min_size_to_sample: 2500
      samples_per_insert: 1024       # batch 256 × 4 updates per env step
      error_buffer: 30000
      max_chunk_steps: 25
      max_batch_size: 512
      max_sequence_length: 11
learner:
  batch_size: 256
  n_step: 10
  gamma: 0.98
  lambda_n: 1.0
  critic_l2: 1.0e-5
  lambda_grad: 1.0
  priority_epsilon: 1.0e-3
  actor_lr: 3.0e-4
  critic_lr: 1.0e-3
  tau: 0.005
  critic: {hidden: [256, 256]}
  table: prioritized
  updates_per_env_step: 4
  min_demo_fraction: 0.1
  pretrain: {steps: 5000, actor: true}
  bc: {weight: 1.0, q_filter: true}
  # Clipped double-Q and target smoothing: with plain critics Q rose to ~23 without a single
  # insertion (overestimation from the demo pretraining, as on Hopper).
  td3: {twin_critics: true, target_noise: 0.2, noise_clip: 0.5, policy_delay: 2}
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 150000, wall_s: 3600}
