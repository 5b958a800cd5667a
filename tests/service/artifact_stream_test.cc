// Artifacts are read from the store a range at a time and streamed to the client, so a
// download of a large model never holds the whole blob in the server's memory.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "service/store/store.h"
#include "tests/service/test_server.h"
#include "tests/service/test_util.h"

namespace ra::service {
namespace {

using testing::TempDir;

// Bytes no chunking bug can reproduce by accident (a shifted or repeated chunk differs).
std::string RandomBytes(std::size_t n) {
  std::mt19937_64 rng(42);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

// A finished job holding one artifact with `data`; returns {job id, artifact id}.
std::pair<std::string, std::string> StoreArtifact(const std::string& db, const std::string& data) {
  auto store = OpenSqliteStore(db);
  EXPECT_TRUE(store) << store.error().message;
  auto job = (*store)->InsertJob(NewJob{"job_stream1", "test", R"({"duration_ms":1})", "h-stream", {}, ""}, 10);
  EXPECT_TRUE(job);
  auto claimed = (*store)->ClaimNextJob();
  EXPECT_TRUE(claimed && claimed->has_value());
  JobOutcome out{JobState::kSucceeded, R"({"ok":true})", "", {}, ""};
  out.artifacts.push_back({"", "", "model.bin", "model", "application/octet-stream", 0, "", data});
  EXPECT_TRUE((*store)->FinishJob(job->id, out));
  auto arts = (*store)->ListArtifacts(job->id);
  EXPECT_TRUE(arts && arts->size() == 1);
  return {job->id, (*arts)[0].id};
}

TEST(ArtifactStream, StoreReadsAnyRangeAndShortensAtTheEnd) {
  TempDir dir;
  const std::string data = RandomBytes(5 * 1024 * 1024 + 123);
  const auto [job, id] = StoreArtifact(dir.File("s.db"), data);
  auto store = OpenSqliteStore(dir.File("s.db"));
  ASSERT_TRUE(store);
  auto info = (*store)->GetArtifactInfo(id);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->size, static_cast<std::int64_t>(data.size()));
  EXPECT_EQ(info->name, "model.bin");
  EXPECT_TRUE(info->data.empty());

  const auto size = static_cast<std::int64_t>(data.size());
  EXPECT_EQ(*(*store)->ReadArtifactRange(id, 0, 10), data.substr(0, 10));
  EXPECT_EQ(*(*store)->ReadArtifactRange(id, 1000003, 4096), data.substr(1000003, 4096));
  EXPECT_EQ(*(*store)->ReadArtifactRange(id, size - 5, 100), data.substr(data.size() - 5));
  EXPECT_EQ(*(*store)->ReadArtifactRange(id, size, 10), "");
  EXPECT_EQ(*(*store)->ReadArtifactRange(id, size + 100, 10), "");
  EXPECT_EQ(*(*store)->ReadArtifactRange(id, 7, 0), "");
  std::string joined;
  for (std::int64_t at = 0; at < size; at += 300000) joined += *(*store)->ReadArtifactRange(id, at, 300000);
  EXPECT_EQ(joined, data);

  auto missing = (*store)->ReadArtifactRange("art_0000000000000000", 0, 10);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().kind, ErrorKind::kNotFound);
  auto missing_info = (*store)->GetArtifactInfo("art_0000000000000000");
  ASSERT_FALSE(missing_info);
  EXPECT_EQ(missing_info.error().kind, ErrorKind::kNotFound);
}

TEST(ArtifactStream, HttpDownloadIsTheWholeArtifactByIdByNameAndByRange) {
  TempDir dir;
  const std::string db = dir.File("h.db");
  const std::string data = RandomBytes(3 * 1024 * 1024 + 7);  // several stream chunks
  const auto [job, id] = StoreArtifact(db, data);
  testing::TestServer server({}, db);
  auto c = server.Client();

  auto by_id = c.Get(("/v1/artifacts/" + id).c_str());
  ASSERT_TRUE(by_id);
  EXPECT_EQ(by_id->status, 200);
  EXPECT_EQ(by_id->get_header_value("Content-Length"), std::to_string(data.size()));
  EXPECT_EQ(by_id->get_header_value("Content-Type"), "application/octet-stream");
  EXPECT_EQ(by_id->get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_TRUE(by_id->body == data) << "streamed body differs (" << by_id->body.size() << " bytes)";

  auto by_name = c.Get(("/v1/jobs/" + job + "/artifacts/model.bin").c_str());
  ASSERT_TRUE(by_name);
  EXPECT_EQ(by_name->status, 200);
  EXPECT_TRUE(by_name->body == data);

  // A resumed download: one range from the middle.
  auto part = c.Get(("/v1/artifacts/" + id).c_str(), {{"Range", "bytes=1048570-1048589"}});
  ASSERT_TRUE(part);
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->body, data.substr(1048570, 20));

  // Generated answers are sent whole: a Range header on JSON once got a 200 with a slice.
  auto health = c.Get("/healthz", {{"Range", "bytes=0-5"}});
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_FALSE(health->has_header("Content-Range"));
  EXPECT_FALSE(testing::Json(health).is_discarded()) << health->body;

  auto missing = c.Get("/v1/artifacts/art_0000000000000000");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

}  // namespace
}  // namespace ra::service
