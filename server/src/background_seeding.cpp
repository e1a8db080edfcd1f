#include "background_seeding.hpp"

#include <exception>

namespace hem::server::http {

BackgroundSeeding::~BackgroundSeeding() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void BackgroundSeeding::start(Work work, std::ostream* log) {
  running_ = true;
  thread_ = std::thread([this, work = std::move(work), log] {
    try {
      work(stop_, [this](int done, int total) {
        total_ = total;
        done_ = done;
      });
    } catch (const std::exception& e) {
      if (log != nullptr) *log << "hem serve: the demo data failed: " << e.what() << '\n';
    }
    running_ = false;
  });
}

std::optional<BackgroundSeeding::State> BackgroundSeeding::running() const {
  if (!running_) return std::nullopt;
  return State{done_.load(), total_.load()};
}

}  // namespace hem::server::http
