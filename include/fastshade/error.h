#pragma once

#include <stdexcept>
#include <string>

namespace fastshade {

namespace detail {

// `message` with every control character written as an escape (\n, \r, \t, \xNN). Errors
// quote what they were given (a scene key, a file name, a line of a file, a message of
// assimp's), and one raw newline there would split the error over two lines; escaping it
// here, where every Error is made, keeps each message one line whatever it quotes.
inline std::string EscapeControlCharacters(const std::string& message) {
  auto isControl = [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; };
  std::string out;
  size_t done = 0;
  for (size_t i = 0; i < message.size(); ++i) {
    const char c = message[i];
    if (!isControl(c)) continue;
    out.append(message, done, i - done);
    done = i + 1;
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      constexpr char kHex[] = "0123456789abcdef";
      const auto u = static_cast<unsigned char>(c);
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  if (done == 0) return message;
  out.append(message, done, std::string::npos);
  return out;
}

}  // namespace detail

// Every failure of the library is an Error whose message is one line that names the
// file (where there is one) and the problem, e.g. "bunny.obj: index 9 out of range".
// Control characters in the message are escaped (detail::EscapeControlCharacters).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message)
      : std::runtime_error(detail::EscapeControlCharacters(message)) {}
  explicit Error(const char* message) : Error(std::string(message)) {}
};

// A setting that cannot work (an option out of range, a method the shading model lacks,
// two settings that contradict each other), as opposed to a file that cannot be read: the
// command line exits with status 2 for it, the Python module raises ValueError.
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace fastshade
