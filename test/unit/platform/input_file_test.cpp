// InputFile (input_file.hpp): one read of each input, a peeked prefix read again, every line end, bounded lines,
// pipes, and the message text of an input's bytes.
#include "irbnav/platform/posix/input_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "pipe_feeder.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::platform::posix::InputFile;
using Line = InputFile::Line;

namespace {

std::string scratch(const std::string& name, const std::string& content) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("irbnav-input-" + std::to_string(::getpid()) + "-" + name)).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(content.data(), 1, content.size(), f);
  std::fclose(f);
  return path;
}

std::vector<std::string> lines(InputFile& in, std::size_t max = 100) {
  std::vector<std::string> out;
  std::string l;
  for (Line r; (r = in.readLine(l, max)) != Line::kEnd;) out.push_back(r == Line::kTooLong ? "<too long>" : l);
  return out;
}

}  // namespace

TEST_GROUP(InputFile){};

TEST(InputFile, EveryLineEndReadsAndALongLineIsSkippedToItsEnd) {
  const std::string path = scratch("ends", "a\nb\r\nc\rd\r\r\n" + std::string(500, 'x') + "\ne");
  InputFile in;
  std::string err;
  CHECK_TRUE(in.open(path, err));
  const std::vector<std::string> got = lines(in);
  const std::vector<std::string> want = {"a", "b", "c", "d", "", "<too long>", "e"};
  CHECK(got == want);
  CHECK_EQUAL(in.size(), in.consumed());
  std::remove(path.c_str());
}

TEST(InputFile, APeekedPrefixIsReadAgainAndNothingIsLostFromAPipe) {
  std::string big;
  for (int i = 0; i < 100'000; ++i) big += std::to_string(i) + (i % 3 == 0 ? "\r\n" : "\n");
  irbnav::test::PipeFeeder feeder(std::vector<std::uint8_t>(big.begin(), big.end()), 4093);
  CHECK(feeder.ok());
  InputFile in;
  std::string err;
  CHECK_TRUE(in.open(feeder.path(), err));
  CHECK_EQUAL(0u, in.size());  // a pipe's size is unknown
  const auto head = in.peek(5);
  CHECK_EQUAL(5u, head.size());
  CHECK_EQUAL('0', static_cast<char>(head[0]));
  const std::vector<std::string> got = lines(in);
  feeder.join();
  CHECK_EQUAL(100'000u, got.size());
  CHECK_EQUAL("0", got.front());
  CHECK_EQUAL("99999", got.back());
  for (int i = 0; i < 100'000; i += 997) CHECK_EQUAL(std::to_string(i), got[static_cast<std::size_t>(i)]);
}

TEST(InputFile, ADirectoryOrAMissingFileIsNamedAndReadAllIsBounded) {
  InputFile dir;
  std::string err;
  CHECK_FALSE(dir.open(std::filesystem::temp_directory_path().string(), err));
  STRCMP_CONTAINS("is a directory (expected a file)", err.c_str());
  InputFile missing;
  CHECK_FALSE(missing.open("/no/such/irbnav/input", err));
  STRCMP_CONTAINS("/no/such/irbnav/input: cannot open: No such file or directory", err.c_str());
  const std::string path = scratch("all", std::string(1000, 'z'));
  InputFile in;
  CHECK_TRUE(in.open(path, err));
  in.peek(10);
  std::vector<std::uint8_t> bytes;
  CHECK_FALSE(in.readAll(bytes, 999, err));
  STRCMP_CONTAINS("longer than 999 bytes", err.c_str());
  InputFile again;
  CHECK_TRUE(again.open(path, err));
  CHECK_TRUE(again.readAll(bytes, 1000, err));
  CHECK_EQUAL(1000u, bytes.size());
  std::remove(path.c_str());
}

TEST(InputFile, InputTextInAMessageCannotDriveTheTerminal) {
  using irbnav::platform::posix::printableText;
  STRCMP_EQUAL("plain 1.5", printableText("plain 1.5").c_str());
  STRCMP_EQUAL("\\x1b[31mred\\x07", printableText("\x1b[31mred\x07").c_str());
  STRCMP_EQUAL("caf\xc3\xa9 \\xc3", printableText("caf\xc3\xa9 \xc3").c_str());  // well-formed UTF-8 kept, broken escaped
  STRCMP_EQUAL("\\xed\\xa0\\x80", printableText("\xed\xa0\x80").c_str());      // a UTF-16 surrogate is not UTF-8
  const std::string cut = printableText(std::string(1000, 'a'), 10);
  STRCMP_EQUAL("aaaaaaaaaa\xe2\x80\xa6", cut.c_str());
}
