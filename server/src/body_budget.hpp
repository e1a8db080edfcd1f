#pragma once
// The bytes of request bodies the server holds at once, across all connections. httplib reads
// each body whole into memory (and a parse holds it again): ten concurrent uploads of 63 MiB
// took 1.2 GB, and a 1 GiB container died. A body is read only once its Content-Length is
// reserved here; a request whose body does not fit beside those in progress is refused at once
// (503 with Retry-After), before a byte of it is read.

#include <atomic>
#include <cstddef>
#include <optional>
#include <utility>

namespace hem::server::http {

class BodyBudget {
 public:
  explicit BodyBudget(std::size_t bytes) : free_(bytes) {}

  // Bytes of the budget taken until it goes.
  class Reservation {
   public:
    Reservation(BodyBudget& budget, std::size_t bytes) : budget_(&budget), bytes_(bytes) {}
    Reservation(Reservation&& other) noexcept
        : budget_(std::exchange(other.budget_, nullptr)), bytes_(other.bytes_) {}
    Reservation& operator=(Reservation&&) = delete;
    Reservation(const Reservation&) = delete;
    Reservation& operator=(const Reservation&) = delete;
    ~Reservation() {
      if (budget_ != nullptr) budget_->free_.fetch_add(bytes_);
    }

   private:
    BodyBudget* budget_;
    std::size_t bytes_;
  };

  // `bytes` taken from the budget, or nothing if fewer are free now.
  std::optional<Reservation> reserve(std::size_t bytes) {
    std::size_t free = free_.load();
    do {
      if (free < bytes) return std::nullopt;
    } while (!free_.compare_exchange_weak(free, free - bytes));
    return std::optional<Reservation>(std::in_place, *this, bytes);
  }

  std::size_t free_bytes() const { return free_.load(); }

 private:
  std::atomic<std::size_t> free_;
};

}  // namespace hem::server::http
