#include "raw_http.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <optional>

#include "fuzz_check.hpp"

namespace hem::fuzz {
namespace {

// Closes the socket however the exchange ends.
class Socket {
 public:
  Socket() : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    if (fd_ < 0) violated("cannot open a socket");
  }
  ~Socket() { ::close(fd_); }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  [[nodiscard]] int fd() const { return fd_; }

 private:
  int fd_;
};

// The status of "HTTP/1.1 200 OK", or 0 if `line` is no status line.
int status_of(std::string_view line) {
  if (!line.starts_with("HTTP/1.") || line.size() < 12 || line[8] != ' ') return 0;
  int status = 0;
  const auto [end, ec] = std::from_chars(line.data() + 9, line.data() + 12, status);
  return ec == std::errc{} && end == line.data() + 12 ? status : 0;
}

// The final answer in `received` (interim 1xx answers skipped), once its body has all the bytes
// its Content-Length announces or, when `closed`, whatever came.
std::optional<RawAnswer> complete_answer(std::string_view received, bool closed = false) {
  std::string_view rest = received;
  for (;;) {
    const auto head_end = rest.find("\r\n\r\n");
    if (head_end == std::string_view::npos) return std::nullopt;
    const std::string_view head = rest.substr(0, head_end + 2);
    const int status = status_of(head.substr(0, head.find("\r\n")));
    if (status == 0) return std::nullopt;
    rest.remove_prefix(head_end + 4);
    if (status < 200) continue;
    constexpr std::string_view kLength = "\r\nContent-Length: ";
    const auto at = head.find(kLength);
    std::size_t length = 0;
    if (at != std::string_view::npos) {
      const char* const first = head.data() + at + kLength.size();
      std::from_chars(first, head.data() + head.size(), length);
    }
    if (!closed && (at == std::string_view::npos || rest.size() < length)) return std::nullopt;
    return RawAnswer{.answered = true, .status = status, .body = std::string(rest)};
  }
}

}  // namespace

RawAnswer exchange(int port, std::string_view request, int timeout_s) {
  const Socket socket;
  const timeval timeout{.tv_sec = timeout_s, .tv_usec = 0};
  ::setsockopt(socket.fd(), SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int connected = -1;
  do {
    connected = ::connect(socket.fd(), reinterpret_cast<const sockaddr*>(&address), sizeof address);
  } while (connected != 0 && errno == EINTR);
  if (connected != 0) {
    violated("cannot connect to the server (is it still running?)");
  }
  // The server may answer (413, 400) and close before it has read everything: a failed send is
  // not a finding, the answer decides.
  // libFuzzer's timer (SIGALRM, once a second) interrupts calls on a socket with a timeout:
  // EINTR is no end of the exchange.
  for (std::size_t sent = 0; sent < request.size();) {
    const ssize_t n =
        ::send(socket.fd(), request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  // No shutdown(SHUT_WR) here: httplib peeks before it answers and takes a half-closed
  // connection for a client that has gone, answering nothing.
  std::string received;
  char buffer[16384];
  for (;;) {
    // Complete once its Content-Length is in: httplib keeps a connection open after a 400 to
    // a request it could not parse (it never saw "Connection: close"), until its keep-alive
    // timeout of 5 s.
    if (auto answer = complete_answer(received)) return *answer;
    const ssize_t n = ::recv(socket.fd(), buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // closed, reset or timed out
    received.append(buffer, static_cast<std::size_t>(n));
  }
  // Closed: an answer without a length ends here (a HEAD answer announces one it does not send).
  return complete_answer(received, true).value_or(RawAnswer{.body = received});
}

std::string http_request(std::string_view method, std::string_view target,
                         std::string_view content_type, std::string_view body) {
  std::string request;
  request.append(method).append(" ").append(target).append(" HTTP/1.1\r\n");
  request.append("Host: 127.0.0.1\r\nConnection: close\r\n");
  if (!content_type.empty()) request.append("Content-Type: ").append(content_type).append("\r\n");
  request.append("Content-Length: ").append(std::to_string(body.size())).append("\r\n\r\n");
  request.append(body);
  return request;
}

}  // namespace hem::fuzz
