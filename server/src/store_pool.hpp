#pragma once
// A Store is used by one thread at a time (hem_db), the server has a pool of worker threads:
// each request leases a Store and gives it back. SQLite's WAL lets the leased connections read
// concurrently; writers wait on the busy timeout.
//
// The pool also counts the database's changes, so that what was computed from it can be reused
// until it changes (ResponseCache): generation() moves on
//  - when a lease that wrote ends (sqlite3_total_changes64 moved), which is before the handler
//    returns and so before its client hears of the write; every writer leases, so no handler can
//    forget to invalidate;
//  - when a lease starts on a Store that sees another connection's commit since it last looked
//    (PRAGMA data_version; another process on the same file, say);
//  - when a Store is opened (it has no past to compare with).
// Whatever a lease reads is current while generation() equals the lease's generation().

#include <sqlite3.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "hem_db/store.hpp"

namespace hem::server {

class StorePool {
 private:
  struct Pooled {
    explicit Pooled(const std::filesystem::path& path)
        : store(path), data_version(store.connection().prepare("PRAGMA data_version")) {
      last_data_version = read_data_version();
    }
    std::int64_t read_data_version() {
      data_version.reset();
      data_version.step();
      const std::int64_t v = data_version.column_int64(0);
      data_version.reset();  // ends the read transaction of the pragma
      return v;
    }
    std::int64_t total_changes() { return sqlite3_total_changes64(store.connection().handle()); }
    db::Store store;
    db::Statement data_version;
    std::int64_t last_data_version = 0;
  };

 public:
  explicit StorePool(std::filesystem::path path) : path_(std::move(path)) {
    idle_.push_back(std::make_unique<Pooled>(path_));  // migrates once, up front
  }

  class Lease {
   public:
    Lease(StorePool& pool, std::unique_ptr<Pooled> pooled)
        : pool_(pool),
          pooled_(std::move(pooled)),
          changes_at_start_(pooled_->total_changes()),
          generation_(pool.generation()) {}
    ~Lease() { pool_.give_back(std::move(pooled_), changes_at_start_); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    db::Store& operator*() { return pooled_->store; }
    db::Store* operator->() { return &pooled_->store; }
    // The pool's generation when the lease started, after its check for others' commits.
    std::uint64_t generation() const { return generation_; }

   private:
    StorePool& pool_;
    std::unique_ptr<Pooled> pooled_;
    std::int64_t changes_at_start_;
    std::uint64_t generation_;
  };

  Lease lease() {
    std::unique_ptr<Pooled> pooled;
    {
      const std::lock_guard lock(mutex_);
      if (!idle_.empty()) {
        pooled = std::move(idle_.back());
        idle_.pop_back();
      }
    }
    if (pooled) {
      const std::int64_t version = pooled->read_data_version();
      if (version != pooled->last_data_version) {
        pooled->last_data_version = version;
        ++generation_;
      }
    } else {
      pooled = std::make_unique<Pooled>(path_);
      ++generation_;
    }
    return Lease(*this, std::move(pooled));
  }

  std::uint64_t generation() const { return generation_.load(); }

 private:
  void give_back(std::unique_ptr<Pooled> pooled, std::int64_t changes_at_start) {
    if (!pooled) return;
    const bool wrote = pooled->total_changes() != changes_at_start;
    const std::lock_guard lock(mutex_);
    if (wrote) {
      // The idle Stores would each see this commit as another connection's at their next lease
      // and move the generation again for nothing: they look now, and the generation moves
      // after, so that a commit of another process they take in on the way is covered too.
      for (auto& idle : idle_)
        idle->last_data_version = idle->read_data_version();
      ++generation_;
    }
    idle_.push_back(std::move(pooled));
  }

  std::filesystem::path path_;
  std::atomic<std::uint64_t> generation_{0};
  std::mutex mutex_;
  std::vector<std::unique_ptr<Pooled>> idle_;
};

}  // namespace hem::server
