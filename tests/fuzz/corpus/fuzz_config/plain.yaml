algorithm: ddpgfd
env: {name: hopper, sparse: false}
replay:
  capacity: 100000
  alpha: 0.6
  tables: [prioritized, uniform]
learner: {hidden: [256, 256], lr: 1e-3}
