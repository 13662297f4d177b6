#pragma once
// Timestamp files of KITTI logs.
//  - KITTI raw: "YYYY-MM-DD HH:MM:SS.fffffffff" per line (UTC, no time zone), read as seconds
//    since the Unix epoch. A double keeps about 0.24 us of resolution at 2011 dates, enough
//    for 10-100 Hz sensors; nanoseconds do not round-trip exactly.
//  - SemanticKITTI / odometry times.txt: one number (s since the sequence start) per line.
// Blank lines are skipped. Timestamps must not decrease (equal ones are accepted).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace unilips::io {

// Throws InputError naming the line: "line L: malformed timestamp ..." or
// "timestamp at line L goes backwards".
std::vector<double> readTimestamps(const std::filesystem::path& path);
// Writes the KITTI raw format with 9 decimals; atomic.
void writeTimestamps(const std::filesystem::path& path, const std::vector<double>& times_s);

// Throws InputError like readTimestamps.
std::vector<double> readTimesTxt(const std::filesystem::path& path);

// "YYYY-MM-DD HH:MM:SS[.f...]" -> seconds since the epoch; false when malformed.
bool parseDateTime(std::string_view text, double& seconds);
std::string formatDateTime(double seconds);  // 9 decimals

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
int64_t daysFromCivil(int64_t y, unsigned m, unsigned d);

}  // namespace unilips::io
