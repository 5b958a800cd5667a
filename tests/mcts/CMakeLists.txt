file(GLOB RA_TEST_MCTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
ra_add_test(mcts_test SOURCES ${RA_TEST_MCTS} DEPS ra_mcts ra_sim ra_reward)
target_include_directories(mcts_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/ladder_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/planner_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/rank_test.cc)
# It replaces the global operator new and delete: GCC, seeing them beside other files'
# allocations in one batch, takes the replacement's free for a mismatched deallocation.
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/allocation_test.cc)
