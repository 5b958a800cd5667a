// The request pipeline at the HTTP boundary, without a server: a handler that throws is
// answered 500 with the request id and counted in /metrics.
#include "service/http/request_pipeline.h"

#include <atomic>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ra::service {
namespace {

TEST(RequestPipeline, HandlerExceptionIsA500WithTheRequestIdAndIsCounted) {
  Router router;
  router.Add("GET", "/boom", [](const HttpRequest&) -> HttpResponse { throw std::runtime_error("kaboom"); });
  Metrics metrics;
  RequestPipeline pipeline(router, metrics, "", 1 << 20,
                           OriginPolicy("127.0.0.1", std::make_shared<const std::atomic<int>>(0)));
  HttpRequest req;
  req.method = "GET";
  req.path = "/boom";
  req.headers = {{"x-request-id", "req-42"}};
  const HttpResponse r = pipeline.Handle(req);
  EXPECT_EQ(r.status, 500);
  EXPECT_NE(r.body.find("\"code\":\"internal\""), std::string::npos) << r.body;
  EXPECT_NE(r.body.find("\"request_id\":\"req-42\""), std::string::npos) << r.body;
  EXPECT_NE(metrics.Render({}, 0).find("ra_http_handler_exceptions_total 1"), std::string::npos);
}

}  // namespace
}  // namespace ra::service
