// The pieces of JSON that every JSON writer here needs (the driver's --json summary, sph-compare's --json report, the
// run's sidecar): a quoted, escaped string, a number that is never NaN or Infinity, a value's shortest exact text.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace sph {

/// "text" with quotes, backslashes and control characters escaped.
inline std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// %.9g, or null: JSON has no NaN or Infinity, and null is what every parser accepts.
inline std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

/// The shortest text that reads back as the same value of its type (a float prints as "0.05", not its widened
/// digits): two values print alike exactly when they are equal. Finite values only.
template <class T>
std::string shortest_text(T value) {
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

}  // namespace sph
