#include "service/ops/migrate_checksum.h"

#include <openssl/evp.h>

#include <charconv>

#include "common/check.h"

namespace ra::service::ops {
namespace {

const char* TypeName(ColumnType t) {
  switch (t) {
    case ColumnType::kInt: return "int";
    case ColumnType::kReal: return "real";
    case ColumnType::kText: return "text";
    case ColumnType::kBytes: return "bytes";
  }
  return "?";
}

}  // namespace

std::string CanonicalRow(const TableShape& shape, const RowCells& row) {
  std::string out;
  for (std::size_t c = 0; c < shape.columns.size(); ++c) {
    const Cell& cell = row[c];
    if (cell.null) {
      out += "N;";
      continue;
    }
    switch (shape.columns[c].type) {
      case ColumnType::kInt: out += "I" + std::to_string(cell.i) + ";"; break;
      case ColumnType::kReal: {
        char buf[32];
        const auto end = std::to_chars(buf, buf + sizeof buf, cell.r).ptr;
        out += "R" + std::string(buf, end) + ";";
        break;
      }
      case ColumnType::kText: out += "T" + std::to_string(cell.s.size()) + ":" + cell.s + ";"; break;
      case ColumnType::kBytes: out += "B" + std::to_string(cell.s.size()) + ":" + cell.s + ";"; break;
    }
  }
  return out;
}

struct TableDigest::Ctx {
  EVP_MD_CTX* md = EVP_MD_CTX_new();
  ~Ctx() { EVP_MD_CTX_free(md); }
};

TableDigest::TableDigest(const TableShape& shape) : shape_(shape), ctx_(std::make_unique<Ctx>()) {
  RA_CHECK(ctx_->md != nullptr && EVP_DigestInit_ex(ctx_->md, EVP_sha256(), nullptr) == 1);
  std::string header = shape.name + "(";
  for (const Column& c : shape.columns) header += c.name + " " + TypeName(c.type) + ",";
  header += ")\n";
  RA_CHECK(EVP_DigestUpdate(ctx_->md, header.data(), header.size()) == 1);
}

TableDigest::~TableDigest() = default;

void TableDigest::Add(const RowCells& row) {
  const std::string text = CanonicalRow(shape_, row) + "\n";
  RA_CHECK(EVP_DigestUpdate(ctx_->md, text.data(), text.size()) == 1);
  ++rows_;
}

std::string TableDigest::Hex() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  RA_CHECK(EVP_DigestFinal_ex(ctx_->md, digest, &size) == 1);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < size; ++i) {
    out.push_back(kHex[digest[i] >> 4]);
    out.push_back(kHex[digest[i] & 15]);
  }
  return out;
}

}  // namespace ra::service::ops
