#include "connection_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <string_view>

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

// A whole answer written directly, for the cases where no request reached httplib (a head too
// slow or too large, a client over its cap). Best effort: the connection closes after it.
void send_canned(int sock, int status, std::string_view reason, std::string_view code,
                 std::string_view message) {
  std::string body = R"({"error":{"code":")";
  body.append(code).append(R"(","message":")").append(message).append("\"}}");
  std::string answer = "HTTP/1.1 " + std::to_string(status) + " ";
  answer.append(reason).append("\r\nContent-Type: application/json\r\nConnection: close\r\n");
  if (status == 503) answer += "Retry-After: 1\r\n";
  answer.append("Content-Length: ").append(std::to_string(body.size())).append("\r\n\r\n");
  answer += body;
  std::size_t sent = 0;
  while (sent < answer.size() && wait_for(sock, POLLOUT, 1000) > 0) {
    const ssize_t n = ::send(sock, answer.data() + sent, answer.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
}

}  // namespace

struct ConnectionServer::Connection {
  Connection(ConnectionServer& owner, int socket, std::string address)
      : server(owner), sock(socket), client(std::move(address)) {}
  ~Connection() {
    ::shutdown(sock, SHUT_RDWR);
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
};

// The stream httplib reads a request from and writes its answer to: the connection's buffer
// first, then the socket, every wait bounded by the I/O timeout.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(ConnectionServer::Connection& connection, std::chrono::milliseconds timeout)
      : c_(connection), timeout_ms_(static_cast<int>(timeout.count())) {}

  bool is_readable() const override {
    return !c_.unread().empty() || wait_for(c_.sock, POLLIN, timeout_ms_) > 0;
  }
  bool is_writable() const override { return wait_for(c_.sock, POLLOUT, timeout_ms_) > 0; }

  ssize_t read(char* ptr, size_t size) override {
    if (const auto bytes = c_.unread(); !bytes.empty()) {
      const std::size_t n = std::min(size, bytes.size());
      std::copy_n(bytes.data(), n, ptr);
      c_.consumed += n;
      return static_cast<ssize_t>(n);
    }
    if (wait_for(c_.sock, POLLIN, timeout_ms_) <= 0) return -1;
    for (;;) {
      const ssize_t n = ::recv(c_.sock, ptr, size, 0);
      if (n >= 0 || errno != EINTR) return n;
    }
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    for (;;) {
      const ssize_t n = ::send(c_.sock, ptr, size, MSG_NOSIGNAL);
      if (n >= 0 || errno != EINTR) return n;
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
  ConnectionServer::Connection& c_;
  int timeout_ms_;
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

ConnectionServer::ConnectionServer(ConnectionLimits limits) : limits_(limits) {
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
  {
    const std::lock_guard lock(mutex_);
    int& of_client = connections_per_client_[client];
    if (of_client >= limits_.max_connections_per_client ||
        connections_ >= limits_.max_connections) {
      if (of_client == 0) connections_per_client_.erase(client);
      send_canned(sock, 503, "Service Unavailable", "too_many_connections",
                  "too many open connections from this client or in all; close some first");
      ::shutdown(sock, SHUT_RDWR);
      ::close(sock);
      return false;
    }
    ++of_client;
    ++connections_;
  }
  auto connection = std::make_unique<Connection>(*this, sock, std::move(client));
  connection->deadline = Clock::now() + limits_.idle_timeout;
  serve(std::move(connection));
  return true;
}

void ConnectionServer::release(const std::string& client) {
  const std::lock_guard lock(mutex_);
  --connections_;
  if (const auto it = connections_per_client_.find(client);
      it != connections_per_client_.end() && --it->second <= 0) {
    connections_per_client_.erase(it);
  }
}

void ConnectionServer::serve(std::unique_ptr<Connection> c) {
  // A client that is not slow sends its next request within this time of our answer (or of its
  // connect): waiting for it here costs a worker less than a round trip through the poller. The
  // rest of a head that has begun is never waited for here, so that a client dribbling bytes
  // holds no worker between them.
  constexpr int kLingerMs = 2;
  try {
    for (;;) {
      if (svr_sock_ == INVALID_SOCKET) return;  // stopping
      if (c->has_whole_head()) {
        ConnectionStream stream(*c, limits_.io_timeout);
        const bool last = c->served + 1 >= limits_.max_requests_per_connection;
        bool connection_closed = false;
        current_connection = c.get();
        const bool ok = process_request(stream, last, connection_closed, nullptr);
        current_connection = nullptr;
        ++c->served;
        if (!ok || last || connection_closed || c->close_after) return;
        c->compact();
        c->scanned = 0;
        c->head_started = !c->unread().empty();
        c->deadline =
            Clock::now() + (c->head_started ? limits_.head_timeout : limits_.idle_timeout);
        continue;
      }
      if (c->unread().size() > limits_.max_head_bytes) {
        send_canned(c->sock, 431, "Request Header Fields Too Large", "head_too_large",
                    "the request line and headers are larger than the server accepts");
        return;
      }
      if (Clock::now() >= c->deadline) {
        if (c->head_started) {
          send_canned(c->sock, 408, "Request Timeout", "request_timeout",
                      "the request's headers did not arrive in time");
        }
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
    parked_.push_back(std::move(connection));
  }
  const char byte = 1;
  [[maybe_unused]] const ssize_t written = ::write(wake_write_, &byte, 1);
}

void ConnectionServer::poll_parked() {
  std::vector<pollfd> fds;
  std::vector<std::unique_ptr<Connection>> ready;
  std::vector<std::unique_ptr<Connection>> expired;
  for (;;) {
    Clock::time_point next_deadline = Clock::now() + std::chrono::seconds(1);
    {
      const std::lock_guard lock(mutex_);
      if (!parking_) break;
      fds.assign(1, pollfd{wake_read_, POLLIN, 0});
      for (const auto& c : parked_) {
        fds.push_back(pollfd{c->sock, POLLIN, 0});
        next_deadline = std::min(next_deadline, c->deadline);
      }
    }
    const int n = ::poll(fds.data(), fds.size(), milliseconds_until(next_deadline) + 1);
    if (n < 0 && errno != EINTR) break;
    if (fds[0].revents != 0) {
      char drain[64];
      while (::read(wake_read_, drain, sizeof drain) > 0) {
      }
    }
    {
      const std::lock_guard lock(mutex_);
      if (!parking_) break;
      const auto now = Clock::now();
      // parked_ only grows while the lock was released: the first fds.size() - 1 are the polled.
      std::size_t kept = 0;
      for (std::size_t i = 0; i < parked_.size(); ++i) {
        const bool polled = i + 1 < fds.size();
        if (polled && fds[i + 1].revents != 0) {
          ready.push_back(std::move(parked_[i]));
        } else if (parked_[i]->deadline <= now) {
          expired.push_back(std::move(parked_[i]));
        } else {
          parked_[kept++] = std::move(parked_[i]);
        }
      }
      parked_.resize(kept);
      for (auto& c : ready) {
        auto* raw = c.release();
        tasks_->enqueue([this, raw] { serve(std::unique_ptr<Connection>(raw)); });
      }
      ready.clear();
    }
    for (auto& c : expired) {
      if (c->head_started) {
        send_canned(c->sock, 408, "Request Timeout", "request_timeout",
                    "the request's headers did not arrive in time");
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
