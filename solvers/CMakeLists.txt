# ra_solvers: the only library that includes Ipopt and NLopt headers.
file(GLOB RA_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
ra_add_library(ra_solvers SOURCES ${RA_SOLVERS_SOURCES} DEPS ra_sim ra_reward ra_common)
target_link_libraries(ra_solvers PRIVATE PkgConfig::IPOPT NLopt::nlopt)
