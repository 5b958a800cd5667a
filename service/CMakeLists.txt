# ra_service: the HTTP/JSON service (SPEC §7). httplib appears only in http_*.cc, sqlite
# only in store/. Engine libraries are linked when their targets exist; each job kind's
# runner is compiled in only then (RA_HAVE_<ENGINE> definitions), so the service builds
# while an engine is still being written.
add_subdirectory(dashboard)
file(GLOB RA_SERVICE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cc)
ra_add_library(ra_service
  SOURCES ${RA_SERVICE_SOURCES}
  DEPS ra_sim ra_reward ra_common PkgConfig::HTTPLIB SQLite::SQLite3
       nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt Threads::Threads
       ra_plots ra_dashboard)
set(RA_SERVICE_ENGINES "mcts;dqn;baselines;solvers" CACHE STRING
  "Engines the service links when their targets exist (narrow it to build the service while an engine is broken)")
foreach(engine IN LISTS RA_SERVICE_ENGINES)
  if(TARGET ra_${engine})
    string(TOUPPER ${engine} upper)
    target_link_libraries(ra_service PUBLIC ra_${engine})
    target_compile_definitions(ra_service PRIVATE RA_HAVE_${upper}=1)
  endif()
endforeach()
# Parameter tuning (baselines/tune.h) is part of ra_baselines once it exists.
if(TARGET ra_baselines AND "baselines" IN_LIST RA_SERVICE_ENGINES AND EXISTS ${PROJECT_SOURCE_DIR}/baselines/tune.h)
  target_compile_definitions(ra_service PRIVATE RA_HAVE_TUNE=1)
endif()
