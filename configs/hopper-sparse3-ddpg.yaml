# DDPG baseline on sparse Hopper (POfD TYPE3: +1 each time the torso passes the next 1-unit
# mark): configs/hopper-sparse3-ddpgfd.yaml minus the demonstrations, BC and pretraining, and
# nothing else. It keeps every stabiliser DDPGfD has (twin critics, target smoothing, observation
# normalisation, n-step returns, prioritized replay, L2, learning rates, networks, replay ratio).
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
  normalise_observations: true   # joint velocities reach ~10
actor:
  envs: 8
  chunk_length: 32
  initial: random            # uniform actions until the first weights
  noise: {type: gaussian, scale: 0.1, spread: 2}
evaluator: {episodes: 5}
replay:
  obs_dim: 11
  act_dim: 3
  task: hopper-sparse3
  max_request_wait_ms: 1000
  checkpoint: {every_s: 30}
  tables:
    prioritized:
      capacity: 1000000
      alpha: 0.6
      beta0: 0.4
      beta_anneal_batches: 200000
      demo_bonus: 1.0                # ε_D
      min_size_to_sample: 5000
      samples_per_insert: 1024       # batch 256 × 4 updates per env step (paper: 20–40)
      error_buffer: 40000            # ≥ (max_chunk_steps − 1) · samples_per_insert
      max_chunk_steps: 32
      max_batch_size: 512
      max_sequence_length: 11
learner:
  batch_size: 256
  n_step: 10                 # n of the n-step return
  gamma: 0.99
  lambda_n: 1.0              # λ1
  critic_l2: 1.0e-5          # λ2
  lambda_grad: 1.0           # λ3 in p = δ² + λ3|∇aQ|² + ε
  priority_epsilon: 1.0e-3   # ε
  actor_lr: 3.0e-4
  critic_lr: 1.0e-3
  tau: 0.005
  critic: {hidden: [256, 256]}
  table: prioritized
  send_priorities: true      # the ddpg preset does not send them; DDPGfD does
  updates_per_env_step: 4    # checked against samples_per_insert / batch_size
  # No demonstrations: no demo share of the batch, no pretraining, no BC loss.
  min_demo_fraction: 0.0
  pretrain: {steps: 0, actor: false}
  bc: {weight: 0.0, q_filter: false}
  # Clipped double-Q and target smoothing, as DDPGfD has them.
  td3: {twin_critics: true, target_noise: 0.2, noise_clip: 0.5, policy_delay: 2}
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 200000, wall_s: 3600}
