// Where a training run's randomness comes from (docs/dqn.md, "Seeds").
//
// Evaluation tracks are the audit's seeds s₀ … s₀+N−1 (as for MCTS), small integers in
// practice and required to be below 2⁶³. Training track k of a run with seed S is
//     TrainingTrackSeed(S, k) = MixSeed(MixSeed(S, kTrackStream), k) | 2⁶³,
// so every training seed has the top bit set: disjoint from every evaluation seed, and
// each run sees its own pseudo-random sequence of tracks. The other random choices use
// separate streams of the same run seed, so e.g. changing the batch size does not
// change the training tracks.
#pragma once

#include <cstdint>

#include "common/rng.h"

namespace ra::dqn {

inline constexpr std::uint64_t kTrainingSeedBit = std::uint64_t{1} << 63;

enum Stream : std::uint64_t {
  kInitStream = 1,     // network initialisation
  kExploreStream = 2,  // ε-greedy coin flips and random actions
  kReplayStream = 3,   // replay batch draws
  kTrackStream = 4,    // training track seeds
};

inline std::uint64_t StreamSeed(std::uint64_t run_seed, Stream stream) {
  return MixSeed(run_seed, stream);
}

inline std::uint64_t TrainingTrackSeed(std::uint64_t run_seed, std::uint64_t episode) {
  return MixSeed(StreamSeed(run_seed, kTrackStream), episode) | kTrainingSeedBit;
}

inline bool IsEvaluationSeedRange(std::uint64_t seed0, std::uint64_t tracks) {
  return seed0 < kTrainingSeedBit && tracks <= kTrainingSeedBit - seed0;
}

}  // namespace ra::dqn
