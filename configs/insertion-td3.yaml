# TD3 (Fujimoto et al. 2018) baseline of the insertion study, sparse reward: the standard recipe
# (1-step targets, uniform replay, clipped double-Q, target smoothing, delayed actor updates) with
# the networks, normalisation, learning rates, batch, replay ratio and exploration of
# configs/insertion-ddpgfd.yaml; no demonstrations.
run:
  name: insertion-td3
  seed: 1
dds: {domain: 0}
task:
  name: peg-insertion
algorithm: td3
policy:
  hidden: [128, 128]
  activation: relu
  normalise_observations: true   # joint velocities and positions differ by orders of magnitude
actor:
  envs: 8
  chunk_length: 25
  initial: random
  noise: {type: gaussian, scale: 0.1, spread: 2}
evaluator: {episodes: 10, every_env_steps: 2000}
replay:
  checkpoint: {every_s: 30}
  tables:
    prioritized: {enabled: false}
    uniform:
      enabled: true
      capacity: 500000
      min_size_to_sample: 2500
      samples_per_insert: 512        # batch 256 × 2 updates per env step
      error_buffer: 30000
      max_chunk_steps: 25
      max_batch_size: 512
      max_sequence_length: 2
learner:
  batch_size: 256
  n_step: 1
  gamma: 0.98
  lambda_n: 0.0
  critic_l2: 0.0
  actor_lr: 3.0e-4
  critic_lr: 1.0e-3
  tau: 0.005
  critic: {hidden: [128, 128]}
  table: uniform
  send_priorities: false
  updates_per_env_step: 2
  # No demonstrations: no demo share of the batch, no pretraining, no BC loss.
  min_demo_fraction: 0.0
  pretrain: {steps: 0, actor: false}
  bc: {weight: 0.0, q_filter: false}
  td3: {twin_critics: true, target_noise: 0.2, noise_clip: 0.5, policy_delay: 2}
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 60000, wall_s: 0}
