// libFuzzer target for the fix link's datagram codec and admission policy (docs/live.md). Built by the
// host-fuzz preset and run by ctest for a fixed number of runs from a fixed seed.
//
// Input layout: byte 0 is the mode: bit 0 set = "repair": every datagram of the right length is signed
// again with the fuzz key before it is fed, so the fuzzer reaches the checks behind the tag (values,
// replay window, capture time, rate). Then records: one length byte L (any value) and L bytes (fewer at
// the end of the input), each fed as one datagram, the arrival time advancing 50 ms per record.
// Invariants (abort = a finding): every accepted fix is finite, has σ ≥ 0 and a capture time within the
// configured bounds of its arrival; the verdict counts add up to the datagrams received.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "irbnav/drivers/fixlink/fix_ingest.hpp"
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"

namespace fixlink = irbnav::drivers::fixlink;

namespace {

irbnav::platform::posix::FixKey fuzzKey() {
  irbnav::platform::posix::FixKey k;
  k.size = 32;
  for (std::size_t i = 0; i < k.size; ++i) k.bytes[i] = static_cast<std::uint8_t>(i * 13 + 5);
  return k;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const irbnav::platform::posix::HmacSha256Authenticator auth(fuzzKey());
  const bool repair = (data[0] & 1u) != 0;
  const fixlink::FixIngestConfig config;
  fixlink::FixIngest ingest(auth, config);
  irbnav::hal::TimeUs t_rx = 1'000'000'000;
  std::size_t i = 1;
  std::uint64_t fed = 0;
  while (i < size) {
    std::size_t len = data[i++];
    if (len > size - i) len = size - i;
    std::uint8_t buf[256];
    std::memcpy(buf, data + i, len);
    i += len;
    if (repair && len == fixlink::kFixDatagramBytes) {
      auth.sign(std::span<const std::uint8_t>(buf, fixlink::kFixDatagramSignedBytes),
                std::span<std::uint8_t, 16>(buf + fixlink::kFixDatagramSignedBytes, 16));
    }
    irbnav::hal::AbsoluteFix f;
    const fixlink::IngestVerdict v = ingest.onDatagram(std::span<const std::uint8_t>(buf, len), t_rx, f);
    ++fed;
    if (v == fixlink::IngestVerdict::kAccepted) {
      for (double x : f.p_n_m) {
        if (!std::isfinite(x)) std::abort();
      }
      if (f.has_attitude) {
        for (double x : f.q_nb) {
          if (!std::isfinite(x)) std::abort();
        }
      }
      if (!(f.sigma_pos_m >= 0.0) || !(f.sigma_att_rad >= 0.0)) std::abort();
      if (f.t_meas_us < t_rx - config.max_age_us || f.t_meas_us > t_rx + config.max_ahead_us) std::abort();
      if (f.t_rx_us != t_rx) std::abort();
    }
    t_rx += 50'000;
  }
  std::uint64_t sum = 0;
  for (int v = 0; v < static_cast<int>(fixlink::IngestVerdict::kCount); ++v) {
    sum += ingest.count(static_cast<fixlink::IngestVerdict>(v));
  }
  if (sum != fed || ingest.received() != fed) std::abort();
  return 0;
}
