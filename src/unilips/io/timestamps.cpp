#include "unilips/io/timestamps.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/text.hpp"

namespace unilips::io {
namespace fs = std::filesystem;

namespace {

struct Civil {
  int64_t y;
  unsigned m, d;
};

Civil civilFromDays(int64_t z) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  return {static_cast<int64_t>(yoe) + era * 400 + (m <= 2), m, d};
}

// Reads exactly `digits` decimal digits at text[pos]; advances pos.
bool readInt(std::string_view text, std::size_t& pos, int digits, int& value) {
  value = 0;
  for (int k = 0; k < digits; ++k, ++pos) {
    if (pos >= text.size() || text[pos] < '0' || text[pos] > '9') return false;
    value = value * 10 + (text[pos] - '0');
  }
  return true;
}

bool expect(std::string_view text, std::size_t& pos, char c) {
  if (pos >= text.size() || text[pos] != c) return false;
  ++pos;
  return true;
}

template <typename Parse>
std::vector<double> readLines(const fs::path& path, const char* what, Parse parse) {
  std::istringstream in(readFileBytes(path));
  std::vector<double> times;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (isBlank(line)) continue;
    double t = 0;
    if (!parse(line, t)) {
      throw InputError(
          path, "line " + std::to_string(line_no) + ": malformed " + what + " \"" + line + "\"");
    }
    if (!times.empty() && t < times.back()) {
      throw InputError(path, "timestamp at line " + std::to_string(line_no) + " goes backwards");
    }
    times.push_back(t);
  }
  return times;
}

}  // namespace

int64_t daysFromCivil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

bool parseDateTime(std::string_view text, double& seconds) {
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.remove_suffix(1);
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  std::size_t p = 0;
  int y, mo, d, h, mi, s;
  if (!readInt(text, p, 4, y) || !expect(text, p, '-') || !readInt(text, p, 2, mo) ||
      !expect(text, p, '-') || !readInt(text, p, 2, d) || !expect(text, p, ' ') ||
      !readInt(text, p, 2, h) || !expect(text, p, ':') || !readInt(text, p, 2, mi) ||
      !expect(text, p, ':') || !readInt(text, p, 2, s)) {
    return false;
  }
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || s > 60) return false;
  double fraction = 0;
  if (p < text.size()) {
    if (!expect(text, p, '.') || p == text.size() || text.size() - p > 9) return false;
    double scale = 0.1;
    for (; p < text.size(); ++p, scale *= 0.1) {
      if (text[p] < '0' || text[p] > '9') return false;
      fraction += (text[p] - '0') * scale;
    }
  }
  const int64_t days = daysFromCivil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  seconds = static_cast<double>(days * 86400 + h * 3600 + mi * 60 + s) + fraction;
  return true;
}

std::string formatDateTime(double seconds) {
  auto whole = static_cast<int64_t>(std::floor(seconds));
  auto nanos = static_cast<int64_t>(std::llround((seconds - static_cast<double>(whole)) * 1e9));
  if (nanos >= 1000000000) {
    whole += 1;
    nanos -= 1000000000;
  }
  const int64_t days = (whole >= 0 ? whole : whole - 86399) / 86400;
  const int64_t sod = whole - days * 86400;
  const Civil c = civilFromDays(days);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04lld-%02u-%02u %02d:%02d:%02d.%09lld",
                static_cast<long long>(c.y), c.m, c.d, static_cast<int>(sod / 3600),
                static_cast<int>(sod / 60 % 60), static_cast<int>(sod % 60),
                static_cast<long long>(nanos));
  return buf;
}

std::vector<double> readTimestamps(const fs::path& path) {
  return readLines(path, "timestamp (expected YYYY-MM-DD HH:MM:SS.fffffffff)",
                   [](const std::string& line, double& t) { return parseDateTime(line, t); });
}

void writeTimestamps(const fs::path& path, const std::vector<double>& times_s) {
  std::string text;
  for (double t : times_s) text += formatDateTime(t) + "\n";
  writeTextAtomic(path, text);
}

std::vector<double> readTimesTxt(const fs::path& path) {
  std::vector<double> v;
  return readLines(path, "time (expected one number)", [&v](const std::string& line, double& t) {
    if (!parseNumbers(line, v) || v.size() != 1) return false;
    t = v[0];
    return true;
  });
}

}  // namespace unilips::io
