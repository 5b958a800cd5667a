#include "dqn/checkpoint.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/check.h"

namespace ra::dqn {
namespace {

constexpr std::uint64_t kMaxParams = std::uint64_t{64} << 20;  // 256 MiB of floats
constexpr std::uint64_t kMaxFileBytes = 4 * kMaxParams + kMaxMetaBytes + 4096;

void PutU32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

std::unexpected<Error> Bad(std::string code, std::string message) {
  return MakeError(ErrorKind::kParse, std::move(code), "invalid model file: " + std::move(message));
}

// Sequential little-endian reader that reports truncation instead of reading past the end.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  bool U32(std::uint32_t& v) {
    if (!Has(4)) return false;
    v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t{Byte(pos_ + static_cast<std::size_t>(i))} << (8 * i);
    pos_ += 4;
    return true;
  }
  bool U64(std::uint64_t& v) {
    if (!Has(8)) return false;
    v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{Byte(pos_ + static_cast<std::size_t>(i))} << (8 * i);
    pos_ += 8;
    return true;
  }
  bool Bytes(std::size_t n, std::string_view& out) {
    if (!Has(n)) return false;
    out = bytes_.substr(pos_, n);
    pos_ += n;
    return true;
  }
  bool Has(std::size_t n) const { return bytes_.size() - pos_ >= n; }
  std::size_t pos() const { return pos_; }

 private:
  std::uint8_t Byte(std::size_t i) const { return static_cast<std::uint8_t>(bytes_[i]); }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

}  // namespace

std::uint32_t Crc32(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> kTable = MakeCrcTable();
  std::uint32_t c = 0xFFFFFFFFu;
  for (char ch : bytes) c = kTable[(c ^ static_cast<std::uint8_t>(ch)) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string SerializeCheckpoint(const Checkpoint& cp) {
  RA_CHECK(cp.network.sizes() == cp.config.LayerSizes());
  const nlohmann::json meta = {{"format", "rewardaudit-dqn"},
                               {"config", ToJson(cp.config)},
                               {"reward", {{"name", cp.reward_name}, {"source", cp.reward_source}}},
                               {"training", cp.training}};
  // Invalid UTF-8 in a reward name must not abort the save: replace it.
  const std::string meta_text = meta.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  RA_CHECK_LE(meta_text.size(), kMaxMetaBytes);
  std::string out;
  out.reserve(64 + meta_text.size() + 4 * cp.network.ParamCount());
  out.append(kCheckpointMagic);
  PutU32(out, kCheckpointVersion);
  PutU32(out, static_cast<std::uint32_t>(meta_text.size()));
  out.append(meta_text);
  PutU32(out, static_cast<std::uint32_t>(cp.network.sizes().size()));
  for (int s : cp.network.sizes()) PutU32(out, static_cast<std::uint32_t>(s));
  PutU64(out, cp.network.ParamCount());
  for (float p : cp.network.params()) PutU32(out, std::bit_cast<std::uint32_t>(p));
  PutU32(out, Crc32(out));
  return out;
}

Result<Checkpoint> ParseCheckpoint(std::string_view bytes) {
  Reader r(bytes);
  std::string_view magic;
  if (!r.Bytes(kCheckpointMagic.size(), magic) || magic != kCheckpointMagic) {
    return Bad("bad_magic", "not a rewardaudit DQN model (wrong magic bytes)");
  }
  std::uint32_t version = 0;
  if (!r.U32(version)) return Bad("truncated", "file ends inside the header");
  if (version != kCheckpointVersion) {
    return Bad("bad_version", "format version " + std::to_string(version) +
                                  " is not supported (this build reads version " +
                                  std::to_string(kCheckpointVersion) + ")");
  }
  std::uint32_t meta_len = 0;
  if (!r.U32(meta_len)) return Bad("truncated", "file ends inside the header");
  if (meta_len > kMaxMetaBytes) {
    return Bad("bad_meta", "metadata length " + std::to_string(meta_len) + " exceeds 1 MiB");
  }
  std::string_view meta_text;
  if (!r.Bytes(meta_len, meta_text)) return Bad("truncated", "file ends inside the metadata");

  Checkpoint cp;
  const nlohmann::json meta = nlohmann::json::parse(meta_text, nullptr, /*allow_exceptions=*/false);
  const bool format_ok = meta.is_object() && meta.contains("format") &&
                         meta["format"].is_string() && meta["format"] == "rewardaudit-dqn";
  if (meta.is_discarded() || !format_ok || !meta.contains("config")) {
    return Bad("bad_meta", "metadata is not a rewardaudit-dqn JSON object");
  }
  auto config = DqnConfigFromJson(meta["config"]);
  if (!config) return Bad("bad_meta", "stored config is invalid: " + config.error().message);
  cp.config = *config;
  if (auto it = meta.find("reward"); it != meta.end() && it->is_object()) {
    if (auto n = it->find("name"); n != it->end() && n->is_string()) cp.reward_name = n->get<std::string>();
    if (auto s = it->find("source"); s != it->end() && s->is_string()) cp.reward_source = s->get<std::string>();
  }
  if (auto it = meta.find("training"); it != meta.end()) cp.training = *it;

  std::uint32_t n_sizes = 0;
  if (!r.U32(n_sizes)) return Bad("truncated", "file ends before the layer sizes");
  const std::vector<int> expected = cp.config.LayerSizes();
  if (n_sizes != expected.size()) {
    return Bad("bad_shape", "the network has " + std::to_string(n_sizes) +
                                " layer sizes but its config describes " +
                                std::to_string(expected.size()));
  }
  std::vector<int> sizes;
  for (std::uint32_t i = 0; i < n_sizes; ++i) {
    std::uint32_t s = 0;
    if (!r.U32(s)) return Bad("truncated", "file ends inside the layer sizes");
    if (s != static_cast<std::uint32_t>(expected[i])) {
      return Bad("bad_shape", "layer size " + std::to_string(i) + " is " + std::to_string(s) +
                                  ", the config says " + std::to_string(expected[i]));
    }
    sizes.push_back(static_cast<int>(s));
  }
  std::uint64_t count = 0;
  if (!r.U64(count)) return Bad("truncated", "file ends before the parameter count");
  cp.network = Mlp(sizes);
  if (count != cp.network.ParamCount() || count > kMaxParams) {
    return Bad("bad_shape", "parameter count " + std::to_string(count) + " does not match the layer sizes (" +
                                std::to_string(cp.network.ParamCount()) + ")");
  }
  std::span<float> params = cp.network.params();
  for (std::uint64_t i = 0; i < count; ++i) {
    std::uint32_t bits = 0;
    if (!r.U32(bits)) return Bad("truncated", "file ends inside the weights");
    params[i] = std::bit_cast<float>(bits);
  }
  const std::size_t body_end = r.pos();
  std::uint32_t crc = 0;
  if (!r.U32(crc)) return Bad("truncated", "file ends before the checksum");
  if (r.Has(1)) return Bad("trailing_bytes", "unexpected bytes after the checksum");
  if (crc != Crc32(bytes.substr(0, body_end))) {
    return Bad("bad_checksum", "checksum mismatch: the file is corrupted");
  }
  for (float p : params) {
    if (!std::isfinite(p)) return Bad("bad_weights", "the network has non-finite weights");
  }
  return cp;
}

Status SaveCheckpoint(const std::string& path, const Checkpoint& checkpoint) {
  const std::string bytes = SerializeCheckpoint(checkpoint);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return MakeError(ErrorKind::kIo, "write_failed", "cannot write '" + tmp + "'");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) return MakeError(ErrorKind::kIo, "write_failed", "error writing '" + tmp + "'");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return MakeError(ErrorKind::kIo, "write_failed", "cannot rename '" + tmp + "' to '" + path + "'");
  }
  return {};
}

Result<Checkpoint> LoadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return MakeError(ErrorKind::kNotFound, "file_not_found", "cannot open '" + path + "'");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) {
    return MakeError(ErrorKind::kLimit, "file_too_large",
                     path + ": " + std::to_string(size) + " bytes is larger than any valid model");
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto cp = ParseCheckpoint(bytes);
  if (!cp) {
    Error e = cp.error();
    e.message = path + ": " + e.message;
    return std::unexpected(std::move(e));
  }
  return cp;
}

}  // namespace ra::dqn
