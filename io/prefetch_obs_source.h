// PrefetchObsSource: an ObsSource that reads its inner source on a thread of
// its own, a bounded number of epochs ahead of the consumer. Parsing a log is
// a third of an offline `solve`; with the base and the rover each prefetched,
// it runs on the second core while the solver works on the previous epoch.
// The consumer sees exactly the inner source's sequence: the same epochs, the
// ephemerides decoded up to each epoch (no earlier), and its ParseError at the
// same place.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dualheading/io/nav_data.h"
#include "dualheading/io/obs_epoch.h"
#include "dualheading/io/obs_source.h"

namespace dualheading::io {

class PrefetchObsSource : public ObsSource {
 public:
  struct Options {
    // Epochs read ahead at most: bounds memory (a 40-satellite, 3-band epoch
    // is ~10 KB) and keeps a damaged log from being read far past the point
    // the consumer stops at.
    std::size_t max_queued = 32;
  };

  // Starts reading `inner` at once. Warnings of `inner` are then added from
  // the reading thread (WarningLog is thread-safe).
  explicit PrefetchObsSource(std::unique_ptr<ObsSource> inner);
  PrefetchObsSource(std::unique_ptr<ObsSource> inner, const Options& options);
  ~PrefetchObsSource() override;  // stops reading and joins
  PrefetchObsSource(const PrefetchObsSource&) = delete;
  PrefetchObsSource& operator=(const PrefetchObsSource&) = delete;

  // The previous contents of `epoch` are kept as storage for a later read
  // (allocations stay off the consumer's path), so pass the same epoch object
  // every time where possible.
  bool Next(ObsEpoch* epoch) override;
  const std::string& name() const override { return name_; }
  void DrainNavData(NavData* out) override;

 private:
  struct Item {
    ObsEpoch epoch;
    NavData nav;  // decoded by `inner` up to and with this epoch
  };
  void Run();

  std::unique_ptr<ObsSource> inner_;
  const std::string name_;
  Options options_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<Item> queue_;
  std::vector<ObsEpoch> spare_;  // storage of epochs the consumer is done with
  bool done_ = false;            // the thread has queued its last item
  std::exception_ptr error_;     // what ended it, thrown after the queue
  bool stopping_ = false;
  // Each side signals only a waiting other side: a wake-up per epoch would
  // cost more than the parsing it hands over.
  bool consumer_waiting_ = false, producer_waiting_ = false;
  NavData nav_;  // of the epochs handed out, not drained yet
  std::thread thread_;
};

}  // namespace dualheading::io
