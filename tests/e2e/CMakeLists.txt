# The README's curl session, run verbatim against the built binary (needs curl).
add_test(NAME e2e_curl_session
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_curl_session.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rewardaudit>)
set_tests_properties(e2e_curl_session PROPERTIES TIMEOUT 900)
