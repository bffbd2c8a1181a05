// Parse + decode throughput of the GX3-35 receive path (framing, routing, decode, time mapping, conversion to
// hal samples) on the real capture ../shared/data/microstrain/mip_data.bin (368,940 bytes, 8,384 packets),
// fed in 4 KiB chunks as a port read would deliver them. Reports MB/s (bytes_per_second) and packets/s.
// Framing alone is measured separately. Skipped, with the reason, when ../shared/data is absent.
#include <cstdio>
#include <vector>

#include <benchmark/benchmark.h>

#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "shared_capture.hpp"

namespace {

namespace gx3 = irbnav::drivers::gx3;

const std::vector<std::uint8_t>& capture() {
  static const std::vector<std::uint8_t> data = irbnav::bench::readMipCapture();
  return data;
}

// The capture, or nothing after telling the benchmark why it is skipped.
const std::vector<std::uint8_t>* captureOrSkip(benchmark::State& state) {
  const std::vector<std::uint8_t>& data = capture();
  if (data.empty()) {
    state.SkipWithError("../shared/data/microstrain/mip_data.bin not found (../shared/data is absent)");
    return nullptr;
  }
  return &data;
}

void reportRates(benchmark::State& state, std::size_t bytes, std::uint64_t packets) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.counters["packets/s"] = benchmark::Counter(static_cast<double>(packets), benchmark::Counter::kIsRate);
}

struct Sink final : gx3::Gx3Listener {
  double sum = 0.0;
  void onImu(const irbnav::hal::ImuSample& s) override { sum += s.f_b_mps2[2]; }
};

void BM_MipParseAndDecode(benchmark::State& state) {
  const std::vector<std::uint8_t>* maybe = captureOrSkip(state);
  if (maybe == nullptr) return;
  const std::vector<std::uint8_t>& data = *maybe;
  std::uint64_t packets = 0;
  for (auto _ : state) {
    gx3::Gx3StreamDecoder decoder;
    Sink sink;
    for (std::size_t i = 0; i < data.size(); i += 4096) {
      const std::size_t n = std::min<std::size_t>(4096, data.size() - i);
      decoder.feed(std::span<const std::uint8_t>(data.data() + i, n), static_cast<irbnav::hal::TimeUs>(i), sink);
    }
    decoder.finish(sink);
    packets += decoder.framing().packets;
    benchmark::DoNotOptimize(sink.sum);
  }
  reportRates(state, data.size(), packets);
}
BENCHMARK(BM_MipParseAndDecode)->Unit(benchmark::kMillisecond);

void BM_MipFramingOnly(benchmark::State& state) {
  const std::vector<std::uint8_t>* maybe = captureOrSkip(state);
  if (maybe == nullptr) return;
  const std::vector<std::uint8_t>& data = *maybe;
  std::uint64_t packets = 0;
  for (auto _ : state) {
    gx3::MipParser parser;
    std::size_t bytes = 0;
    parser.feed(std::span<const std::uint8_t>(data), 0, [&](const gx3::MipPacketView& v) { bytes += v.bytes.size(); });
    packets += parser.counters().packets;
    benchmark::DoNotOptimize(bytes);
  }
  reportRates(state, data.size(), packets);
}
BENCHMARK(BM_MipFramingOnly)->Unit(benchmark::kMillisecond);

}  // namespace
