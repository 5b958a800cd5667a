# Includes the comparisons of engines with the reference policies (pure pursuit and hold
# on the simulator, a trained DQN against the random policy): baselines sits above both.
file(GLOB RA_TEST_BASELINES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
ra_add_test(baselines_test SOURCES ${RA_TEST_BASELINES} DEPS ra_baselines ra_dqn ra_mcts ra_solvers ra_sim ra_reward)
