# The README's curl session, run verbatim against the built binary (needs curl).
add_test(NAME e2e_curl_session
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_curl_session.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>)
set_tests_properties(e2e_curl_session PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED procs ENVIRONMENT ${RA_TEST_TAG})

# The README's CI recipe (curl-only gate script, CLI gate script, webhook receiver), verbatim.
add_test(NAME e2e_ci_recipe
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_ci_recipe.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>)
set_tests_properties(e2e_ci_recipe PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED procs
  ENVIRONMENT ${RA_TEST_TAG})

# Scale-out on PostgreSQL: its own throw-away cluster, a serving-only server, two workers,
# one SIGKILLed mid-job, a database restart; the ranking equals the SQLite run's.
add_test(NAME e2e_scale_out_pg
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scale_out_pg.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>)
set_tests_properties(e2e_scale_out_pg PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED procs
  ENVIRONMENT ${RA_TEST_TAG})

# `worker --concurrency 2` and SIGTERM drain / second-SIGTERM requeue on the shared cluster.
add_test(NAME e2e_worker_drain_pg
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/worker_drain_pg.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>
          ${PROJECT_BINARY_DIR}/pg-test)
set_tests_properties(e2e_worker_drain_pg PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED "pg;procs" ENVIRONMENT ${RA_TEST_TAG})

# A `study` job as tasks over two workers on the shared cluster, the helper SIGKILLed while
# agents train; the result equals the SQLite run's whole in one process.
add_test(NAME e2e_study_tasks_pg
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_tasks_pg.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>
          ${PROJECT_BINARY_DIR}/pg-test)
set_tests_properties(e2e_study_tasks_pg PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED "pg;procs" ENVIRONMENT ${RA_TEST_TAG})

# `rewardaudit backup` while a job runs, `restore` into a new store, both served alike
# (docs/operations.md): on the SQLite default, and on the shared PostgreSQL cluster.
add_test(NAME e2e_backup_restore_sqlite
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/backup_restore.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit> sqlite)
set_tests_properties(e2e_backup_restore_sqlite PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED procs ENVIRONMENT ${RA_TEST_TAG})
add_test(NAME e2e_backup_restore_pg
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/backup_restore.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit> postgresql
          ${PROJECT_BINARY_DIR}/pg-test)
set_tests_properties(e2e_backup_restore_pg PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED "pg;procs"
  ENVIRONMENT ${RA_TEST_TAG})

# `rewardaudit migrate` SQLite → PostgreSQL → SQLite with rank, train, gate and study jobs
# served identically after each move, and a stopped migration resumed (docs/operations.md).
add_test(NAME e2e_migrate_pg
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/migrate_pg.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>
          ${PROJECT_BINARY_DIR}/pg-test)
set_tests_properties(e2e_migrate_pg PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED "pg;procs"
  ENVIRONMENT ${RA_TEST_TAG})

# Upgrades: every committed fixture store of an older schema (tests/fixtures/store/) opens,
# migrates and serves its jobs as the current version's fixture does (docs/operations.md).
add_test(NAME e2e_store_upgrade
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/store_upgrade.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>)
set_tests_properties(e2e_store_upgrade PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED procs ENVIRONMENT ${RA_TEST_TAG})

# Workers on Slurm (deploy/slurm/, docs/operations.md "Slurm workers"): a one-node Slurm
# cluster started inside the test, the worker array drained by the time limit's early
# SIGTERM and by scancel, a rank job over the array's workers equal to one process's.
# The Slurm daemons' logs and spool live in slurm-test/ (tests/procs/leftover_processes.sh).
add_test(NAME e2e_slurm_pg
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_pg.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>
          ${PROJECT_BINARY_DIR}/pg-test ${PROJECT_BINARY_DIR}/slurm-test)
set_tests_properties(e2e_slurm_pg PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED "pg;procs"
  ENVIRONMENT ${RA_TEST_TAG})
