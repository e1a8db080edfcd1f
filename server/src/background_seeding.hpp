#pragma once
// Internal to the HTTP server: the demo data made in the background, so that `hem serve`
// answers from its first second (a container's health check, a user's first click) while the
// virtual rig runs; GET /api/health tells how far it is, and the dashboard shows the samples as
// they are stored.

#include <atomic>
#include <functional>
#include <optional>
#include <ostream>
#include <thread>

namespace hem::server::http {

class BackgroundSeeding {
 public:
  // work(stop, progress): stops early when `stop` is set; calls progress(done, total).
  using Progress = std::function<void(int done, int total)>;
  using Work = std::function<void(const std::atomic<bool>& stop, const Progress& progress)>;

  BackgroundSeeding() = default;
  BackgroundSeeding(const BackgroundSeeding&) = delete;
  BackgroundSeeding& operator=(const BackgroundSeeding&) = delete;
  // Asks the work to stop after the sample it is making, and waits for it.
  ~BackgroundSeeding();

  // Runs `work` on a thread of its own; a failure is written to `log`, not thrown.
  void start(Work work, std::ostream* log);

  struct State {
    int done = 0;
    int total = 0;
  };
  // While the work runs: how far it is.
  std::optional<State> running() const;

 private:
  std::atomic<bool> stop_{false}, running_{false};
  std::atomic<int> done_{0}, total_{0};
  std::thread thread_;
};

}  // namespace hem::server::http
