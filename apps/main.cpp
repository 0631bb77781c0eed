// dualheading command line: one program, one subcommand per job.
#include "apps/commands.h"

int main(int argc, char** argv) {
  using namespace dualheading::apps;
  return RunCommandLine(
      argc, argv,
      {RegisterInfo, RegisterSolve, RegisterZeroBaseline, RegisterBudget, RegisterAllan,
       RegisterFuse, RegisterCalibrateWheels, RegisterCalibrateBaseline, RegisterCalibrateMount,
       RegisterSimulate, RegisterPlotForward});
}
