// api_spec/openapi.yaml and the server agree: the same routes and methods, the spec's
// examples satisfy its own schemas, and the server's actual responses satisfy the
// schemas of the status they came with (required keys and types, recursively).
#include <gtest/gtest.h>

#include <set>

#include "tests/service/openapi_spec.h"
#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::Json;

using testing::Spec;

const json& Resolve(const json& node) {
  if (node.is_object() && node.contains("$ref")) {
    std::string ref = node["$ref"];
    EXPECT_TRUE(ref.starts_with("#/")) << ref;
    return Resolve(Spec().at(json::json_pointer(ref.substr(1))));
  }
  return node;
}

bool TypeMatches(const json& value, const std::string& type) {
  if (type == "object") return value.is_object();
  if (type == "array") return value.is_array();
  if (type == "string") return value.is_string();
  if (type == "integer") return value.is_number_integer();
  if (type == "number") return value.is_number();
  if (type == "boolean") return value.is_boolean();
  if (type == "null") return value.is_null();
  return false;
}

// Empty when `value` satisfies `schema`; otherwise the first problem, with its path.
std::string Check(const json& value, const json& schema_in, const std::string& path) {
  const json& schema = Resolve(schema_in);
  if (!schema.is_object()) return path + ": schema is not an object: " + schema.dump().substr(0, 80);
  if (schema.contains("allOf")) {
    for (const auto& s : schema["allOf"]) {
      if (auto e = Check(value, s, path); !e.empty()) return e;
    }
  }
  for (const char* any : {"oneOf", "anyOf"}) {
    if (!schema.contains(any)) continue;
    bool ok = false;
    for (const auto& s : schema[any]) ok = ok || Check(value, s, path).empty();
    if (!ok) return path + ": matches none of " + any;
  }
  if (schema.contains("type")) {
    bool ok = false;
    if (schema["type"].is_array()) {
      for (const auto& t : schema["type"]) ok = ok || TypeMatches(value, t);
    } else {
      ok = TypeMatches(value, schema["type"]);
    }
    if (!ok) return path + ": expected type " + schema["type"].dump() + ", found " + value.dump().substr(0, 80);
  }
  if (schema.contains("enum")) {
    bool ok = false;
    for (const auto& e : schema["enum"]) ok = ok || e == value;
    if (!ok) return path + ": " + value.dump() + " not in enum " + schema["enum"].dump();
  }
  if (value.is_object()) {
    const json required = schema.value("required", json::array());
    const json properties = schema.value("properties", json::object());
    for (const auto& r : required) {
      if (!value.contains(r.get<std::string>())) return path + ": missing required key '" + r.get<std::string>() + "'";
    }
    for (const auto& [k, s] : properties.items()) {
      if (value.contains(k)) {
        if (auto e = Check(value[k], s, path + "." + k); !e.empty()) return e;
      }
    }
  }
  if (value.is_array() && schema.contains("items")) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (auto e = Check(value[i], schema["items"], path + "[" + std::to_string(i) + "]"); !e.empty()) return e;
    }
  }
  return "";
}

// The OpenAPI path template of a router pattern is the same text ("/v1/jobs/{id}").
std::set<std::string> SpecRoutes() {
  std::set<std::string> out;
  for (const auto& [path, item] : Spec().at("paths").items()) {
    for (const auto& [method, op] : item.items()) {
      if (method == "parameters") continue;
      std::string m = method;
      for (auto& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      out.insert(m + " " + path);
    }
  }
  return out;
}

TEST(OpenApi, RouteTableAndSpecListTheSameRoutes) {
  testing::TestServer s;
  std::set<std::string> server;
  for (const Route& r : s.service().router().routes()) server.insert(r.method + " " + r.pattern);
  const auto spec = SpecRoutes();
  for (const auto& r : server) EXPECT_TRUE(spec.count(r)) << "route missing from api_spec/openapi.yaml: " << r;
  for (const auto& r : spec) EXPECT_TRUE(server.count(r)) << "spec lists a route the server lacks: " << r;
  // Mutating routes are exactly those with the bearer requirement; every other operation
  // says explicitly that it is public (`security: []`, Redocly's security-defined rule).
  for (const Route& r : s.service().router().routes()) {
    std::string m = r.method;
    for (auto& c : m) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const json& op = Spec()["paths"][r.pattern][m];
    ASSERT_TRUE(op.contains("security")) << r.method << " " << r.pattern;
    EXPECT_EQ(!op["security"].empty(), r.options.mutating) << r.method << " " << r.pattern;
  }
}

TEST(OpenApi, ExamplesSatisfyTheirSchemas) {
  int checked = 0;
  std::function<void(const json&, const std::string&)> walk = [&](const json& node, const std::string& where) {
    if (node.is_object()) {
      if (node.contains("schema") && node.contains("example")) {
        EXPECT_EQ(Check(node["example"], node["schema"], where), "");
        ++checked;
      }
      for (const auto& [k, v] : node.items()) walk(v, where + "/" + k);
    } else if (node.is_array()) {
      for (const auto& v : node) walk(v, where);
    }
  };
  walk(Spec(), "");
  EXPECT_GT(checked, 15);
}

// The schema of `status` for METHOD path in the spec (application/json content).
json ResponseSchema(const std::string& method, const std::string& path, int status) {
  const json& op = Spec()["paths"][path][method];
  const std::string code = std::to_string(status);
  EXPECT_TRUE(op["responses"].contains(code)) << method << " " << path << " does not document " << code;
  if (!op["responses"].contains(code)) return json::object();
  const json& resp = Resolve(op["responses"][code]);
  if (!resp.contains("content") || !resp["content"].contains("application/json")) return json::object();
  return resp["content"]["application/json"]["schema"];
}

void Conforms(const httplib::Result& r, const std::string& method, const std::string& path) {
  ASSERT_TRUE(r);
  const json schema = ResponseSchema(method, path, r->status);
  if (schema.empty()) return;
  const json body = json::parse(r->body, nullptr, false);
  ASSERT_FALSE(body.is_discarded()) << r->body;
  EXPECT_EQ(Check(body, schema, method + " " + path + " " + std::to_string(r->status)), "");
}

TEST(OpenApi, ServerResponsesSatisfyTheSpec) {
  testing::TestServer s({.token = "t0k", .workers = 1});
  auto c = s.Client();
  httplib::Headers auth = {{"Authorization", "Bearer t0k"}};
  const std::string kJson = "application/json";
  Conforms(c.Get("/healthz"), "get", "/healthz");
  Conforms(c.Get("/v1/limits"), "get", "/v1/limits");
  Conforms(c.Post("/v1/validate", R"({"source":"off_track ? -1 : 1"})", kJson), "post", "/v1/validate");
  Conforms(c.Post("/v1/validate", R"({"source":"1 +"})", kJson), "post", "/v1/validate");
  Conforms(c.Post("/v1/validate", R"({"source":"1","x":2})", kJson), "post", "/v1/validate");
  Conforms(c.Post("/v1/rewards", R"({"name":"a","source":"1"})", kJson), "post", "/v1/rewards");
  auto created = c.Post("/v1/rewards", auth, R"({"name":"a","source":"1"})", kJson);
  Conforms(created, "post", "/v1/rewards");
  Conforms(c.Post("/v1/rewards", auth, R"({"name":"a","source":"1"})", kJson), "post", "/v1/rewards");
  Conforms(c.Post("/v1/rewards", auth, R"({"name":"a","source":"2"})", kJson), "post", "/v1/rewards");
  const std::string rid = Json(created)["id"];
  Conforms(c.Get("/v1/rewards"), "get", "/v1/rewards");
  Conforms(c.Get(("/v1/rewards/" + rid).c_str()), "get", "/v1/rewards/{id}");
  Conforms(c.Get("/v1/rewards/rwd_none"), "get", "/v1/rewards/{id}");
  auto job = c.Post("/v1/jobs", auth, json{{"kind", "test"}, {"rewards", {rid}}, {"duration_ms", 50}}.dump(), kJson);
  Conforms(job, "post", "/v1/jobs");
  const std::string jid = Json(job)["id"];
  Conforms(c.Post("/v1/jobs", auth, R"({"kind":"test","bogus":1})", kJson), "post", "/v1/jobs");
  Conforms(c.Delete(("/v1/rewards/" + rid).c_str(), auth), "delete", "/v1/rewards/{id}");
  Conforms(c.Get(("/v1/jobs/" + jid + "?wait=10").c_str()), "get", "/v1/jobs/{id}");
  Conforms(c.Post("/v1/jobs", auth, json{{"kind", "test"}, {"rewards", {{{"name", "a"}, {"source", "1"}}}}, {"duration_ms", 50}}.dump(), kJson),
           "post", "/v1/jobs");  // cached
  Conforms(c.Get("/v1/jobs?limit=2"), "get", "/v1/jobs");
  Conforms(c.Get("/v1/jobs?state=nope"), "get", "/v1/jobs");
  Conforms(c.Get(("/v1/jobs/" + jid + "/artifacts").c_str()), "get", "/v1/jobs/{id}/artifacts");
  auto by_name = c.Get(("/v1/jobs/" + jid + "/artifacts/out.txt").c_str());
  ASSERT_TRUE(by_name);
  EXPECT_EQ(by_name->status, 200);
  EXPECT_EQ(by_name->body, "hello");
  Conforms(c.Get(("/v1/jobs/" + jid + "/artifacts/none.csv").c_str()), "get", "/v1/jobs/{id}/artifacts/{name}");
  Conforms(c.Post("/v1/validate", "1 +", "text/plain"), "post", "/v1/validate");
  auto plain = c.Post("/v1/rewards?name=plain", auth, "off_track ? 0 : 1", "text/plain");
  Conforms(plain, "post", "/v1/rewards");
  EXPECT_EQ(plain->status, 201);
  Conforms(c.Post(("/v1/jobs/" + jid + "/cancel").c_str(), auth, "", kJson), "post", "/v1/jobs/{id}/cancel");
  const std::string slow = Json(c.Post("/v1/jobs", auth, R"({"kind":"test","duration_ms":5000})", kJson))["id"];
  Conforms(c.Post(("/v1/jobs/" + slow + "/cancel").c_str(), auth, "", kJson), "post", "/v1/jobs/{id}/cancel");
  Conforms(c.Delete(("/v1/rewards/" + rid).c_str(), auth), "delete", "/v1/rewards/{id}");
  Conforms(c.Get("/v1/jobs/job_none"), "get", "/v1/jobs/{id}");
  Conforms(c.Get("/v1/artifacts/art_none"), "get", "/v1/artifacts/{id}");
  Conforms(c.Post("/v1/models/art_none/act", R"({"obs":[0,0,0,0,0,0,0,0,0,0]})", kJson), "post", "/v1/models/{id}/act");
  Conforms(c.Post("/v1/models/art_none/act", R"({"obs":"x"})", kJson), "post", "/v1/models/{id}/act");
  auto metrics = c.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
}

// A rank job with a ladder and the learnability axis: its job, its result (RankResult with
// the ladder and each row's learnability) and the plot route's answers match the contract.
TEST(OpenApi, RankLadderJobSatisfiesTheSpec) {
  testing::TestServer s({.workers = 1});
  auto c = s.Client();
  const json body = {{"kind", "rank"},
                     {"rewards", {{{"name", "a"}, {"source", "off_track ? 0 : 1"}}, {{"name", "b"}, {"source", "1 - abs(d)"}}}},
                     {"tracks", {{"count", 2}}},
                     {"mcts", {{"iterations", 10}, {"rollout", "hold"}, {"reuse", true}}},
                     {"env", {{"max_steps", 30}}},
                     {"references", false},
                     {"learnability", true},
                     {"ladder", {{"axis", "iterations"}, {"levels", {5, 10}}}}};
  auto queued = c.Post("/v1/jobs", body.dump(), "application/json");
  Conforms(queued, "post", "/v1/jobs");
  const std::string id = Json(queued)["id"];
  auto done = c.Get(("/v1/jobs/" + id + "?wait=60").c_str());
  Conforms(done, "get", "/v1/jobs/{id}");
  const json job = Json(done);
  ASSERT_EQ(job["state"], "succeeded") << job.dump();
  EXPECT_EQ(Check(job["result"], json{{"$ref", "#/components/schemas/RankResult"}}, "result"), "");
  EXPECT_EQ(Check(job["config"]["mcts"], json{{"$ref", "#/components/schemas/MctsConfig"}}, "config.mcts"), "");
  ASSERT_TRUE(job["result"].contains("ladder"));
  EXPECT_TRUE(job["result"]["ranking"][0].contains("learnability")) << job["result"].dump();
  EXPECT_EQ(Check(job["result"]["ranking"][0]["learnability"], json{{"$ref", "#/components/schemas/Learnability"}},
                  "learnability"), "");
  EXPECT_EQ(Check(json{{"axis", "speed"}}, json{{"$ref", "#/components/schemas/LadderRequest"}}, "ladder"),
            "ladder: missing required key 'levels'");
  auto bad = c.Post("/v1/jobs", json{{"kind", "rank"}, {"rewards", body["rewards"]}, {"ladder", {{"axis", "speed"}}}}.dump(),
                    "application/json");
  Conforms(bad, "post", "/v1/jobs");
  EXPECT_EQ(bad->status, 422);
  auto plot = c.Get(("/v1/jobs/" + id + "/plots/ladder.svg").c_str());
  ASSERT_TRUE(plot);
  EXPECT_EQ(plot->status, 200);
  Conforms(c.Get("/v1/jobs/job_none/plots/ladder.svg"), "get", "/v1/jobs/{id}/plots/{name}.svg");
}

}  // namespace
}  // namespace ra::service
