#pragma once
// Reads a real recording from ../shared/data (never copied into the repository). Returns false, after
// printing a SKIPPED line that names the test and the missing file, when the folder is absent.
#include <cstdint>
#include <cstdio>
#include <vector>

namespace irbnav::test {

inline bool readSharedCapture(const char* relative_path, const char* test_name, std::vector<std::uint8_t>& out) {
  char path[1024];
  std::snprintf(path, sizeof path, "%s/%s", IRBNAV_SHARED_DATA_DIR, relative_path);
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    std::printf("\nSKIPPED %s: %s not found (../shared/data is absent)\n", test_name, path);
    return false;
  }
  std::uint8_t buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.insert(out.end(), buf, buf + n);
  std::fclose(f);
  return true;
}

}  // namespace irbnav::test
