# The experiments' engine in experiments/: Kendall's τ, the ladder study's plots, the
# ladder study as tasks and its config; the distance-regret validation; the
# predictive-validity study on a tiny config and its scatter plots.
ra_add_test(experiments_test SOURCES kendall_test.cc ladder_plots_test.cc ladder_study_tasks_test.cc
  distance_regret_test.cc predictive_validity_test.cc predictive_plots_test.cc
  DEPS ra_experiments)
