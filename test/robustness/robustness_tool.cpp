// The robustness suite's helper (robustness.sh): writes the hostile device inputs a text editor cannot make, and
// checks that an output is what every output of irbnav must be.
//   robustness_tool mip-beyond-range OUT    a GX3-35 capture: 200 timed AHRS packets, valid checksums, two of
//                                           them ±3e38 g and one 60 rad/s (beyond any GX3-35's range)
//   robustness_tool mip-tick-jump OUT       200 timed packets whose counter jumps by exactly 2^31 ticks at 100
//   robustness_tool irbcap-time OUT T_US    a timestamped capture of 10 packets, the sixth record at T_US
//   robustness_tool check FILE...           each file is UTF-8 text without control bytes (but tab, LF, CR) and
//                                           without a non-finite number ("nan", "inf" as a field or JSON value)
// Exit 0 when written or clean; 1 with the reason otherwise.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "irbnav/drivers/gx3/mip_ahrs_decode.hpp"
#include "irbnav/drivers/gx3/mip_packet_builder.hpp"
#include "irbnav/platform/replay/capture_writer.hpp"

namespace gx3 = irbnav::drivers::gx3;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes ahrs(std::uint32_t ticks, float ax_g, float gz_radps) {
  gx3::MipPacketBuilder b(gx3::kDataSetAhrs);
  gx3::BeWriter& a = b.beginField(gx3::kFieldScaledAccel);
  for (float x : {ax_g, 0.0f, -1.0f}) a.f32(x);
  gx3::BeWriter& g = b.beginField(gx3::kFieldScaledGyro);
  for (float x : {0.0f, 0.0f, gz_radps}) g.f32(x);
  b.beginField(gx3::kFieldInternalTimestamp).u32(ticks);
  b.finish();
  const gx3::MipPacket p = b.packet();
  return Bytes(p.bytes().begin(), p.bytes().end());
}

bool writeFile(const char* path, const Bytes& b) {
  std::FILE* f = std::fopen(path, "wb");
  const bool ok = f != nullptr && std::fwrite(b.data(), 1, b.size(), f) == b.size();
  if (f == nullptr || std::fclose(f) != 0 || !ok) {
    std::fprintf(stderr, "robustness_tool: %s: cannot write\n", path);
    return false;
  }
  return true;
}

int mipBeyondRange(const char* out) {
  Bytes all;
  for (std::uint32_t k = 0; k < 200; ++k) {
    const float ax = k == 50 ? 3e38f : k == 51 ? -3e38f : 0.01f;
    const float gz = k == 120 ? 60.0f : 0.1f;
    const Bytes p = ahrs(625 * k, ax, gz);  // 100 Hz: 625 ticks of 16 µs
    all.insert(all.end(), p.begin(), p.end());
  }
  return writeFile(out, all) ? 0 : 1;
}

int mipTickJump(const char* out) {
  Bytes all;
  for (std::uint32_t k = 0; k < 200; ++k) {
    const std::uint32_t ticks = 625 * k + (k >= 100 ? 0x80000000u : 0u);
    const Bytes p = ahrs(ticks, 0.01f, 0.1f);
    all.insert(all.end(), p.begin(), p.end());
  }
  return writeFile(out, all) ? 0 : 1;
}

int irbcapTime(const char* out, const char* t_text) {
  const std::int64_t t = std::strtoll(t_text, nullptr, 10);
  irbnav::platform::replay::TimestampedCaptureWriter w;
  std::string err;
  const std::vector<std::string> header = {"format=irbnav-capture", "version=1"};
  if (!w.open(out, header, err)) {
    std::fprintf(stderr, "robustness_tool: %s\n", err.c_str());
    return 1;
  }
  for (std::uint32_t k = 0; k < 10; ++k) {
    const Bytes p = ahrs(625 * k, 0.01f, 0.1f);
    if (!w.received(p, k == 5 ? t : 1'000'000 + 10'000 * static_cast<std::int64_t>(k))) return 1;
  }
  return 0;
}

// The length of the well-formed UTF-8 sequence at s[i] (1 for ASCII), or 0.
std::size_t utf8(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return 1;
  const std::size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  }
  return n;
}

bool isDelimiter(char c) { return c == ',' || c == ':' || c == '[' || c == ']' || c == '{' || c == '}' || c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

// A field (between delimiters) that spells a non-finite number, as printf or fmt writes one.
bool nonFiniteToken(std::string_view t) {
  while (!t.empty() && (t.front() == '-' || t.front() == '+')) t.remove_prefix(1);
  std::string lower(t);
  for (char& c : lower) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
  return lower == "nan" || lower == "inf" || lower == "infinity" || lower == "-nan";
}

int check(int argc, char** argv) {
  int bad = 0;
  for (int a = 2; a < argc; ++a) {
    std::FILE* f = std::fopen(argv[a], "rb");
    if (f == nullptr) {
      std::printf("%s: missing\n", argv[a]);
      ++bad;
      continue;
    }
    std::string s;
    char buf[65536];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
    std::fclose(f);
    std::size_t line = 1, start = 0;
    std::string problem;
    for (std::size_t i = 0; i < s.size() && problem.empty();) {
      const auto c = static_cast<unsigned char>(s[i]);
      const std::size_t n = utf8(s, i);
      if (n == 0) problem = "a byte that is not UTF-8";
      if (c < 0x20 && c != '\n' && c != '\r' && c != '\t') problem = "a control byte";
      if (c == 0x7F) problem = "a control byte";
      if (!problem.empty()) break;
      if (i + 1 == s.size() || isDelimiter(s[i])) {
        const std::size_t end = isDelimiter(s[i]) ? i : i + 1;
        if (nonFiniteToken(std::string_view(s).substr(start, end - start))) problem = "a non-finite number";
        start = i + 1;
      }
      if (c == '\n') ++line;
      i += n == 0 ? 1 : n;
    }
    if (!problem.empty()) {
      std::printf("%s:%zu: %s\n", argv[a], line, problem.c_str());
      ++bad;
    }
  }
  return bad == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "mip-beyond-range" && argc == 3) return mipBeyondRange(argv[2]);
  if (cmd == "mip-tick-jump" && argc == 3) return mipTickJump(argv[2]);
  if (cmd == "irbcap-time" && argc == 4) return irbcapTime(argv[2], argv[3]);
  if (cmd == "check" && argc >= 3) return check(argc, argv);
  std::fprintf(stderr, "usage: robustness_tool mip-beyond-range OUT | mip-tick-jump OUT | irbcap-time OUT T_US | "
                       "check FILE...\n");
  return 2;
}
