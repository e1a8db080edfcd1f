// Rig profiles (db/migrations/005_rig_profiles.sql) on a real file: stored and read back
// verbatim by name, replaced with their created time kept, one per name, deleted; and the
// migration that adds them to a database of version 4 keeps what it held.

#include <gtest/gtest.h>

#include <string>

#include "db_test_data.hpp"
#include "hem/support/error.hpp"
#include "hem_db/migrations.hpp"
#include "hem_db/store.hpp"
#include "hem_test.hpp"

namespace hem::db {
namespace {

// Text a round trip through anything but a TEXT column would change.
const std::string kProfileJson =
    "{\"name\":\"lab-rig-3\",\"kind\":\"frf\",\"delimiter\":\";\",\"note\":\"\xC2\xB5m, tan "
    "\xCE\xB4, \\\"quoted\\\"\\n\"}";

TEST(StoreRigProfiles, RoundTripByNameAcrossAReopen) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  Timestamp created;
  {
    Store store(path);
    EXPECT_TRUE(store.rig_profiles().empty());
    EXPECT_FALSE(store.find_rig_profile("lab-rig-3"));
    bool was_created = false;
    const RigProfileRecord put = store.put_rig_profile("lab-rig-3", kProfileJson, &was_created);
    EXPECT_TRUE(was_created);
    EXPECT_EQ(put.created_at, put.updated_at);
    created = put.created_at;
    ASSERT_TRUE(store.create_rig_profile("a-first-by-name", "{}"));
  }
  Store store(path);
  const auto all = store.rig_profiles();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].name, "a-first-by-name");  // by name
  EXPECT_EQ(all[1].name, "lab-rig-3");
  EXPECT_EQ(all[1].profile_json, kProfileJson);
  EXPECT_EQ(all[1].created_at, created);
  EXPECT_EQ(store.find_rig_profile("lab-rig-3")->profile_json, kProfileJson);
}

TEST(StoreRigProfiles, PutReplacesCreateRefusesATakenNameDeleteRemoves) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const RigProfileRecord first = store.put_rig_profile("lab-rig-3", "{\"v\":1}");
  bool was_created = true;
  const RigProfileRecord second = store.put_rig_profile("lab-rig-3", "{\"v\":2}", &was_created);
  EXPECT_FALSE(was_created);
  EXPECT_EQ(second.created_at, first.created_at);
  EXPECT_GE(second.updated_at, first.updated_at);
  EXPECT_EQ(store.find_rig_profile("lab-rig-3")->profile_json, "{\"v\":2}");
  EXPECT_EQ(store.find_rig_profile("lab-rig-3")->created_at, first.created_at);
  // A second create of the name stores nothing.
  EXPECT_FALSE(store.create_rig_profile("lab-rig-3", "{\"v\":3}"));
  EXPECT_EQ(store.find_rig_profile("lab-rig-3")->profile_json, "{\"v\":2}");
  EXPECT_EQ(store.rig_profiles().size(), 1u);
  // The schema refuses what the server never sends: an empty name or text.
  EXPECT_THROW(store.put_rig_profile("", "{}"), hem::InvalidInput);
  EXPECT_THROW(store.put_rig_profile("x", ""), hem::InvalidInput);
  EXPECT_THROW(store.put_rig_profile(std::string(65, 'a'), "{}"), hem::InvalidInput);
  store.delete_rig_profile("lab-rig-3");
  EXPECT_FALSE(store.find_rig_profile("lab-rig-3"));
  EXPECT_THROW(store.delete_rig_profile("lab-rig-3"), hem::NotFound);
}

TEST(StoreRigProfiles, TheMigrationKeepsAVersion4Database) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  Id sample = 0;
  {
    // A database as a hem of schema 4 left it: a sample with a run, no profiles table.
    Store store(path);
    sample = store.create_sample(test::awkward_sample()).id;
    store.add_run(sample, test::awkward_run(2, 8));
    store.connection().execute("DROP TABLE rig_profiles");
    store.connection().execute("PRAGMA user_version = 4");
  }
  Store store(path);  // applies 005_rig_profiles
  EXPECT_EQ(schema_version(store.connection()), embedded_migrations().back().version);
  ASSERT_EQ(store.runs_of_sample(sample).size(), 1u);
  EXPECT_EQ(store.run(store.runs_of_sample(sample)[0].id).dwells.size(), 2u);
  EXPECT_TRUE(store.rig_profiles().empty());
  store.put_rig_profile("lab-rig-3", kProfileJson);
  EXPECT_EQ(store.rig_profiles().size(), 1u);
}

}  // namespace
}  // namespace hem::db
