// Job records (db/migrations/004_jobs.sql) on a real file: ids never given twice (not after a
// prune, not after a reopen), the unfinished jobs of a stopped server failed at once.

#include <gtest/gtest.h>

#include "db_test_data.hpp"
#include "hem_db/store.hpp"
#include "hem_test.hpp"

namespace hem::db {
namespace {

TEST(StoreJobs, IdsAreNeverGivenTwice) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  Id last = 0;
  {
    Store store(path);
    const Id sample = store.create_sample(test::awkward_sample()).id;
    for (int i = 0; i < 3; ++i) {
      const JobRecord job = store.add_job(sample, "diagnosis");
      EXPECT_GT(job.id, last);
      EXPECT_EQ(job.status, JobStatus::queued);
      last = job.id;
      JobUpdate done;
      done.status = JobStatus::done;
      done.progress = 1;
      EXPECT_TRUE(store.update_job(job.id, done));
    }
    store.prune_finished_jobs(0);  // the newest row goes too
    EXPECT_THROW((void)store.job(last), NotFound);
  }
  Store reopened(path);
  const JobRecord next = reopened.add_job(reopened.list_samples().front().sample.id, "diagnosis");
  EXPECT_GT(next.id, last);
}

TEST(StoreJobs, UnfinishedJobsFailWithTheReasonGiven) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const Id sample = store.create_sample(test::awkward_sample()).id;
  const Id queued = store.add_job(sample, "diagnosis").id;
  const Id running = store.add_job(sample, "diagnosis").id;
  const Id done = store.add_job(sample, "diagnosis").id;
  JobUpdate update;
  update.progress = 0.4;
  update.stage = "fitting";
  ASSERT_TRUE(store.update_job(running, update));
  update.status = JobStatus::done;
  ASSERT_TRUE(store.update_job(done, update));
  EXPECT_EQ(store.fail_unfinished_jobs("interrupted", "the server stopped"), 2);
  for (const Id id : {queued, running}) {
    const JobRecord job = store.job(id);
    EXPECT_EQ(job.status, JobStatus::failed);
    EXPECT_EQ(job.error_code, "interrupted");
    EXPECT_EQ(job.error_message, "the server stopped");
  }
  EXPECT_EQ(store.job(running).stage, "fitting");
  EXPECT_EQ(store.job(done).status, JobStatus::done);
  EXPECT_FALSE(store.update_job(done + 100, update));
  // A job goes with its sample.
  store.delete_sample(sample);
  EXPECT_THROW((void)store.job(done), NotFound);
}

}  // namespace
}  // namespace hem::db
