// Writes the fix link fuzzer's seed corpus into the directory given: signed datagrams at times near the
// fuzzer's arrival clock (with and without attitude, in and out of order, one replayed), in the repair
// mode, so mutations start from inputs that pass every check (fixlink_fuzz.cpp has the input layout).
#include <cstdio>
#include <string>
#include <vector>

#include "irbnav/drivers/fixlink/fix_datagram.hpp"
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"

namespace fixlink = irbnav::drivers::fixlink;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  irbnav::platform::posix::FixKey k;
  k.size = 32;
  for (std::size_t i = 0; i < k.size; ++i) k.bytes[i] = static_cast<std::uint8_t>(i * 13 + 5);
  const irbnav::platform::posix::HmacSha256Authenticator auth(k);
  const std::uint64_t orders[][4] = {{1, 2, 3, 4}, {5, 3, 4, 4}, {100, 40, 101, 200}};
  int n = 0;
  for (const auto& order : orders) {
    for (bool att : {true, false}) {
      std::vector<std::uint8_t> input{1};  // repair mode
      for (int j = 0; j < 4; ++j) {
        fixlink::FixDatagram f;
        f.sequence = order[j];
        f.t_capture_us = 1'000'000'000 + 50'000 * j - 2'000'000;
        f.t_send_us = f.t_capture_us + 1'500'000;
        f.p_n_m = {1.0 + j, -2.0, 0.1};
        f.has_attitude = att;
        f.q_nb = {0.7071f, 0.0f, 0.0f, 0.7071f};
        f.sigma_pos_m = 0.3f;
        f.sigma_att_rad = 0.0175f;
        std::array<std::uint8_t, fixlink::kFixDatagramBytes> d{};
        fixlink::encodeFixDatagram(f, auth, d);
        input.push_back(static_cast<std::uint8_t>(d.size()));
        input.insert(input.end(), d.begin(), d.end());
      }
      const std::string path = std::string(argv[1]) + "/seed-" + std::to_string(n++);
      std::FILE* out = std::fopen(path.c_str(), "wb");
      if (out == nullptr || std::fwrite(input.data(), 1, input.size(), out) != input.size() || std::fclose(out) != 0) {
        std::fprintf(stderr, "cannot write %s\n", path.c_str());
        return 1;
      }
    }
  }
  std::printf("%d seeds written to %s\n", n, argv[1]);
  return 0;
}
