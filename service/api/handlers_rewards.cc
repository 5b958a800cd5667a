// POST /v1/validate, and the reward spec resource: POST/GET /v1/rewards,
// GET/DELETE /v1/rewards/{id}.
#include "service/http/api_error.h"
#include "service/handlers.h"
#include "service/http/request_json.h"
#include "service/jobs/reward_check.h"

namespace ra::service {
namespace {

std::string RewardJson(const RewardRecord& r) {
  const auto params = nlohmann::json::parse(r.params_json, nullptr, false);
  const auto spec = nlohmann::json::parse(r.spec_json, nullptr, false);
  return DumpJson({{"id", r.id},
                   {"name", r.name},
                   {"source", r.source},
                   {"params", params.is_discarded() ? nlohmann::json::object() : params},
                   {"created_at", r.created_at},
                   {"spec", spec.is_discarded() ? nlohmann::json::object() : spec},
                   {"links", {{"self", "/v1/rewards/" + r.id}}}});
}

Status OnlyKeys(const nlohmann::json& body, std::initializer_list<std::string_view> keys) {
  if (!body.is_object()) return FieldError("(body)", "must be a JSON object");
  for (const auto& [key, _] : body.items()) {
    bool known = false;
    for (auto k : keys) known = known || k == key;
    if (!known) return FieldError(key, "unknown key");
  }
  return {};
}

// {source, params?, env?} → the checked reward (env sets the audit's state box).
Result<CheckedReward> CheckBody(const nlohmann::json& body) {
  if (!body.contains("source") || !body["source"].is_string()) {
    return FieldError("source", "is required: the reward spec text");
  }
  sim::EnvConfig env;
  if (body.contains("env")) {
    RA_ASSIGN_OR_RETURN(auto e, sim::EnvConfigFromJson(body["env"]));
    env = e;
  }
  const nlohmann::json* params = body.contains("params") ? &body["params"] : nullptr;
  return CheckReward(body["source"].get<std::string>(), params, env);
}

// A text/plain body is the spec itself (`curl --data-binary @spec.rwd -H 'Content-Type:
// text/plain'`), with the name from ?name= for POST /v1/rewards; JSON otherwise.
bool IsPlainText(const HttpRequest& req) {
  const auto type = req.Header("content-type");
  return type && type->starts_with("text/plain");
}

Result<nlohmann::json> BodyOf(const HttpRequest& req) {
  if (!IsPlainText(req)) return ParseJsonBody(req);
  nlohmann::json j = {{"source", req.body}};
  if (auto name = req.Query("name")) j["name"] = std::string(*name);
  return j;
}

}  // namespace

HttpResponse Validate(ServiceContext&, const HttpRequest& req) {
  auto body = BodyOf(req);
  if (!body) return ErrorResponse(body.error());
  if (auto s = OnlyKeys(*body, {"source", "params", "env"}); !s) return ErrorResponse(s.error());
  auto checked = CheckBody(*body);
  if (!checked) return ErrorResponse(checked.error());
  nlohmann::json out = checked->description;
  out["ok"] = true;
  out["overrides"] = checked->params;
  return JsonResponse(200, out);
}

HttpResponse CreateReward(ServiceContext& ctx, const HttpRequest& req) {
  auto body = BodyOf(req);
  if (!body) return ErrorResponse(body.error());
  if (auto s = OnlyKeys(*body, {"name", "source", "params"}); !s) return ErrorResponse(s.error());
  if (!body->contains("name") || !(*body)["name"].is_string() || (*body)["name"].get<std::string>().empty() ||
      (*body)["name"].get<std::string>().size() > 64) {
    return ErrorResponse(FieldError("name", "is required: a non-empty string of at most 64 bytes").error());
  }
  auto checked = CheckBody(*body);
  if (!checked) return ErrorResponse(checked.error());
  RewardRecord rec;
  rec.name = (*body)["name"].get<std::string>();
  rec.source = (*body)["source"].get<std::string>();
  rec.params_json = DumpJson(checked->params);
  rec.spec_json = DumpJson(checked->description);
  auto inserted = ctx.store.InsertReward(rec);
  if (!inserted) return ErrorResponse(inserted.error());
  HttpResponse r = RawJsonResponse(inserted->created ? 201 : 200, RewardJson(inserted->record));
  r.SetHeader("Location", "/v1/rewards/" + inserted->record.id);
  return r;
}

HttpResponse ListRewards(ServiceContext& ctx, const HttpRequest& req) {
  auto limit = QueryInt(req, "limit", 50, 1, 200);
  if (!limit) return ErrorResponse(limit.error());
  std::int64_t after = 0;
  if (auto t = req.Query("page_token"); t && !t->empty()) {
    auto seq = DecodePageToken(*t);
    if (!seq) return ErrorResponse(seq.error());
    after = *seq;
  }
  auto page = ctx.store.ListRewards(*limit, after);
  if (!page) return ErrorResponse(page.error());
  std::string out = "{\"rewards\":[";
  for (std::size_t i = 0; i < page->rewards.size(); ++i) {
    if (i) out += ',';
    out += RewardJson(page->rewards[i]);
  }
  out += "],\"next_page_token\":";
  out += page->next_after_seq ? "\"" + EncodePageToken(page->next_after_seq) + "\"" : "null";
  out += '}';
  return RawJsonResponse(200, std::move(out));
}

HttpResponse GetReward(ServiceContext& ctx, const HttpRequest& req) {
  auto rec = ctx.store.GetReward(req.Param("id"));
  if (!rec) return ErrorResponse(rec.error());
  return RawJsonResponse(200, RewardJson(*rec));
}

HttpResponse DeleteReward(ServiceContext& ctx, const HttpRequest& req) {
  if (auto s = ctx.store.DeleteReward(req.Param("id")); !s) return ErrorResponse(s.error());
  return JsonResponse(200, {{"id", std::string(req.Param("id"))}, {"deleted", true}});
}

}  // namespace ra::service
