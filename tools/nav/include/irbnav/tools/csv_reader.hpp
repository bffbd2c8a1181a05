#pragma once
/// @file
/// CsvReader: irbnav's own comma-separated files (docs/formats.md: reference trajectories, fixes,
/// trajectories) and blank-separated ones without a header (TUM trajectories), read line by line with errors
/// that name the file, the line, the column and what was expected. Lines starting with '#' are comments
/// (anywhere); blank lines are skipped and counted; the first other line is the header (open()), which must
/// hold the expected column names in order, unless the file has none (openWithoutHeader()). Numbers are read with the
/// phone readers' strict parser (drivers/phone_mems/text_fields.hpp): finite, the whole field, nothing after.
/// Times are seconds in the file, read to integer microseconds without passing through a binary double.
/// The file is read once (platform/posix/input_file.hpp: a pipe works); LF, CR LF and lone CR end a line; a
/// line over 64 KiB, or with more fields than the header, is an error naming it.
/// Tools layer: allocates, never throws.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "irbnav/drivers/phone_mems/text_fields.hpp"
#include "irbnav/platform/posix/input_file.hpp"

namespace irbnav::tools {

class CsvReader {
 public:
  /// Opens `path` and checks its header against `columns`, or against `earlier` (the columns of the format's
  /// earlier version, still read; legacy() tells). False with error(), which names `columns`.
  bool open(const std::string& path, std::span<const std::string_view> columns,
            std::span<const std::string_view> earlier = {});
  /// Opens `path`, a file without a header whose rows hold `columns` (the names its errors give), fields
  /// separated by `separator` (' ': one or more blanks, the TUM trajectory format). False with error().
  bool openWithoutHeader(const std::string& path, std::span<const std::string_view> columns, char separator);
  /// The header was the earlier version's.
  bool legacy() const { return legacy_; }
  /// The next data row: true with a row, false at the end (error() empty) or on a malformed row (error() set).
  bool next();

  /// Field i of the current row is empty.
  bool empty(std::size_t i) const { return split_.fields[i].empty(); }
  /// The text of field i (valid until next()).
  std::string_view text(std::size_t i) const { return split_.fields[i]; }
  /// A finite number from field i; false with error() naming the field.
  bool number(std::size_t i, double& out);
  /// Seconds in field i as integer µs; false with error().
  bool seconds(std::size_t i, std::int64_t& out_us);
  /// Records "<file>:<line>: column <n> '<name>': <what>" as the error; returns false.
  bool fail(std::size_t i, std::string_view what);

  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  std::size_t line() const { return line_no_; }
  std::size_t rows() const { return rows_; }
  std::size_t blankLines() const { return blank_; }
  std::size_t commentLines() const { return comments_; }
  /// The comment lines before the header, without their '#'.
  const std::vector<std::string>& headerComments() const { return header_comments_; }

 private:
  bool readLine(std::string_view& out);

  platform::posix::InputFile in_;
  std::string path_, text_, error_;
  std::vector<std::string> names_, header_comments_;
  drivers::phone_mems::FieldSplit split_{};
  std::size_t line_no_ = 0, rows_ = 0, blank_ = 0, comments_ = 0;
  bool legacy_ = false;
  char separator_ = ',';
};

}  // namespace irbnav::tools
