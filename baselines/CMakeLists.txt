file(GLOB RA_BASELINES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# Tuning and the rank reference drive mcts::Rank (mcts does not depend on baselines).
ra_add_library(ra_baselines SOURCES ${RA_BASELINES_SOURCES} DEPS ra_solvers ra_mcts ra_sim ra_reward ra_common)
# OMPL (baselines/ompl_feasibility.cc only): link libompl.so alone — OMPL_LIBRARIES also
# names Boost -dev libraries that are not installed; never ompl.pc (forces -std=c++14).
list(GET OMPL_LIBRARIES 0 RA_OMPL_LIBRARY)
target_include_directories(ra_baselines SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ra_baselines PRIVATE ${RA_OMPL_LIBRARY})
