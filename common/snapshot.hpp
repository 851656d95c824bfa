// A rung's snapshot: the bytes a checkpoint holds so that a restarted run goes on exactly as the uninterrupted one
// (docs/checks.md, "Checkpoint and restart"). Each family writes what its next steps depend on, with these two
// classes: plain values and arrays of trivially copyable types, read back in the order they were written. The
// snapshot is the rung's own; the checkpoint file around it (common/checkpoint.hpp) refuses a snapshot of another
// rung, precision or build, so a reader never meets another rung's layout.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "state.hpp"

namespace sph {

/// A snapshot that does not hold what its reader expects (cut short, or bytes left over).
class SnapshotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SnapshotWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <class T>
  void put(const std::vector<T>& values) {
    put_span(values.data(), values.size());
  }
  /// The first `count` values of an array, read back as a vector of `count` (no copy of the array made first).
  template <class T>
  void put_span(const T* values, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(count));
    bytes_.append(reinterpret_cast<const char*>(values), count * sizeof(T));
  }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }
  /// Empties it, keeping its memory: a run that checkpoints every N steps reuses one buffer, not fresh pages.
  void clear() { bytes_.clear(); }

 private:
  std::string bytes_;
};

class SnapshotReader {
 public:
  explicit SnapshotReader(const std::string& bytes) : bytes_(bytes) {}

  template <class T>
  void get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    take(&value, sizeof(T));
  }
  template <class T>
  void get(std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::uint64_t count = 0;
    get(count);
    if (count > (bytes_.size() - at_) / (sizeof(T) ? sizeof(T) : 1))
      throw SnapshotError("snapshot: an array of " + std::to_string(count) + " runs past the end");
    values.resize(count);
    take(values.data(), count * sizeof(T));
  }
  /// Every byte was read: a rung that reads less than it wrote is a defect the restart reports.
  void finish() const {
    if (at_ != bytes_.size())
      throw SnapshotError("snapshot: " + std::to_string(bytes_.size() - at_) + " bytes left unread");
  }

 private:
  void take(void* to, std::size_t size) {
    if (size > bytes_.size() - at_) throw SnapshotError("snapshot: cut short");
    if (size) std::memcpy(to, bytes_.data() + at_, size);
    at_ += size;
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

/// An array that must hold `count` values (a rung's own array beside the state).
template <class T>
void get_sized(SnapshotReader& in, std::vector<T>& values, std::size_t count, const char* what) {
  in.get(values);
  if (values.size() != count)
    throw SnapshotError(std::string("snapshot: ") + what + " holds " + std::to_string(values.size()) + ", not " +
                        std::to_string(count));
}

/// The whole state, every array (what a state-vector rung's snapshot is).
template <class Real>
void put_state(SnapshotWriter& out, const ParticleState<Real>& s) {
  out.put(static_cast<std::uint64_t>(s.n));
  out.put(s.mass);
  for (const std::vector<Real>* field : {&s.rho, &s.x, &s.vh, &s.v, &s.a, &s.drho}) out.put(*field);
}

template <class Real>
void get_state(SnapshotReader& in, ParticleState<Real>& s) {
  std::uint64_t n = 0;
  in.get(n);
  s.n = n;
  in.get(s.mass);
  for (std::vector<Real>* field : {&s.rho, &s.x, &s.vh, &s.v, &s.a, &s.drho}) in.get(*field);
  if (s.rho.size() != n || s.x.size() != 2 * n || s.vh.size() != 2 * n || s.v.size() != 2 * n || s.a.size() != 2 * n ||
      (!s.drho.empty() && s.drho.size() != n))
    throw SnapshotError("snapshot: the state's arrays do not match n = " + std::to_string(n));
}

}  // namespace sph
