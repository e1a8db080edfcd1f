#pragma once
// An input stream over text the caller keeps alive: the readers of an upload read its body where
// it is, not a copy of it (a 64 MiB upload held twice more was 128 MiB of the server's memory).

#include <istream>
#include <streambuf>
#include <string_view>

namespace hem::server::services {

namespace text_view_detail {
// Before the stream among the bases, so that it exists when the stream is given it.
struct TextViewBuffer : std::streambuf {
  explicit TextViewBuffer(std::string_view text) {
    // The get area is only read from: std::streambuf's interface wants char*.
    char* const begin = const_cast<char*>(text.data());
    setg(begin, begin, begin + text.size());
  }
};
}  // namespace text_view_detail

class TextViewStream : private text_view_detail::TextViewBuffer, public std::istream {
 public:
  explicit TextViewStream(std::string_view text)
      : TextViewBuffer(text), std::istream(static_cast<std::streambuf*>(this)) {}
};

}  // namespace hem::server::services
