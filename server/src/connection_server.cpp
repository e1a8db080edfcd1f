#include "connection_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <strings.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <nlohmann/json.hpp>
#include <string_view>
#include <variant>

namespace hem::server::http {

using Clock = std::chrono::steady_clock;

namespace {

// The connection whose request this worker serves, for close_after_this_request().
thread_local ConnectionServer::Connection* current_connection = nullptr;

int milliseconds_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::clamp<long long>(left.count(), 0, 1'000'000));
}

// poll(2) for one socket, restarted on EINTR; > 0 ready, 0 timed out, < 0 error.
int wait_for(int sock, short events, int timeout_ms) {
  pollfd fd{sock, events, 0};
  for (;;) {
    const int n = ::poll(&fd, 1, timeout_ms);
    if (n >= 0 || errno != EINTR) return n;
  }
}

void address_and_port(int sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  const int result = peer ? ::getpeername(sock, reinterpret_cast<sockaddr*>(&address), &length)
                          : ::getsockname(sock, reinterpret_cast<sockaddr*>(&address), &length);
  if (result != 0) return;
  char text[INET6_ADDRSTRLEN] = "";
  if (address.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&address);
    ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  } else if (address.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&address);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  }
  ip = text;
}

std::string peer_address(int sock) {
  std::string ip = "?";
  int port = 0;
  address_and_port(sock, true, ip, port);
  return ip;
}

std::string_view reason_phrase(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 408:
      return "Request Timeout";
    case 411:
      return "Length Required";
    case 413:
      return "Payload Too Large";
    case 414:
      return "URI Too Long";
    case 416:
      return "Range Not Satisfiable";
    case 431:
      return "Request Header Fields Too Large";
    case 503:
      return "Service Unavailable";
    case 505:
      return "HTTP Version Not Supported";
    default:
      return "Error";
  }
}

// A whole answer written directly, for the cases where no request reached httplib (a head too
// slow, too large or refused, a client over its cap, a body over the budget). Best effort: the
// connection closes after it.
void send_canned(int sock, const Refusal& refusal) {
  const nlohmann::json error = {{"error", {{"code", refusal.code}, {"message", refusal.message}}}};
  const std::string body = error.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string answer = "HTTP/1.1 " + std::to_string(refusal.status) + " ";
  answer.append(reason_phrase(refusal.status));
  answer.append("\r\nContent-Type: application/json\r\nConnection: close\r\n");
  if (refusal.status == 503) answer += "Retry-After: 1\r\n";
  answer.append("Content-Length: ").append(std::to_string(body.size())).append("\r\n\r\n");
  answer += body;
  std::size_t sent = 0;
  while (sent < answer.size() && wait_for(sock, POLLOUT, 1000) > 0) {
    const ssize_t n =
        ::send(sock, answer.data() + sent, answer.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
}

const Refusal kHeadTimeout{408, "request_timeout", "the request's headers did not arrive in time"};

// How long the rest of a refused request is read and dropped before the connection closes.
constexpr std::chrono::milliseconds kDrainTime{2'000};

// httplib percent-decoded every header value it read: `req` gets them as they were sent (a
// token with %41 in it is compared as sent; framing was checked on the bytes sent).
constexpr const char* kAddedByHttplib[] = {"REMOTE_ADDR", "REMOTE_PORT", "LOCAL_ADDR",
                                           "LOCAL_PORT"};

void use_headers_as_sent(httplib::Request& req, const RequestHead& head) {
  // The four that httplib adds itself (the addresses) stay as it set them.
  const auto is_httplibs = [](const std::string& name) {
    return std::any_of(std::begin(kAddedByHttplib), std::end(kAddedByHttplib),
                       [&](const char* added) { return ::strcasecmp(name.c_str(), added) == 0; });
  };
  for (const auto& [name, value] : head.headers) {
    if (!is_httplibs(name)) req.headers.erase(name);
  }
  for (const auto& [name, value] : head.headers) {
    if (!is_httplibs(name)) req.headers.emplace(name, value);
  }
}

}  // namespace

struct ConnectionServer::Connection {
  Connection(ConnectionServer& owner, int socket, std::string address)
      : server(owner), sock(socket), client(std::move(address)) {}
  ~Connection() {
    if (dropped) {
      // A reset: the answer still queued for a peer that does not read it is discarded, not
      // kept in the kernel (megabytes a peer) until the peer reads or the kernel gives up.
      const linger abort{1, 0};
      ::setsockopt(sock, SOL_SOCKET, SO_LINGER, &abort, sizeof abort);
    } else {
      ::shutdown(sock, SHUT_RDWR);
    }
    ::close(sock);
    server.release(client);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Bytes received and not yet taken by httplib.
  std::string_view unread() const { return std::string_view(buffer).substr(consumed); }
  // Whether unread() holds a whole request line and header block. Each byte is looked at
  // once: a head sent a byte at a time must not cost its length squared.
  bool has_whole_head() {
    const auto bytes = unread();
    const std::size_t from = scanned > 3 ? scanned - 3 : 0;
    const bool whole = bytes.find("\r\n\r\n", from) != std::string_view::npos ||
                       bytes.find("\n\n", from) != std::string_view::npos;  // bare LF: a 400
    scanned = whole ? 0 : bytes.size();
    return whole;
  }
  void compact() {
    buffer.erase(0, consumed);
    consumed = 0;
  }

  ConnectionServer& server;
  int sock;
  std::string client;
  std::string buffer;
  std::size_t consumed = 0;
  std::size_t scanned = 0;  // bytes of unread() known to hold no end of head
  // Until when the connection may wait for what it waits for now (a head's rest, or a request).
  Clock::time_point deadline;
  bool head_started = false;  // bytes of the next request have arrived
  std::size_t served = 0;
  bool close_after = false;
  // The peer was too slow for a read or write of a request: it is reset, not closed.
  bool dropped = false;
  // Parked until its client has a worker free (not polled: it may be readable all along).
  bool waiting_for_worker = false;
  // Refused, its answer sent: what the client still sends of the request is read and dropped
  // in the poller until it closes or the deadline (closing on unread bytes resets the
  // connection, and a client in the middle of its upload saw a reset, not the answer).
  bool draining = false;
  std::size_t drained = 0;

  void start_draining(std::chrono::milliseconds drain_time) {
    ::shutdown(sock, SHUT_WR);
    draining = true;
    deadline = Clock::now() + drain_time;
  }
  // Reads and drops what has come, 256 KiB at most a turn (the poller does it for all);
  // false once the client closed or sent more than kMaxDrainBytes.
  bool drain() {
    constexpr std::size_t kMaxDrainBytes = std::size_t{64} << 20;
    char discard[16 * 1024];
    for (int chunk = 0; chunk < 16; ++chunk) {
      const ssize_t n = ::recv(sock, discard, sizeof discard, MSG_DONTWAIT);
      if (n <= 0) return n < 0 && (errno == EAGAIN || errno == EINTR);
      drained += static_cast<std::size_t>(n);
      if (drained > kMaxDrainBytes) return false;
    }
    return true;
  }
};

// When a transfer that began with its first read or write is due to have moved its next byte:
// after the grace period, at the minimum rate on average. (Not in the anonymous namespace:
// ConnectionStream, which holds two, is not either.)
class TransferPace {
 public:
  TransferPace(std::chrono::milliseconds grace, std::size_t min_bytes_per_s)
      : grace_(grace), min_bytes_per_s_(std::max<std::size_t>(min_bytes_per_s, 1)) {}

  Clock::time_point next_byte_due() {
    if (!started_) {
      started_ = true;
      start_ = Clock::now();
    }
    const auto pace = std::chrono::microseconds(static_cast<long long>(
        static_cast<double>(moved_ + 1) * 1e6 / static_cast<double>(min_bytes_per_s_)));
    return start_ + grace_ + pace;
  }
  void moved(std::size_t bytes) { moved_ += bytes; }

 private:
  std::chrono::milliseconds grace_;
  std::size_t min_bytes_per_s_;
  bool started_ = false;
  Clock::time_point start_;
  std::size_t moved_ = 0;
};

// The stream httplib reads a request from and writes its answer to: the connection's buffer
// first, then the socket. Every wait is bounded by the I/O timeout and by the transfer's pace:
// a body that arrives, or an answer that is taken, slower than the minimum rate fails.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(ConnectionServer::Connection& connection, const ConnectionLimits& limits,
                   std::atomic<int>& stalled_transfers)
      : c_(connection),
        timeout_ms_(static_cast<int>(limits.io_timeout.count())),
        stall_after_ms_(static_cast<int>(limits.stall_after.count())),
        max_stalled_(limits.max_stalled_transfers),
        stalled_(stalled_transfers),
        read_pace_(limits.transfer_grace, limits.min_transfer_bytes_per_s),
        write_pace_(limits.transfer_grace, limits.min_transfer_bytes_per_s) {}

  bool is_readable() const override {
    return !c_.unread().empty() || wait_for(c_.sock, POLLIN, timeout_ms_) > 0;
  }
  bool is_writable() const override { return wait_for(c_.sock, POLLOUT, timeout_ms_) > 0; }

  ssize_t read(char* ptr, size_t size) override {
    if (const auto bytes = c_.unread(); !bytes.empty()) {
      const std::size_t n = std::min(size, bytes.size());
      std::copy_n(bytes.data(), n, ptr);
      c_.consumed += n;
      read_pace_.moved(n);
      return static_cast<ssize_t>(n);
    }
    for (;;) {
      if (!wait_paced(POLLIN, read_pace_)) return drop();
      const ssize_t n = ::recv(c_.sock, ptr, size, MSG_DONTWAIT);
      if (n > 0) read_pace_.moved(static_cast<std::size_t>(n));
      if (n >= 0 || (errno != EINTR && errno != EAGAIN)) return n;
    }
  }

  // Never blocks in send(2) (a blocking send of a whole answer to a peer that reads nothing
  // would hold the worker for good): what the socket takes now, after a bounded wait.
  ssize_t write(const char* ptr, size_t size) override {
    for (;;) {
      if (!wait_paced(POLLOUT, write_pace_)) return drop();
      const ssize_t n = ::send(c_.sock, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) write_pace_.moved(static_cast<std::size_t>(n));
      if (n >= 0 || (errno != EINTR && errno != EAGAIN)) return n;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address_and_port(c_.sock, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address_and_port(c_.sock, false, ip, port);
  }
  socket_t socket() const override { return c_.sock; }

 private:
  int wait_ms(TransferPace& pace) const {
    return std::min(timeout_ms_, milliseconds_until(pace.next_byte_due()));
  }
  // Whether the socket is ready for `events` before the pace's due time. A wait longer than
  // stall_after counts as stalled while it lasts, and is not begun when as many transfers as
  // may are stalled already.
  bool wait_paced(short events, TransferPace& pace) {
    const int whole = wait_ms(pace);
    const int first = std::min(whole, stall_after_ms_);
    if (wait_for(c_.sock, events, first) > 0) return true;
    if (first >= whole) return false;
    if (stalled_.fetch_add(1) >= max_stalled_) {
      stalled_.fetch_sub(1);
      return false;
    }
    const bool ready = wait_for(c_.sock, events, wait_ms(pace)) > 0;
    stalled_.fetch_sub(1);
    return ready;
  }
  // The peer moved nothing in time: the request fails, and the connection is reset.
  ssize_t drop() {
    c_.dropped = true;
    return -1;
  }

  ConnectionServer::Connection& c_;
  int timeout_ms_;
  int stall_after_ms_;
  int max_stalled_;
  std::atomic<int>& stalled_;
  TransferPace read_pace_;
  TransferPace write_pace_;
};

// The workers, as httplib's task queue: shutting it down (when listening ends) first stops the
// poller, which hands connections to it, then lets the workers finish what is queued.
class ConnectionServer::Tasks final : public httplib::TaskQueue {
 public:
  Tasks(ConnectionServer& server, int threads)
      : server_(server), pool_(static_cast<std::size_t>(threads)) {}
  void enqueue(std::function<void()> task) override { pool_.enqueue(std::move(task)); }
  void shutdown() override {
    server_.stop_parking();
    pool_.shutdown();
    const std::lock_guard lock(server_.mutex_);
    server_.tasks_ = nullptr;
  }

 private:
  ConnectionServer& server_;
  httplib::ThreadPool pool_;
};

ConnectionServer::ConnectionServer(ConnectionLimits limits)
    : limits_(limits), body_budget_(limits.body_budget_bytes) {
  // httplib keeps a connection open after it refused a request (a body too large or too slow,
  // a Range it cannot serve), and reads whatever of that request is left as the next one.
  set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.status < 400) return;
    close_after_this_request();
    res.headers.erase("Keep-Alive");
    if (res.get_header_value("Connection") != "close") res.set_header("Connection", "close");
  });
  new_task_queue = [this]() -> httplib::TaskQueue* {
    auto* tasks = new Tasks(*this, limits_.threads);
    int pipe_ends[2];
    if (::pipe2(pipe_ends, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("pipe2 failed");
    {
      const std::lock_guard lock(mutex_);
      tasks_ = tasks;
      wake_read_ = pipe_ends[0];
      wake_write_ = pipe_ends[1];
      parking_ = true;
    }
    poller_ = std::thread([this] { poll_parked(); });
    return tasks;
  };
}

ConnectionServer::~ConnectionServer() {
  stop_parking();
}

void ConnectionServer::close_after_this_request() {
  if (current_connection != nullptr) current_connection->close_after = true;
}

int ConnectionServer::open_connections() const {
  const std::lock_guard lock(mutex_);
  return connections_;
}

bool ConnectionServer::process_and_close_socket(socket_t sock) {
  std::string client = peer_address(sock);
  bool has_worker = false;
  {
    const std::lock_guard lock(mutex_);
    ClientCounts& of_client = clients_[client];
    if (of_client.connections >= limits_.max_connections_per_client ||
        connections_ >= limits_.max_connections) {
      if (of_client.connections == 0 && of_client.workers == 0) clients_.erase(client);
      send_canned(sock, Refusal{503, "too_many_connections",
                                "too many open connections from this client or in all; close some "
                                "first"});
      ::shutdown(sock, SHUT_RDWR);
      ::close(sock);
      return false;
    }
    ++of_client.connections;
    ++connections_;
    has_worker = take_worker_locked(client);
  }
  auto connection = std::make_unique<Connection>(*this, sock, std::move(client));
  connection->deadline = Clock::now() + limits_.idle_timeout;
  if (has_worker) {
    serve(std::move(connection));
  } else {
    connection->waiting_for_worker = true;
    connection->deadline = Clock::now() + limits_.head_timeout;
    park(std::move(connection));
  }
  return true;
}

void ConnectionServer::release(const std::string& client) {
  const std::lock_guard lock(mutex_);
  --connections_;
  if (const auto it = clients_.find(client); it != clients_.end()) {
    --it->second.connections;
    if (it->second.connections <= 0 && it->second.workers <= 0) clients_.erase(it);
  }
}

bool ConnectionServer::take_worker_locked(const std::string& client) {
  ClientCounts& counts = clients_[client];
  if (counts.workers >= limits_.max_workers_per_client) return false;
  ++counts.workers;
  return true;
}

void ConnectionServer::return_worker(const std::string& client) {
  bool wake = false;
  {
    const std::lock_guard lock(mutex_);
    if (const auto it = clients_.find(client); it != clients_.end()) {
      --it->second.workers;
      if (it->second.connections <= 0 && it->second.workers <= 0) clients_.erase(it);
    }
    wake = waiting_for_worker_ > 0 && parking_;
  }
  if (wake) {
    const char byte = 1;
    [[maybe_unused]] const ssize_t written = ::write(wake_write_, &byte, 1);
  }
}

bool ConnectionServer::serve_request(Connection& c) {
  const auto refuse = [&](const Refusal& refusal) {
    send_canned(c.sock, refusal);
    c.start_draining(kDrainTime);
    return false;
  };
  const auto parsed = parse_request_head(c.unread(), limits_.head);
  if (const auto* refusal = std::get_if<Refusal>(&parsed)) return refuse(*refusal);
  const auto& head = std::get<RequestHead>(parsed);
  if (auto refusal = check_body_length(head.content_length, limits_.max_body_bytes)) {
    return refuse(*refusal);
  }
  const auto reservation = body_budget_.reserve(head.content_length);
  if (!reservation) {
    return refuse(Refusal{503, "server_busy",
                          "the server is receiving as many request bodies as it holds at once (" +
                              std::to_string(limits_.body_budget_bytes >> 20) +
                              " MiB in all); try again"});
  }
  ConnectionStream stream(c, limits_, stalled_transfers_);
  const bool last = c.served + 1 >= limits_.max_requests_per_connection;
  bool connection_closed = false;
  current_connection = &c;
  const bool ok = process_request(stream, last, connection_closed, [&head](httplib::Request& req) {
    use_headers_as_sent(req, head);
    // httplib appends the body as it comes: without this, a 63 MiB body grew to 128 MiB.
    req.body.reserve(head.content_length);
  });
  current_connection = nullptr;
  ++c.served;
  if (ok && c.close_after) c.start_draining(kDrainTime);  // refused: its body may be unread
  return ok && !last && !connection_closed && !c.close_after;
}

void ConnectionServer::serve(std::unique_ptr<Connection> c) {
  // Runs on a worker taken for c's client (take_worker_locked), given back however this ends.
  struct WorkerReturn {
    ConnectionServer& server;
    std::string client;
    ~WorkerReturn() { server.return_worker(client); }
  } const worker_return{*this, c->client};
  // A client that is not slow sends its next request within this time of our answer (or of its
  // connect): waiting for it here costs a worker less than a round trip through the poller. The
  // rest of a head that has begun is never waited for here, so that a client dribbling bytes
  // holds no worker between them.
  constexpr int kLingerMs = 2;
  try {
    for (;;) {
      if (svr_sock_ == INVALID_SOCKET) return;  // stopping
      if (c->has_whole_head()) {
        if (!serve_request(*c)) {
          if (c->draining) park(std::move(c));
          return;
        }
        c->compact();
        c->scanned = 0;
        c->head_started = !c->unread().empty();
        c->deadline =
            Clock::now() + (c->head_started ? limits_.head_timeout : limits_.idle_timeout);
        continue;
      }
      if (c->unread().size() > limits_.max_head_bytes) {
        send_canned(c->sock,
                    Refusal{431, "head_too_large",
                            "the request line and headers are larger than the server accepts"});
        return;
      }
      if (Clock::now() >= c->deadline) {
        if (c->head_started) send_canned(c->sock, kHeadTimeout);
        return;
      }
      const int linger = c->head_started ? 0 : kLingerMs;
      const int ready =
          wait_for(c->sock, POLLIN, std::min(linger, milliseconds_until(c->deadline)));
      if (ready < 0) return;
      if (ready == 0) {
        if (Clock::now() >= c->deadline) continue;  // answered at the top of the next turn
        park(std::move(c));
        return;
      }
      char chunk[16 * 1024];
      const ssize_t n = ::recv(c->sock, chunk, sizeof chunk, 0);
      if (n == 0) return;  // the client closed
      if (n < 0) {
        if (errno == EINTR || errno == EAGAIN) continue;
        return;
      }
      c->compact();
      c->buffer.append(chunk, static_cast<std::size_t>(n));
      if (!c->head_started) {
        c->head_started = true;
        c->deadline = Clock::now() + limits_.head_timeout;
      }
    }
  } catch (...) {
    // Nothing may leave a worker (httplib's pool would terminate the process); the connection
    // is closed by its destructor.
    current_connection = nullptr;
  }
}

void ConnectionServer::park(std::unique_ptr<Connection> connection) {
  {
    const std::lock_guard lock(mutex_);
    if (!parking_) return;  // stopping: the connection closes here
    if (connection->waiting_for_worker) ++waiting_for_worker_;
    parked_.push_back(std::move(connection));
  }
  const char byte = 1;
  [[maybe_unused]] const ssize_t written = ::write(wake_write_, &byte, 1);
}

void ConnectionServer::poll_parked() {
  std::vector<pollfd> fds;
  std::vector<const Connection*> polled;  // fds[i + 1] is polled[i]'s
  std::vector<const Connection*> readable;
  std::vector<std::unique_ptr<Connection>> expired;
  for (;;) {
    Clock::time_point next_deadline = Clock::now() + std::chrono::seconds(1);
    {
      const std::lock_guard lock(mutex_);
      if (!parking_) break;
      fds.assign(1, pollfd{wake_read_, POLLIN, 0});
      polled.clear();
      for (const auto& c : parked_) {
        next_deadline = std::min(next_deadline, c->deadline);
        if (c->waiting_for_worker) continue;
        fds.push_back(pollfd{c->sock, POLLIN, 0});
        polled.push_back(c.get());
      }
    }
    const int n = ::poll(fds.data(), fds.size(), milliseconds_until(next_deadline) + 1);
    if (n < 0 && errno != EINTR) break;
    if (fds[0].revents != 0) {
      char drain[64];
      while (::read(wake_read_, drain, sizeof drain) > 0) {
      }
    }
    readable.clear();
    for (std::size_t i = 0; i < polled.size(); ++i) {
      if (fds[i + 1].revents != 0) readable.push_back(polled[i]);
    }
    std::sort(readable.begin(), readable.end(), std::less<>{});  // looked up once a connection
    {
      const std::lock_guard lock(mutex_);
      if (!parking_) break;
      const auto now = Clock::now();
      std::size_t kept = 0;
      for (auto& c : parked_) {
        const bool ready =
            c->waiting_for_worker ||
            std::binary_search(readable.begin(), readable.end(), c.get(), std::less<>{});
        if (c->draining) {
          if ((ready && !c->drain()) || c->deadline <= now) {
            expired.push_back(std::move(c));
          } else {
            parked_[kept++] = std::move(c);
          }
          continue;
        }
        if (ready && take_worker_locked(c->client)) {
          if (c->waiting_for_worker) --waiting_for_worker_;
          c->waiting_for_worker = false;
          auto* raw = c.release();
          tasks_->enqueue([this, raw] { serve(std::unique_ptr<Connection>(raw)); });
          continue;
        }
        if (ready && !c->waiting_for_worker) {
          // Its client holds all its workers: it waits for one, up to a head's time.
          c->waiting_for_worker = true;
          ++waiting_for_worker_;
          c->deadline = now + limits_.head_timeout;
        }
        if (c->deadline <= now) {
          if (c->waiting_for_worker) --waiting_for_worker_;
          expired.push_back(std::move(c));
          continue;
        }
        parked_[kept++] = std::move(c);
      }
      parked_.resize(kept);
    }
    for (auto& c : expired) {
      if (c->draining) continue;  // answered already
      if (c->waiting_for_worker) {
        send_canned(c->sock, Refusal{503, "server_busy",
                                     "this client's other requests hold all the workers it may "
                                     "use; try again"});
      } else if (c->head_started) {
        send_canned(c->sock, kHeadTimeout);
      }
    }
    expired.clear();  // closes them, outside the lock (release() takes it)
  }
}

void ConnectionServer::stop_parking() {
  std::vector<std::unique_ptr<Connection>> parked;
  {
    const std::lock_guard lock(mutex_);
    if (!parking_) return;
    parking_ = false;
    parked.swap(parked_);
  }
  const char byte = 1;
  [[maybe_unused]] const ssize_t written = ::write(wake_write_, &byte, 1);
  if (poller_.joinable()) poller_.join();
  parked.clear();
  ::close(wake_read_);
  ::close(wake_write_);
  wake_read_ = wake_write_ = -1;
}

}  // namespace hem::server::http
