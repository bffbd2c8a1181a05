#include "irbnav/tools/csv_reader.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace irbnav::tools {

namespace pm = drivers::phone_mems;

namespace {
constexpr std::size_t kMaxLineBytes = 1 << 16;
}  // namespace

bool CsvReader::readLine(std::string_view& out) {
  for (;;) {
    const platform::posix::InputFile::Line l = in_.readLine(text_, kMaxLineBytes);
    if (l == platform::posix::InputFile::Line::kEnd) break;
    ++line_no_;
    if (l == platform::posix::InputFile::Line::kError) {
      error_ = in_.error();
      return false;
    }
    if (l == platform::posix::InputFile::Line::kTooLong) {
      error_ = fmt::format("{}:{}: a line of more than {} bytes (expected {})", path_, line_no_, kMaxLineBytes,
                           names_.empty() ? std::string("the header") : fmt::format("{} fields", names_.size()));
      return false;
    }
    const std::string_view t = pm::trimLine(text_);
    if (t.empty()) {
      ++blank_;
      continue;
    }
    if (t.front() == '#') {
      ++comments_;
      if (names_.empty()) header_comments_.emplace_back(pm::trimLine(t.substr(1)));
      continue;
    }
    out = t;
    return true;
  }
  return false;
}

bool CsvReader::open(const std::string& path, std::span<const std::string_view> columns,
                     std::span<const std::string_view> earlier) {
  path_ = path;
  legacy_ = false;
  separator_ = ',';
  if (!in_.open(path, error_)) return false;
  std::string_view head;
  if (!readLine(head)) {
    if (error_.empty()) error_ = fmt::format("{}: empty file: expected the header '{}'", path, fmt::join(columns, ","));
    return false;
  }
  pm::splitFields(head, ',', split_);
  if (split_.too_many) {
    error_ = fmt::format("{}:{}: more than {} columns in the header, expected {} ('{}')", path, line_no_, pm::kMaxFields,
                         columns.size(), fmt::join(columns, ","));
    return false;
  }
  if (!earlier.empty() && split_.count == earlier.size() &&
      std::equal(earlier.begin(), earlier.end(), split_.fields.begin())) {
    names_.assign(earlier.begin(), earlier.end());
    legacy_ = true;
    return true;
  }
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i >= split_.count || split_.fields[i] != columns[i]) {
      error_ = fmt::format("{}:{}: column {}: expected '{}', found '{}' (the header must be '{}')", path, line_no_,
                           i + 1, columns[i],
                           i < split_.count ? platform::posix::printableText(split_.fields[i]) : "end of line",
                           fmt::join(columns, ","));
      return false;
    }
  }
  if (split_.count != columns.size()) {
    error_ = fmt::format("{}:{}: {} columns in the header, expected {} ('{}')", path, line_no_, split_.count,
                         columns.size(), fmt::join(columns, ","));
    return false;
  }
  names_.assign(columns.begin(), columns.end());
  return true;
}

bool CsvReader::openWithoutHeader(const std::string& path, std::span<const std::string_view> columns,
                                  char separator) {
  path_ = path;
  legacy_ = false;
  separator_ = separator;
  names_.assign(columns.begin(), columns.end());
  return in_.open(path, error_);
}

bool CsvReader::next() {
  std::string_view row;
  if (!readLine(row)) return false;
  pm::splitFields(row, separator_, split_);
  if (split_.too_many || split_.count != names_.size()) {
    error_ = fmt::format("{}:{}: {} fields, expected {} ('{}')", path_, line_no_,
                         split_.too_many ? fmt::format("more than {}", pm::kMaxFields) : std::to_string(split_.count),
                         names_.size(), fmt::join(names_, ","));
    return false;
  }
  ++rows_;
  return true;
}

bool CsvReader::fail(std::size_t i, std::string_view what) {
  error_ = fmt::format("{}:{}: column {} '{}': {}", path_, line_no_, i + 1, names_[i], what);
  return false;
}

bool CsvReader::number(std::size_t i, double& out) {
  if (pm::parseDouble(split_.fields[i], out)) return true;
  return fail(i, fmt::format("expected a finite number, found '{}'", platform::posix::printableText(split_.fields[i])));
}

bool CsvReader::seconds(std::size_t i, std::int64_t& out_us) {
  if (pm::parseSecondsToUs(split_.fields[i], out_us)) return true;
  return fail(i, fmt::format("expected a time in seconds, found '{}'", platform::posix::printableText(split_.fields[i])));
}

}  // namespace irbnav::tools
