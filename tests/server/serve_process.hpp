#pragma once
// `hem serve` in a process of its own on loopback (tests/server): for the tests that kill it
// (kill -9, as a crash or the OOM killer would) or run it under a memory limit.

#include <fcntl.h>
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hem_test.hpp"

extern char** environ;

namespace hem::test {

// `hem serve` as its own process, for a test that kills it or limits its memory: with
// `address_space_bytes`, it runs under that RLIMIT_AS (prlimit(1), util-linux), so that a request
// that would take more memory fails the server instead of the machine.
class ServeProcess {
 public:
  explicit ServeProcess(const std::filesystem::path& database,
                        std::optional<std::size_t> address_space_bytes = std::nullopt) {
    const auto log = test_dir() / "serve.err";
    std::filesystem::remove(log);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const std::string db = database.string();
    std::vector<std::string> args;
    if (address_space_bytes)
      args = {"/usr/bin/prlimit", "--as=" + std::to_string(*address_space_bytes)};
    for (const char* arg : {HEM_BINARY, "serve", "--port", "0", "--no-demo", "--db"})
      args.emplace_back(arg);
    args.push_back(db);
    std::vector<char*> argv;
    for (auto& arg : args)
      argv.push_back(arg.data());
    argv.push_back(nullptr);
    const int spawned = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) throw std::runtime_error("cannot start hem serve");
    // "hem serve: listening on http://127.0.0.1:PORT/ (db ...)"
    const std::string prefix = "listening on http://127.0.0.1:";
    for (int i = 0; i < 1000 && port_ == 0; ++i) {
      const std::string text = read_file(log);
      if (const auto at = text.find(prefix); at != std::string::npos)
        port_ = std::atoi(text.c_str() + at + prefix.size());
      if (port_ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (port_ == 0) {
      kill_hard();
      throw std::runtime_error("hem serve did not say its port: " + read_file(log));
    }
  }
  ~ServeProcess() { kill_hard(); }
  // Whether the process still runs (not ended by a crash or an allocation failure).
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == 0) return true;
    pid_ = -1;
    return false;
  }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  // kill -9: no destructor, no cleanup, as a crash or the OOM killer ends it.
  void kill_hard() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace hem::test
