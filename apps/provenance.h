// Provenance sidecar (--provenance): beside a subcommand's --output file,
// OUTPUT.json records what produced it, so that a result found later can be
// traced and reproduced: program version and `git describe` of the build
// (at configure time), the command line, the options given and the
// defaults of the others, every input file with its size, modification
// time and SHA-256 (regular files only: a FIFO is not drained), the
// output's SHA-256, the start and end of the run (UTC) and its exit code. Opt-in: plain
// CSV readers see the output unchanged.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <string>
#include <vector>

namespace dualheading::apps {

// Adds --provenance to every subcommand (at any depth) that has an --output
// option.
void AddProvenanceOption(CLI::App& app);

// What is known of the run before the command runs.
struct RunStart {
  std::vector<std::string> argv;
  std::chrono::system_clock::time_point started;
};

// Throws CLI::ValidationError when --provenance is given with an output that
// is no file (stdout "-"): nothing to put a sidecar beside.
void CheckProvenance(const CLI::App& command);

// The sidecar's path for an output: OUTPUT + ".json".
std::string ProvenancePath(const std::string& output);

// The sidecar's JSON text.
std::string ProvenanceJson(const CLI::App& command, const RunStart& run, int exit_code);

// After the command: writes OUTPUT.json through io::OutputFile when
// --provenance was given and the output exists. Throws io::OutputError when
// the write fails.
void WriteProvenanceIfAsked(const CLI::App& command, const RunStart& run, int exit_code);

}  // namespace dualheading::apps
