#include "core/report_format.h"

#include <cstdarg>
#include <cstdio>

namespace atlas {

void AppendFormat(std::string* out, const char* format, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  *out += buffer;
}

}  // namespace atlas
