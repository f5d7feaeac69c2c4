# DDPGfD with POfD-shaped rewards on sparse InvertedPendulum (TYPE2: +1 once the pole has stayed up
# for 200 consecutive steps): the default job (configs/default.yaml) plus learner.shaping.lambda1,
# so every sampled sequence's rewards (demonstrations included) are rewritten as
# r' = r − λ1·log D_w(s, a) with the newest weights of apprentice-discriminator, which the launcher
# starts for this config (learner.shaping.lambda1 > 0). Until the first discriminator weights
# arrive (the discriminator trains on policy pairs of versions ≥ 1; with pretrain.actor the first
# weights go out after publish_every pretraining updates) the learner trains on unshaped rewards.
# Measured (2 loaded cores, --seconds 120): discriminator v1 after 176 unshaped updates, eval
# return 1000 at 50 s / 34k env steps. Demonstrations: demos/inverted-pendulum-sparse2.h5.
# Evaluation reports the dense return (steps balanced, up to 1000).
run:
  name: inverted-pendulum-sparse-ddpgfd-pofd
  seed: 1
dds: {domain: 0}
task:
  name: inverted-pendulum-sparse2
algorithm: ddpgfd
demos:
  path: demos/inverted-pendulum-sparse2.h5
policy:
  hidden: [64, 64]
actor:
  envs: 4
  chunk_length: 16
  initial: random
  noise: {type: gaussian, scale: 0.2, spread: 4}
evaluator: {episodes: 3}
replay:
  checkpoint: {every_s: 30}
  tables:
    prioritized:
      capacity: 300000
      alpha: 0.6
      beta0: 0.4
      demo_bonus: 1.0
      min_size_to_sample: 1000
      samples_per_insert: 128        # batch 128 × 1 update per env step
      error_buffer: 8000
      max_chunk_steps: 16
      max_batch_size: 256
      max_sequence_length: 11
learner:
  batch_size: 128
  n_step: 10
  gamma: 0.99
  lambda_n: 1.0
  critic_l2: 1.0e-5
  actor_lr: 1.0e-4
  critic_lr: 1.0e-3
  critic: {hidden: [64, 64]}
  table: prioritized
  updates_per_env_step: 1
  min_demo_fraction: 0.1
  pretrain: {steps: 2000, actor: true}
  bc: {weight: 0.5, q_filter: true}
  publish_every: 100
  checkpoint: {every_s: 30}
  shaping:
    lambda1: 0.1                     # POfD's value; r' = r + λ1·(−log D_w), −log D_w = softplus(l)
  discriminator_stale_s: 30          # no new weights for this long: discriminator_stale = 1
discriminator:
  hidden: [100, 100]
  window_steps: 10000                # newest policy pairs (off-policy: whatever the actors just did)
  round_steps: 1000
  updates_per_round: 10
  min_policy_steps: 1000
  checkpoint: {every_s: 30}
budget: {env_steps: 400000, wall_s: 600}
