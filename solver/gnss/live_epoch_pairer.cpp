// LiveEpochPairer: time-tag merge with a wall-clock timeout per base epoch.
#include "dualheading/solver/gnss/live_epoch_pairer.h"

#include <algorithm>

namespace dualheading::solver {

void LiveEpochPairer::AddBase(io::ObsEpoch epoch, double arrival_s) {
  ++counts_.base_epochs;
  base_.push_back({std::move(epoch), arrival_s});
}

void LiveEpochPairer::AddRover(io::ObsEpoch epoch, double arrival_s) {
  rover_.push_back({std::move(epoch), arrival_s});
  if (rover_.size() > options_.max_waiting_rover) {
    rover_.pop_front();
    ++counts_.rover_only;
  }
}

std::optional<double> LiveEpochPairer::NextDeadline() const {
  if (base_.empty()) return std::nullopt;
  return base_.front().arrival_s + options_.partner_timeout_s;
}

bool LiveEpochPairer::Pop(double now_s, Decision* out) {
  if (base_.empty()) return false;
  const Arrived& b = base_.front();
  // Rover epochs before this base epoch can pair with no later one.
  while (!rover_.empty() &&
         rover_.front().epoch.time - b.epoch.time < -options_.max_tag_difference_s) {
    const bool late = last_timed_out_ &&
                      rover_.front().epoch.time - *last_timed_out_ <= options_.max_tag_difference_s;
    ++(late ? counts_.rover_late : counts_.rover_only);
    rover_.pop_front();
  }
  out->timed_out = false;
  out->rover.reset();
  if (!rover_.empty()) {
    const Arrived& r = rover_.front();
    out->ready_s = std::max(b.arrival_s, r.arrival_s);
    if (r.epoch.time - b.epoch.time <= options_.max_tag_difference_s) {
      out->rover = std::move(rover_.front().epoch);
      rover_.pop_front();
      ++counts_.paired;
    } else {
      ++counts_.base_only;  // the rover is ahead: this epoch has no partner
    }
  } else if (rover_ended_) {
    out->ready_s = b.arrival_s;
    ++counts_.base_only;
  } else if (now_s >= b.arrival_s + options_.partner_timeout_s) {
    out->ready_s = b.arrival_s + options_.partner_timeout_s;
    out->timed_out = true;
    last_timed_out_ = b.epoch.time;
    ++counts_.timed_out;
  } else {
    return false;
  }
  out->base = std::move(base_.front().epoch);
  base_.pop_front();
  return true;
}

}  // namespace dualheading::solver
