#include "sphview.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace sph {

namespace {

void put_u32(unsigned char* out, std::uint32_t value) {
  out[0] = static_cast<unsigned char>(value >> 24);
  out[1] = static_cast<unsigned char>(value >> 16);
  out[2] = static_cast<unsigned char>(value >> 8);
  out[3] = static_cast<unsigned char>(value);
}

std::uint32_t get_u32(const unsigned char* in) {
  return (std::uint32_t{in[0]} << 24) | (std::uint32_t{in[1]} << 16) | (std::uint32_t{in[2]} << 8) |
         std::uint32_t{in[3]};
}

// The raw bytes, for the byte-for-byte comparison. A directory opens as an ifstream on Linux and then throws
// std::ios_failure from inside the iterator at the first read: refuse it here, as the reader does.
std::vector<unsigned char> read_bytes(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw SphViewError(path + " is a directory, not an SPHView01 file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SphViewError(path + ": cannot open: " + std::strerror(errno));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

SphViewWriter::SphViewWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot open output file '" + path + "': " + std::strerror(errno));
}

std::string sphview_header(std::uint32_t n) {
  unsigned char header[kSphViewHeaderBytes];
  std::memcpy(header, kSphViewMagic, 10);
  put_u32(header + 10, n);
  put_u32(header + 14, std::bit_cast<std::uint32_t>(1.0f));
  return {reinterpret_cast<const char*>(header), sizeof header};
}

SphViewWriter::SphViewWriter(const std::string& path, std::uint32_t n, std::size_t frames)
    : path_(path), n_(n), frames_(frames), buffer_(kSphViewParticleBytes * n) {
  file_ = reopen_cut_back(path, whole_bytes(), sphview_header(n), "-o (output file)");
}

namespace {

// Why `file` (open for reading at its start) cannot be continued, or "".
std::string continuation_refusal(std::FILE* file, std::uint64_t whole_bytes, const std::string& start) {
  struct stat info {};
  if (::fstat(fileno(file), &info) != 0 || !S_ISREG(info.st_mode)) return "not a regular file";
  if (static_cast<std::uint64_t>(info.st_size) < whole_bytes)
    return "holds " + std::to_string(info.st_size) + " bytes, fewer than the " + std::to_string(whole_bytes) +
           " the checkpoint says were written";
  std::string first(start.size(), '\0');
  if (std::fread(first.data(), 1, first.size(), file) != first.size() || first != start)
    return "does not start as the checkpointed run's did (another scene, size or file)";
  return "";
}

std::FILE* open_continuable(const std::string& path, std::uint64_t whole_bytes, const std::string& start,
                            const std::string& what, const char* mode) {
  const std::string where = what + " '" + path + "'";
  std::FILE* file = std::fopen(path.c_str(), mode);
  if (!file) throw std::runtime_error(where + ": cannot open it to go on writing: " + std::strerror(errno));
  const std::string refusal = continuation_refusal(file, whole_bytes, start);
  if (refusal.empty()) return file;
  std::fclose(file);
  throw std::runtime_error(where + ": " + refusal + "; restart with the output the checkpointed run wrote");
}

}  // namespace

void check_continuable(const std::string& path, std::uint64_t whole_bytes, const std::string& start,
                       const std::string& what) {
  std::fclose(open_continuable(path, whole_bytes, start, what, "rb"));
}

std::FILE* reopen_cut_back(const std::string& path, std::uint64_t whole_bytes, const std::string& start,
                           const std::string& what) {
  std::FILE* file = open_continuable(path, whole_bytes, start, what, "r+b");
  if (::ftruncate(fileno(file), static_cast<off_t>(whole_bytes)) != 0 || std::fseek(file, 0, SEEK_END) != 0) {
    const int error = errno;
    std::fclose(file);
    throw std::runtime_error(what + " '" + path + "': cannot cut it back to its whole part: " + std::strerror(error));
  }
  return file;
}

void SphViewWriter::write_header(std::uint32_t n) {
  n_ = n;
  const std::string header = sphview_header(n);
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size())
    throw OutputWriteError("cannot write the header to '" + path_ + "': " + std::strerror(errno));
  buffer_.resize(kSphViewParticleBytes * n);
}

SphViewWriter::~SphViewWriter() {
  if (file_) std::fclose(file_);
}

void SphViewWriter::write_frame(const std::vector<float>& xy) {
  if (xy.size() != 2 * std::size_t{n_}) throw std::logic_error("write_frame: wrong number of coordinates");
  unsigned char* out = buffer_.data();
  for (std::size_t i = 0; i < n_; ++i, out += kSphViewParticleBytes) {
    put_u32(out, std::bit_cast<std::uint32_t>(xy[2 * i]));
    put_u32(out + 4, std::bit_cast<std::uint32_t>(xy[2 * i + 1]));
    put_u32(out + 8, 0);
  }
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) == buffer_.size() && std::fflush(file_) == 0) {
    ++frames_;
    return;
  }
  const int error = errno;
  // Part of the frame (or, for frame 0, of the header) may have reached the file.
  const std::string not_cut = close_and_cut_back(file_, path_, kSphViewHeaderBytes + frames_ * buffer_.size());
  throw OutputWriteError("cannot write frame " + std::to_string(frames_) + " to '" + path_ +
                         "': " + std::strerror(error) + "; " +
                         (not_cut.empty() ? "the " + std::to_string(frames_) + " frames before it are whole"
                                          : "the file could not be cut back to its whole frames (" + not_cut + ")"));
}

std::string close_and_cut_back(std::FILE*& file, const std::string& path, std::uint64_t whole_bytes) {
  std::fclose(file);
  file = nullptr;
  struct stat info {};
  const auto whole = static_cast<off_t>(whole_bytes);
  if (::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && info.st_size > whole &&
      ::truncate(path.c_str(), whole) != 0)
    return std::strerror(errno);
  return "";
}

void SphViewWriter::close() {
  if (file_ && std::fclose(file_) != 0) {
    file_ = nullptr;
    throw std::runtime_error("cannot close '" + path_ + "': " + std::strerror(errno));
  }
  file_ = nullptr;
}

namespace {

// The starter's n is a signed int: a count from 2^31 on reads as negative there, whatever the file holds.
constexpr std::uint32_t kFirstNegativeCount = std::uint32_t{1} << 31;
// Frames are decoded this many particles at a time, so the read buffer stays small at any n.
constexpr std::size_t kChunkParticles = 4096;

// The first bytes of a file that is not SPHView01, printable, for the refusal: a text file, an image, a
// CSV given by mistake are told apart by them.
std::string quoted_prefix(const unsigned char* bytes, std::size_t count) {
  std::string out = "\"";
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char c = bytes[i];
    if (c == '\n') {
      out += "\\n";
    } else if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  return out + "\"";
}

}  // namespace

SphViewReader::SphViewReader(const std::string& path, PartialFrame partial) : path_(path) {
  // stat before open: opening a FIFO would block until a writer came, and a directory opens fine on Linux
  // and only fails at the first read.
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) throw SphViewError(path + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw SphViewError(path + " is a directory, not an SPHView01 file");
  if (!S_ISREG(info.st_mode))
    throw SphViewError(path +
                       " is not a regular file (a device, pipe or socket): an SPHView01 file's frame "
                       "count comes from its size");
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw SphViewError(path + ": cannot open: " + std::strerror(errno));
  // The size of what was opened, not of what the path named a moment ago.
  if (::fstat(fileno(file_), &info) != 0 || !S_ISREG(info.st_mode)) {
    std::fclose(file_);
    file_ = nullptr;
    throw SphViewError(path + ": cannot read its size: " + std::strerror(errno));
  }
  const auto size = static_cast<std::uint64_t>(info.st_size);
  try {
    unsigned char header[kSphViewHeaderBytes];
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(size, kSphViewHeaderBytes));
    if (std::fread(header, 1, want, file_) != want)
      throw SphViewError(path + ": cannot read the header: " + std::strerror(errno));
    // The magic first, on whatever is there: a short text file is foreign before it is truncated.
    const std::size_t magic_bytes = std::min<std::size_t>(want, 10);
    if (std::memcmp(header, kSphViewMagic, magic_bytes) != 0)
      throw SphViewError(path + ": not an SPHView01 file (it starts with " + quoted_prefix(header, magic_bytes) +
                         ", not \"SPHView01\\n\"; " + std::to_string(size) + " bytes)");
    if (want < kSphViewHeaderBytes)
      throw SphViewError(path + ": truncated header (" + std::to_string(want) + " of 18 bytes)");
    n_ = get_u32(header + 10);
    scale_ = std::bit_cast<float>(get_u32(header + 14));

    const std::uint64_t body = size - kSphViewHeaderBytes;
    const std::uint64_t frame_bytes = std::uint64_t{kSphViewParticleBytes} * n_;  // < 2^36: no overflow
    const std::string holds = std::to_string(body) + " bytes after its 18-byte header";
    const std::string count = "header says n = " + std::to_string(n_) + " particles";
    const std::string frame_size = " (" + std::to_string(frame_bytes) + " bytes a frame)";
    if (n_ == 0) throw SphViewError(path + ": " + count + ", and a run has at least one; the file has " + holds);
    if (n_ >= kFirstNegativeCount)
      throw SphViewError(path + ": " + count + frame_size + ", which is negative (" +
                         std::to_string(static_cast<std::int64_t>(n_) - (std::int64_t{1} << 32)) +
                         ") as the starter's signed 32-bit count; the file has " + holds);
    if (body > 0 && body < frame_bytes)
      throw SphViewError(path + ": " + count + frame_size + " but the file has " + holds +
                         ": not even one whole frame");
    frames_ = static_cast<std::size_t>(body / frame_bytes);
    ignored_bytes_ = body % frame_bytes;
    if (ignored_bytes_ != 0) {
      std::ostringstream msg;
      if (partial == PartialFrame::refuse) {
        msg << path << ": truncated: " << frames_ << " whole frames then " << ignored_bytes_ << " of " << frame_bytes
            << " bytes of a partial frame (n = " << n_ << ")";
        throw SphViewError(msg.str());
      }
      msg << path << ": ends in a partial frame (a run stopped while writing it?): read its " << frames_
          << " whole frames and ignored the " << ignored_bytes_ << " of " << frame_bytes << " bytes of frame "
          << frames_ << " after them; --strict refuses such a file";
      partial_note_ = msg.str();
    }
  } catch (...) {
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
}

SphViewReader::~SphViewReader() {
  if (file_) std::fclose(file_);
}

bool SphViewReader::next_frame(std::vector<float>& xy) {
  if (frames_read_ == frames_) return false;
  // n has been checked against the file's size: this allocation is at most the file's own size.
  xy.resize(2 * std::size_t{n_});
  chunk_.resize(kSphViewParticleBytes * std::min<std::size_t>(n_, kChunkParticles));
  for (std::size_t first = 0; first < n_; first += kChunkParticles) {
    const std::size_t count = std::min<std::size_t>(n_ - first, kChunkParticles);
    const std::size_t want = kSphViewParticleBytes * count;
    if (std::fread(chunk_.data(), 1, want, file_) != want) {
      const std::string why = std::ferror(file_) ? std::strerror(errno) : "it ended early (did it shrink?)";
      throw SphViewError(path_ + ": cannot read frame " + std::to_string(frames_read_) + " of the " +
                         std::to_string(frames_) + " its size promised: " + why);
    }
    const unsigned char* in = chunk_.data();
    for (std::size_t i = first; i < first + count; ++i, in += kSphViewParticleBytes) {
      xy[2 * i] = std::bit_cast<float>(get_u32(in));
      xy[2 * i + 1] = std::bit_cast<float>(get_u32(in + 4));
    }
  }
  ++frames_read_;
  return true;
}

SphViewFile read_sphview(const std::string& path, PartialFrame partial) {
  SphViewReader reader(path, partial);
  SphViewFile file;
  file.n = reader.n();
  file.scale = reader.scale();
  file.frames.reserve(reader.frames());
  std::vector<float> xy;
  while (reader.next_frame(xy)) file.frames.push_back(xy);
  return file;
}

FirstDifference first_difference(const std::string& path_a, const std::string& path_b) {
  const std::vector<unsigned char> a = read_bytes(path_a);
  const std::vector<unsigned char> b = read_bytes(path_b);
  FirstDifference diff;
  if (a == b) return diff;
  diff.identical = false;
  const std::size_t common = std::min(a.size(), b.size());
  std::size_t at = 0;
  while (at < common && a[at] == b[at]) ++at;
  std::ostringstream where;
  if (at < kSphViewHeaderBytes) {
    where << "header, byte " << at;
  } else if (at == common) {
    where << "file lengths differ (" << a.size() << " vs " << b.size() << " bytes); the common prefix is identical";
  } else {
    // A header with n = 0 has no frames to place the byte in (and would divide by zero below).
    const std::uint32_t n = std::max<std::uint32_t>(get_u32(a.data() + 10), 1);
    const std::size_t offset = at - kSphViewHeaderBytes;
    const std::size_t frame = offset / (kSphViewParticleBytes * n);
    const std::size_t particle = (offset / kSphViewParticleBytes) % n;
    const std::size_t field = (offset % kSphViewParticleBytes) / 4;
    const std::size_t start = at - (offset % 4);
    where << "frame " << frame << ", particle " << particle << ", field "
          << (field == 0   ? "x"
              : field == 1 ? "y"
                           : "colour");
    if (field < 2 && start + 4 <= common) {
      where.precision(9);
      where << " (" << std::bit_cast<float>(get_u32(a.data() + start)) << " vs "
            << std::bit_cast<float>(get_u32(b.data() + start)) << ")";
    }
  }
  diff.where = where.str();
  return diff;
}

}  // namespace sph
