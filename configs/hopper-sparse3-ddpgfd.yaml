# DDPGfD on sparse Hopper (POfD TYPE3: +1 each time the torso passes the next 1-unit mark).
# Demonstrations: demos/hopper-sparse3.h5 (noisy episodes of the dense-Hopper PPO expert). Run:
#   scripts/launch_cluster.sh --config configs/hopper-sparse3-ddpgfd.yaml   (or start each process)
run:
  name: hopper-sparse3-ddpgfd
  seed: 1
dds: {domain: 0}
task:
  name: hopper-sparse3
  sparse_k: 1.0
algorithm: ddpgfd
demos:
  path: demos/hopper-sparse3.h5
policy:
  hidden: [256, 256]
  activation: relu
  normalise_observations: true   # joint velocities reach ~10: BC from the demos needs it
actor:
  envs: 8
  chunk_length: 32
  initial: random            # uniform actions until the first weights (after pretraining)
  noise: {type: gaussian, scale: 0.1, spread: 2}
evaluator: {episodes: 5}
replay:
  obs_dim: 11
  act_dim: 3
  task: hopper-sparse3
  demos: demos/hopper-sparse3.h5     # the server loads them into the never-evicted region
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
  updates_per_env_step: 4    # checked against samples_per_insert / batch_size
  min_demo_fraction: 0.1
  pretrain: {steps: 5000, actor: true}
  bc: {weight: 2.0, q_filter: true}
  # Clipped double-Q and target smoothing: with plain DDPG critics the demo-only pretraining
  # overestimated Q (critic loss 0.14 → 200 within 14k updates); with them it stays ~0.05.
  td3: {twin_critics: true, target_noise: 0.2, noise_clip: 0.5, policy_delay: 2}
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 200000, wall_s: 3600}
