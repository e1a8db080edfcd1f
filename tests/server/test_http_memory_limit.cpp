// The memory budget (issue 29, items 1 and 7): `hem serve` under an address-space limit of
// 3 GiB (RLIMIT_AS; its 64 threads and their arenas reserve about 0.9 GiB idle) survives the
// requests that took a server's memory: 1000 overlapping ranges of a run with its signals (a
// multipart answer of gigabytes), a rig plan of 300 amplitudes by 10^6 frequencies (4.8 GB of
// plan), ten 63 MiB uploads at once (1.2 GB held). Each is answered, and health after them.
// Release builds only: the sanitizers reserve terabytes of address space.

#include <httplib.h>

#include <future>
#include <vector>

#include "http_test_server.hpp"
#include "serve_process.hpp"

namespace hem::server {

#if !HEM_TESTS_SANITIZED
TEST(HttpMemoryLimit, AServerUnder3GiBSurvivesTheRequestsThatTookItsMemory) {
  test::ServeProcess serve(test::scratch_dir() / "hem.sqlite", std::size_t{3} << 30);
  auto c = serve.client();
  const auto rig = c.Post("/api/rig", R"({"preset": "sample1", "protocol": "case1", "seed": 1})",
                          "application/json");
  ASSERT_TRUE(rig && rig->status == 201) << (rig ? rig->body : "no response");
  const std::string run = "/api/runs/" +
                          std::to_string(test::json_of(rig)["run"]["id"].get<long long>()) +
                          "?signals=1";
  const auto whole = c.Get(run);
  ASSERT_TRUE(whole && whole->status == 200);

  // 1000 ranges of the whole answer: refused before anything is made (at most 8 ranges).
  std::string ranges = "bytes=0-";
  for (int i = 1; i < 1000; ++i)
    ranges += ",0-";
  const auto ranged = c.Get(run, {{"Range", ranges}});
  ASSERT_TRUE(ranged) << "no answer to the ranges";
  EXPECT_EQ(ranged->status, 416);
  EXPECT_LT(ranged->body.size(), 1000u);

  // A plan too large to make is counted, not made.
  nlohmann::json plan = {{"preset", "sample1"}, {"protocol", "custom"}, {"freq_hz", "1:1000000:1"}};
  plan["amplitudes_mm"] = std::vector<double>(300, 0.5);
  const auto refused = c.Post("/api/rig", plan.dump(), "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 422) << refused->body;

  // Six uploads of 63 MiB at once (the issue's ten held 1.2 GB; six are past the 128 MiB body
  // budget as well): each answered (refused for now past the body budget, or read
  // and refused for what it holds), none left without an answer.
  const std::string sample =
      "/api/samples/" + std::to_string(test::json_of(rig)["sample"]["id"].get<long long>());
  const std::string body(63u << 20, '7');
  std::vector<std::future<int>> uploads;
  for (int i = 0; i < 6; ++i) {
    uploads.push_back(std::async(std::launch::async, [&] {
      auto client = serve.client();
      const auto r = client.Post(sample + "/runs?file_name=big.csv", body, "text/csv");
      return r ? r->status : 0;
    }));
  }
  int busy = 0;
  for (auto& upload : uploads) {
    const int status = upload.get();
    EXPECT_TRUE(status == 400 || status == 413 || status == 503) << status;
    busy += status == 503;
  }
  EXPECT_GE(busy, 1);  // the budget held some back

  const auto health = c.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_TRUE(serve.running());
}
#endif

}  // namespace hem::server
