// Text formatting shared by the command-line summaries and the written reports.
#pragma once

#include <sstream>
#include <string>

namespace cosmos {

/// x in fixed notation with `digits` decimals ("0.0464").
inline std::string fixed(double x, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << x;
  return s.str();
}

/// s with & < > " replaced by their entities, for XML (JUnit reports) and HTML text and attributes.
inline std::string escapeMarkup(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace cosmos
