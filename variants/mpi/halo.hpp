// What the MPI rung's ranks send each other (variants/mpi.cpp), in the three exchanges miniMD names: migration at a
// list rebuild (each particle's whole state to the rank that owns its column now, however many slabs away), the
// ghosts' first copy at a rebuild (every own particle in a column beside another rank's slab, to that rank), and
// their refresh every step (positions and velocities before the density pass, densities before the force pass).
// The ghosts live in the storage's tail (SoaParticles::ghosts, variants/lists/particles.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "variants/lists/particles.hpp"
#include "variants/mpi/ranks.hpp"
#include "variants/mpi/slabs.hpp"

namespace sph {

/// What a particle carries to its new owner at a rebuild: its whole state (the next force pass recomputes the
/// density and acceleration, but store() and check() may be asked before it).
struct Migrant {
  std::uint32_t id;
  float x, y, vx, vy, vxh, vyh, ax, ay, rho;
};

class Halo {
 public:
  explicit Halo(Ranks& ranks)
      : ranks_(ranks),
        send_(static_cast<std::size_t>(ranks.size())),
        recv_(static_cast<std::size_t>(ranks.size())),
        exports_(static_cast<std::size_t>(ranks.size())) {}

  /// The ranks beside this one: the owners of the columns just outside its slab, past any empty slab between (an
  /// empty slab has no columns, so nothing is beside it). Ghosts go only to them, and so do migrants while the slabs
  /// stay where they were: between two rebuilds a particle moves less than a column (the skin rule rebuilds within
  /// skin h / 2 and one step of a particle's move, and a step moves less than h; a column is (1 + skin) h wide).
  [[nodiscard]] std::vector<int> neighbours(const Slabs& slabs) const {
    const int me = ranks_.rank();
    const std::vector<int>& first = slabs.first_columns();
    const int lo = first[static_cast<std::size_t>(me)], hi = first[static_cast<std::size_t>(me) + 1];
    std::vector<int> peers;
    if (lo == hi) return peers;
    if (lo > 0) peers.push_back(slabs.owner(static_cast<std::size_t>(lo - 1)));
    if (hi < static_cast<int>(slabs.columns())) {
      const int right = slabs.owner(static_cast<std::size_t>(hi));
      if (peers.empty() || peers.front() != right) peers.push_back(right);
    }
    return peers;
  }

  /// Moves every particle whose column another rank owns to that rank: the stayers compacted in place, in order, the
  /// arrivals appended in rank order. Drops the ghosts. `slabs_moved`: the slabs were re-planned since the last
  /// migration, so a particle may now belong to any rank and every rank exchanges with every other; else only
  /// neighbours exchange.
  void migrate(SoaParticles& p, const Slabs& slabs, float rho0, bool slabs_moved) {
    peers_ = neighbours(slabs);
    const std::vector<int>* among = slabs_moved ? nullptr : &peers_;
    std::size_t kept = 0;
    for (std::size_t s = 0; s < p.n; ++s) {
      const int q = slabs.owner_of(p.x[s]);
      if (q == ranks_.rank()) {
        p.ids[kept] = p.ids[s];
        for (std::vector<float>* f : p.fields()) (*f)[kept] = (*f)[s];
        ++kept;
      } else {
        if (among && std::find(among->begin(), among->end(), q) == among->end())
          throw std::logic_error("MPI rung: particle " + std::to_string(p.ids[s]) + " moved from rank " +
                                 std::to_string(ranks_.rank()) + " to rank " + std::to_string(q) +
                                 ", not a neighbour, between two rebuilds (more than a column)");
        put(send_[static_cast<std::size_t>(q)],
            Migrant{p.ids[s], p.x[s], p.y[s], p.vx[s], p.vy[s], p.vxh[s], p.vyh[s], p.ax[s], p.ay[s], p.rho[s]});
        ++migrated_;
        migrated_far_ += std::abs(q - ranks_.rank()) > 1;  // past a slab between (an empty one: a slab is wider
      }                                                    // than a particle moves between rebuilds)
    }
    migrate_bytes_ += exchange(among);
    std::size_t arriving = 0;
    for (const std::vector<std::byte>& b : recv_) arriving += b.size() / sizeof(Migrant);
    p.resize_keeping(kept + arriving, rho0);
    std::size_t s = kept;
    for (const std::vector<std::byte>& b : recv_)
      take_all<Migrant>(b, [&](const Migrant& m) {
        p.ids[s] = m.id, p.x[s] = m.x, p.y[s] = m.y, p.vx[s] = m.vx, p.vy[s] = m.vy, p.vxh[s] = m.vxh;
        p.vyh[s] = m.vyh, p.ax[s] = m.ax, p.ay[s] = m.ay, p.rho[s] = m.rho;
        ++s;
      });
  }

  /// Sends every own particle in a column beside another rank's slab to that rank (in slot order, so sorted by box
  /// when the own particles are), and takes the ghosts it is sent into the tail, in rank order; keeps the export
  /// lists for the refreshes.
  void send_ghosts(SoaParticles& p, const Slabs& slabs) {
    peers_ = neighbours(slabs);
    for (std::vector<std::uint32_t>& e : exports_) e.clear();
    const int me = ranks_.rank();
    for (std::size_t s = 0; s < p.n; ++s) {
      const std::size_t c = slabs.column_of(p.x[s]);
      const int left = c > 0 ? slabs.owner(c - 1) : me;
      const int right = c + 1 < slabs.columns() ? slabs.owner(c + 1) : me;
      for (const int q : {left, right}) {
        if (q == me || (q == right && right == left)) continue;
        exports_[static_cast<std::size_t>(q)].push_back(static_cast<std::uint32_t>(s));
        put(send_[static_cast<std::size_t>(q)], GhostInit{p.ids[s], p.x[s], p.y[s], p.vx[s], p.vy[s]});
      }
    }
    halo_bytes_ += exchange(&peers_);
    std::size_t ghosts = 0;
    for (const std::vector<std::byte>& b : recv_) ghosts += b.size() / sizeof(GhostInit);
    p.resize_ghosts(ghosts);
    std::size_t g = p.padded();
    for (const std::vector<std::byte>& b : recv_)
      take_all<GhostInit>(b, [&](const GhostInit& ghost) {
        p.ids[g] = ghost.id, p.x[g] = ghost.x, p.y[g] = ghost.y, p.vx[g] = ghost.vx, p.vy[g] = ghost.vy;
        ++g;
      });
  }

  /// The refresh between rebuilds: the same ghosts, in the same order, with their owners' new positions and
  /// velocities.
  void refresh_kinematics(SoaParticles& p) {
    for (std::size_t q = 0; q < exports_.size(); ++q) {
      const std::vector<std::uint32_t>& e = exports_[q];
      put_all<Kinematics>(send_[q], e.size(), [&](std::size_t k) {
        const std::uint32_t s = e[k];
        return Kinematics{p.x[s], p.y[s], p.vx[s], p.vy[s]};
      });
    }
    halo_bytes_ += exchange(&peers_);
    std::size_t g = p.padded();
    for (const std::vector<std::byte>& b : recv_)
      take_all<Kinematics>(b, [&](const Kinematics& k) {
        p.x[g] = k.x, p.y[g] = k.y, p.vx[g] = k.vx, p.vy[g] = k.vy;
        ++g;
      });
  }
  /// The ghosts' densities, after the density pass.
  void refresh_densities(SoaParticles& p) {
    for (std::size_t q = 0; q < exports_.size(); ++q) {
      const std::vector<std::uint32_t>& e = exports_[q];
      put_all<float>(send_[q], e.size(), [&](std::size_t k) { return p.rho[e[k]]; });
    }
    halo_bytes_ += exchange(&peers_);
    std::size_t g = p.padded();
    for (const std::vector<std::byte>& b : recv_) take_all<float>(b, [&](float rho) { p.rho[g++] = rho; });
  }

  // Traffic since construction: bytes that left this rank, particles it sent away (and past a slab between).
  [[nodiscard]] long long halo_bytes() const { return halo_bytes_; }
  [[nodiscard]] long long migrate_bytes() const { return migrate_bytes_; }
  [[nodiscard]] long long migrated() const { return migrated_; }
  [[nodiscard]] long long migrated_far() const { return migrated_far_; }
  /// Exchanges among neighbours only, and with every rank (a migration right after the slabs were re-planned).
  [[nodiscard]] long long neighbour_exchanges() const { return neighbour_exchanges_; }
  [[nodiscard]] long long global_exchanges() const { return global_exchanges_; }

 private:
  /// A ghost's first copy at a rebuild, then its refreshes each step.
  struct GhostInit {
    std::uint32_t id;
    float x, y, vx, vy;
  };
  struct Kinematics {
    float x, y, vx, vy;
  };

  // send_ to and recv_ from the peers (every rank when null); counts the bytes that leave this rank.
  long long exchange(const std::vector<int>* peers) {
    long long bytes = 0;
    for (int q = 0; q < ranks_.size(); ++q)
      if (q != ranks_.rank()) bytes += static_cast<long long>(send_[static_cast<std::size_t>(q)].size());
    if (peers) {
      ranks_.exchange_among(*peers, send_, recv_);
      ++neighbour_exchanges_;
    } else {
      ranks_.exchange(send_, recv_);
      ++global_exchanges_;
    }
    for (std::vector<std::byte>& b : send_) b.clear();
    return bytes;
  }

  Ranks& ranks_;
  std::vector<std::vector<std::byte>> send_, recv_;
  std::vector<std::vector<std::uint32_t>> exports_;  // per rank: the owned slots it holds as ghosts, in order
  std::vector<int> peers_;                           // the ranks beside this one (neighbours()) at the last rebuild
  long long halo_bytes_ = 0, migrate_bytes_ = 0, migrated_ = 0, migrated_far_ = 0;
  long long neighbour_exchanges_ = 0, global_exchanges_ = 0;
};

}  // namespace sph
