// The trained-network artifact: a versioned binary file the CLI writes, the service
// stores and serves, and both load again to act. Format version 1, all integers and
// floats little-endian (docs/dqn.md, "Checkpoint format"):
//
//   offset  size        field
//   0       8           magic "RADQN\r\n\x1a" (the \r\n\x1a catch text-mode mangling)
//   8       4           u32 version = 1
//   12      4           u32 meta_len ≤ 1 MiB
//   16      meta_len    meta: UTF-8 JSON {"format":"rewardaudit-dqn", "config":{DqnConfig},
//                       "reward":{"name","source"}, "training":{...}}
//   …       4           u32 n = number of layer sizes (2 ≤ n ≤ kMaxHiddenLayers + 2)
//   …       4·n         u32 layer sizes {10, hidden…, 3}; must equal config.LayerSizes()
//   …       8           u64 parameter count; must equal the sizes' Σ (n_{l+1}·n_l + n_{l+1})
//   …       4·count     f32 parameters, layer by layer: W_l column-major, then b_l
//   …       4           u32 CRC-32 (IEEE 802.3) of every preceding byte
//
// Loading checks each field in order and says which one is wrong; a loaded network gives
// bit-identical Q-values to the saved one (the floats are copied bit for bit).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "dqn/dqn_config.h"
#include "dqn/mlp.h"

namespace ra::dqn {

inline constexpr std::string_view kCheckpointMagic{"RADQN\r\n\x1a", 8};
inline constexpr std::uint32_t kCheckpointVersion = 1;
inline constexpr std::uint32_t kMaxMetaBytes = 1u << 20;

struct Checkpoint {
  DqnConfig config;            // the training config (network shape included)
  Mlp network;                 // the online network
  std::string reward_name;     // e.g. the spec's file stem; may be empty
  std::string reward_source;   // the reward spec text, so the model can be re-scored
  nlohmann::json training = nlohmann::json::object();  // informational training summary
};

// The file's bytes. The network must have config.LayerSizes() (a bug otherwise).
std::string SerializeCheckpoint(const Checkpoint& checkpoint);
// Errors: kParse with codes bad_magic, bad_version, truncated, bad_meta, bad_shape,
// bad_checksum, trailing_bytes, bad_weights (non-finite).
Result<Checkpoint> ParseCheckpoint(std::string_view bytes);

// Writes to `path`.tmp and renames, so a crash never leaves a half-written model.
Status SaveCheckpoint(const std::string& path, const Checkpoint& checkpoint);
Result<Checkpoint> LoadCheckpoint(const std::string& path);

// CRC-32 (IEEE, reflected, polynomial 0xEDB88320) as in zlib.
std::uint32_t Crc32(std::string_view bytes);

}  // namespace ra::dqn
