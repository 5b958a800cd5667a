# plots_test: every SVG renderer's output parsed by libxml2 (strict XML 1.0), series
# counts, escaping of user strings; plus a real (tiny) MCTS ranking drawn end to end.
find_package(LibXml2 REQUIRED)
file(GLOB RA_TEST_PLOTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
ra_add_test(plots_test SOURCES ${RA_TEST_PLOTS} ${CMAKE_CURRENT_SOURCE_DIR}/svg_check.cc
  DEPS ra_plots ra_mcts ra_baselines ra_sim ra_reward LibXml2::LibXml2)
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/level_chart_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/renderers_test.cc)
