file(GLOB RA_TEST_SIM CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
ra_add_test(sim_test SOURCES ${RA_TEST_SIM} DEPS ra_sim ra_baselines)
