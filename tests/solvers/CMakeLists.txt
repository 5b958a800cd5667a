file(GLOB RA_TEST_SOLVERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
ra_add_test(solvers_test SOURCES ${RA_TEST_SOLVERS} DEPS ra_solvers ra_sim ra_reward)
