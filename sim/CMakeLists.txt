file(GLOB RA_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
ra_add_library(ra_sim SOURCES ${RA_SIM_SOURCES} DEPS ra_reward ra_common nlohmann_json::nlohmann_json fmt::fmt)
ra_native_sources(${CMAKE_CURRENT_SOURCE_DIR}/lane_env.cc ${CMAKE_CURRENT_SOURCE_DIR}/track.cc)
