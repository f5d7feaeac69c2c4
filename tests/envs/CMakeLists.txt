apprentice_test(envs_tasks_test SOURCES tasks_test.cc DEPS apprentice_envs LABELS unit)
