# apprentice_nets: MLPs, policy/critic/discriminator heads, losses, optimisers, normaliser and
# weight serialisation shared by actors, learner and discriminator (float32, Eigen on OpenBLAS).
apprentice_library(apprentice_nets
  SOURCES
    layout.cc parameters.cc activations.cc mlp.cc
    deterministic_policy.cc gaussian_policy.cc critic.cc discriminator.cc
    losses.cc optimiser.cc serialisation.cc state_payload.cc normaliser.cc conjugate_gradient.cc
  DEPS apprentice_common apprentice_eigen fmt::fmt)
