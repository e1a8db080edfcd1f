#pragma once
// Bodies of the read endpoints that cost the most to make (a sample's FRF points as JSON: a
// query and 60 kB of text; its plots: fixed points, model and SVG, about 1.5 ms), kept until the
// database changes. Each body is stored with the StorePool generation of the lease it was read
// under and served only to leases of that same generation, so any write, through any handler or
// another process, retires it (store_pool.hpp says when the generation moves). Bounded: past
// max_bytes the least recently used bodies go; bodies of an older generation go as soon as a
// newer one is stored, since no new lease can ask for them.

#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace hem::server {

class ResponseCache {
 public:
  using Body = std::shared_ptr<const std::string>;

  explicit ResponseCache(std::size_t max_bytes = std::size_t{64} << 20) : max_bytes_(max_bytes) {}

  // The body of `key` made at `generation`, else what make() returns, kept for the next caller.
  // Two callers that miss at once both make it (the cache never waits on a caller's work).
  template <class Make>
  Body get_or_make(const std::string& key, std::uint64_t generation, Make&& make) {
    if (Body hit = find(key, generation)) return hit;
    Body body = std::make_shared<const std::string>(make());
    insert(key, generation, body);
    return body;
  }

  Body find(const std::string& key, std::uint64_t generation) {
    const std::lock_guard lock(mutex_);
    const auto it = entries_.find(key);
    if (it == entries_.end() || it->second.generation != generation) return nullptr;
    lru_.splice(lru_.begin(), lru_, it->second.lru);
    return it->second.body;
  }

  void insert(const std::string& key, std::uint64_t generation, Body body) {
    const std::lock_guard lock(mutex_);
    if (generation < newest_generation_ || body->size() > max_bytes_) return;
    if (generation > newest_generation_) {
      entries_.clear();
      lru_.clear();
      bytes_ = 0;
      newest_generation_ = generation;
    }
    if (const auto it = entries_.find(key); it != entries_.end()) erase(it);
    lru_.push_front(key);
    bytes_ += body->size();
    entries_.emplace(key, Entry{generation, std::move(body), lru_.begin()});
    while (bytes_ > max_bytes_)
      erase(entries_.find(lru_.back()));
  }

  std::size_t bytes() const {
    const std::lock_guard lock(mutex_);
    return bytes_;
  }

 private:
  struct Entry {
    std::uint64_t generation;
    Body body;
    std::list<std::string>::iterator lru;
  };
  void erase(std::unordered_map<std::string, Entry>::iterator it) {
    bytes_ -= it->second.body->size();
    lru_.erase(it->second.lru);
    entries_.erase(it);
  }

  const std::size_t max_bytes_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Entry> entries_;
  std::list<std::string> lru_;  // most recently used first
  std::size_t bytes_ = 0;
  std::uint64_t newest_generation_ = 0;
};

}  // namespace hem::server
