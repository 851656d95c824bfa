// The few collective operations a domain-decomposed rung needs (variants/mpi.cpp, variants/mpi/), behind an interface,
// so that the same rung runs in-process on one rank (OneRank below: the registry, the ladder tests and the benchmark,
// with no MPI library) and on many under mpirun (MpiRanks in variants/mpi_main.cpp, the only file that includes
// <mpi.h>). Every call is collective: all ranks make it, in the same order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace sph {

class Ranks {
 public:
  virtual ~Ranks() = default;
  [[nodiscard]] virtual int rank() const = 0;
  [[nodiscard]] virtual int size() const = 0;

  /// All-to-all with a variable count per pair: send[q] goes to rank q, recv[q] arrives from rank q.
  virtual void exchange(const std::vector<std::vector<std::byte>>& send, std::vector<std::vector<std::byte>>& recv) = 0;
  /// The same among neighbours only: send[q] goes to and recv[q] arrives from each rank q in `peers`, a set that is
  /// the same on both sides of every pair (q is among r's peers exactly when r is among q's) and leaves this rank
  /// out; the buffers of every other rank are sent nothing and receive nothing. No rank waits on one it does not
  /// exchange with. The default (one rank, or a library with only the collective) is exchange().
  virtual void exchange_among(const std::vector<int>& peers, const std::vector<std::vector<std::byte>>& send,
                              std::vector<std::vector<std::byte>>& recv) {
    (void)peers;
    exchange(send, recv);
  }
  /// Element-wise maximum over the ranks, in place (the same vector length on every rank).
  virtual void max(std::vector<double>& values) = 0;
  /// Element-wise sum over the ranks, in place.
  virtual void sum(std::vector<long long>& values) = 0;
  /// root's bytes to every rank (the same length must be known to all: send it first if not).
  virtual void broadcast(std::vector<std::byte>& bytes, int root) = 0;
  /// Every rank's bytes, concatenated in rank order, at rank 0 (empty elsewhere).
  virtual void gather(const std::vector<std::byte>& mine, std::vector<std::byte>& at_root) = 0;

  /// root's value of a trivially copyable `value` to every rank.
  template <class T>
  void broadcast_value(T& value, int root) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<std::byte> bytes(sizeof(T));
    std::memcpy(bytes.data(), &value, sizeof(T));
    broadcast(bytes, root);
    std::memcpy(&value, bytes.data(), sizeof(T));
  }
  /// root's text to every rank (its length first, so the others need not know it).
  void broadcast_text(std::string& text, int root) {
    std::uint64_t length = text.size();
    broadcast_value(length, root);
    std::vector<std::byte> bytes(length);
    std::memcpy(bytes.data(), text.data(), length);
    broadcast(bytes, root);
    text.assign(reinterpret_cast<const char*>(bytes.data()), length);
  }
};

/// One rank, no communication: what is sent to rank 0 arrives from rank 0.
class OneRank final : public Ranks {
 public:
  [[nodiscard]] int rank() const override { return 0; }
  [[nodiscard]] int size() const override { return 1; }
  void exchange(const std::vector<std::vector<std::byte>>& send, std::vector<std::vector<std::byte>>& recv) override {
    recv = send;
  }
  void max(std::vector<double>&) override {}
  void sum(std::vector<long long>&) override {}
  void broadcast(std::vector<std::byte>&, int) override {}
  void gather(const std::vector<std::byte>& mine, std::vector<std::byte>& at_root) override { at_root = mine; }
};

/// Appends a trivially copyable value's bytes.
template <class T>
inline void put(std::vector<std::byte>& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

/// Appends make(0), .., make(count - 1) (trivially copyable T) with one resize: the per-step halo's packing.
template <class T, class Make>
inline void put_all(std::vector<std::byte>& out, std::size_t count, Make&& make) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::size_t at = out.size();
  out.resize(at + count * sizeof(T));
  std::byte* p = out.data() + at;
  for (std::size_t k = 0; k < count; ++k) {
    const T value = make(k);
    std::memcpy(p + k * sizeof(T), &value, sizeof(T));
  }
}

/// Calls use(value) for every T in `in`, in order.
template <class T, class Use>
inline void take_all(const std::vector<std::byte>& in, Use&& use) {
  static_assert(std::is_trivially_copyable_v<T>);
  for (std::size_t at = 0; at + sizeof(T) <= in.size(); at += sizeof(T)) {
    T value;
    std::memcpy(&value, in.data() + at, sizeof(T));
    use(value);
  }
}

}  // namespace sph
