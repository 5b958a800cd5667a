// D6 of the attack run at be1411a (rows RG-2, RG-3, RG-4, RG-7) and the Range table
// RG-1…RG-16 of docs/service.md ("Range requests"): each row once against the decision
// function and once over HTTP on a streamed artifact of a throw-away store.
#include <random>
#include <string_view>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "service/http/byte_range.h"
#include "service/store/store.h"
#include "tests/service/raw_http.h"
#include "tests/service/test_server.h"
#include "tests/service/test_util.h"

namespace ra::service {
namespace {

using Kind = RangeDecision::Kind;

// Larger than one stream chunk (256 KiB), so offsets past the first chunk are exercised.
constexpr std::uint64_t kLen = 549574;  // the findings' artifact size

std::string Bytes(std::size_t n) {
  std::mt19937_64 rng(7);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

std::string Repeat(const std::string& spec, int n) {
  std::string out = "bytes=";
  for (int i = 0; i < n; ++i) out += (i ? "," : "") + spec;
  return out;
}

const std::string kHuge = "99999999999999999999999999999";

struct Row {
  const char* id;
  std::string range;
  Kind kind;
  std::uint64_t first = 0, length = 0;
};

std::vector<Row> Rows() {
  return {
      {"RG-1 single range", "bytes=0-99", Kind::kPartial, 0, 100},
      {"RG-1 single range past the first chunk", "bytes=300000-300009", Kind::kPartial, 300000, 10},
      {"RG-2 1000 x 0-0 (multi-range)", Repeat("0-0", 1000), Kind::kWhole},
      {"RG-3 1000 x 0- (multi-range, open ends)", Repeat("0-", 1000), Kind::kWhole},
      {"RG-4 first past the end", "bytes=999999999-", Kind::kUnsatisfiable},
      {"RG-5 suffix", "bytes=-100", Kind::kPartial, kLen - 100, 100},
      {"RG-5 suffix longer than the artifact", "bytes=-9999999", Kind::kPartial, 0, kLen},
      {"RG-6 open end", "bytes=100-", Kind::kPartial, 100, kLen - 100},
      {"RG-7 zero suffix", "bytes=-0", Kind::kUnsatisfiable},
      {"RG-8 first at the length", "bytes=" + std::to_string(kLen) + "-", Kind::kUnsatisfiable},
      {"RG-8 last past the end is clamped", "bytes=549570-999999999", Kind::kPartial, 549570, 4},
      {"RG-9 overlapping ranges", "bytes=0-10,5-15", Kind::kWhole},
      {"RG-10 huge last", "bytes=0-" + kHuge, Kind::kPartial, 0, kLen},
      {"RG-10 huge first", "bytes=" + kHuge + "-", Kind::kUnsatisfiable},
      {"RG-10 huge suffix", "bytes=-" + kHuge, Kind::kPartial, 0, kLen},
      {"RG-11 inverted", "bytes=10-5", Kind::kWhole},
      {"RG-12 malformed: letters", "bytes=abc", Kind::kWhole},
      {"RG-12 malformed: two dashes", "bytes=1-2-3", Kind::kWhole},
      {"RG-12 malformed: bare dash", "bytes=-", Kind::kWhole},
      {"RG-12 malformed: empty set", "bytes=", Kind::kWhole},
      {"RG-12 malformed: sign", "bytes=+1-2", Kind::kWhole},
      {"RG-12 malformed: negative", "bytes=-5-10", Kind::kWhole},
      {"RG-14 another unit", "items=0-5", Kind::kWhole},
      {"RG-14 unit is case-insensitive", "BYTES=0-4", Kind::kPartial, 0, 5},
      {"RG-15 whitespace around elements, empty elements", "bytes= 0-4 , ", Kind::kPartial, 0, 5},
      {"RG-15 whitespace inside a range", "bytes=0 - 4", Kind::kWhole},
  };
}

TEST(EdgeRange, EveryRowOfTheTableIsDecidedPerRfc9110) {
  for (const Row& row : Rows()) {
    const RangeDecision d = DecideRange(row.range, 1, kLen);
    EXPECT_EQ(d.kind, row.kind) << row.id;
    if (row.kind == Kind::kPartial) {
      EXPECT_EQ(d.first, row.first) << row.id;
      EXPECT_EQ(d.length, row.length) << row.id;
      EXPECT_LE(d.first + d.length, kLen) << row.id;
    }
  }
  // RG-15 two Range fields: ignored. RG-16 If-Range.
  EXPECT_EQ(DecideRange("bytes=0-4", 2, kLen).kind, Kind::kWhole);
  EXPECT_EQ(DecideRange("bytes=0-4", 1, kLen, "\"art_1\"", "\"art_1\"").kind, Kind::kPartial);
  EXPECT_EQ(DecideRange("bytes=0-4", 1, kLen, "\"art_2\"", "\"art_1\"").kind, Kind::kWhole);
  EXPECT_EQ(DecideRange("bytes=0-4", 1, kLen, "Tue, 15 Nov 1994 08:12:31 GMT", "\"art_1\"").kind, Kind::kWhole);
  // An empty artifact satisfies no range.
  EXPECT_EQ(DecideRange("bytes=0-", 1, 0).kind, Kind::kUnsatisfiable);
  EXPECT_EQ(DecideRange("bytes=-5", 1, 0).kind, Kind::kUnsatisfiable);
  EXPECT_EQ(DecideRange(std::nullopt, 0, kLen).kind, Kind::kWhole);
}

class EdgeRangeHttp : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = Bytes(kLen);
    const std::string db = dir_.File("range.db");
    {
      auto store = OpenSqliteStore(db);
      ASSERT_TRUE(store) << store.error().message;
      auto job = (*store)->InsertJob(NewJob{"job_range1", "test", R"({"duration_ms":1})", "h-range", {}, ""}, 10);
      ASSERT_TRUE(job);
      auto claimed = (*store)->ClaimNextJob();
      ASSERT_TRUE(claimed && claimed->has_value());
      JobOutcome out{JobState::kSucceeded, R"({"ok":true})", "", {}, ""};
      out.artifacts.push_back({"", "", "blob.bin", "model", "application/octet-stream", 0, "", data_});
      ASSERT_TRUE((*store)->FinishJob(job->id, out));
      auto arts = (*store)->ListArtifacts(job->id);
      ASSERT_TRUE(arts && arts->size() == 1);
      path_ = "/v1/artifacts/" + (*arts)[0].id;
      etag_ = "\"" + (*arts)[0].id + "\"";
    }
    server_ = std::make_unique<testing::TestServer>(testing::TestServerOptions{}, db);
  }

  std::string HostLine() const { return "Host: 127.0.0.1:" + std::to_string(server_->port()) + "\r\n"; }

  httplib::Result Get(const httplib::Headers& headers) {
    auto c = server_->Client();
    c.set_read_timeout(10, 0);
    return c.Get(path_, headers);
  }

  // Asserts the answer the table's row asks for.
  void Expect(const Row& row, const httplib::Result& r) {
    ASSERT_TRUE(r) << row.id;
    switch (row.kind) {
      case Kind::kWhole:
        EXPECT_EQ(r->status, 200) << row.id;
        EXPECT_FALSE(r->has_header("Content-Range")) << row.id;
        EXPECT_EQ(r->get_header_value("Content-Length"), std::to_string(kLen)) << row.id;
        EXPECT_TRUE(r->body == data_) << row.id << ": " << r->body.size() << " bytes";  // never amplified
        break;
      case Kind::kPartial:
        EXPECT_EQ(r->status, 206) << row.id;
        EXPECT_EQ(r->get_header_value("Content-Range"),
                  "bytes " + std::to_string(row.first) + "-" + std::to_string(row.first + row.length - 1) + "/" +
                      std::to_string(kLen))
            << row.id;
        EXPECT_EQ(r->get_header_value("Content-Length"), std::to_string(row.length)) << row.id;
        EXPECT_TRUE(r->body == data_.substr(row.first, row.length)) << row.id;
        break;
      case Kind::kUnsatisfiable:
        EXPECT_EQ(r->status, 416) << row.id;
        EXPECT_EQ(r->get_header_value("Content-Range"), "bytes */" + std::to_string(kLen)) << row.id;
        EXPECT_EQ(r->get_header_value("Content-Length"), std::to_string(r->body.size())) << row.id;
        EXPECT_NE(r->body.find("range_not_satisfiable"), std::string::npos) << row.id;
        EXPECT_EQ(r->get_header_value("Cache-Control"), "no-store") << row.id;
        break;
    }
  }

  testing::TempDir dir_;
  std::string data_, path_, etag_;
  std::unique_ptr<testing::TestServer> server_;
};

// One test per row RG-1…RG-16: the row's variants, decided and then answered over HTTP.
class EdgeRangeRow : public EdgeRangeHttp, public ::testing::WithParamInterface<int> {};

TEST_P(EdgeRangeRow, AnswersPerTheTable) {
  const std::string prefix = "RG-" + std::to_string(GetParam()) + " ";
  int variants = 0;
  for (const Row& row : Rows()) {
    if (!std::string_view(row.id).starts_with(prefix)) continue;
    ++variants;
    EXPECT_EQ(DecideRange(row.range, 1, kLen).kind, row.kind) << row.id;
    Expect(row, Get({{"Range", row.range}}));
  }
  switch (GetParam()) {
    case 13: {  // generated answers ignore Range
      auto c = server_->Client();
      auto health = c.Get("/healthz", {{"Range", "bytes=0-5"}});
      ASSERT_TRUE(health);
      EXPECT_EQ(health->status, 200);
      EXPECT_FALSE(health->has_header("Content-Range"));
      EXPECT_FALSE(testing::Json(health).is_discarded()) << health->body;
      auto jobs = c.Get("/v1/jobs", {{"Range", "bytes=999999999-"}});
      ASSERT_TRUE(jobs);
      EXPECT_EQ(jobs->status, 200);
      EXPECT_FALSE(jobs->has_header("Content-Range"));
      ++variants;
      break;
    }
    case 15: {  // two Range fields: ignored
      testing::RawConnection raw(server_->port());
      ASSERT_TRUE(raw.ok());
      ASSERT_TRUE(raw.Send("GET " + path_ + " HTTP/1.1\r\n" + HostLine() + "Range: bytes=0-4\r\nRange: bytes=5-9\r\n\r\n"));
      const std::string r = raw.Receive(5000);
      EXPECT_EQ(testing::RawConnection::Status(r), 200) << r.substr(0, 300);
      EXPECT_EQ(r.find("Content-Range"), std::string::npos);
      EXPECT_EQ(DecideRange("bytes=0-4", 2, kLen).kind, Kind::kWhole);
      ++variants;
      break;
    }
    case 16: {  // If-Range against the artifact's strong ETag
      auto whole = Get({});
      ASSERT_TRUE(whole);
      EXPECT_EQ(whole->get_header_value("ETag"), etag_);
      EXPECT_EQ(whole->get_header_value("Accept-Ranges"), "bytes");
      Expect({"RG-16 If-Range matches", "bytes=10-19", Kind::kPartial, 10, 10},
             Get({{"Range", "bytes=10-19"}, {"If-Range", etag_}}));
      Expect({"RG-16 If-Range names another", "bytes=10-19", Kind::kWhole},
             Get({{"Range", "bytes=10-19"}, {"If-Range", "\"art_other\""}}));
      Expect({"RG-16 If-Range is a date", "bytes=10-19", Kind::kWhole},
             Get({{"Range", "bytes=10-19"}, {"If-Range", "Tue, 15 Nov 1994 08:12:31 GMT"}}));
      ++variants;
      break;
    }
    default:
      break;
  }
  EXPECT_GT(variants, 0) << "row " << GetParam() << " has no case";
}

INSTANTIATE_TEST_SUITE_P(Rows, EdgeRangeRow, ::testing::Range(1, 17),
                         [](const ::testing::TestParamInfo<int>& info) { return "RG" + std::to_string(info.param); });

TEST_F(EdgeRangeHttp, RG4_PastTheEndIs416AtOnceAndTheConnectionStaysUsable) {
  testing::RawConnection raw(server_->port());
  ASSERT_TRUE(raw.ok());
  const std::string head = "GET " + path_ + " HTTP/1.1\r\n" + HostLine() + "Range: bytes=999999999-\r\n\r\n";
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(raw.Send(head));
  const std::string first = raw.Receive(3000);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_EQ(testing::RawConnection::Status(first), 416) << first;
  EXPECT_NE(first.find("Content-Range: bytes */549574"), std::string::npos) << first;
  // Keep-alive: the next request on the same connection is answered.
  ASSERT_TRUE(raw.Send("GET /healthz HTTP/1.1\r\n" + HostLine() + "\r\n"));
  EXPECT_EQ(testing::RawConnection::Status(raw.Receive(3000)), 200);
}

TEST_F(EdgeRangeHttp, RG2_RG3_MultiRangeIsTheWhole200NeverAZeroTotal) {
  for (const std::string spec : {"0-0", "0-"}) {
    auto r = Get({{"Range", Repeat(spec, 1000)}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << spec;
    EXPECT_EQ(r->body.find("/0\r\n"), std::string::npos);
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/octet-stream");
    EXPECT_EQ(r->body.size(), kLen);
  }
}

TEST_F(EdgeRangeHttp, RG7_ZeroSuffixIs416) { Expect({"RG-7", "bytes=-0", Kind::kUnsatisfiable}, Get({{"Range", "bytes=-0"}})); }

}  // namespace
}  // namespace ra::service
