# ra_dashboard: the dashboard page (issue 8) embedded into the binary. The files beside
# this one are turned into byte arrays at build time by embed.cmake (re-run whenever a
# file changes); no build step for the page itself, no network at run time.
set(RA_DASHBOARD_FILES index.html app.js style.css)
set(RA_DASHBOARD_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc)
list(TRANSFORM RA_DASHBOARD_FILES PREPEND ${CMAKE_CURRENT_LIST_DIR}/ OUTPUT_VARIABLE RA_DASHBOARD_PATHS)
add_custom_command(
  OUTPUT ${RA_DASHBOARD_GENERATED}
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_CURRENT_LIST_DIR} "-DFILES=${RA_DASHBOARD_FILES}"
          -DOUT=${RA_DASHBOARD_GENERATED} -P ${CMAKE_CURRENT_LIST_DIR}/embed.cmake
  DEPENDS ${RA_DASHBOARD_PATHS} ${CMAKE_CURRENT_LIST_DIR}/embed.cmake
  COMMENT "Embedding the dashboard files"
  VERBATIM)
ra_add_library(ra_dashboard
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/dashboard.cc ${RA_DASHBOARD_GENERATED}
  DEPS)
