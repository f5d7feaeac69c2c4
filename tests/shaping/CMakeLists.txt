# Reward shaping: the rewriting formula (huge logits included), λ1 schedules and settings, the
# discriminator model's input preparation and weight loading, and the DDS weights follower.
apprentice_test(shaping_test SOURCES shaping_test.cc follower_test.cc DEPS apprentice_shaping LABELS unit TIMEOUT 60)
