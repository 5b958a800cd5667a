# ra_plots: SVG rendering of rankings, trajectories, search trees, learning curves and
# MPC references (issue 8). Depends only on the simulator (tracks) and common; the
# service and the CLI feed it JSON and plain structs.
file(GLOB RA_PLOTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
ra_add_library(ra_plots SOURCES ${RA_PLOTS_SOURCES}
  DEPS ra_sim ra_common nlohmann_json::nlohmann_json fmt::fmt)
# Each chart keeps its own 800 × 500 canvas constants and input checks.
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/ladder_svg.cc ${CMAKE_CURRENT_SOURCE_DIR}/level_chart.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_svg.cc ${CMAKE_CURRENT_SOURCE_DIR}/ranking_svg.cc ${CMAKE_CURRENT_SOURCE_DIR}/scatter_svg.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/trajectories_svg.cc ${CMAKE_CURRENT_SOURCE_DIR}/tree_svg.cc)
