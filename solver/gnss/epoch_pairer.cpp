// EpochPairer: merge of two time-ordered streams by time tag.
#include "dualheading/solver/gnss/epoch_pairer.h"

namespace dualheading::solver {

bool EpochPairer::Next(io::ObsEpoch* base, std::optional<io::ObsEpoch>* rover) {
  if (!base_.Next(base)) return false;
  ++counts_.base_epochs;
  // The caller's previous rover epoch becomes the storage of the next read.
  if (*rover) spare_rover_ = std::move(**rover);
  rover->reset();
  while (!rover_done_) {
    if (!pending_rover_) {
      pending_rover_.emplace(std::move(spare_rover_));
      spare_rover_ = io::ObsEpoch();
      if (!rover_.Next(&*pending_rover_)) {
        pending_rover_.reset();
        rover_done_ = true;
        break;
      }
      if (!counts_.first_rover_time) counts_.first_rover_time = pending_rover_->time;
      counts_.last_rover_time = pending_rover_->time;
    }
    const double dt = pending_rover_->time - base->time;
    if (dt < -options_.max_tag_difference_s) {  // rover epoch with no base
      ++counts_.rover_only;
      spare_rover_ = std::move(*pending_rover_);
      pending_rover_.reset();
      continue;
    }
    if (dt <= options_.max_tag_difference_s) {
      *rover = std::move(pending_rover_);
      pending_rover_.reset();
      ++counts_.paired;
      return true;
    }
    break;  // rover is ahead: this base epoch has no partner
  }
  ++counts_.base_only;
  return true;
}

}  // namespace dualheading::solver
