#pragma once
// A client that sends exactly the bytes it is given over TCP: what the hardening tests need to
// send what no well-behaved client would (a path with raw bytes, a head a byte at a time, two
// Content-Lengths, pipelined requests), from any loopback address (127.0.0.0/8).

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hem::test {

struct RawResponse {
  int status = 0;
  std::string head;
  std::string body;
};

class RawHttpClient {
 public:
  // A receive buffer of `receive_buffer_bytes` (0: the system's) makes a client that reads
  // slowly: the server's writes stall once that and its own send buffer are full.
  explicit RawHttpClient(int port, const std::string& source = "127.0.0.1",
                         int receive_buffer_bytes = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) throw std::runtime_error("socket failed");
    if (receive_buffer_bytes > 0) {
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
    }
    sockaddr_in from{};
    from.sin_family = AF_INET;
    ::inet_pton(AF_INET, source.c_str(), &from.sin_addr);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&from), sizeof from) != 0) {
      throw std::runtime_error("cannot bind " + source);
    }
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0) {
      throw std::runtime_error("cannot connect");
    }
  }
  ~RawHttpClient() { ::close(fd_); }
  RawHttpClient(const RawHttpClient&) = delete;
  RawHttpClient& operator=(const RawHttpClient&) = delete;

  // False if the server closed the connection (a write then fails).
  bool send(std::string_view bytes) {
    while (!bytes.empty()) {
      const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
  }

  // The next whole response (head and Content-Length body), or nothing if none arrives within
  // `timeout` or the connection closes first.
  std::optional<RawResponse> read_response(
      std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (auto response = take_response()) return response;
      if (!receive_until(deadline)) return std::nullopt;
    }
  }

  // Whether the server resets the connection within `timeout`, seen without reading what it
  // sent before.
  bool reset_within(std::chrono::milliseconds timeout) {
    pollfd fd{fd_, 0, 0};  // POLLERR and POLLHUP are reported whatever is asked
    return ::poll(&fd, 1, static_cast<int>(timeout.count())) > 0 &&
           (fd.revents & (POLLERR | POLLHUP)) != 0;
  }

  // Whether the server closes the connection within `timeout` (bytes it sends meanwhile are
  // kept for read_response).
  bool closed_within(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!receive_until(deadline)) return eof_;
    }
    return false;
  }

 private:
  // Reads what arrives before `deadline`; false on time-out or end of stream.
  bool receive_until(std::chrono::steady_clock::time_point deadline) {
    if (eof_) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd fd{fd_, POLLIN, 0};
    if (::poll(&fd, 1, static_cast<int>(left.count())) <= 0) return false;
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) {
      eof_ = true;
      return false;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }

  std::optional<RawResponse> take_response() {
    const auto end_of_head = buffer_.find("\r\n\r\n");
    if (end_of_head == std::string::npos) return std::nullopt;
    RawResponse r;
    r.head = buffer_.substr(0, end_of_head);
    std::size_t length = 0;
    for (std::string_view key : {"Content-Length: ", "content-length: "}) {
      if (const auto at = r.head.find(key); at != std::string::npos) {
        length = std::stoul(r.head.substr(at + key.size()));
      }
    }
    if (buffer_.size() < end_of_head + 4 + length) return std::nullopt;
    r.body = buffer_.substr(end_of_head + 4, length);
    r.status = std::stoi(r.head.substr(9, 3));
    buffer_.erase(0, end_of_head + 4 + length);
    return r;
  }

  int fd_ = -1;
  std::string buffer_;
  bool eof_ = false;
};

}  // namespace hem::test
