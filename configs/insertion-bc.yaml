# Supervised imitator of the insertion study (the DDPGfD paper's reference line): maximum
# likelihood of the demonstrated actions (a Gaussian policy; its mean, evaluated deterministically,
# is the ℓ2 fit), with the policy network and observation normalisation of
# configs/insertion-ddpgfd.yaml and the same demonstrations. It never acts in the environment:
# its budget is learner.max_iterations, and an evaluator scores each published policy.
run: {name: insertion-bc, seed: 1}
dds: {domain: 0}
task: {name: peg-insertion}
algorithm: bc
demos: {path: demos/peg-insertion.h5}
policy:
  hidden: [128, 128]
  activation: relu
  normalise_observations: true
evaluator: {episodes: 10, every_env_steps: 0}   # no env steps: every new policy is scored
learner:
  bc: {updates_per_iteration: 100, minibatch: 64, learning_rate: 1.0e-3}
  max_iterations: 300
budget: {env_steps: 0, wall_s: 0}
