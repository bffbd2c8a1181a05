#pragma once
/// @file
/// Splitting one line of a delimited text recording into fields, and reading numbers from them, without
/// allocating: fields are views into the caller's line. Handles the quirks of the phone apps' exports
/// (docs/phone-formats.md): a byte-order mark, CR before LF, double-quoted fields (phyphox
/// headers), spaces around values, and the separators `,` `;` `|` `\t` and runs of spaces (Tyrex text files).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace irbnav::drivers::phone_mems {

inline constexpr std::size_t kMaxFields = 160;  ///< SensorLog has 78 columns; room for more sensors.

/// ' ' means "one or more spaces or tabs" (whitespace-separated files).
struct FieldSplit {
  std::array<std::string_view, kMaxFields> fields{};
  std::size_t count = 0;
  bool too_many = false;  ///< The line had more than kMaxFields fields (the rest are not split).
};

/// Splits `line` (without its newline) at `separator`; strips CR, quotes and surrounding blanks of each field.
void splitFields(std::string_view line, char separator, FieldSplit& out);

/// Strips a UTF-8 byte-order mark, a trailing CR and surrounding blanks.
std::string_view trimLine(std::string_view line);

/// A finite double from the whole field ("1.5", "-3E-2", "  7 "). False for empty, "NaN", junk, or trailing text.
bool parseDouble(std::string_view field, double& out);
/// A field written with a decimal comma ("9,81", phyphox's and spreadsheets' semicolon exports) as the same
/// text with a point, into `buf` (fields up to 63 bytes with exactly one comma and no point); else `field`.
std::string_view decimalCommaToPoint(std::string_view field, std::array<char, 64>& buf);
/// An integer from the whole field. False otherwise.
bool parseInt64(std::string_view field, std::int64_t& out);

/// Seconds (as text, any precision) to integer microseconds, rounded to nearest; exact for up to 15 digits
/// before the point (the decimal digits are read as an integer, never through a binary double).
bool parseSecondsToUs(std::string_view field, std::int64_t& out_us);

}  // namespace irbnav::drivers::phone_mems
