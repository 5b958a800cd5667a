# The store contract: one parameterised suite run against SQLite and against a real,
# throw-away PostgreSQL 15 cluster. The cluster is a CTest fixture: pg_cluster_start
# before the first test that needs it, pg_cluster_stop after the last (also when tests
# fail). Without PostgreSQL binaries the start records why and the PostgreSQL cases skip.
set(RA_PG_STATE ${PROJECT_BINARY_DIR}/pg-test)
add_test(NAME pg_cluster_start COMMAND bash ${PROJECT_SOURCE_DIR}/tests/pg/pg_cluster.sh start ${RA_PG_STATE})
add_test(NAME pg_cluster_stop COMMAND bash ${PROJECT_SOURCE_DIR}/tests/pg/pg_cluster.sh stop ${RA_PG_STATE})
# Tagged (tests/CMakeLists.txt): a cluster left running is found by leftover_processes.
set_tests_properties(pg_cluster_start PROPERTIES FIXTURES_SETUP pg TIMEOUT 120 ENVIRONMENT ${RA_TEST_TAG})
set_tests_properties(pg_cluster_stop PROPERTIES FIXTURES_CLEANUP pg TIMEOUT 60)

add_library(ra_pg_test_db STATIC pg_test_db.cc)
target_include_directories(ra_pg_test_db PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(ra_pg_test_db PRIVATE ${RA_WARNINGS})
target_compile_definitions(ra_pg_test_db PRIVATE
  RA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RA_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(ra_pg_test_db PUBLIC ra_service)

add_executable(store_contract_test store_contract_test.cc store_postgres_test.cc store_schema_test.cc store_migrate_test.cc store_upgrade_test.cc
  job_rules_test.cc store_retention_test.cc)
target_compile_options(store_contract_test PRIVATE ${RA_WARNINGS})
target_link_libraries(store_contract_test PRIVATE ra_pg_test_db ra_service SQLite::SQLite3 GTest::gtest_main)
ra_precompile(store_contract_test <gtest/gtest.h>)
target_compile_definitions(store_contract_test PRIVATE
  RA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RA_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(store_contract_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED pg ENVIRONMENT RA_TEST_PG_STATE=${RA_PG_STATE})

# The upgrade fixtures' maker (tests/fixtures/store/README.md): a store at an older schema
# version holding a current store's rows.
add_executable(make_store_fixture ${PROJECT_SOURCE_DIR}/tests/fixtures/store/make_store_fixture.cc)
target_include_directories(make_store_fixture PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(make_store_fixture PRIVATE ${RA_WARNINGS})
target_link_libraries(make_store_fixture PRIVATE ra_service)
