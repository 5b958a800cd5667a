file(GLOB RA_TEST_DQN CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
ra_add_test(dqn_test SOURCES ${RA_TEST_DQN} DEPS ra_dqn ra_sim)
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/trainer_test.cc)
