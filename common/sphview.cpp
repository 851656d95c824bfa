#include "sphview.hpp"

#include <bit>
#include <cerrno>
#include <cstring>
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

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SphViewError(path + ": cannot open: " + std::strerror(errno));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

SphViewWriter::SphViewWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot open output file '" + path + "': " + std::strerror(errno));
}

void SphViewWriter::write_header(std::uint32_t n) {
  n_ = n;
  unsigned char header[kSphViewHeaderBytes];
  std::memcpy(header, kSphViewMagic, 10);
  put_u32(header + 10, n);
  put_u32(header + 14, std::bit_cast<std::uint32_t>(1.0f));
  if (std::fwrite(header, 1, sizeof header, file_) != sizeof header)
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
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
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() || std::fflush(file_) != 0)
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
}

void SphViewWriter::close() {
  if (file_ && std::fclose(file_) != 0) {
    file_ = nullptr;
    throw std::runtime_error("cannot close '" + path_ + "': " + std::strerror(errno));
  }
  file_ = nullptr;
}

SphViewFile read_sphview(const std::string& path) {
  const std::vector<unsigned char> bytes = read_bytes(path);
  if (bytes.size() < kSphViewHeaderBytes)
    throw SphViewError(path + ": truncated header (" + std::to_string(bytes.size()) + " of 18 bytes)");
  if (std::memcmp(bytes.data(), kSphViewMagic, 10) != 0)
    throw SphViewError(path + ": not an SPHView01 file (the first line is not 'SPHView01')");
  SphViewFile file;
  file.n = get_u32(bytes.data() + 10);
  file.scale = std::bit_cast<float>(get_u32(bytes.data() + 14));
  const std::size_t frame_bytes = kSphViewParticleBytes * file.n;
  const std::size_t body = bytes.size() - kSphViewHeaderBytes;
  if (file.n == 0) {
    if (body != 0) throw SphViewError(path + ": n = 0 but the file has frame data");
    return file;
  }
  if (body % frame_bytes != 0) {
    std::ostringstream msg;
    msg << path << ": truncated: " << body / frame_bytes << " whole frames then " << body % frame_bytes << " of "
        << frame_bytes << " bytes of a partial frame";
    throw SphViewError(msg.str());
  }
  const unsigned char* in = bytes.data() + kSphViewHeaderBytes;
  for (std::size_t f = 0; f < body / frame_bytes; ++f) {
    std::vector<float> xy(2 * std::size_t{file.n});
    for (std::size_t i = 0; i < file.n; ++i, in += kSphViewParticleBytes) {
      xy[2 * i] = std::bit_cast<float>(get_u32(in));
      xy[2 * i + 1] = std::bit_cast<float>(get_u32(in + 4));
    }
    file.frames.push_back(std::move(xy));
  }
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
    const std::uint32_t n = get_u32(a.data() + 10);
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
