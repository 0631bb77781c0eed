// AddTimeWindowOptions and BuildTimeWindow.
#include "apps/time_window_options.h"

#include <iostream>

#include "apps/option_checks.h"

namespace dualheading::apps {

void AddTimeWindowOptions(CLI::App* cmd, TimeWindowArgs* args, const std::string& what) {
  cmd->add_option("--start", args->start,
                  what + " epochs from this time on (like rnx2rtkp -ts): " + io::kGpstTimeForms)
      ->check(GpstTime());
  cmd->add_option(
         "--end", args->end,
         what + " epochs up to this time (included; like rnx2rtkp -te): " + io::kGpstTimeForms)
      ->check(GpstTime());
  cmd->add_option("--interval-s,--interval", args->interval_s,
                  what +
                      " only epochs whose GPS time of week is a multiple of this, within 5 ms "
                      "(like rnx2rtkp -ti; 0: every epoch) [s]")
      ->check(FiniteRange(0, 86400, "s"))
      ->capture_default_str();
}

bool BuildTimeWindow(const TimeWindowArgs& args, const std::string& command,
                     io::TimeWindow::Options* window) {
  if (!args.start.empty()) window->start = io::ParseGpstTime(args.start);
  if (!args.end.empty()) window->end = io::ParseGpstTime(args.end);
  window->interval_s = args.interval_s;
  if (const std::string why = window->Check(); !why.empty()) {
    std::cerr << command << ": --start/--end/--interval-s: " << why << "\n";
    return false;
  }
  return true;
}

}  // namespace dualheading::apps
