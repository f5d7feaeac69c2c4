apprentice_test(policy_test SOURCES policy_test.cc DEPS apprentice_policy LABELS unit)
