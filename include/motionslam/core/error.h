// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The one exception type of the library. Every message says what was wrong and where
/// (file and line, or settings key), so that a program can print it and exit non-zero.

#include <sstream>
#include <stdexcept>
#include <string>

namespace motionslam {

/// Bad input or a failed operation; `what()` is a complete, user-facing message.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}

  /// "file:line: message" (line 0 means the whole file: "file: message").
  static Error at(const std::string& file, int line, const std::string& message);
};

namespace detail {
inline void append(std::ostringstream&) {}
template <typename T, typename... Rest>
void append(std::ostringstream& os, const T& v, const Rest&... rest) {
  os << v;
  append(os, rest...);
}
}  // namespace detail

/// Builds a message from streamable parts: `throw Error(cat("bad value ", v, " for ", key));`
template <typename... Parts>
std::string cat(const Parts&... parts) {
  std::ostringstream os;
  detail::append(os, parts...);
  return os.str();
}

}  // namespace motionslam
