# ra_service: the HTTP/JSON service (SPEC §7). httplib appears only in http_*.cc, sqlite
# and libpq only in store/; the engines run the job kinds (rank, train, mpc, tune).
add_subdirectory(dashboard)
file(GLOB RA_SERVICE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cc)
ra_add_library(ra_service
  SOURCES ${RA_SERVICE_SOURCES}
  DEPS ra_sim ra_reward ra_common PkgConfig::HTTPLIB SQLite::SQLite3 PkgConfig::PQ
       nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt Threads::Threads
       ra_plots ra_dashboard ra_mcts ra_dqn ra_baselines ra_solvers ra_gate OpenSSL::Crypto)
