// `irbnav send-imu`: an IMU recording sent as a phone would stream it to `irbnav run --phone-listen`:
// irbnav IMU CSV lines over UDP, the header first, each sample when the monotonic clock has advanced by its
// time since the first, the lines of each 10 ms in one datagram; corrupt lines on request (docs/live.md).
#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/platform/posix/datagram_socket.hpp"
#include "irbnav/platform/posix/pseudo_terminal.hpp"
#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

namespace {

namespace px = platform::posix;

struct SendImuOptions {
  std::vector<std::string> imu;
  std::string format = "auto";
  std::string to = "127.0.0.1:5602";
  std::uint32_t corrupt_every = 0;
  std::size_t chunk_bytes = 0;
  bool quiet = false;
};

int runSendImu(const SendImuOptions& o) {
  std::string err;
  std::unique_ptr<ImuInput> in = openImuInput(InputOptions{o.imu, o.format, false}, err);
  px::DatagramEndpoint to;
  px::DatagramSocket sock;
  if (in == nullptr || !px::parseDatagramEndpoint(o.to, to, err) || !sock.connect(to, err)) {
    fmt::print(stderr, "irbnav send-imu: {}\n", err);
    return 1;
  }
  px::installInterruptHandler();
  std::uint64_t samples = 0, datagrams = 0, corrupted = 0, failed = 0;
  std::string batch = std::string(kImuCsvHeader) + "\n";
  hal::TimeUs t_start = hal::kTimeUnknownUs, t_first = 0, t_batch = 0;
  auto flush = [&]() {
    // Whole lines a datagram, or (--chunk-bytes) cut every N bytes wherever that falls, as a TCP relay would.
    const std::size_t step = o.chunk_bytes != 0 ? o.chunk_bytes : batch.size();
    for (std::size_t at = 0; at < batch.size(); at += step) {
      const std::size_t n = std::min(step, batch.size() - at);
      if (!sock.send(std::span(reinterpret_cast<const std::uint8_t*>(batch.data() + at), n))) ++failed;
      ++datagrams;
    }
    batch.clear();
  };
  InputEvent e;
  while (!px::interruptRequested() && in->next(e)) {
    if (e.kind != InputEvent::Kind::kImu) continue;
    if (t_start == hal::kTimeUnknownUs) {
      t_start = hal::monotonicNow();
      t_first = e.imu.t_meas_us;
      t_batch = t_first;
    }
    if (e.imu.t_meas_us - t_batch >= 10'000) {  // a new 10 ms: send what is ready, then wait for this one
      flush();
      t_batch = e.imu.t_meas_us;
      const hal::TimeUs due = t_start + (e.imu.t_meas_us - t_first);
      while (!px::interruptRequested() && hal::monotonicNow() < due) {
        std::this_thread::sleep_for(std::chrono::microseconds(std::min<hal::TimeUs>(due - hal::monotonicNow(), 20'000)));
      }
    }
    ++samples;
    if (o.corrupt_every != 0 && samples % o.corrupt_every == 0) {
      batch += "3.14,not-a-number,0,0,0,0,0\n";  // a line corrupted in transit
      ++corrupted;
    }
    batch += formatImuRowExact(e.imu) + "\n";
  }
  flush();
  if (!in->error().empty()) {
    fmt::print(stderr, "irbnav send-imu: {}\n", in->error());
    return 1;
  }
  fmt::print("irbnav send-imu: {} samples in {} datagrams to {}; {} corrupt lines; {} sends failed{}\n", samples,
             datagrams, o.to, corrupted, failed, px::interruptRequested() ? "; stopped by the user" : "");
  return 0;
}

}  // namespace

CommandAction addSendImuCommand(CLI::App& app) {
  auto o = std::make_shared<SendImuOptions>();
  CLI::App* cmd = app.add_subcommand("send-imu", "Stream an IMU recording as a phone would, to `irbnav run --phone-listen`");
  cmd->add_option("--imu", o->imu, "The recording (any format `replay` reads but a MIP capture)")->required()->expected(1, 2);
  cmd->add_option("--format", o->format, "The recording's format")
      ->check(CLI::IsMember(inputFormatNames()))
      ->capture_default_str();
  cmd->add_option("--to", o->to, "Where to send: HOST:PORT or unix:PATH")->capture_default_str();
  cmd->add_option("--corrupt-every", o->corrupt_every, "Fault: a corrupt line before every Nth sample");
  cmd->add_option("--chunk-bytes", o->chunk_bytes, "Cut the stream into datagrams of this many bytes, across lines "
                                                   "(as a TCP relay would); default: whole lines")
      ->check(finiteRange(std::size_t{1}, std::size_t{65000}));
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->footer("Exit codes: 0 sent (a send refused by the network is counted); 1 unreadable input or endpoint; 2 bad usage.");
  return [o]() { return runSendImu(*o); };
}

}  // namespace irbnav::tools
