#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "build_info.hpp"
#include "json.hpp"
#include "sphview.hpp"

namespace sph {

namespace {

constexpr char kMagic[] = "SPH-CHECKPOINT 1\n";  // the file's first line; the header follows, then a blank line
constexpr std::size_t kMagicBytes = sizeof kMagic - 1;

// FNV-1a over 8-byte words (the tail byte by byte): a checksum against a file cut or changed, not against an
// adversary; a word at a time keeps a 100 MB checkpoint's check near memory speed. Fed in pieces (the header, then
// the snapshot where it lies), it gives what one pass over the whole file would.
class Checksum {
 public:
  void add(const char* data, std::size_t size) {
    while (size > 0 && pending_ > 0) take_byte(*data++), --size;  // finish the word a previous piece began
    for (; size >= 8; data += 8, size -= 8) {
      std::uint64_t word;
      std::memcpy(&word, data, 8);
      hash_ = (hash_ ^ word) * kPrime;
    }
    while (size > 0) take_byte(*data++), --size;
  }
  [[nodiscard]] std::uint64_t value() const {
    std::uint64_t hash = hash_;
    for (std::size_t i = 0; i < pending_; ++i) hash = (hash ^ static_cast<unsigned char>(word_[i])) * kPrime;
    return hash;
  }

 private:
  void take_byte(char c) {
    word_[pending_++] = c;
    if (pending_ < 8) return;
    std::uint64_t word;
    std::memcpy(&word, word_, 8);
    hash_ = (hash_ ^ word) * kPrime;
    pending_ = 0;
  }
  static constexpr std::uint64_t kPrime = 0x100000001b3ull;
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
  char word_[8] = {};
  std::size_t pending_ = 0;
};

std::string header_text(const CheckpointInfo& c) {
  std::ostringstream out;
  out << "rung " << c.rung << "\nprecision " << c.precision << "\nbuild " << c.build << "\nn " << c.n << "\nsteps "
      << c.steps << "\nframes " << c.frames << "\noutput_bytes " << c.output_bytes << "\nobservables_bytes "
      << c.observables_bytes << "\n"
      << c.parameters;
  return out.str();
}

}  // namespace

std::string checkpoint_parameters(const Params& p) {
  std::ostringstream out;
  auto line = [&](const char* flag, const std::string& value) { out << flag << " " << value << "\n"; };
  line("-f", std::to_string(p.steps_per_frame));
  line("-t", shortest_text(p.dt));
  line("-s", shortest_text(p.h));
  line("-d", shortest_text(p.rho0));
  line("-k", shortest_text(p.k));
  line("-v", shortest_text(p.mu));
  line("-g", shortest_text(p.g));
  line("--scene", scene_name(p.scene));
  line("--physics", model_name(p.model));
  line("--alpha", shortest_text(p.alpha));
  line("--delta", shortest_text(p.delta));
  line("--skin", shortest_text(p.skin));
  line("--box-scale", shortest_text(p.box_scale));
  line("--leaf-size", std::to_string(p.leaf_size));
  line("--evict-every", std::to_string(p.evict_every));
  line("--evict-margin", shortest_text(p.evict_margin));
  line("--perturb", shortest_text(p.perturb));
  line("--seed", std::to_string(p.seed));
  line("--spacing-ratio", shortest_text(p.spacing_ratio));
  return out.str();
}

std::string build_identity() { return std::string("g++ ") + __VERSION__ + ", " + SPH_BUILD_FLAGS; }

void write_checkpoint(const std::string& path, const CheckpointInfo& info, const std::string& snapshot) {
  // The header and the snapshot's length, the snapshot where it lies (not copied), the checksum of both.
  std::string head = kMagic + header_text(info) + "\n";
  const std::uint64_t body = snapshot.size();
  head.append(reinterpret_cast<const char*>(&body), sizeof body);
  Checksum sum;
  sum.add(head.data(), head.size());
  sum.add(snapshot.data(), snapshot.size());
  const std::uint64_t tail = sum.value();

  const std::string temporary = path + ".partial";
  auto fail = [&](const std::string& what) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw OutputWriteError("cannot " + what + " checkpoint '" + path + "': " + std::strerror(error) +
                           "; the previous checkpoint there, if any, is whole");
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail("create");
  auto write_all = [&](const char* data, std::size_t size) {
    for (std::size_t at = 0; at < size;) {
      const ssize_t wrote = ::write(fd, data + at, size - at);
      if (wrote <= 0) {
        ::close(fd);
        fail("write");
      }
      at += static_cast<std::size_t>(wrote);
    }
  };
  write_all(head.data(), head.size());
  write_all(snapshot.data(), snapshot.size());
  write_all(reinterpret_cast<const char*>(&tail), sizeof tail);
  // On disk before it replaces the old one: a crash now leaves one whole checkpoint, old or new.
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("flush");
  }
  if (::close(fd) != 0) fail("close");
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail("rename into place the");
}

Checkpoint read_checkpoint(const std::string& path) {
  const std::string where = "--restart " + path + ": ";
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw BadInput(where + "cannot open it: " + std::strerror(errno));
  std::string bytes(static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg())), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
    throw BadInput(where + "cannot read it: " + std::strerror(errno));
  if (bytes.compare(0, kMagicBytes, kMagic) != 0)
    throw BadInput(where + "not a checkpoint (it does not start with '" + std::string(kMagic, kMagicBytes - 1) +
                   "'; checkpoints are written by --checkpoint FILE)");
  const std::size_t header_end = bytes.find("\n\n", kMagicBytes);
  constexpr std::size_t kWord = sizeof(std::uint64_t);
  if (header_end == std::string::npos || bytes.size() < header_end + 2 + 2 * kWord)
    throw BadInput(where + "cut short (" + std::to_string(bytes.size()) + " bytes): a run killed while writing it? " +
                   "A checkpoint is renamed into place only when whole; this one was copied or cut afterwards");
  std::uint64_t body = 0, sum = 0;
  std::memcpy(&body, bytes.data() + header_end + 2, kWord);
  const std::size_t body_at = header_end + 2 + kWord;
  if (body > bytes.size() - body_at - kWord || bytes.size() != body_at + body + kWord)
    throw BadInput(where + "cut short or padded: " + std::to_string(bytes.size()) + " bytes, its header says " +
                   std::to_string(body_at + body + kWord));
  std::memcpy(&sum, bytes.data() + body_at + body, kWord);
  Checksum computed;
  computed.add(bytes.data(), body_at + body);
  if (computed.value() != sum) throw BadInput(where + "corrupted: its checksum does not match its contents");

  Checkpoint c;
  std::istringstream header(bytes.substr(kMagicBytes, header_end + 1 - kMagicBytes));
  std::string key, line;
  std::ostringstream parameters;
  while (std::getline(header, line)) {
    const std::size_t space = line.find(' ');
    key = line.substr(0, space);
    const std::string value = space == std::string::npos ? "" : line.substr(space + 1);
    CheckpointInfo& i = c.info;
    if (key == "rung")
      i.rung = value;
    else if (key == "precision")
      i.precision = value;
    else if (key == "build")
      i.build = value;
    else if (key == "n")
      i.n = std::stoull(value);
    else if (key == "steps")
      i.steps = std::stoll(value);
    else if (key == "frames")
      i.frames = std::stoi(value);
    else if (key == "output_bytes")
      i.output_bytes = std::stoull(value);
    else if (key == "observables_bytes")
      i.observables_bytes = std::stoull(value);
    else
      parameters << line << "\n";
  }
  c.info.parameters = parameters.str();
  c.snapshot = bytes.substr(body_at, body);
  return c;
}

void check_continues(const CheckpointInfo& saved, const CheckpointInfo& here, const Params& params,
                     const std::string& path) {
  const std::string where = "--restart " + path + ": ";
  if (saved.rung != here.rung || saved.precision != here.precision)
    throw BadInput(where + "written by rung " + saved.rung + " (" + saved.precision + "); this is " + here.rung + " (" +
                   here.precision + "): restart it with sph-" + saved.rung +
                   (saved.precision == "double" ? "-f64" : ""));
  if (saved.build != here.build)
    throw BadInput(where + "written by another build (" + saved.build + "; this one is " + here.build +
                   "), whose arithmetic may round differently: restart it with the build that wrote it");
  std::istringstream a(saved.parameters), b(here.parameters);
  std::string line_a, line_b;
  while (std::getline(a, line_a) && std::getline(b, line_b)) {
    if (line_a == line_b) continue;
    const std::string flag = line_a.substr(0, line_a.find(' '));
    throw BadInput(where + "the run it continues had " + line_a + "; this one has " + line_b +
                   ": give the checkpointed run's " + flag);
  }
  if (saved.parameters != here.parameters) throw BadInput(where + "its parameters are not this executable's");
  if (saved.n != here.n)
    throw BadInput(where + "holds " + std::to_string(saved.n) + " particles; this run places " +
                   std::to_string(here.n));
  if (saved.frames > params.frames)
    throw BadInput(where + "the run had written " + std::to_string(saved.frames) + " frames, more than -F " +
                   std::to_string(params.frames) + " asks for");
}

}  // namespace sph
