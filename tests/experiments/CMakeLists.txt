# Statistics of the experiments in experiments/ (header-only).
ra_add_test(experiments_test SOURCES kendall_test.cc DEPS ra_experiments)
