// The thread pool: every index run once, results by index the same for any thread count,
// nested loops that finish, the lowest index's exception, and the thread count's checks.

#include "hem/support/thread_pool.hpp"

#include <atomic>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

// A value that depends on its index through enough floating-point work to differ in its last
// bits if it were summed in another order.
double work(std::size_t i) {
  double x = 1.0 + 1e-3 * static_cast<double>(i);
  for (int k = 0; k < 2000; ++k)
    x = x + std::sin(x) * 1e-3 / (1.0 + x * x);
  return x;
}

TEST(ThreadPool, RunsEveryIndexOnce) {
  for (const unsigned threads : {1u, 2u, 5u}) {
    ThreadPool pool(threads);
    std::vector<std::atomic<int>> count(1000);
    pool.parallel_for(count.size(), [&](std::size_t i) { count[i].fetch_add(1); });
    for (std::size_t i = 0; i < count.size(); ++i)
      ASSERT_EQ(count[i].load(), 1) << "index " << i << " with " << threads << " threads";
    pool.parallel_for(0, [](std::size_t) { FAIL() << "no index in an empty loop"; });
  }
}

TEST(ThreadPool, ResultsBitwiseTheSameForOneAndTwoThreads) {
  const auto run = [](unsigned threads) {
    ThreadPool pool(threads);
    std::vector<double> out(257);
    pool.parallel_for(out.size(), [&](std::size_t i) { out[i] = work(i); });
    return out;
  };
  const auto one = run(1), two = run(2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(one[i]), std::bit_cast<std::uint64_t>(two[i])) << i;
}

TEST(ThreadPool, NestedLoopsFinish) {
  // Every outer index runs an inner loop on the same pool, three levels deep, on fewer
  // threads than loops: a pool that waited for a busy thread would hang here.
  for (const unsigned threads : {2u, 3u}) {
    ThreadPool pool(threads);
    std::vector<double> out(6 * 5 * 4, 0.0);
    pool.parallel_for(6, [&](std::size_t i) {
      pool.parallel_for(5, [&](std::size_t j) {
        pool.parallel_for(4, [&](std::size_t k) { out[(i * 5 + j) * 4 + k] = work(i + j + k); });
      });
    });
    for (std::size_t i = 0; i < 6; ++i) {
      for (std::size_t j = 0; j < 5; ++j) {
        for (std::size_t k = 0; k < 4; ++k)
          ASSERT_EQ(out[(i * 5 + j) * 4 + k], work(i + j + k));
      }
    }
  }
}

TEST(ThreadPool, RethrowsTheLowestIndexsException) {
  for (const unsigned threads : {1u, 2u, 4u}) {
    ThreadPool pool(threads);
    std::vector<int> ran(100, 0);
    try {
      pool.parallel_for(ran.size(), [&](std::size_t i) {
        ran[i] = 1;
        if (i == 7 || i == 3 || i == 60) throw std::runtime_error(std::to_string(i));
      });
      FAIL() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "3") << threads << " threads";
    }
    // Every index below the first failure ran, as in a serial loop.
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_EQ(ran[i], 1) << i;
  }
}

TEST(ThreadPool, RefusesABadThreadCount) {
  EXPECT_THROW(ThreadPool(0), InvalidInput);
  EXPECT_THROW(set_thread_count(0), InvalidInput);
  EXPECT_THROW(set_thread_count(5000), InvalidInput);
  const char* before = std::getenv("HEM_THREADS");
  const std::string saved = before ? before : "";
  ::setenv("HEM_THREADS", "3", 1);
  EXPECT_EQ(default_thread_count(), 3u);
  for (const char* bad : {"0", "two", "2x", "", "-1", "99999"}) {
    ::setenv("HEM_THREADS", bad, 1);
    try {
      (void)default_thread_count();
      ADD_FAILURE() << "HEM_THREADS='" << bad << "' accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("HEM_THREADS"), std::string::npos) << e.what();
    }
  }
  if (before) {
    ::setenv("HEM_THREADS", saved.c_str(), 1);
  } else {
    ::unsetenv("HEM_THREADS");
  }
  EXPECT_GE(default_thread_count(), 1u);
}

TEST(ThreadPool, ProcessPoolIsResized) {
  set_thread_count(2);
  EXPECT_EQ(thread_pool().threads(), 2u);
  set_thread_count(1);
  EXPECT_EQ(thread_pool().threads(), 1u);
  std::vector<double> out(10);
  parallel_for(out.size(), [&](std::size_t i) { out[i] = work(i); });
  EXPECT_EQ(out[9], work(9));
}

}  // namespace
}  // namespace hem
