# DDPG baseline of the insertion study: configs/insertion-ddpgfd.yaml minus demonstrations, BC and
# pretraining, and nothing else. It keeps every stabiliser DDPGfD has (twin critics, target
# smoothing, observation normalisation, n-step returns, prioritized replay, L2, learning rates,
# networks, batch and replay ratio), so the comparison measures the demonstrations alone. With a
# -shaped task (task.name=peg-insertion-shaped, ...) it is the shaped-reward baseline.
run:
  name: insertion-ddpg
  seed: 1
dds: {domain: 0}
task:
  name: peg-insertion
algorithm: ddpg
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
    prioritized:
      capacity: 500000
      alpha: 0.3
      beta0: 0.4
      beta_anneal_batches: 100000
      demo_bonus: 1.0
      min_size_to_sample: 2500
      samples_per_insert: 512        # batch 256 × 2 updates per env step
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
  critic: {hidden: [128, 128]}
  table: prioritized
  send_priorities: true
  updates_per_env_step: 2
  # No demonstrations: no demo share of the batch, no pretraining, no BC loss.
  min_demo_fraction: 0.0
  pretrain: {steps: 0, actor: false}
  bc: {weight: 0.0, q_filter: false}
  # Clipped double-Q and target smoothing, as DDPGfD has them.
  td3: {twin_critics: true, target_noise: 0.2, noise_clip: 0.5, policy_delay: 2}
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 60000, wall_s: 0}
