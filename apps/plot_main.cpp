// dualheading-plot: the `dualheading plot` subcommand as a program of its own,
// so that only it loads cairo (see plot_forward.cpp).
#include "apps/commands.h"

int main(int argc, char** argv) {
  return dualheading::apps::RunCommandLine(argc, argv, {dualheading::apps::RegisterPlot});
}
