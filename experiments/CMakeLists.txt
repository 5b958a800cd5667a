# ra_experiments: the studies' engines beside their results. ranking_agreement/ holds the
# ranking-agreement studies (compute, then JSON, Markdown and SVG renderers) and kendall.h;
# `rewardaudit experiment` (cli/cmd_experiment.cc) parses arguments, loads the spec files
# and writes what these return.
# distance_regret/ validates the analysis module's distance against the planner's regret
# (docs/analysis.md), so the library also sees ra_analysis (below it in
# docs/architecture.md). predictive_validity/ measures how well the planner, the
# learnability axis and a training probe predict trained agents (docs/learnability.md),
# so it sees ra_learnability.
file(GLOB RA_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ranking_agreement/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/distance_regret/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/predictive_validity/*.cc)
ra_add_library(ra_experiments SOURCES ${RA_EXPERIMENTS_SOURCES}
  DEPS ra_plots ra_analysis ra_baselines ra_learnability ra_mcts ra_dqn ra_sim ra_reward ra_common nlohmann_json::nlohmann_json fmt::fmt)
# Both report renderers keep a helper Tau(double) in an anonymous namespace.
ra_unity_alone(${CMAKE_CURRENT_SOURCE_DIR}/ranking_agreement/speed_study_report.cc)
