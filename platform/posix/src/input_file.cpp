// One input, read once (input_file.hpp).
#include "irbnav/platform/posix/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace irbnav::platform::posix {

namespace {

constexpr std::size_t kChunk = 1 << 16;

}  // namespace

InputFile::~InputFile() {
  if (owns_fd_ && fd_ >= 0) ::close(fd_);
}

bool InputFile::open(const std::string& path, std::string& error) {
  path_ = path;
  if (path == "-") {
    fd_ = STDIN_FILENO;
    owns_fd_ = false;
  } else {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) {
      const int e = errno;
      error = path + ": cannot open: " + std::strerror(e);
      return false;
    }
    owns_fd_ = true;
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    error = path + ": is a directory (expected a file)";
    return false;
  }
  regular_ = S_ISREG(st.st_mode);
  size_ = regular_ ? static_cast<std::uint64_t>(st.st_size) : 0;
  buf_.resize(kChunk);
  return true;
}

bool InputFile::fill() {
  if (eof_ || fd_ < 0 || !error_.empty()) return false;
  if (begin_ > 0 && begin_ == end_) begin_ = end_ = 0;
  if (end_ == buf_.size()) {
    if (begin_ > 0) {  // make room by moving the unread bytes to the front
      std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
      end_ -= begin_;
      begin_ = 0;
    } else {
      buf_.resize(buf_.size() * 2);  // a peek longer than the buffer
    }
  }
  for (;;) {
    const ssize_t n = ::read(fd_, buf_.data() + end_, buf_.size() - end_);
    if (n > 0) {
      end_ += static_cast<std::size_t>(n);
      return true;
    }
    if (n == 0) {
      eof_ = true;
      return false;
    }
    if (errno == EINTR) continue;
    error_ = path_ + ": read error after " + std::to_string(consumed_) + " bytes: " + std::strerror(errno);
    return false;
  }
}

std::span<const std::uint8_t> InputFile::peek(std::size_t n) {
  while (available() < n && fill()) {
  }
  return {buf_.data() + begin_, std::min(n, available())};
}

std::size_t InputFile::read(std::span<std::uint8_t> dst) {
  if (available() == 0 && !fill()) return 0;
  const std::size_t n = std::min(dst.size(), available());
  std::memcpy(dst.data(), buf_.data() + begin_, n);
  begin_ += n;
  consumed_ += n;
  skip_lf_ = false;
  return n;
}

bool InputFile::readAll(std::vector<std::uint8_t>& out, std::uint64_t max_bytes, std::string& error) {
  out.clear();
  std::uint8_t chunk[1 << 16];
  for (;;) {
    const std::size_t n = read(chunk);
    if (n == 0) break;
    if (out.size() + n > max_bytes) {
      error = path_ + ": longer than " + std::to_string(max_bytes) + " bytes";
      return false;
    }
    out.insert(out.end(), chunk, chunk + n);
  }
  if (!error_.empty()) {
    error = error_;
    return false;
  }
  return true;
}

InputFile::Line InputFile::readLine(std::string& out, std::size_t max_bytes) {
  out.clear();
  bool too_long = false, any = false;
  for (;;) {
    if (available() == 0 && !fill()) {
      if (!error_.empty()) return Line::kError;
      if (too_long) return Line::kTooLong;
      return any ? Line::kLine : Line::kEnd;
    }
    if (skip_lf_) {  // the LF of a CR LF split across two reads
      skip_lf_ = false;
      if (buf_[begin_] == '\n') {
        ++begin_;
        ++consumed_;
        continue;
      }
    }
    any = true;
    const std::uint8_t* first = buf_.data() + begin_;
    const std::uint8_t* last = buf_.data() + end_;
    const std::uint8_t* eol = std::find_if(first, last, [](std::uint8_t c) { return c == '\n' || c == '\r'; });
    const auto n = static_cast<std::size_t>(eol - first);
    if (!too_long && out.size() + n <= max_bytes) {
      out.append(reinterpret_cast<const char*>(first), n);
    } else {
      too_long = true;  // the rest of the line is skipped, never held
      out.clear();
    }
    begin_ += n;
    consumed_ += n;
    if (eol == last) continue;
    const bool cr = *eol == '\r';
    ++begin_;
    ++consumed_;
    if (cr) {
      if (available() == 0) {
        skip_lf_ = true;  // decided by the next byte, whenever it comes
      } else if (buf_[begin_] == '\n') {
        ++begin_;
        ++consumed_;
      }
    }
    return too_long ? Line::kTooLong : Line::kLine;
  }
}

namespace {

// The length of the well-formed UTF-8 sequence of two or more bytes at text[i] (RFC 3629), or 0.
std::size_t utf8Sequence(std::string_view text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = b(i);
  std::size_t n = 0;
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) n = 3;
  else if (c >= 0xF0 && c <= 0xF4) n = 4;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  }
  if (n == 3 && ((c == 0xE0 && b(i + 1) < 0xA0) || (c == 0xED && b(i + 1) >= 0xA0))) return 0;  // overlong, surrogate
  if (n == 4 && ((c == 0xF0 && b(i + 1) < 0x90) || (c == 0xF4 && b(i + 1) >= 0x90))) return 0;  // overlong, > U+10FFFF
  return n;
}

}  // namespace

std::string printableText(std::string_view text, std::size_t max_bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (out.size() >= max_bytes) {
      out += "\xe2\x80\xa6";  // …
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    const std::size_t n = c >= 0x80 ? utf8Sequence(text, i) : 0;
    if (n > 0) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    out += "\\x";
    out += kHex[c >> 4];
    out += kHex[c & 15];
    ++i;
  }
  return out;
}

}  // namespace irbnav::platform::posix
