# BC baseline on sparse HalfCheetah (TYPE3, +1 per 15 units of torso x), for POfD's comparison
# (Kang et al. 2018): maximum likelihood of the demonstrated actions (no rollouts), POfD's
# demonstration.
run: {name: halfcheetah-sparse3-bc, seed: 1}
dds: {domain: 0}
task: {name: halfcheetah-sparse3}
algorithm: bc
demos: {path: demos/pofd/halfcheetah-sparse3.h5, episodes: 1}
evaluator: {episodes: 5}   # BC needs no training actors; an evaluator shows its return
learner:
  bc: {updates_per_iteration: 200, minibatch: 64, learning_rate: 1.0e-3}
  max_iterations: 500
budget: {env_steps: 1000000, wall_s: 7200}
