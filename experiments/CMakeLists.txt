# ra_experiments: the studies' shared code beside their results (header-only today:
# ranking_agreement/kendall.h, Kendall's τ-b).
add_library(ra_experiments INTERFACE)
ra_include_root(ra_experiments)
target_include_directories(ra_experiments INTERFACE ${RA_INCLUDE_ROOT})
target_link_libraries(ra_experiments INTERFACE ra_common)
