# DQN (docs/dqn.md): the network on Eigen float32 (see ARCHITECTURE.md, "The DQN network is
# written on Eigen, not libtorch"), replay, learner, training loop, checkpoints, policy.
file(GLOB RA_DQN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
ra_add_library(ra_dqn SOURCES ${RA_DQN_SOURCES}
  DEPS ra_sim ra_reward ra_common Eigen3::Eigen nlohmann_json::nlohmann_json)
# Every file, not only the network's: Eigen objects cross all of them, and mixing ISAs
# would let the linker keep an SSE2 copy of a hot Eigen kernel. AVX2+FMA is 4-5x faster
# than the SSE2 baseline on these sizes.
ra_native_sources(${RA_DQN_SOURCES})
if(RA_NATIVE)
  # GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics headers
  # (_mm512_undefined_ps) when Eigen inlines them: a known false positive.
  set_property(SOURCE ${RA_DQN_SOURCES} APPEND PROPERTY COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
# EIGEN_MAX_ALIGN_BYTES=16 is set for the whole build (top CMakeLists.txt).
