#include "service/wire/job_view.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

namespace ra::service {
namespace {

// Our ids, kinds and timestamps are plain ASCII without quotes; quoted via the JSON
// library anyway so that nothing odd in a store written by someone else can break out.
std::string Quoted(const std::string& s) {
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string OrNull(const std::string& s) { return s.empty() ? "null" : Quoted(s); }

}  // namespace

std::string JobJson(const JobRecord& job, const JobViewOptions& options) {
  std::string out;
  out.reserve(256 + (options.config ? job.config_json.size() : 0) +
              (options.result ? job.result_json.size() + job.error_json.size() : 0));
  out += "{\"id\":" + Quoted(job.id);
  out += ",\"kind\":" + Quoted(job.kind);
  out += ",\"state\":\"";
  out += JobStateName(job.state);
  out += "\",\"progress\":" + fmt::format("{}", job.progress);
  out += ",\"eta_s\":" + (job.eta_s ? fmt::format("{:.3f}", *job.eta_s) : std::string("null"));
  out += ",\"created_at\":" + OrNull(job.created_at);
  out += ",\"started_at\":" + OrNull(job.started_at);
  out += ",\"finished_at\":" + OrNull(job.finished_at);
  out += ",\"attempts\":" + std::to_string(job.attempts);
  out += ",\"crashes\":" + std::to_string(job.crashes);
  out += ",\"cancel_requested\":";
  out += job.cancel_requested ? "true" : "false";
  out += ",\"pinned\":";
  out += job.pinned ? "true" : "false";
  if (options.config) out += ",\"config\":" + (job.config_json.empty() ? std::string("null") : job.config_json);
  if (options.result) {
    out += ",\"result\":" + (job.result_json.empty() ? std::string("null") : job.result_json);
    out += ",\"error\":" + (job.error_json.empty() ? std::string("null") : job.error_json);
  }
  if (options.cached) out += ",\"cached\":true";
  out += ",\"links\":{\"self\":\"/v1/jobs/" + job.id + "\",\"artifacts\":\"/v1/jobs/" + job.id +
         "/artifacts\",\"cancel\":\"/v1/jobs/" + job.id + "/cancel\"}}";
  return out;
}

}  // namespace ra::service
