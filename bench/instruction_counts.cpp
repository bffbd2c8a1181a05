// irbnav_instruction_counts CASE: runs one hot path once, inside a function named measure<Case>, so that
// `valgrind --tool=callgrind --collect-atstart=no --toggle-collect='measure*'` counts the instructions of that
// path alone (deterministic, unlike time); scripts/perf.sh runs every case and divides by the units printed
// here. Cases:
//   mip        the GX3-35 receive path (framing, decode, time mapping, hal samples) over the real capture
//              ../shared/data/microstrain/mip_data.bin in 256-byte chunks; unit: a packet
//   framing    MipParser alone over the same chunks; unit: a packet
//   strapdown-double, strapdown-float   Strapdown::step on 100 Hz rate samples of a hand-held walk; unit: a step
//   predict-double, predict-float       ErrorStateFilter::predict (the step and its share of the 20 Hz
//              covariance propagation); unit: a sample
//   predict-ped-float                   the same with eskf-ped's aiding sources on
// Prints "CASE UNITS unit" on standard output. Not a test: it asserts nothing.
#include <cstdio>
#include <cstring>
#include <span>
#include <vector>

#include "irbnav/core/error_state_filter.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/core/synthetic_motion.hpp"
#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "shared_capture.hpp"

namespace {

namespace gx3 = irbnav::drivers::gx3;
using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;

constexpr std::size_t kChunkBytes = 256;
constexpr std::int64_t kSamples = 10'000;

std::vector<irbnav::hal::ImuSample> walkSamples() {
  const SyntheticImu imu(SyntheticMotion::handheldWalk(), 10'000, irbnav::hal::ImuKind::kRate,
                         irbnav::core::kStandardGravityMps2);
  std::vector<irbnav::hal::ImuSample> out;
  for (std::int64_t k = 0; k <= kSamples; ++k) out.push_back(imu.sample(k));
  return out;
}

struct Sink final : gx3::Gx3Listener {
  double sum = 0.0;
  void onImu(const irbnav::hal::ImuSample& s) override { sum += s.f_b_mps2[2]; }
};

__attribute__((noinline)) std::uint64_t measureMip(const std::vector<std::uint8_t>& data, double& sum) {
  gx3::Gx3StreamDecoder decoder;
  Sink sink;
  for (std::size_t i = 0; i < data.size(); i += kChunkBytes) {
    const std::size_t n = std::min(kChunkBytes, data.size() - i);
    decoder.feed(std::span<const std::uint8_t>(data.data() + i, n), static_cast<irbnav::hal::TimeUs>(i), sink);
  }
  decoder.finish(sink);
  sum = sink.sum;
  return decoder.framing().packets;
}

__attribute__((noinline)) std::uint64_t measureFraming(const std::vector<std::uint8_t>& data, std::size_t& bytes) {
  gx3::MipParser parser;
  for (std::size_t i = 0; i < data.size(); i += kChunkBytes) {
    const std::size_t n = std::min(kChunkBytes, data.size() - i);
    parser.feed(std::span<const std::uint8_t>(data.data() + i, n), static_cast<irbnav::hal::TimeUs>(i),
                [&](const gx3::MipPacketView& v) { bytes += v.bytes.size(); });
  }
  return parser.counters().packets;
}

template <typename S>
__attribute__((noinline)) void measureStrapdown(irbnav::core::Strapdown<S>& sd,
                                                const std::vector<irbnav::hal::ImuSample>& samples) {
  for (std::size_t k = 1; k < samples.size(); ++k) sd.step(samples[k]);
}

template <typename S>
__attribute__((noinline)) void measurePredict(irbnav::core::ErrorStateFilter<S>& f,
                                              const std::vector<irbnav::hal::ImuSample>& samples) {
  for (std::size_t k = 1; k < samples.size(); ++k) f.predict(samples[k]);
}

template <typename S>
int strapdownCase(const char* name) {
  const std::vector<irbnav::hal::ImuSample> samples = walkSamples();
  irbnav::core::Strapdown<S> sd;
  sd.step(samples[0]);
  measureStrapdown<S>(sd, samples);
  std::printf("%s %lld step %.3f\n", name, static_cast<long long>(kSamples), static_cast<double>(sd.state().p_n_m(0)));
  return 0;
}

template <typename S>
int predictCase(const char* name, bool pedestrian) {
  const std::vector<irbnav::hal::ImuSample> samples = walkSamples();
  irbnav::core::FilterConfig c;
  c.pedestrian.level_walking = c.pedestrian.walking_speed = c.pedestrian.standstill = pedestrian;
  c.pedestrian.walking_direction = pedestrian;
  irbnav::core::ErrorStateFilter<S> f(c);
  irbnav::hal::AbsoluteFix fix;
  fix.has_attitude = true;
  f.primeSample(samples[0]);
  f.initialise(fix);
  measurePredict<S>(f, samples);
  std::printf("%s %lld sample %.3f\n", name, static_cast<long long>(kSamples), static_cast<double>(f.state().p_n_m(0)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const char* c = argc == 2 ? argv[1] : "";
  if (std::strcmp(c, "mip") == 0 || std::strcmp(c, "framing") == 0) {
    const std::vector<std::uint8_t> data = irbnav::bench::readMipCapture();
    if (data.empty()) {
      std::fprintf(stderr, "irbnav_instruction_counts: ../shared/data/microstrain/mip_data.bin not found\n");
      return 1;
    }
    double sum = 0.0;
    std::size_t bytes = 0;
    const std::uint64_t packets = c[0] == 'm' ? measureMip(data, sum) : measureFraming(data, bytes);
    std::printf("%s %llu packet (%zu bytes) %.3f %zu\n", c, static_cast<unsigned long long>(packets), data.size(), sum,
                bytes);
    return 0;
  }
  if (std::strcmp(c, "strapdown-double") == 0) return strapdownCase<double>(c);
  if (std::strcmp(c, "strapdown-float") == 0) return strapdownCase<float>(c);
  if (std::strcmp(c, "predict-double") == 0) return predictCase<double>(c, false);
  if (std::strcmp(c, "predict-float") == 0) return predictCase<float>(c, false);
  if (std::strcmp(c, "predict-ped-float") == 0) return predictCase<float>(c, true);
  std::fprintf(stderr,
               "usage: irbnav_instruction_counts mip|framing|strapdown-double|strapdown-float|predict-double|"
               "predict-float|predict-ped-float\n");
  return 2;
}
