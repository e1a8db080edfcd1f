// Two connections (and threads) on one file in WAL mode: writers wait for each other (busy
// timeout) and readers see committed uploads whole.

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "db_test_data.hpp"
#include "hem_db/store.hpp"
#include "hem_test.hpp"

namespace {

using hem::db::Store;
using namespace hem::db::test;

TEST(Concurrency, TwoConnectionsSeeEachOthersCommits) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  Store writer(path);
  Store reader(path);
  const auto sample = writer.create_sample(awkward_sample());
  EXPECT_EQ(reader.sample(sample.id).name, sample.name);
  writer.add_run(sample.id, awkward_run(3, 8));
  EXPECT_EQ(reader.frf_points_of_sample(sample.id).size(), 3U);
}

TEST(Concurrency, ThreadsWriteAndReadOneFile) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  const auto sample_id = Store(path).create_sample(awkward_sample()).id;
  constexpr int kWriters = 3;
  constexpr int kRunsEach = 8;
  constexpr int kDwells = 5;
  std::atomic<int> failures{0};
  std::atomic<bool> writing{true};
  std::vector<std::thread> threads;
  for (int writer = 0; writer < kWriters; ++writer) {
    threads.emplace_back([&, writer] {
      try {
        Store store(path);  // one connection per thread
        for (int i = 0; i < kRunsEach; ++i) {
          store.add_run(sample_id, awkward_run(kDwells, 16, std::to_string(writer) + ".csv"));
          store.add_identification(sample_id, {"pim", "{}"});
        }
      } catch (const std::exception& error) {
        ADD_FAILURE() << "writer " << writer << ": " << error.what();
        ++failures;
      }
    });
  }
  std::thread reader([&] {
    try {
      Store store(path);
      while (writing) {
        // A run is seen with all its dwells or not at all.
        const auto points = store.frf_points_of_sample(sample_id);
        if (points.size() % kDwells != 0) {
          ADD_FAILURE() << points.size() << " points: a partial run was visible";
          ++failures;
        }
      }
    } catch (const std::exception& error) {
      ADD_FAILURE() << "reader: " << error.what();
      ++failures;
    }
  });
  for (auto& thread : threads)
    thread.join();
  writing = false;
  reader.join();
  EXPECT_EQ(failures, 0);
  Store store(path);
  EXPECT_EQ(store.runs_of_sample(sample_id).size(), std::size_t{kWriters * kRunsEach});
  EXPECT_EQ(store.frf_points_of_sample(sample_id).size(),
            std::size_t{kWriters * kRunsEach * kDwells});
  EXPECT_EQ(store.identifications_of_sample(sample_id).size(), std::size_t{kWriters * kRunsEach});
}

TEST(Concurrency, NewFileOpenedByManyThreadsIsMigratedOnce) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&] {
      try {
        Store store(path);
        store.create_sample(awkward_sample());
      } catch (const std::exception& error) {
        ADD_FAILURE() << error.what();
        ++failures;
      }
    });
  for (auto& thread : threads)
    thread.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(Store(path).list_samples().size(), 4U);
}

}  // namespace
