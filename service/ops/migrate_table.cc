#include "service/ops/migrate_table.h"

namespace ra::service::ops {

std::string ColumnList(const TableShape& shape) {
  std::string out;
  for (const Column& c : shape.columns) out += (out.empty() ? "\"" : ", \"") + c.name + "\"";
  return out;
}

KeySql KeyClauses(const TableShape& shape, std::string (*placeholder)(int), const char* text_collate) {
  std::string left, right, order;
  for (std::size_t i = 0; i < shape.key.size(); ++i) {
    const Column& c = shape.columns[static_cast<std::size_t>(shape.key[i])];
    const std::string collate = c.type == ColumnType::kText ? text_collate : "";
    const std::string sep = i == 0 ? "" : ", ";
    left += sep + "\"" + c.name + "\"" + collate;
    right += sep + placeholder(static_cast<int>(i)) + collate;
    order += sep + "\"" + c.name + "\"" + collate;
  }
  return {"(" + left + ") > (" + right + ")", order};
}

}  // namespace ra::service::ops
