# PPO on dense HalfCheetah: the demonstrator for the sparse-HalfCheetah experiments. POfD's
# demonstrations (Kang et al. 2018) came from an expert trained on the dense reward;
# scripts/train_expert.sh trains this config over the cluster and snapshots it on every new best
# evaluation; an early, weaker snapshot recorded with action noise on halfcheetah-sparse3 gives the
# imperfect demonstration in demos/pofd/ (demos/pofd/README.md):
#   SPARSE_TASK=halfcheetah-sparse3 scripts/train_expert.sh halfcheetah 1000000
run: {name: halfcheetah-ppo, seed: 1}
dds: {domain: 0}
task: {name: halfcheetah}
algorithm: ppo
actor: {envs: 8, chunk_length: 64}
evaluator: {episodes: 5, every_env_steps: 20000}   # snapshots for train_expert.sh at this cadence
learner:
  batch_steps: 2048
  max_policy_lag: 1
  gamma: 0.99
  gae_lambda: 0.95
  lambda2: 0.0
  ppo: {clip: 0.2, epochs: 10, minibatch: 64, learning_rate: 3.0e-4}
budget: {env_steps: 1000000, wall_s: 7200}
