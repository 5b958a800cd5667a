# ra_service: the HTTP/JSON service (docs/service.md), one sub-folder per part:
#   http/      the HTTP edge: server, router, request pipeline, errors, metrics (httplib only
#              in http/http_*.cc)
#   api/       the JSON API's handlers (handlers_<resource>.cc); routes.cc is the table
#   wire/      what every part writes out: JSON text and error objects, log-safe values, a
#              job's JSON form, CSV cells, and the metrics seam the workers count through
#   jobs/      the job kinds: requests, work caps, each kind's adapter to its engine
#   worker/    the worker runtime: pool, supervisor, worker process, registration, tasks
#   webhooks/  the outbox's dispatcher, URL policy and signatures (OpenSSL only here)
#   ui/        the plot and dashboard handlers, plot replay, the embedded dashboard
#   store/     the store's roles and shared rules; store/sqlite/ and store/postgres/ the two
#              backends, one file per role each (sqlite and libpq only here)
#   ops/       operators' commands on a whole store: backup, restore and migrate (SQLite's backup API in
#              ops/sqlite_copy.cc; PostgreSQL through pg_dump and pg_restore)
add_subdirectory(ui/dashboard)
file(GLOB RA_SERVICE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/http/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/api/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/wire/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/jobs/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/worker/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/webhooks/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/ui/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/store/sqlite/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/store/postgres/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/ops/*.cc)
ra_add_library(ra_service
  SOURCES ${RA_SERVICE_SOURCES}
  DEPS ra_sim ra_reward ra_common PkgConfig::HTTPLIB SQLite::SQLite3 PkgConfig::PQ
       nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt Threads::Threads
       ra_experiments ra_plots ra_dashboard ra_learnability ra_mcts ra_dqn ra_baselines ra_solvers ra_gate ra_analysis OpenSSL::SSL OpenSSL::Crypto
  PCH <spdlog/spdlog.h>)
# These keep helpers named like train_job.cc's (ReadConfig, …) and migrate_sqlite.cc's.
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/jobs/tune_job.cc ${CMAKE_CURRENT_SOURCE_DIR}/ops/migrate_postgres.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/jobs/mpc_job.cc)
