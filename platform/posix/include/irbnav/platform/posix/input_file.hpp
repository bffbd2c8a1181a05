#pragma once
/// @file
/// InputFile: one input, opened and read exactly once, so a pipe, a FIFO, process substitution (`<(cat f)`) or
/// standard input (`-`) reads like a file. Format detection looks at a buffered prefix (peek), which the
/// reader then gets again: nothing is read twice, nothing is lost.
///
/// Errors name the path and say what it is when it cannot be read: no such file, a directory, permission
/// denied, a read error. Lines end at LF, CR LF or a lone CR (classic Mac files); a line longer than the
/// caller's bound is skipped to its end and reported as such (kTooLong), never held whole in memory.
/// Sizes: a regular file's is known (for progress); a pipe's is 0 (unknown). Owns its descriptor.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace irbnav::platform::posix {

class InputFile {
 public:
  InputFile() = default;
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Opens `path` ("-": standard input). False with "<path>: <why>".
  bool open(const std::string& path, std::string& error);
  bool isOpen() const { return fd_ >= 0; }

  /// Up to n bytes from the current position, without consuming them (fewer at the end of the input).
  std::span<const std::uint8_t> peek(std::size_t n);
  /// Reads up to dst.size() bytes; 0 at the end or on an error (error() then set).
  std::size_t read(std::span<std::uint8_t> dst);

  /// The rest of the input into `out`, at most max_bytes. False with "<path>: ..." when longer or on an error.
  bool readAll(std::vector<std::uint8_t>& out, std::uint64_t max_bytes, std::string& error);

  enum class Line : std::uint8_t { kLine, kEnd, kTooLong, kError };
  /// The next line into `out` without its end (kLine; the last line may lack one), kEnd after the last,
  /// kTooLong for a line over max_bytes (skipped to its end: the next call reads the line after), kError.
  Line readLine(std::string& out, std::size_t max_bytes);

  const std::string& path() const { return path_; }
  const std::string& error() const { return error_; }
  /// The size of a regular file, bytes; 0 when unknown (a pipe, a FIFO, a terminal).
  std::uint64_t size() const { return size_; }
  /// Bytes consumed so far (peeked bytes not counted until read).
  std::uint64_t consumed() const { return consumed_; }
  bool isRegular() const { return regular_; }

 private:
  bool fill();  // reads more into the buffer; false at the end or on an error
  std::size_t available() const { return end_ - begin_; }

  int fd_ = -1;
  bool owns_fd_ = false, regular_ = false, eof_ = false;
  std::string path_, error_;
  std::vector<std::uint8_t> buf_;
  std::size_t begin_ = 0, end_ = 0;  // unread bytes: buf_[begin_, end_)
  std::uint64_t size_ = 0, consumed_ = 0;
  bool skip_lf_ = false;  // a line ended in CR: a LF right after it belongs to that end
};

/// Text from an input as it may appear in a message: printable ASCII and well-formed UTF-8 kept, every other byte
/// (a terminal escape, a control character, broken UTF-8) written as \xNN, and cut to about max_bytes with "…",
/// so a message never drives the user's terminal nor floods it.
std::string printableText(std::string_view text, std::size_t max_bytes = 80);

}  // namespace irbnav::platform::posix
