file(GLOB RA_MCTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
ra_add_library(ra_mcts SOURCES ${RA_MCTS_SOURCES}
  DEPS ra_sim ra_reward ra_common nlohmann_json::nlohmann_json)
ra_native_sources(${CMAKE_CURRENT_SOURCE_DIR}/uct_planner.cc)
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/rank_json.cc)
