#pragma once
// A Store is used by one thread at a time (hem_db), the server has a pool of worker threads:
// each request leases a Store and gives it back. SQLite's WAL lets the leased connections read
// concurrently; writers wait on the busy timeout.

#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "hem_db/store.hpp"

namespace hem::server {

class StorePool {
 public:
  explicit StorePool(std::filesystem::path path) : path_(std::move(path)) {
    idle_.push_back(std::make_unique<db::Store>(path_));  // migrates once, up front
  }

  class Lease {
   public:
    Lease(StorePool& pool, std::unique_ptr<db::Store> store)
        : pool_(pool), store_(std::move(store)) {}
    ~Lease() { pool_.give_back(std::move(store_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    db::Store& operator*() { return *store_; }
    db::Store* operator->() { return store_.get(); }

   private:
    StorePool& pool_;
    std::unique_ptr<db::Store> store_;
  };

  Lease lease() {
    {
      const std::lock_guard lock(mutex_);
      if (!idle_.empty()) {
        auto store = std::move(idle_.back());
        idle_.pop_back();
        return Lease(*this, std::move(store));
      }
    }
    return Lease(*this, std::make_unique<db::Store>(path_));
  }

 private:
  void give_back(std::unique_ptr<db::Store> store) {
    if (!store) return;
    const std::lock_guard lock(mutex_);
    idle_.push_back(std::move(store));
  }

  std::filesystem::path path_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<db::Store>> idle_;
};

}  // namespace hem::server
