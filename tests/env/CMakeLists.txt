cfgail_test(env_test LABEL env
  SOURCES goal_env_test.cc mujoco_util_test.cc fetch_env_test.cc fetch_fidelity_test.cc
  DEPS cfgail_env)
