#pragma once
// httplib's Server with its connections handled by hem: a worker thread is busy only while a
// request is being read, served or written, never while a client is idle or slow.
//
// httplib 0.11 gives every accepted connection a worker for the connection's whole life and
// reads it with a buffer made anew for each request. So 100 clients sending their headers a
// byte at a time held the 64 workers and nobody else was served; pipelined requests beyond the
// first were lost with the discarded buffer; a Content-Length the client never sends held a
// worker for the whole read timeout. Here:
//  - each connection keeps one read buffer for its life (pipelined requests are all answered);
//  - a request is handed to httplib only when its line and headers are complete; until then,
//    and between keep-alive requests, the connection waits in one poller thread (poll(2)), not
//    in a worker, under a deadline: the request head within head_timeout of its first byte
//    (else 408), the next request within idle_timeout;
//  - connections are counted per client address and in all, and refused with 503 past a cap;
//    a client address holds at most max_workers_per_client workers at once (its other ready
//    connections wait in the poller), so that the others always find one;
//  - a head is taken apart by hem first (request_head.hpp): bad framing is refused and the
//    connection closed before httplib reads it, and httplib's Request gets the header values as
//    sent, not percent-decoded;
//  - a body is read only once its length fits in the server's body budget (body_budget.hpp),
//    else 503 at once;
//  - a body must arrive, and an answer be taken, at a minimum rate after a grace period: a slow
//    peer is dropped, not waited for; and at most max_stalled_transfers workers wait on a
//    stalled peer at once (peers from many addresses escape any per-client cap);
//  - after any answer with a status from 400 the connection closes (httplib kept it open and
//    took what was left of a refused request for the next one).
//
// Eigen stays out of this header (httplib.h defines the macro _res, docs/architecture.md).

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "body_budget.hpp"
#include "request_head.hpp"

namespace hem::server::http {

struct ConnectionLimits {
  // Workers serving requests at once.
  int threads = 64;
  // A request's line and headers must arrive within this time from their first byte (slow
  // headers are the cheapest way to hold a server: this bounds them), and be no larger than
  // max_head_bytes (431 beyond).
  std::chrono::milliseconds head_timeout{10'000};
  std::size_t max_head_bytes = 64 * 1024;
  // A keep-alive connection with no new request for this long is closed.
  std::chrono::milliseconds idle_timeout{5'000};
  // Each read of a body and each write of an answer must make progress within this time.
  std::chrono::milliseconds io_timeout{30'000};
  // A body, and an answer, must move at min_transfer_bytes_per_s on average from transfer_grace
  // after it began: a peer slower than that (a byte every 5 s, or reading nothing) is dropped.
  // 32 KiB/s is a poor mobile link's rate.
  std::chrono::milliseconds transfer_grace{10'000};
  std::size_t min_transfer_bytes_per_s = 32 * 1024;
  // A read or write that waits longer than stall_after on its peer is stalled while it goes
  // on; past max_stalled_transfers stalled at once, a transfer that stalls is dropped at once
  // (peers from many addresses, each slow, would otherwise hold every worker for the grace).
  std::chrono::milliseconds stall_after{1'000};
  int max_stalled_transfers = 32;
  // The largest body (413 beyond), and the bytes of bodies read at once in all (503 beyond).
  std::size_t max_body_bytes = std::size_t{64} << 20;
  std::size_t body_budget_bytes = std::size_t{128} << 20;
  HeadLimits head;
  // Requests served on one connection before it is closed.
  std::size_t max_requests_per_connection = 100;
  // Open connections per client address and in all (503 beyond): a browser opens 6, a load
  // test a few dozen.
  int max_connections_per_client = 128;
  int max_connections = 1000;
  // Workers one client address may hold at once (below `threads`: the others keep theirs).
  int max_workers_per_client = 32;
};

class ConnectionServer : public httplib::Server {
 public:
  explicit ConnectionServer(ConnectionLimits limits);
  ~ConnectionServer() override;
  ConnectionServer(const ConnectionServer&) = delete;
  ConnectionServer& operator=(const ConnectionServer&) = delete;

  const ConnectionLimits& limits() const { return limits_; }

  // Called from a handler (pre-routing or routed): the connection is closed after this answer,
  // whatever httplib would do (a body left unread must not be taken for the next request).
  // (httplib's post-routing handler is taken by this class for that after every refusal: do
  // not set another.)
  static void close_after_this_request();

  // Connections open now (for tests and logs).
  int open_connections() const;

  struct Connection;

 private:
  class Tasks;

  bool process_and_close_socket(socket_t sock) override;
  // Reads and serves requests of `connection` until it must wait for its client (then parks
  // it) or is done (then closes it). Runs on a worker.
  void serve(std::unique_ptr<Connection> connection);
  void park(std::unique_ptr<Connection> connection);
  void poll_parked();
  void stop_parking();
  void release(const std::string& client);
  // A worker for a connection of `client`, if it holds fewer than its cap (mutex_ held).
  bool take_worker_locked(const std::string& client);
  void return_worker(const std::string& client);
  // The request at the start of `c`'s buffer, whose head is whole: checked, then served by
  // httplib. Whether the connection may serve another.
  bool serve_request(Connection& c);

  struct ClientCounts {
    int connections = 0;
    int workers = 0;
  };

  ConnectionLimits limits_;
  BodyBudget body_budget_;
  std::atomic<int> stalled_transfers_{0};
  Tasks* tasks_ = nullptr;  // owned by httplib (new_task_queue) while listening

  mutable std::mutex mutex_;
  std::condition_variable parking_stopped_;
  std::map<std::string, ClientCounts> clients_;
  int connections_ = 0;
  int waiting_for_worker_ = 0;  // parked connections whose client holds all its workers
  std::vector<std::unique_ptr<Connection>> parked_;
  bool parking_ = false;
  int wake_read_ = -1;
  int wake_write_ = -1;
  std::thread poller_;
};

}  // namespace hem::server::http
