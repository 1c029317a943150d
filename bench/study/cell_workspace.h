#pragma once
// What the cells of a study can reuse instead of rebuilding (bench/study/cell_runner.h, run_cell):
//  - TruthCache: the truth trajectory of a grid point and what the metrics take from it
//    (bench/metrics/truth_reference.h), shared by its replicates when it does not depend on the
//    cell's seed (controller fed the true state, no sampling jitter: the seed then
//    drives only the sensor noise, which is applied to the shared truth per cell). Thread-safe:
//    the first cell of a grid point simulates it, the others wait for it and read it.
//  - CellWorkspace: one worker thread's buffers (samples, estimates, what the metrics take from
//    a truth of the cell's own, error signals), kept from cell to cell. Each is several megabytes for a long run, above
//    glibc's mmap threshold, so a fresh vector per cell is a fresh mapping, page-faulted in and zeroed every time.
// Neither changes a result: a cell computes the same numbers with or without them.

#include <any>
#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace stobench {

class TruthCache {
 public:
  /// capacity: the grid points kept; beyond it the lowest grid index is dropped (a study runs its
  /// cells grid point by grid point, so one per worker thread plus one suffices; a dropped point
  /// needed again is simulated again). The keys are the grid indices of one study.
  explicit TruthCache(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  /// The value for grid point `key`, made by make() on first use (by one thread; the others wait).
  /// T must be the same type for every use of a key.
  template <class T, class Make>
  std::shared_ptr<const T> get(int key, Make&& make) {
    std::shared_ptr<Entry> entry;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::shared_ptr<Entry>& slot = entries_[key];
      if (!slot) slot = std::make_shared<Entry>();
      entry = slot;
      while (entries_.size() > capacity_) entries_.erase(oldest_other_than(key));
    }
    // If make() throws, the flag stays unset and the next cell of the grid point tries again.
    std::call_once(entry->once, [&] { entry->value = std::make_shared<const T>(make()); });
    return std::any_cast<std::shared_ptr<const T>>(entry->value);
  }

 private:
  struct Entry {
    std::once_flag once;
    std::any value;  ///< std::shared_ptr<const T>
  };

  std::map<int, std::shared_ptr<Entry>>::iterator oldest_other_than(int key) {
    auto it = entries_.begin();
    return it->first == key ? std::next(it) : it;
  }

  std::size_t capacity_;
  std::mutex mutex_;
  std::map<int, std::shared_ptr<Entry>> entries_;  ///< held by shared_ptr: a dropped entry lives on in its readers
};

/// One worker thread's buffers. buffers<T>() is a T default-built on first use and kept, so its
/// vectors keep their capacity from cell to cell.
class CellWorkspace {
 public:
  template <class T>
  T& buffers() {
    for (std::any& b : typed_) {
      if (T* existing = std::any_cast<T>(&b)) return *existing;
    }
    return *std::any_cast<T>(&typed_.emplace_back(T{}));
  }

  std::vector<double> e1, e2;  ///< an estimator's error signals

 private:
  /// One per type asked for: the buffers of a plant dimension N, and of a block of replicates
  /// (bench/study/cell_runner.cc); a study has one plant type, so a few at most. A deque, so that
  /// adding one leaves the references to the others valid.
  std::deque<std::any> typed_;
};

}  // namespace stobench
