# ra_experiments: the studies' engines beside their results. ranking_agreement/ holds the
# ranking-agreement studies (compute, then JSON, Markdown and SVG renderers) and kendall.h;
# `rewardaudit experiment` (cli/cmd_experiment.cc) parses arguments, loads the spec files
# and writes what these return.
file(GLOB RA_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ranking_agreement/*.cc)
ra_add_library(ra_experiments SOURCES ${RA_EXPERIMENTS_SOURCES}
  DEPS ra_plots ra_baselines ra_mcts ra_dqn ra_sim ra_reward ra_common nlohmann_json::nlohmann_json fmt::fmt)
