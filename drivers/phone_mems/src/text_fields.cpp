#include "irbnav/drivers/phone_mems/text_fields.hpp"

#include <charconv>
#include <cmath>

namespace irbnav::drivers::phone_mems {

namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trimBlanks(std::string_view s) {
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string_view unquote(std::string_view s) {
  s = trimBlanks(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

}  // namespace

std::string_view trimLine(std::string_view line) {
  if (line.size() >= 3 && static_cast<unsigned char>(line[0]) == 0xEF && static_cast<unsigned char>(line[1]) == 0xBB &&
      static_cast<unsigned char>(line[2]) == 0xBF) {
    line.remove_prefix(3);
  }
  return trimBlanks(line);
}

void splitFields(std::string_view line, char separator, FieldSplit& out) {
  out.count = 0;
  out.too_many = false;
  line = trimLine(line);
  if (line.empty()) return;
  std::size_t pos = 0;
  while (pos <= line.size()) {
    std::size_t end;
    if (separator == ' ') {
      while (pos < line.size() && blank(line[pos])) ++pos;
      end = pos;
      while (end < line.size() && !blank(line[end])) ++end;
    } else if (pos < line.size() && line[pos] == '"') {
      end = line.find('"', pos + 1);  // a quoted field may hold the separator
      end = end == std::string_view::npos ? line.size() : line.find(separator, end);
      if (end == std::string_view::npos) end = line.size();
    } else {
      end = line.find(separator, pos);
      if (end == std::string_view::npos) end = line.size();
    }
    if (out.count == kMaxFields) {
      out.too_many = true;
      return;
    }
    out.fields[out.count++] = unquote(line.substr(pos, end - pos));
    if (end >= line.size()) break;
    pos = end + 1;
  }
}

bool parseDouble(std::string_view field, double& out) {
  field = trimBlanks(field);
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const auto r = std::from_chars(field.data(), field.data() + field.size(), out);
  return r.ec == std::errc() && r.ptr == field.data() + field.size() && std::isfinite(out);
}

std::string_view decimalCommaToPoint(std::string_view field, std::array<char, 64>& buf) {
  const std::size_t comma = field.find(',');
  if (comma == std::string_view::npos || field.size() >= buf.size() || field.find(',', comma + 1) != std::string_view::npos ||
      field.find('.') != std::string_view::npos) {
    return field;
  }
  for (std::size_t i = 0; i < field.size(); ++i) buf[i] = i == comma ? '.' : field[i];
  return std::string_view(buf.data(), field.size());
}

bool parseInt64(std::string_view field, std::int64_t& out) {
  field = trimBlanks(field);
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const auto r = std::from_chars(field.data(), field.data() + field.size(), out);
  return r.ec == std::errc() && r.ptr == field.data() + field.size();
}

bool parseSecondsToUs(std::string_view field, std::int64_t& out_us) {
  field = trimBlanks(field);
  if (field.empty()) return false;
  // Exponent forms ("1.5E-2", phyphox) go through a double: their precision is the printed one anyway.
  if (field.find_first_of("eE") != std::string_view::npos) {
    double s;
    if (!parseDouble(field, s) || std::fabs(s) > 9.0e12) return false;
    out_us = std::llround(s * 1e6);
    return true;
  }
  bool negative = false;
  if (field.front() == '-' || field.front() == '+') {
    negative = field.front() == '-';
    field.remove_prefix(1);
  }
  const std::size_t dot = field.find('.');
  const std::string_view whole = field.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? std::string_view() : field.substr(dot + 1);
  if (whole.empty() && frac.empty()) return false;
  std::int64_t w = 0;
  if (!whole.empty()) {
    // Digits only (from_chars would take a second sign: "--5"), and few enough that the µs cannot overflow.
    if (whole.front() < '0' || whole.front() > '9') return false;
    const auto r = std::from_chars(whole.data(), whole.data() + whole.size(), w);
    if (r.ec != std::errc() || r.ptr != whole.data() + whole.size() || w > 9'000'000'000'000) return false;
  }
  std::int64_t us = 0;
  int digits = 0;
  bool round_up = false;
  for (std::size_t i = 0; i < frac.size(); ++i) {
    const char c = frac[i];
    if (c < '0' || c > '9') return false;
    if (digits < 6) {
      us = us * 10 + (c - '0');
      ++digits;
    } else if (digits == 6) {
      round_up = c >= '5';
      ++digits;
    }
  }
  for (; digits < 6; ++digits) us *= 10;
  std::int64_t total = w * 1'000'000 + us + (round_up ? 1 : 0);
  out_us = negative ? -total : total;
  return true;
}

}  // namespace irbnav::drivers::phone_mems
