# DDPGfD (Večerík et al. 2017) on the 7-DoF arm insertion suite, reward 1 on insertion only: the
# method of the insertion study (results/ddpgfd/protocol.tsv sets task.name and the
# demonstrations per row). The baselines differ from this file only in what their name says:
#   insertion-ddpg.yaml  the same file minus demonstrations, BC and pretraining (same stabilisers:
#                        twin critics, target smoothing, observation normalisation, n-step, PER,
#                        L2, learning rates, networks, batch and replay ratio); with a -shaped task
#                        it is the shaped-reward baseline
#   insertion-td3.yaml   TD3 (Fujimoto et al. 2018): 1-step targets, uniform replay, no L2
#   insertion-bc.yaml    a supervised imitator of the same demonstrations (no env interaction)
run:
  name: insertion-ddpgfd
  seed: 1
dds: {domain: 0}
task:
  name: peg-insertion
algorithm: ddpgfd
demos:
  path: demos/peg-insertion.h5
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
  # What the demonstrations add: a share of every batch, pretraining, and the BC loss.
  min_demo_fraction: 0.1
  pretrain: {steps: 2000, actor: true}
  # BC on every demonstration sample, no Q-filter: on peg insertion the filter kept 0.3-4 % of
  # them (the critic rates the actor's own action higher almost everywhere) and DDPGfD ended at
  # success 0.1-0.2 after 60k env steps; unfiltered BC at weight 10 ended at 0.98 (results/ddpgfd/tuning).
  bc: {weight: 10.0, q_filter: false}
  # Clipped double-Q and target smoothing: with plain critics Q rises without a single insertion
  # (overestimation from the demonstration pretraining).
  td3: {twin_critics: true, target_noise: 0.2, noise_clip: 0.5, policy_delay: 2}
  publish_every: 100
  checkpoint: {every_s: 30}
budget: {env_steps: 60000, wall_s: 0}
