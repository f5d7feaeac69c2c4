# The default job of scripts/launch_cluster.sh: DDPGfD on the 7-DoF arm peg insertion (a task of
# Večerík et al. 2017), reward 1 on insertion only, from five imperfect scripted demonstrations
# (demos/peg-insertion.h5: four insertions and one failed episode), with the settings of the
# insertion study (configs/insertion-ddpgfd.yaml, results/ddpgfd/). The policy starts from
# pretraining on the demonstrations and learns to insert reliably from its own experience within
# minutes on a 2-core machine (2 updates per env step). Evaluation reports the dense return (minus
# the distance to the hole, per step) and the success rate over the last 10 evaluation episodes.
run:
  name: default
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
  updates_per_env_step: 2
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
# Ten minutes, or sooner once 9 of the last 10 evaluation episodes insert, three readings in a row.
budget:
  env_steps: 400000
  wall_s: 600
  target: {metric: eval_success, value: 0.9, rounds: 3}
