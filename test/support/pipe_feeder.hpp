#pragma once
// PipeFeeder: bytes written into a pipe by a thread, in small chunks, while a test reads the pipe by a path
// ("/dev/fd/N") as a user's `<(cat file)` would be read: what the readers of platform/ must handle like a file.
// Test code: it allocates freely.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace irbnav::test {

class PipeFeeder {
 public:
  /// Starts writing `bytes`, `chunk` at a time; the write end closes after the last.
  PipeFeeder(std::vector<std::uint8_t> bytes, std::size_t chunk) : bytes_(std::move(bytes)) {
    ok_ = ::pipe(fds_) == 0;
    if (!ok_) return;
    writer_ = std::thread([this, chunk] {
      for (std::size_t at = 0; at < bytes_.size();) {
        const ssize_t n = ::write(fds_[1], bytes_.data() + at, std::min(chunk, bytes_.size() - at));
        if (n <= 0) break;
        at += static_cast<std::size_t>(n);
      }
      ::close(fds_[1]);
    });
  }
  ~PipeFeeder() {
    if (writer_.joinable()) writer_.join();
    if (ok_) ::close(fds_[0]);
  }
  PipeFeeder(const PipeFeeder&) = delete;
  PipeFeeder& operator=(const PipeFeeder&) = delete;

  bool ok() const { return ok_; }
  /// The read end as a path.
  std::string path() const { return "/dev/fd/" + std::to_string(fds_[0]); }
  /// Waits for the writer (after the reader has read everything).
  void join() {
    if (writer_.joinable()) writer_.join();
  }

 private:
  std::vector<std::uint8_t> bytes_;
  int fds_[2] = {-1, -1};
  bool ok_ = false;
  std::thread writer_;
};

}  // namespace irbnav::test
