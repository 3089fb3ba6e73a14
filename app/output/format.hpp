// Text formatting shared by the command-line summaries and the written reports.
#pragma once

#include <nlohmann/json.hpp>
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

/// A length in metres as millimetres with one decimal ("12.3 mm").
inline std::string formatMillimetres(double metres) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << metres * 1e3 << " mm";
  return s.str();
}

/// x with six significant digits ("0.1", "1e+06"), for messages.
inline std::string formatNumber(double x) {
  std::ostringstream s;
  s.precision(6);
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

/// `j` as JSON text (`indent` < 0: one line). Invalid UTF-8 in a string — a file name given on the
/// command line — is written as U+FFFD instead of throwing, so that no output is lost to a name.
inline std::string jsonText(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace cosmos
