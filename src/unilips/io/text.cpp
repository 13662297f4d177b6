#include "unilips/io/text.hpp"

#include <cmath>
#include <cstdlib>
#include <string>

namespace unilips::io {

bool parseNumbers(std::string_view text, std::vector<double>& out) {
  out.clear();
  const std::string s(text);  // strtod needs a terminated string
  const char* p = s.c_str();
  while (true) {
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
    if (*p == '\0') return true;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v)) return false;
    if (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n') return false;
    out.push_back(v);
    p = end;
  }
}

bool isBlank(std::string_view line) {
  return line.find_first_not_of(" \t\r\n") == std::string_view::npos;
}

}  // namespace unilips::io
