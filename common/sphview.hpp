// SPHView01, the starter's binary frame format (docs/physics.md, the run and the file), big-endian:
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

/// An output that could not be written (a full disk, a quota, an I/O error): a frame of the SPHView01 file, a
/// row of --observables or the --final-state CSV. One line naming the file, what could not be written and the
/// system's reason; the writer has cut the file back to what was whole before it. The driver exits
/// kExitOutputFailed (4) on it.
class OutputWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// After a failed write to `file` (it is closed, ignoring the error its flush gives again), cuts `path`, when it
/// is a regular file longer than `whole_bytes`, back to that length: the part of the failed write that reached it
/// goes, what was whole before stays. Returns "" or why the cut failed. For every writer of an output file.
std::string close_and_cut_back(std::FILE*& file, const std::string& path, std::uint64_t whole_bytes);

/// Opens an output a checkpointed run wrote, to go on writing it (--restart): refuses (std::runtime_error naming
/// `what` and the file) one that is missing or holds fewer than `whole_bytes` or whose first bytes are not `start`,
/// then cuts it back to `whole_bytes` (what the run wrote after its checkpoint goes) and leaves it open at its end.
std::FILE* reopen_cut_back(const std::string& path, std::uint64_t whole_bytes, const std::string& start,
                           const std::string& what);
/// reopen_cut_back's refusal without the reopening: throws as it does, changes nothing. A restart checks each of
/// its outputs so before it cuts any of them.
void check_continuable(const std::string& path, std::uint64_t whole_bytes, const std::string& start,
                       const std::string& what);
/// The first bytes of an SPHView01 file for n particles (for check_continuable).
std::string sphview_header(std::uint32_t n);

/// Writes frames as they come; every frame is one fwrite and is flushed, so a run that stops early
/// leaves only whole frames behind, and one whose frame cannot be written (OutputWriteError) too.
class SphViewWriter {
 public:
  /// Opens (truncates) the file; throws std::runtime_error with the OS reason when it cannot.
  explicit SphViewWriter(const std::string& path);
  /// Goes on with a file that holds the header for n particles and at least `frames` whole frames (--restart): cuts
  /// it back to them and appends after them; write_header is not called. Throws std::runtime_error when the file is
  /// not such a file, before changing it.
  SphViewWriter(const std::string& path, std::uint32_t n, std::size_t frames);
  /// The file's length once every frame written so far is whole.
  [[nodiscard]] std::uint64_t whole_bytes() const { return kSphViewHeaderBytes + frames_ * buffer_.size(); }
  ~SphViewWriter();
  SphViewWriter(const SphViewWriter&) = delete;
  SphViewWriter& operator=(const SphViewWriter&) = delete;

  /// The 18-byte header, once, before the first frame.
  void write_header(std::uint32_t n);
  /// xy: 2n positions in original particle order. Throws OutputWriteError when the frame cannot be
  /// written, after cutting the file back to the header and the frames before it.
  void write_frame(const std::vector<float>& xy);
  void close();

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::uint32_t n_ = 0;
  std::size_t frames_ = 0;  // whole frames written (flushed) so far
  std::vector<unsigned char> buffer_;
};

/// Every refusal of an input file: one line that names the file, what is wrong and what the file holds
/// (its size, the header's count), so that a tool can print it as it is and exit 2.
class SphViewError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a reader does with a file that ends in a partial frame: what a run leaves when it is killed while
/// writing one (kill -9, a lost session, a time limit). Every other damaged file is refused either way.
enum class PartialFrame {
  refuse,  ///< one line naming the file, as for any other damaged file (the tools' --strict)
  drop,    ///< read the whole frames before it; partial_frame_note() says what was left out
};

/// Reads an SPHView01 file frame by frame, holding one frame at a time (the caller's vector), so that
/// runs of any length can be compared or converted in bounded memory.
///
/// The constructor checks everything that the header and the file's size can tell before any frame is
/// read: that the path is a regular file that opens, the magic, a whole header, a particle count that is
/// neither 0 nor negative as the starter's signed int and that fits the file (a frame of 12 n bytes), and
/// that the frames are whole. No allocation depends on the header's n until n has been checked against
/// the file's size, so a hostile header costs no memory. A header with no frame after it is valid: it is
/// what a run leaves that stopped before its first frame. A partial last frame is refused, or with
/// PartialFrame::drop left out, provided at least one whole frame comes before it.
class SphViewReader {
 public:
  /// Throws SphViewError (one line, naming the file) on every bad input.
  explicit SphViewReader(const std::string& path, PartialFrame partial = PartialFrame::refuse);
  ~SphViewReader();
  SphViewReader(const SphViewReader&) = delete;
  SphViewReader& operator=(const SphViewReader&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::uint32_t n() const { return n_; }
  [[nodiscard]] float scale() const { return scale_; }
  /// The whole frames the file holds, from its size when it was opened.
  [[nodiscard]] std::size_t frames() const { return frames_; }
  /// The frames next_frame has returned so far (the index of the next one).
  [[nodiscard]] std::size_t frames_read() const { return frames_read_; }
  /// The bytes of a partial last frame left out under PartialFrame::drop (0 when the file ends on a frame).
  [[nodiscard]] std::uint64_t ignored_bytes() const { return ignored_bytes_; }
  /// One line for a tool's warning when a partial last frame was left out, naming the file, the frames kept
  /// and the bytes ignored; "" when the file ends on a frame.
  [[nodiscard]] const std::string& partial_frame_note() const { return partial_note_; }

  /// Reads the next frame into xy (resized to 2n: x0, y0, x1, y1, ...); false after the last frame.
  /// Throws SphViewError when the file cannot deliver a frame its size promised (it shrank, a read error).
  bool next_frame(std::vector<float>& xy);

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::uint32_t n_ = 0;
  float scale_ = 1;
  std::size_t frames_ = 0;
  std::size_t frames_read_ = 0;
  std::uint64_t ignored_bytes_ = 0;
  std::string partial_note_;
  std::vector<unsigned char> chunk_;  // a bounded read buffer: frames are decoded a chunk of particles at a time
};

/// A whole SPHView01 file in memory.
struct SphViewFile {
  std::uint32_t n = 0;
  float scale = 1;
  std::vector<std::vector<float>> frames;  // each 2n: x0, y0, x1, y1, ...
};

/// Reads a whole file through SphViewReader (for the tests and small files; tools stream instead).
/// Throws SphViewError as the reader does.
SphViewFile read_sphview(const std::string& path, PartialFrame partial = PartialFrame::refuse);

/// Where two files first differ, for explaining a mismatch against the reference.
struct FirstDifference {
  bool identical = true;
  std::string where;  // "header", "frame 12, particle 7 (x: 0.25 vs 0.250001)", "file lengths: ..."
};
FirstDifference first_difference(const std::string& path_a, const std::string& path_b);

}  // namespace sph
