// Number formatting shared by the command-line summaries.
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

}  // namespace cosmos
