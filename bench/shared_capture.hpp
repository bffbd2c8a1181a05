#pragma once
// The real GX3-35 capture of ../shared/data (docs/mip-protocol.md §5.1), read whole for the benchmarks; empty
// when ../shared/data is absent (each program says so). Never copied into the repository.
#include <cstdint>
#include <cstdio>
#include <vector>

namespace irbnav::bench {

inline std::vector<std::uint8_t> readMipCapture() {
  std::vector<std::uint8_t> out;
  std::FILE* f = std::fopen(IRBNAV_SHARED_DATA_DIR "/microstrain/mip_data.bin", "rb");
  if (f == nullptr) return out;
  std::uint8_t buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.insert(out.end(), buf, buf + n);
  std::fclose(f);
  return out;
}

}  // namespace irbnav::bench
