// format(): vsnprintf into a fixed buffer (a message is one line; no allocation but the result).
#include "aerial_phri/common/format.h"

#include <cstdarg>
#include <cstdio>

namespace aerial_phri {

std::string format(const char* fmt, ...) {
  char buf[768];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, args);
  va_end(args);
  return buf;
}

}  // namespace aerial_phri
