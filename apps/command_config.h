// Configuration files for every subcommand: `--config FILE` reads options
// from a TOML or INI file (CLI11's parser), `--write-config FILE` writes the
// options of the run as such a file. RunCommandLine sets both up once for
// all subcommands (AddConfigOptions) and writes the file after parsing
// (WriteConfigIfAsked).
//
// File format (one key per long option, without the dashes):
//     # comment
//     [solve]                      optional; keys before any section belong
//     base = "data/base.obs"       to the subcommand that runs, a section of
//     nav = ["a.nav", "b.nav"]     another subcommand is skipped (one file
//     baseline-length = 0.9902     can serve several)
//     live = true
// `*.ini` files are read as INI (`;` comments, space-separated lists),
// anything else as TOML. An option given on the command line overrides the
// file. A key that is no option, a section of no subcommand, a key given
// twice or a value an option refuses is an error naming the file and the key
// (exit 2). Relative paths are read from the current directory, as on the
// command line.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace dualheading::apps {

// Adds --config FILE and --write-config FILE to every subcommand of `app`
// registered so far that has no subcommands of its own (`solve`, `plot
// heading`; a `[plot.heading]` section), except prefix commands (which pass
// their words on), and makes `app` read the file through CLI11 after the
// command line.
void AddConfigOptions(CLI::App& app);

// The subcommand that runs: the last of the chain parsed (`app` itself
// before one).
CLI::App* RunningCommand(CLI::App& app);
// Its names below the main app: {"plot", "heading"}.
std::vector<std::string> CommandPath(const CLI::App& command);

// The options of `command` after parsing, as a configuration file that
// --config reads back: a `[name]` section with one `key = value` line per
// option given (on the command line or in a --config file) and every other
// option with its default as a comment, each under its help text.
std::string EffectiveConfig(const CLI::App& command);

// The options of `command` that were given, key -> values (for provenance).
std::vector<std::pair<std::string, std::vector<std::string>>> GivenOptions(const CLI::App& command);

// Every value of `command`'s options that names an existing regular file,
// except the values of `outputs` (option names such as "--output").
std::vector<std::string> InputFilesOf(const CLI::App& command,
                                      const std::vector<std::string>& outputs);

// Writes EffectiveConfig(command) to the --write-config file when one was
// given, through io::OutputFile (never over an input of the run). Throws
// io::OutputError when it cannot.
void WriteConfigIfAsked(const CLI::App& command);

}  // namespace dualheading::apps
