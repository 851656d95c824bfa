// main() of sph-mpi: the MPI rung (variants/mpi.cpp) over MPI_COMM_WORLD, started by mpirun. Every rank
// parses the same command line and places the same particles; rank 0 writes the frames and prints; bad input
// exits 2 and a failed state check 3 on every rank, after MPI_Finalize, so that mpirun returns that status.
// The only file that includes <mpi.h> (built when CMake finds MPI; otherwise sph-mpi is the one-rank rung).
#include <mpi.h>
#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>

#include "common/driver.hpp"
#include "variants/mpi.hpp"

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer (CI's second build): Open MPI keeps allocations of its dlopen'ed components until exit,
// which LeakSanitizer would report as leaks, with no symbols left to suppress them by. This executable alone is
// exempt from the leak check (not from ASan's other checks); the rung's own code is leak-checked in-process,
// where the registry runs the same class on one rank without MPI.
extern "C" int __lsan_is_turned_off() { return 1; }
#endif

namespace sph {
namespace {

void check(int status, const char* what) {
  if (status != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

int as_count(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("MPI: a message over 2 GB");
  return static_cast<int>(bytes);
}

class MpiRanks final : public Ranks {
 public:
  MpiRanks() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    read_fault();
  }
  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return size_; }

  void exchange(const std::vector<std::vector<std::byte>>& send, std::vector<std::vector<std::byte>>& recv) override {
    const auto n = static_cast<std::size_t>(size_);
    std::vector<int> send_counts(n), recv_counts(n), send_at(n), recv_at(n);
    std::size_t total = 0;
    for (std::size_t q = 0; q < n; ++q)
      send_counts[q] = as_count(send[q].size()), send_at[q] = as_count(total), total += send[q].size();
    packed_.resize(total);
    for (std::size_t q = 0; q < n; ++q)
      if (!send[q].empty()) std::memcpy(packed_.data() + send_at[q], send[q].data(), send[q].size());
    check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Alltoall");
    std::size_t received = 0;
    for (std::size_t q = 0; q < n; ++q)
      recv_at[q] = as_count(received), received += static_cast<std::size_t>(recv_counts[q]);
    unpacked_.resize(received);
    check(MPI_Alltoallv(packed_.data(), send_counts.data(), send_at.data(), MPI_BYTE, unpacked_.data(),
                        recv_counts.data(), recv_at.data(), MPI_BYTE, MPI_COMM_WORLD),
          "MPI_Alltoallv");
    recv.resize(n);
    for (std::size_t q = 0; q < n; ++q)
      recv[q].assign(unpacked_.begin() + recv_at[q], unpacked_.begin() + recv_at[q] + recv_counts[q]);
  }
  // Point to point with each peer: the byte counts first, then the bytes, every transfer posted before any wait.
  void exchange_among(const std::vector<int>& peers, const std::vector<std::vector<std::byte>>& send,
                      std::vector<std::vector<std::byte>>& recv) override {
    constexpr int kCountTag = 1, kBytesTag = 2;
    const std::size_t k = peers.size();
    std::vector<unsigned long long> out(k), in(k);
    std::vector<MPI_Request> requests(2 * k);
    recv.resize(static_cast<std::size_t>(size_));
    for (std::vector<std::byte>& r : recv) r.clear();
    for (std::size_t i = 0; i < k; ++i) {
      out[i] = send[static_cast<std::size_t>(peers[i])].size();
      check(MPI_Irecv(&in[i], 1, MPI_UNSIGNED_LONG_LONG, peers[i], kCountTag, MPI_COMM_WORLD, &requests[i]),
            "MPI_Irecv");
      check(MPI_Isend(&out[i], 1, MPI_UNSIGNED_LONG_LONG, peers[i], kCountTag, MPI_COMM_WORLD, &requests[k + i]),
            "MPI_Isend");
    }
    check(MPI_Waitall(as_count(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
    for (std::size_t i = 0; i < k; ++i) {
      std::vector<std::byte>& into = recv[static_cast<std::size_t>(peers[i])];
      into.resize(static_cast<std::size_t>(in[i]));
      const std::vector<std::byte>& from = send[static_cast<std::size_t>(peers[i])];
      check(MPI_Irecv(into.data(), as_count(into.size()), MPI_BYTE, peers[i], kBytesTag, MPI_COMM_WORLD, &requests[i]),
            "MPI_Irecv");
      check(MPI_Isend(from.data(), as_count(from.size()), MPI_BYTE, peers[i], kBytesTag, MPI_COMM_WORLD,
                      &requests[k + i]),
            "MPI_Isend");
    }
    check(MPI_Waitall(as_count(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  }
  void max(std::vector<double>& values) override {
    inject_fault();
    check(MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD),
          "MPI_Allreduce");
  }
  void sum(std::vector<long long>& values) override {
    check(MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD),
          "MPI_Allreduce");
  }
  void broadcast(std::vector<std::byte>& bytes, int root) override {
    check(MPI_Bcast(bytes.data(), as_count(bytes.size()), MPI_BYTE, root, MPI_COMM_WORLD), "MPI_Bcast");
  }
  void gather(const std::vector<std::byte>& mine, std::vector<std::byte>& at_root) override {
    const int count = as_count(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(size_)), at(static_cast<std::size_t>(size_));
    check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
    std::size_t total = 0;
    for (int q = 0; q < size_; ++q) at[q] = as_count(total), total += static_cast<std::size_t>(counts[q]);
    at_root.resize(rank_ == 0 ? total : 0);
    check(MPI_Gatherv(mine.data(), count, MPI_BYTE, at_root.data(), counts.data(), at.data(), MPI_BYTE, 0,
                      MPI_COMM_WORLD),
          "MPI_Gatherv");
  }

 private:
  // Fault injection for tests/mpi_ranks.sh: SPH_MPI_FAULT=RANK:CALL:KIND makes rank RANK fail in its CALL-th
  // max() (one per step at least: the skin rule's displacement), as a failure of that rank alone would:
  // KIND `throw` (an exception) or `oom` (std::bad_alloc). Read once; unset, it costs one branch per call.
  void inject_fault() {
    if (fault_call_ < 0) return;
    if (++calls_ == fault_call_ && fault_rank_ == rank_) {
      if (fault_kind_ == "oom") throw std::bad_alloc();
      throw std::runtime_error("injected fault (SPH_MPI_FAULT) in call " + std::to_string(calls_) + " of max()");
    }
  }
  void read_fault() {
    const char* spec = std::getenv("SPH_MPI_FAULT");
    if (!spec || !*spec) return;
    const std::string text = spec;
    const auto a = text.find(':'), b = a == std::string::npos ? a : text.find(':', a + 1);
    try {
      if (b == std::string::npos) throw std::invalid_argument("two colons");
      fault_rank_ = std::stoi(text.substr(0, a));
      fault_call_ = std::stoll(text.substr(a + 1, b - a - 1));
      fault_kind_ = text.substr(b + 1);
    } catch (const std::logic_error&) {
      fault_call_ = -1;
      std::fprintf(stderr, "sph-mpi: warning: SPH_MPI_FAULT='%s' is not RANK:CALL:KIND (KIND throw or oom); ignored\n",
                   spec);
    }
  }

  int rank_ = 0, size_ = 1;
  int fault_rank_ = -1;
  long long fault_call_ = -1, calls_ = 0;
  std::string fault_kind_;
  std::vector<std::byte> packed_, unpacked_;
};

MpiRanks* world = nullptr;
std::vector<double> fixed_edges;  // --slabs

std::unique_ptr<Simulation<float>> make_on_world(const RungConfig& config) {
  return make_slab_rung(config, *world, fixed_edges);
}

// A failure on some ranks only (RunRole::abort_all): one line naming the rank and the cause, then every rank ends.
void abort_all(int rank_status, const std::string& cause) {
  std::fprintf(stderr, "sph-mpi: rank %d: %s; ending every rank (MPI_Abort, exit %d)\n", world->rank(), cause.c_str(),
               rank_status);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, rank_status);
  std::_Exit(rank_status);  // MPI_Abort does not return; if it did, this process still must not go on
}

// Threads per rank that fit the node (issue 29): unless OMP_NUM_THREADS says otherwise, each rank takes the cores
// of its node over the ranks on it (at least 1), and no more than its affinity mask allows. OpenMP's own default
// is every core for every rank: 4 ranks on 2 cores then run 8 threads that spin against each other, and the
// default dam took over 300 s instead of 4. One warning line from rank 0 when OMP_NUM_THREADS oversubscribes.
void fit_threads_to_node(int rank) {
  MPI_Comm node = MPI_COMM_NULL;
  int on_node = 1;
  if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) == MPI_SUCCESS) {
    MPI_Comm_size(node, &on_node);
    MPI_Comm_free(&node);
  }
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  const int cores = online > 0 ? static_cast<int>(online) : 1;
  const char* given = std::getenv("OMP_NUM_THREADS");
  if (given && *given) {
    const int threads = omp_get_max_threads();
    if (rank == 0 && static_cast<long long>(threads) * on_node > cores)
      std::fprintf(stderr,
                   "sph-mpi: warning: %d ranks x %d threads (OMP_NUM_THREADS) on a node of %d cores: oversubscribed, "
                   "threads will wait for each other; unset OMP_NUM_THREADS to fit them\n",
                   on_node, threads, cores);
    return;
  }
  cpu_set_t mask;
  CPU_ZERO(&mask);
  const int allowed = sched_getaffinity(0, sizeof mask, &mask) == 0 ? CPU_COUNT(&mask) : cores;
  omp_set_num_threads(std::max(1, std::min(allowed, cores / on_node)));
}

bool all_ok(bool ok_here) {
  int ok = ok_here ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return ok == 1;
}

}  // namespace
}  // namespace sph

int main(int argc, char** argv) {
  // Threads inside a rank (OpenMP) never call MPI: only the main thread does.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int status = sph::kExitBadInput;
  {
    sph::MpiRanks ranks;
    sph::world = &ranks;
    sph::fit_threads_to_node(ranks.rank());
    const sph::RunRole role{ranks.rank() == 0, ranks.size(), &sph::all_ok, &sph::abort_all};
    // sph-mpi's own option, taken out before the shared parser sees the rest.
    std::vector<const char*> rest{argv[0]};
    std::string slabs;
    bool help = false;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--slabs" && i + 1 < argc)
        slabs = argv[++i];
      else if (arg.rfind("--slabs=", 0) == 0)
        slabs = arg.substr(8);
      else
        rest.push_back(argv[i]), help = help || arg == "-h" || arg == "--help";
    }
    try {
      if (!slabs.empty() && !help) sph::fixed_edges = sph::parse_slab_edges(slabs, ranks.size());
      status = sph::run_driver<float>(static_cast<int>(rest.size()), rest.data(), sph::find_rung("mpi"),
                                      &sph::make_on_world, role);
      if (help && role.writes)
        std::cout << "\nsph-mpi runs under mpirun: mpirun -np R sph-mpi [options] (-x OMP_NUM_THREADS=T for T threads "
                     "per rank).\n  --slabs X1,..,X(R-1)  fix the slab edges at these x (nondecreasing, in [0, 1]; a "
                     "slab may be empty)\n                       instead of balancing them by particle count at every "
                     "list rebuild\n";
    } catch (const sph::BadInput& e) {  // identical on every rank: each exits 2, rank 0 says why
      if (role.writes) std::cerr << "sph-mpi: error: " << e.what() << "\nRun 'sph-mpi --help' for the options.\n";
      status = sph::kExitBadInput;
    } catch (const std::exception& e) {
      // Only an error on some ranks lands here (the others may be waiting in a collective): stop them all.
      std::fprintf(stderr, "sph-mpi: rank %d: %s\n", ranks.rank(), e.what());
      MPI_Abort(MPI_COMM_WORLD, sph::kExitBadInput);
    }
  }
  MPI_Finalize();
  return status;
}
