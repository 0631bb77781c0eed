// PrefetchObsSource: one reader thread and a bounded queue.
#include "dualheading/io/prefetch_obs_source.h"

#include <utility>

namespace dualheading::io {
namespace {

// Appends what `from` decoded to `to`, as the readers' DrainNavData do.
void MoveNav(NavData* from, NavData* to) {
  to->kepler.insert(to->kepler.end(), from->kepler.begin(), from->kepler.end());
  to->glonass.insert(to->glonass.end(), from->glonass.begin(), from->glonass.end());
  if (from->klobuchar.valid) to->klobuchar = from->klobuchar;
  if (from->leap_seconds >= 0) to->leap_seconds = from->leap_seconds;
  to->ignored_bad_fields += from->ignored_bad_fields;
  *from = NavData();
}

}  // namespace

PrefetchObsSource::PrefetchObsSource(std::unique_ptr<ObsSource> inner)
    : PrefetchObsSource(std::move(inner), Options()) {}

PrefetchObsSource::PrefetchObsSource(std::unique_ptr<ObsSource> inner, const Options& options)
    : inner_(std::move(inner)), name_(inner_->name()), options_(options) {
  if (options_.max_queued < 1) options_.max_queued = 1;
  thread_ = std::thread([this] { Run(); });
}

PrefetchObsSource::~PrefetchObsSource() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  space_.notify_all();
  thread_.join();
}

void PrefetchObsSource::Run() {
  std::exception_ptr error;
  try {
    Item item;
    while (inner_->Next(&item.epoch)) {
      inner_->DrainNavData(&item.nav);
      std::unique_lock<std::mutex> lock(mutex_);
      if (queue_.size() >= options_.max_queued) {
        // Resume at half: one wake-up per max_queued/2 epochs, not per epoch.
        producer_waiting_ = true;
        space_.wait(lock, [this] { return stopping_ || queue_.size() <= options_.max_queued / 2; });
        producer_waiting_ = false;
      }
      if (stopping_) return;
      queue_.push_back(std::move(item));
      item = Item();
      // Read the next epoch into storage the consumer handed back: its vectors
      // keep their capacity, so steady state allocates nothing.
      if (!spare_.empty()) {
        item.epoch = std::move(spare_.back());
        spare_.pop_back();
      }
      const bool wake = consumer_waiting_;
      lock.unlock();
      if (wake) ready_.notify_one();
    }
  } catch (...) {
    error = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    error_ = error;
  }
  ready_.notify_one();
}

bool PrefetchObsSource::Next(ObsEpoch* epoch) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (queue_.empty() && !done_) {
    consumer_waiting_ = true;
    ready_.wait(lock, [this] { return !queue_.empty() || done_; });
    consumer_waiting_ = false;
  }
  if (queue_.empty()) {
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return false;
  }
  Item item = std::move(queue_.front());
  queue_.pop_front();
  // The caller's previous epoch goes back to the reader as storage.
  std::swap(*epoch, item.epoch);
  if (spare_.size() < options_.max_queued) spare_.push_back(std::move(item.epoch));
  const bool wake = producer_waiting_ && queue_.size() <= options_.max_queued / 2;
  lock.unlock();
  if (wake) space_.notify_one();
  MoveNav(&item.nav, &nav_);
  return true;
}

void PrefetchObsSource::DrainNavData(NavData* out) { MoveNav(&nav_, out); }

}  // namespace dualheading::io
