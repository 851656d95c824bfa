// SPHView01: what we write reads back exactly; a damaged file is refused with a reason.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "common/sphview.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

std::vector<std::vector<float>> random_frames(std::size_t n, std::size_t frames) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.1f, 1.1f);
  std::vector<std::vector<float>> out(frames, std::vector<float>(2 * n));
  for (auto& frame : out)
    for (float& c : frame) c = u(rng);
  return out;
}

std::string write_file(const TempDir& dir, std::size_t n, const std::vector<std::vector<float>>& frames) {
  const std::string path = dir.file("frames.out");
  SphViewWriter writer(path);
  writer.write_header(static_cast<std::uint32_t>(n));
  for (const auto& frame : frames) writer.write_frame(frame);
  writer.close();
  return path;
}

TEST(SphView, RoundTripIsExact) {
  TempDir dir;
  const auto frames = random_frames(7, 3);
  const std::string path = write_file(dir, 7, frames);
  EXPECT_EQ(file_size(path), 18u + 3 * 7 * 12);
  const SphViewFile file = read_sphview(path);
  EXPECT_EQ(file.n, 7u);
  EXPECT_EQ(file.scale, 1.0f);
  EXPECT_EQ(file.frames, frames);
}

TEST(SphView, HeaderIsTheStartersBigEndianLayout) {
  TempDir dir;
  const std::string path = write_file(dir, 258, random_frames(258, 1));
  std::ifstream in(path, std::ios::binary);
  char header[18];
  in.read(header, 18);
  EXPECT_EQ(std::string(header, 10), "SPHView01\n");
  const unsigned char expected[8] = {0, 0, 1, 2, 0x3f, 0x80, 0, 0};  // n = 258, then 1.0f
  EXPECT_EQ(0, std::memcmp(header + 10, expected, 8));
}

TEST(SphView, TruncatedOrForeignFilesAreRefusedWithAReason) {
  TempDir dir;
  const std::string path = write_file(dir, 5, random_frames(5, 2));
  std::filesystem::resize_file(path, file_size(path) - 5);
  try {
    read_sphview(path);
    FAIL() << "a partial frame was accepted";
  } catch (const SphViewError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated: 1 whole frames then 55 of 60 bytes"), std::string::npos)
        << e.what();
  }
  std::filesystem::resize_file(path, 10);
  EXPECT_THROW(read_sphview(path), SphViewError);
  { std::ofstream(path, std::ios::binary) << "SPHView00 5 1\n0.1 0.2 0\n"; }
  try {
    read_sphview(path);
    FAIL() << "a text SPHView00 file was accepted";
  } catch (const SphViewError& e) {
    EXPECT_NE(std::string(e.what()).find("not an SPHView01 file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_sphview(dir.file("missing.out")), SphViewError);
}

}  // namespace
}  // namespace sph::test
