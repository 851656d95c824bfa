// The list family's rebuild order (variants/lists/): a stable counting sort of the particles by box rank
// (variants/lists/boxes.hpp), so that a box's particles are consecutive and the 3 x 3 boxes around a particle lie
// near it in memory, then every stream permuted to the new slots. Stable and deterministic, so the slots, and with
// them the lists and every sum, are a function of the previous order alone. SimdPar runs the same sort on its
// threads (variants/simdpar.hpp: per-thread histograms, the same slots).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "variants/lists/boxes.hpp"
#include "variants/lists/particles.hpp"

namespace sph {

/// What a rebuild does with the force pass's outputs (rho, ax, ay): sort them with the rest (a loaded or exported
/// state reads them back), or leave them, when the force pass that follows rewrites every one before anything reads
/// it (compute_forces): three of the permutation's ten streams.
enum class ForceOutputs { sorted, recomputed };

/// The sort's result, which the list build reads: where each box's slots start (in rank order) and each slot's box.
struct BoxSlots {
  std::vector<std::uint32_t> box_start;   // boxes + 1 entries: box b holds slots [box_start[b], box_start[b + 1])
  std::vector<std::int32_t> column, row;  // each slot's box at the last build
};

/// The serial sort (SoA, Gather, SIMD). sort() ranks every particle's box, counts, numbers the slots box by box
/// (in a box, in the old order), permutes every stream, copies the build positions and records each slot's box.
class CountingSort {
 public:
  template <class Partition>
  void sort(SoaParticles& p, const BoxRanks& boxes, Partition& /*share*/, ForceOutputs outputs, std::size_t /*chunk*/) {
    const std::size_t n = p.n, count = boxes.boxes();
    slots_.column.resize(n);
    slots_.row.resize(n);
    slot_of_.resize(n);
    rank_.resize(n);
    cursor_.assign(count, 0);
    for (std::size_t s = 0; s < n; ++s) {
      rank_[s] = boxes.rank(boxes.column_of(p.x[s]), boxes.column_of(p.y[s]));
      ++cursor_[rank_[s]];
    }
    slots_.box_start.resize(count + 1);
    std::uint32_t running = 0;  // each box's first slot, boxes in rank order
    for (std::size_t b = 0; b < count; ++b)
      slots_.box_start[b] = running, running += std::exchange(cursor_[b], running);
    slots_.box_start[count] = running;
    for (std::size_t s = 0; s < n; ++s) slot_of_[s] = cursor_[rank_[s]]++;
    permute(p.ids, rank_);  // rank's storage: every slot is taken
    for (std::vector<float>* field : p.carried()) permute(*field, scratch_);
    if (outputs == ForceOutputs::sorted)
      for (std::vector<float>* field : p.force_outputs()) permute(*field, scratch_);
    // The build positions, and each slot's box from its new position (the values it was ranked by).
    for (std::size_t s = 0; s < n; ++s) {
      p.x0[s] = p.x[s], p.y0[s] = p.y[s];
      slots_.column[s] = boxes.column_of(p.x[s]), slots_.row[s] = boxes.column_of(p.y[s]);
    }
  }

  [[nodiscard]] const BoxSlots& slots() const { return slots_; }
  [[nodiscard]] std::size_t bytes() const {
    return scratch_.capacity() * sizeof(float) +
           (rank_.capacity() + slots_.box_start.capacity() + slot_of_.capacity() + cursor_.capacity()) *
               sizeof(std::uint32_t) +
           (slots_.column.capacity() + slots_.row.capacity()) * sizeof(std::int32_t);
  }

 private:
  // field[slot_of[s]] = field[s] for the real particles, through a scratch array (padding copied).
  template <class T>
  void permute(std::vector<T>& field, std::vector<T>& scratch) {
    const std::size_t n = slot_of_.size();
    scratch.resize(field.size());
    for (std::size_t s = 0; s < n; ++s) scratch[slot_of_[s]] = field[s];
    std::copy(field.begin() + static_cast<std::ptrdiff_t>(n), field.end(),
              scratch.begin() + static_cast<std::ptrdiff_t>(n));
    field.swap(scratch);
  }

  BoxSlots slots_;
  std::vector<std::uint32_t> slot_of_;  // each old slot's new slot
  std::vector<std::uint32_t> rank_;     // each slot's box rank (then the ids' permutation scratch)
  std::vector<std::uint32_t> cursor_;   // per box: its count, then its next free slot
  std::vector<float> scratch_;
};

}  // namespace sph
