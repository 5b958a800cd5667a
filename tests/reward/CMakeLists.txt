file(GLOB RA_TEST_REWARD CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
ra_add_test(reward_test SOURCES ${RA_TEST_REWARD} DEPS ra_reward)
# GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string`
# (GCC bug 105329); the tests build strings that way all over, so silence only that.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(reward_test PRIVATE -Wno-restrict)
endif()
