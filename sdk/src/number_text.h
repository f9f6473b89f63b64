// Numbers in the SDK's error messages (private to libchoreo_sdk).
#pragma once

#include <sstream>
#include <string>

namespace choreo::sdk::detail {

/// `x` with `precision` significant digits, as messages quote a bad value; −0 prints as 0.
inline std::string Num(double x, int precision = 6) {
  std::ostringstream s;
  s.precision(precision);
  s << x + 0.0;
  return s.str();
}

}  // namespace choreo::sdk::detail
