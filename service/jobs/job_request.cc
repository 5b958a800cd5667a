#include "service/jobs/job_request.h"

#include <algorithm>
#include <cstdio>
#include <set>

#include "service/wire/json_text.h"
#include "service/jobs/job_work.h"
#include "service/jobs/reward_check.h"
#include "service/jobs/work_caps.h"

namespace ra::service {
namespace {

constexpr std::size_t kMaxRewardName = 64;

std::string Index(std::string_view field, std::size_t i) {
  return std::string(field) + "[" + std::to_string(i) + "]";
}

// {name, source, params?} given inline.
Result<nlohmann::json> InlineReward(const nlohmann::json& item, const std::string& field) {
  for (const auto& [key, _] : item.items()) {
    if (key != "name" && key != "source" && key != "params") {
      return FieldError(field + "." + key, "unknown key (expected name, source, params)");
    }
  }
  if (!item.contains("name") || !item["name"].is_string() || item["name"].get<std::string>().empty() ||
      item["name"].get<std::string>().size() > kMaxRewardName) {
    return FieldError(field + ".name", "must be a non-empty string of at most 64 bytes");
  }
  if (!item.contains("source") || !item["source"].is_string()) {
    return FieldError(field + ".source", "must be a string with the reward spec");
  }
  const nlohmann::json* params = item.contains("params") ? &item["params"] : nullptr;
  RA_ASSIGN_OR_RETURN(auto checked, CheckReward(item["source"].get<std::string>(), params, {}, field));
  return nlohmann::json{{"name", item["name"]}, {"source", item["source"]}, {"params", checked.params}};
}

struct Resolved {
  nlohmann::json rewards = nlohmann::json::array();
  std::vector<std::string> ids;
};

// One reward given by stored id or inline; a stored one's id is added to `ids`.
Result<nlohmann::json> ResolveOne(const nlohmann::json& item, const std::string& field, Store& store,
                                  std::vector<std::string>& ids) {
  if (item.is_string()) {
    auto rec = store.GetReward(item.get<std::string>());
    if (!rec) {
      if (rec.error().kind == ErrorKind::kNotFound) {
        return FieldError(field, "no stored reward has id '" + item.get<std::string>() + "'");
      }
      return std::unexpected(rec.error());
    }
    nlohmann::json entry = {{"name", rec->name},
                            {"source", rec->source},
                            {"params", nlohmann::json::parse(rec->params_json, nullptr, false)}};
    if (entry["params"].is_discarded()) entry["params"] = nlohmann::json::object();
    ids.push_back(rec->id);
    return entry;
  }
  if (item.is_object()) return InlineReward(item, field);
  return FieldError(field, "must be a reward id (string) or an object {name, source, params?}");
}

Result<Resolved> ResolveRewards(const nlohmann::json& list, Store& store) {
  if (!list.is_array()) return FieldError("rewards", "must be an array of reward ids or {name, source} objects");
  Resolved out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = Index("rewards", i);
    RA_ASSIGN_OR_RETURN(auto entry, ResolveOne(list[i], field, store, out.ids));
    if (!names.insert(entry["name"].get<std::string>()).second) {
      return FieldError(field + ".name", "duplicate reward name '" + entry["name"].get<std::string>() + "' in this job");
    }
    out.rewards.push_back(std::move(entry));
  }
  return out;
}

// Rewards in named roles (a gate's candidate and baseline): one key each, any may name
// the same reward (a pair gated against itself passes).
Result<Resolved> ResolveRoles(const nlohmann::json& body, const std::vector<std::string>& roles, Store& store) {
  if (body.contains("rewards")) {
    std::string keys;
    for (const auto& r : roles) keys += (keys.empty() ? "" : " and ") + r;
    return FieldError("rewards", "this kind takes its rewards as " + keys + ", not a rewards list");
  }
  Resolved out;
  for (const std::string& role : roles) {
    if (!body.contains(role)) return FieldError(role, "is required: a stored reward id or {name, source, params?}");
    RA_ASSIGN_OR_RETURN(auto entry, ResolveOne(body[role], role, store, out.ids));
    out.rewards.push_back(std::move(entry));
  }
  // The same stored reward in both roles blocks its deletion once.
  std::sort(out.ids.begin(), out.ids.end());
  out.ids.erase(std::unique(out.ids.begin(), out.ids.end()), out.ids.end());
  return out;
}

// The winner of a succeeded rank job, as a reward entry.
Result<nlohmann::json> WinnerOf(const nlohmann::json& from, Store& store) {
  if (!from.is_string()) return FieldError("from_job", "must be a job id");
  auto job = store.GetJob(from.get<std::string>());
  if (!job) {
    if (job.error().kind == ErrorKind::kNotFound) {
      return FieldError("from_job", "no job has id '" + from.get<std::string>() + "'");
    }
    return std::unexpected(job.error());
  }
  if (job->kind != "rank" || job->state != JobState::kSucceeded) {
    Error e{ErrorKind::kConflict, "wrong_state",
            "from_job must be a succeeded rank job; " + job->id + " is a " + job->kind + " job in state " +
                std::string(JobStateName(job->state)),
            {}, "from_job"};
    return std::unexpected(std::move(e));
  }
  const auto result = nlohmann::json::parse(job->result_json, nullptr, false);
  const auto config = nlohmann::json::parse(job->config_json, nullptr, false);
  if (result.is_discarded() || config.is_discarded() || !result.contains("ranking") ||
      result["ranking"].empty()) {
    return MakeError(ErrorKind::kInternal, "bad_rank_result", "the rank job's stored result has no ranking");
  }
  // A ladder's winner is the first of its order (the area over all levels), not the
  // easiest level's.
  const bool ladder = result.contains("ladder") && result["ladder"].contains("order") &&
                      result["ladder"]["order"].is_array() && !result["ladder"]["order"].empty();
  const std::string winner =
      ladder ? result["ladder"]["order"][0].get<std::string>() : result["ranking"][0].value("name", "");
  for (const auto& r : config.value("rewards", nlohmann::json::array())) {
    if (r.value("name", "") == winner) return r;
  }
  return MakeError(ErrorKind::kInternal, "bad_rank_result", "the rank job's winner is not among its rewards");
}

}  // namespace

std::string ConfigHash(std::string_view canonical) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : canonical) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Result<PreparedJob> PrepareJob(const nlohmann::json& body, Store& store, const JobKindRegistry& kinds,
                               const JobLimits& limits) {
  if (!body.is_object()) return FieldError("(body)", "must be a JSON object");
  PreparedJob out;
  if (!body.contains("kind") || !body["kind"].is_string()) {
    std::string known;
    for (const auto& n : kinds.Names()) known += (known.empty() ? "" : ", ") + n;
    return FieldError("kind", "is required: one of " + known);
  }
  const std::string kind = body["kind"].get<std::string>();
  out.kind = kinds.Find(kind);
  if (out.kind == nullptr) {
    std::string known;
    for (const auto& n : kinds.Names()) known += (known.empty() ? "" : ", ") + n;
    return FieldError("kind", "unknown job kind '" + kind + "' (this server runs: " + known + ")");
  }
  if (body.contains("force")) {
    if (!body["force"].is_boolean()) return FieldError("force", "must be a boolean");
    out.force = body["force"].get<bool>();
  }
  nlohmann::json request = body;
  request.erase("kind");
  request.erase("force");

  Resolved resolved;
  if (body.contains("from_job")) {
    if (kind != "train") return FieldError("from_job", "is only accepted by train jobs");
    if (body.contains("rewards")) return FieldError("rewards", "give either rewards or from_job, not both");
    RA_ASSIGN_OR_RETURN(auto winner, WinnerOf(body["from_job"], store));
    resolved.rewards.push_back(std::move(winner));
  } else if (const auto roles = out.kind->RewardRoles(); !roles.empty()) {
    RA_ASSIGN_OR_RETURN(auto r, ResolveRoles(body, roles, store));
    resolved = std::move(r);
    for (const auto& role : roles) request.erase(role);
  } else if (body.contains("rewards")) {
    RA_ASSIGN_OR_RETURN(auto r, ResolveRewards(body["rewards"], store));
    resolved = std::move(r);
  }
  const int n = static_cast<int>(resolved.rewards.size());
  const int max = out.kind->RewardCap(limits);
  if (n < out.kind->MinRewards() || n > max) {
    return FieldError("rewards", "a " + kind + " job takes " +
                                     (out.kind->MinRewards() == max ? std::to_string(max)
                                                                    : std::to_string(out.kind->MinRewards()) +
                                                                          " to " + std::to_string(max)) +
                                     " rewards, got " + std::to_string(n));
  }
  request.erase("rewards");
  request.erase("from_job");
  request["rewards"] = resolved.rewards;
  RA_ASSIGN_OR_RETURN(auto config, out.kind->Normalize(request, limits));
  out.config = std::move(config);
  out.config["kind"] = kind;
  out.config["rewards"] = resolved.rewards;
  if (body.contains("from_job")) out.config["from_job"] = body["from_job"];
  // Every kind through the same caps, on the config it will run with.
  JobWork work;
  RA_TRY(out.kind->DeclareWork(out.config, work));
  RA_TRY(AdmitWork(work, limits, kind));
  out.config_text = DumpJson(out.config);
  out.config_hash = ConfigHash(out.config_text);
  out.reward_ids = std::move(resolved.ids);
  return out;
}

}  // namespace ra::service
