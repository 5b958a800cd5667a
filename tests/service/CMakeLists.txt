file(GLOB RA_TEST_SERVICE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
find_package(yaml-cpp REQUIRED)
ra_add_test(service_test PROCS SOURCES ${RA_TEST_SERVICE}
  DEPS ra_service PkgConfig::HTTPLIB SQLite::SQLite3 yaml-cpp OpenSSL::Crypto)
# The restart tests drive the real binary.
add_dependencies(service_test rewardaudit)
target_compile_definitions(service_test PRIVATE RA_REWARDAUDIT_BIN="$<TARGET_FILE:rewardaudit>")
# These keep their own kJson, Submit, WaitFinal, RankJob, Clock or Read helpers.
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/compare_job_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/compare_route_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/engine_jobs_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/gate_job_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/webhook_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/robustness_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/fault_hold_test.cc)
