// One table per config: each field declared once — name, member, unit, range or allowed
// values, one doc line — and the table drives JSON both ways, the per-field range checks
// with field-named errors, the Markdown tables of docs/*.md and the OpenAPI schema the
// contract test compares with api_spec/openapi.yaml (OMPL's `declareParam` is the model).
// Defaults are the struct's member initialisers: the table reads them from `C{}`.
// docs/config.md says how to add a field.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/json_reader.h"

namespace ra::config {

enum class FieldType { kNumber, kInteger, kBoolean, kString, kArray, kObject };

// A closed, open or missing bound on each side; `Ge(0)`, `Gt(0)`, `In(0, 1)`, `InOpen…`.
struct Bounds {
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  bool empty() const { return !min && !max; }
};
inline Bounds In(double lo, double hi) { return {lo, hi, false, false}; }      // [lo, hi]
inline Bounds InLoOpen(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
inline Bounds InOpen(double lo, double hi) { return {lo, hi, true, true}; }     // (lo, hi)
inline Bounds Gt(double lo) { return {lo, std::nullopt, true, false}; }
inline Bounds Ge(double lo) { return {lo, std::nullopt, false, false}; }
inline Bounds NoBounds() { return {}; }

template <class C>
struct Field {
  std::string name;
  FieldType type = FieldType::kNumber;
  std::string unit;                  // "m/s", "rad", "steps", "" for none
  Bounds bounds;                     // checked by ValidateFields (numbers and integers)
  std::vector<std::string> allowed;  // a string field's values
  std::string doc;                   // one line
  std::string range_text;            // docs' range column where bounds do not say it
  nlohmann::json schema;             // OpenAPI schema extras (array items, nested $ref)
  bool required = false;
  std::function<nlohmann::json(const C&)> get;              // null: key left out
  std::function<Status(C&, JsonReader&)> read;              // absent key: unchanged
  std::function<std::optional<double>(const C&)> numeric;   // value that bounds check
  std::function<bool(const C&)> checked_if;                 // bounds apply only when true
};

template <class C>
using Table = std::vector<Field<C>>;

template <class C>
Field<C> MakeField(std::string name, FieldType type, std::string unit, Bounds bounds, std::string doc) {
  Field<C> f;
  f.name = std::move(name);
  f.type = type;
  f.unit = std::move(unit);
  f.bounds = bounds;
  f.doc = std::move(doc);
  return f;
}

// ---- field factories -------------------------------------------------------------

template <class C>
Field<C> Number(std::string name, double C::*m, std::string unit, Bounds b, std::string doc) {
  auto f = MakeField<C>(name, FieldType::kNumber, std::move(unit), b, std::move(doc));
  f.get = [m](const C& c) { return nlohmann::json(c.*m); };
  f.read = [m, name](C& c, JsonReader& r) { return r.Number(name, c.*m); };
  f.numeric = [m](const C& c) { return std::optional<double>(c.*m); };
  return f;
}

template <class C, class I>
  requires std::is_integral_v<I> && (!std::is_same_v<I, bool>)
Field<C> Integer(std::string name, I C::*m, std::string unit, Bounds b, std::string doc) {
  auto f = MakeField<C>(name, FieldType::kInteger, std::move(unit), b, std::move(doc));
  f.get = [m](const C& c) { return nlohmann::json(c.*m); };
  if constexpr (std::is_same_v<I, std::uint64_t>) {
    f.read = [m, name](C& c, JsonReader& r) { return r.Unsigned(name, c.*m); };
  } else {
    f.read = [m, name](C& c, JsonReader& r) { return r.Integer(name, c.*m); };
  }
  f.numeric = [m](const C& c) { return std::optional<double>(static_cast<double>(c.*m)); };
  return f;
}

template <class C>
Field<C> Bool(std::string name, bool C::*m, std::string doc) {
  auto f = MakeField<C>(name, FieldType::kBoolean, "", {}, std::move(doc));
  f.get = [m](const C& c) { return nlohmann::json(c.*m); };
  f.read = [m, name](C& c, JsonReader& r) { return r.Bool(name, c.*m); };
  return f;
}

// An enum's names: {value, "name"} pairs. NameOf gives the first name when `v` is missing.
template <class E, std::size_t N>
std::string_view NameOf(const std::pair<E, std::string_view> (&names)[N], E v) {
  for (const auto& [value, name] : names) {
    if (value == v) return name;
  }
  return names[0].second;
}
template <class E, std::size_t N>
std::optional<E> ValueOf(const std::pair<E, std::string_view> (&names)[N], std::string_view name) {
  for (const auto& [value, n] : names) {
    if (n == name) return value;
  }
  return std::nullopt;
}
template <class E, std::size_t N>
std::vector<std::string> NamesOf(const std::pair<E, std::string_view> (&names)[N]) {
  std::vector<std::string> out;
  for (const auto& [value, n] : names) out.emplace_back(n);
  return out;
}

// `must be "a", "b" or "c"`: the error for a value outside `names`.
std::string AllowedMessage(std::span<const std::string> names);

// An enum stored as one of `names` ({value, "name"} pairs, static storage).
template <class C, class E, std::size_t N>
Field<C> Enum(std::string name, E C::*m, const std::pair<E, std::string_view> (&names)[N], std::string doc) {
  auto f = MakeField<C>(name, FieldType::kString, "", {}, std::move(doc));
  f.allowed = NamesOf(names);
  f.get = [m, &names](const C& c) { return nlohmann::json(NameOf(names, c.*m)); };
  f.read = [m, &names, name, allowed = f.allowed](C& c, JsonReader& r) -> Status {
    std::string text;
    if (auto s = r.String(name, text); !s || !r.Has(name)) return s;
    const std::optional<E> v = ValueOf(names, text);
    if (!v) return FieldError(r.Path(name), AllowedMessage(allowed) + ", got \"" + text + "\"");
    c.*m = *v;
    return {};
  };
  return f;
}

// A nested config: written by `to_json`, read by `from_json(j, base)` (which names its own
// fields' paths and validates them).
template <class C, class S, class ToJsonFn, class FromJsonFn>
Field<C> Nested(std::string name, S C::*m, ToJsonFn to_json, FromJsonFn from_json, std::string ref,
                std::string doc) {
  auto f = MakeField<C>(name, FieldType::kObject, "", {}, std::move(doc));
  f.range_text = "object: " + ref;
  f.schema = {{"$ref", "#/components/schemas/" + ref}};
  f.get = [m, to_json](const C& c) { return nlohmann::json(to_json(c.*m)); };
  f.read = [m, from_json, name](C& c, JsonReader& r) -> Status {
    const nlohmann::json* v = r.Child(name);
    if (!v) return {};
    auto parsed = from_json(*v, c.*m);
    if (!parsed) return std::unexpected(parsed.error());
    c.*m = *std::move(parsed);
    return {};
  };
  return f;
}

// ---- what the table drives ----------------------------------------------------------

template <class C>
nlohmann::json ToJson(const Table<C>& table, const C& c) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field<C>& f : table) {
    nlohmann::json v = f.get(c);
    if (!v.is_null()) j[f.name] = std::move(v);
  }
  return j;
}

// Reads the keys present over `base` (unknown keys are an error naming "prefix.key");
// the caller validates the result.
template <class C>
Result<C> FromJson(const Table<C>& table, const nlohmann::json& j, std::string_view prefix, const C& base) {
  C c = base;
  JsonReader r(j, std::string(prefix));
  for (const Field<C>& f : table) {
    if (f.read) RA_TRY(f.read(c, r));
  }
  RA_TRY(r.RejectUnknown());
  for (const Field<C>& f : table) {
    if (f.required && !r.Has(f.name)) return FieldError(r.Path(f.name), "is required");
  }
  return c;
}

// "must be in (0, 1], got 0", "must be > 0, got -3"; integers printed whole.
std::string BoundsMessage(const Bounds& b, double v, bool integer);
bool InBounds(const Bounds& b, double v);
std::string BoundsText(const Bounds& b, bool integer);

// Checks every field's bounds in table order; the error names "prefix.field".
template <class C>
Status ValidateFields(const Table<C>& table, const C& c, std::string_view prefix) {
  for (const Field<C>& f : table) {
    if (!f.numeric || f.bounds.empty()) continue;
    if (f.checked_if && !f.checked_if(c)) continue;
    const std::optional<double> v = f.numeric(c);
    if (!v || InBounds(f.bounds, *v)) continue;
    const std::string path = prefix.empty() ? f.name : std::string(prefix) + "." + f.name;
    if (!std::isfinite(*v)) return FieldError(path, "must be a finite number");
    return FieldError(path, BoundsMessage(f.bounds, *v, f.type == FieldType::kInteger));
  }
  return {};
}

std::string_view TypeName(FieldType type);

// The docs' table: | field | type | default | unit | range | meaning |, one row a field.
template <class C>
std::string MarkdownTable(const Table<C>& table, const C& defaults = {}) {
  std::string out = "| field | type | default | unit | range | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const Field<C>& f : table) {
    std::string range = f.range_text;
    if (range.empty() && !f.allowed.empty()) {
      for (const std::string& a : f.allowed) range += (range.empty() ? "`" : ", `") + a + "`";
    }
    if (range.empty()) range = BoundsText(f.bounds, f.type == FieldType::kInteger);
    const nlohmann::json d = f.get(defaults);
    // A nested config's defaults are in its own table, not repeated as a JSON blob here.
    std::string def = d.is_null() || d.is_object() || f.required ? "–" : "`" + d.dump() + "`";
    std::string doc = f.doc;
    if (f.required) doc = "required; " + doc;
    out += "| `" + f.name + "` | " + std::string(TypeName(f.type)) + " | " + def + " | " +
           (f.unit.empty() ? "–" : f.unit) + " | " + (range.empty() ? "–" : range) + " | " + doc + " |\n";
  }
  return out;
}

// The OpenAPI (JSON Schema) object of the config: type, bounds, enum, default, description.
template <class C>
nlohmann::json OpenApiSchema(const Table<C>& table, const C& defaults = {}) {
  nlohmann::json props = nlohmann::json::object();
  nlohmann::json required = nlohmann::json::array();
  for (const Field<C>& f : table) {
    nlohmann::json p = f.schema.is_object() ? f.schema : nlohmann::json::object();
    if (!p.contains("$ref")) {
      p["type"] = std::string(TypeName(f.type));
      if (f.bounds.min) p[f.bounds.min_exclusive ? "exclusiveMinimum" : "minimum"] = *f.bounds.min;
      if (f.bounds.max) p[f.bounds.max_exclusive ? "exclusiveMaximum" : "maximum"] = *f.bounds.max;
      if (!f.allowed.empty()) p["enum"] = f.allowed;
      if (const nlohmann::json d = f.get(defaults); !d.is_null() && !f.required) p["default"] = d;
    }
    p["description"] = f.doc;
    props[f.name] = std::move(p);
    if (f.required) required.push_back(f.name);
  }
  nlohmann::json s = {{"type", "object"}, {"additionalProperties", false}, {"properties", props}};
  if (!required.empty()) s["required"] = required;
  return s;
}

}  // namespace ra::config
