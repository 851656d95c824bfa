// SPHView01, the starter's binary frame format (SPEC section 7), big-endian:
//   "SPHView01\n" | n (uint32) | scale = 1.0 (float32) | frames of n x (x float32, y float32, colour uint32 = 0)
// There is no frame marker: a reader reads whole frames until the end of the file.
#pragma once

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

inline constexpr char kSphViewMagic[] = "SPHView01\n";  // 10 bytes without the terminating NUL
inline constexpr std::size_t kSphViewHeaderBytes = 18;
inline constexpr std::size_t kSphViewParticleBytes = 12;

/// Writes frames as they come; every frame is one fwrite and is flushed, so a run that stops early
/// leaves only whole frames behind.
class SphViewWriter {
 public:
  /// Opens (truncates) the file; throws std::runtime_error with the OS reason when it cannot.
  explicit SphViewWriter(const std::string& path);
  ~SphViewWriter();
  SphViewWriter(const SphViewWriter&) = delete;
  SphViewWriter& operator=(const SphViewWriter&) = delete;

  /// The 18-byte header, once, before the first frame.
  void write_header(std::uint32_t n);
  /// xy: 2n positions in original particle order.
  void write_frame(const std::vector<float>& xy);
  void close();

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::uint32_t n_ = 0;
  std::vector<unsigned char> buffer_;
};

class SphViewError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A whole SPHView01 file in memory.
struct SphViewFile {
  std::uint32_t n = 0;
  float scale = 1;
  std::vector<std::vector<float>> frames;  // each 2n: x0, y0, x1, y1, ...
};

/// Reads and validates a file; throws SphViewError saying what is wrong (bad magic, truncated header,
/// a partial last frame with its byte count).
SphViewFile read_sphview(const std::string& path);

/// Where two files first differ, for explaining a mismatch against the reference.
struct FirstDifference {
  bool identical = true;
  std::string where;  // "header", "frame 12, particle 7 (x: 0.25 vs 0.250001)", "file lengths: ..."
};
FirstDifference first_difference(const std::string& path_a, const std::string& path_b);

}  // namespace sph
