// The sampling strategy of a table, Reverb-style: one small interface, one file per strategy
// (prioritized_selector.h, uniform_selector.h). Items are dense slot numbers [0, capacity) that
// the table assigns; the selector knows nothing of keys, steps or demonstrations.
//
// Thread-safety: the const methods only read, so several threads may call them at once (the
// table's samplers do, under its shared lock); the others need exclusive access.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace apprentice::replay {

class Selector {
 public:
  virtual ~Selector() = default;

  // priority: the raw priority the table computed (learner priority + ε_D for demos); the
  // selector turns it into a selection weight (p^α for the prioritized one). O(log n).
  virtual void Insert(size_t slot, double priority) = 0;
  // Insert on every slot of [begin, end) with one priority (a chunk's new steps). The default
  // inserts one by one; the trees override it to update each node once.
  virtual void InsertRange(size_t begin, size_t end, double priority) {
    for (size_t slot = begin; slot < end; ++slot) Insert(slot, priority);
  }
  virtual void Update(size_t slot, double priority) = 0;
  virtual void Delete(size_t slot) = 0;
  virtual void Clear() = 0;

  // Selection weight of a present slot (0 when absent). O(1).
  virtual double Weight(size_t slot) const = 0;
  // Total weight of slots [begin, end). O(log n).
  virtual double Mass(size_t begin, size_t end) const = 0;
  // Smallest positive weight in [begin, end); +inf when none. O(log n).
  virtual double MinWeight(size_t begin, size_t end) const = 0;
  // Slot in [begin, end) drawn with probability Weight(slot) / Mass(begin, end), given a uniform
  // u in [0, 1). Requires Mass(begin, end) > 0. O(log n).
  virtual size_t Sample(size_t begin, size_t end, double u) const = 0;

  virtual std::string name() const = 0;
};

}  // namespace apprentice::replay
