#include "service/http/router.h"

#include "common/check.h"

namespace ra::service {

std::vector<Router::Segment> Router::Compile(std::string_view pattern) {
  RA_CHECK(!pattern.empty() && pattern.front() == '/');
  std::vector<Segment> out;
  std::size_t i = 1;
  while (i <= pattern.size()) {
    const auto slash = pattern.find('/', i);
    const std::string_view seg = pattern.substr(i, slash == std::string_view::npos ? std::string_view::npos : slash - i);
    Segment s;
    const auto open = seg.find('{');
    if (open == std::string_view::npos) {
      s.literal = std::string(seg);
    } else {
      const auto close = seg.find('}', open);
      RA_CHECK_NE(close, std::string_view::npos);
      s.param = true;
      s.literal = std::string(seg.substr(0, open));
      s.name = std::string(seg.substr(open + 1, close - open - 1));
      s.suffix = std::string(seg.substr(close + 1));
    }
    out.push_back(std::move(s));
    if (slash == std::string_view::npos) break;
    i = slash + 1;
  }
  return out;
}

void Router::Add(std::string method, std::string pattern, RouteHandler handler, RouteOptions options) {
  for (const Route& r : routes_) RA_CHECK(!(r.method == method && r.pattern == pattern));
  compiled_.push_back(Compile(pattern));
  const int index = static_cast<int>(routes_.size());
  routes_.push_back({std::move(method), std::move(pattern), std::move(handler), options, index});
}

bool Router::MatchPath(const std::vector<Segment>& segs, std::string_view path,
                       std::map<std::string, std::string, std::less<>>* params) const {
  if (path.empty() || path.front() != '/') return false;
  std::size_t i = 1;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    if (i > path.size()) return false;
    const auto slash = path.find('/', i);
    const std::string_view seg = path.substr(i, slash == std::string_view::npos ? std::string_view::npos : slash - i);
    const Segment& s = segs[k];
    if (!s.param) {
      if (seg != s.literal) return false;
    } else {
      if (seg.size() <= s.literal.size() + s.suffix.size()) return false;
      if (seg.substr(0, s.literal.size()) != s.literal) return false;
      if (seg.substr(seg.size() - s.suffix.size()) != s.suffix) return false;
      if (params) {
        (*params)[s.name] = std::string(
            seg.substr(s.literal.size(), seg.size() - s.literal.size() - s.suffix.size()));
      }
    }
    const bool last = k + 1 == segs.size();
    if (last) return slash == std::string_view::npos;
    if (slash == std::string_view::npos) return false;
    i = slash + 1;
  }
  return false;
}

Router::Match Router::Find(HttpRequest& request) const {
  Match m;
  // HEAD is answered like GET (httplib strips the body).
  const std::string_view method = request.method == "HEAD" ? std::string_view("GET") : std::string_view(request.method);
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    if (!MatchPath(compiled_[i], request.path, nullptr)) continue;
    if (routes_[i].method == method) {
      request.path_params.clear();
      MatchPath(compiled_[i], request.path, &request.path_params);
      m.outcome = Outcome::kFound;
      m.route = &routes_[i];
      return m;
    }
    if (!m.allow.empty()) m.allow += ", ";
    m.allow += routes_[i].method;
    m.outcome = Outcome::kMethodNotAllowed;
  }
  return m;
}

}  // namespace ra::service
