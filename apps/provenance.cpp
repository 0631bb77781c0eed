// The --provenance sidecar: version, command line, options, inputs, times.
#include "apps/provenance.h"

#include <sys/stat.h>

#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

#include "apps/command_config.h"
#include "dualheading/io/output/output_file.h"
#include "dualheading/io/sha256.h"

#ifndef DUALHEADING_GIT_DESCRIBE
#define DUALHEADING_GIT_DESCRIBE ""
#endif

namespace dualheading::apps {
namespace {

// "2026-12-20T10:04:08.123Z"
std::string IsoUtc(std::chrono::system_clock::time_point t) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch());
  const std::time_t s = static_cast<std::time_t>(ms.count() / 1000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[80];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms.count() % 1000));
  return buf;
}

std::chrono::system_clock::time_point ModifiedAt(const struct stat& st) {
  return std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::seconds(st.st_mtim.tv_sec) + std::chrono::nanoseconds(st.st_mtim.tv_nsec)));
}

const CLI::Option* GivenOutput(const CLI::App& command) {
  const CLI::Option* output = command.get_option_no_throw("--output");
  return output != nullptr && output->count() > 0 ? output : nullptr;
}

bool Asked(const CLI::App& command) {
  const CLI::Option* flag = command.get_option_no_throw("--provenance");
  return flag != nullptr && flag->count() > 0 && flag->as<bool>();
}

void AddTo(CLI::App* app) {
  for (CLI::App* sub : app->get_subcommands({})) {
    AddTo(sub);
    if (sub->get_option_no_throw("--output") == nullptr) continue;
    const std::string help =
        "Also write OUTPUT.json beside --output: version, command line, options, input files "
        "(size, modification time, SHA-256), start and end of the run";
    sub->add_flag(std::string("--provenance"), help)->configurable(false);
  }
}

}  // namespace

void AddProvenanceOption(CLI::App& app) { AddTo(&app); }

std::string ProvenancePath(const std::string& output) { return output + ".json"; }

void CheckProvenance(const CLI::App& command) {
  if (!Asked(command)) return;
  const CLI::Option* output = GivenOutput(command);
  if (output == nullptr || output->as<std::string>() == "-")
    throw CLI::ValidationError("--provenance",
                               "needs --output FILE (OUTPUT.json is written beside it)");
}

std::string ProvenanceJson(const CLI::App& command, const RunStart& run, int exit_code) {
  nlohmann::json j;
  j["program"] = "dualheading";
  j["version"] = DUALHEADING_VERSION;
  j["git_describe"] = DUALHEADING_GIT_DESCRIBE;
  j["command"] = CLI::detail::join(CommandPath(command), " ");
  j["command_line"] = run.argv;
  nlohmann::json given = nlohmann::json::object();
  for (const auto& [name, values] : GivenOptions(command))
    given[name] = values.size() == 1 ? nlohmann::json(values.front()) : nlohmann::json(values);
  j["options"] = given;
  nlohmann::json defaults = nlohmann::json::object();
  for (const CLI::Option* opt : command.get_options({}))
    if (opt->count() == 0 && !opt->get_default_str().empty() && opt->get_configurable())
      defaults[opt->get_single_name()] = opt->get_default_str();
  j["defaults"] = defaults;
  j["inputs"] = nlohmann::json::array();
  for (const std::string& path : InputFilesOf(command, {"--output"})) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) continue;
    nlohmann::json input = {{"path", path},
                            {"size_bytes", static_cast<long long>(st.st_size)},
                            {"modified_utc", IsoUtc(ModifiedAt(st))}};
    // Only regular files: a FIFO or a device would be read (and drained).
    if (S_ISREG(st.st_mode))
      if (const auto sha = io::Sha256OfFile(path)) input["sha256"] = *sha;
    j["inputs"].push_back(input);
  }
  if (const CLI::Option* output = GivenOutput(command)) {
    const std::string path = output->as<std::string>();
    j["output"] = path;
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode))
      if (const auto sha = io::Sha256OfFile(path)) j["output_sha256"] = *sha;
  }
  const auto finished = std::chrono::system_clock::now();
  j["started_utc"] = IsoUtc(run.started);
  j["finished_utc"] = IsoUtc(finished);
  j["duration_s"] = std::chrono::duration<double>(finished - run.started).count();
  j["exit_code"] = exit_code;
  return j.dump(2) + "\n";
}

void WriteProvenanceIfAsked(const CLI::App& command, const RunStart& run, int exit_code) {
  if (!Asked(command)) return;
  const CLI::Option* output = GivenOutput(command);
  if (output == nullptr) return;
  const std::string path = output->as<std::string>();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return;  // nothing was written
  // A failed run leaves an earlier output as it was: that one is not this
  // run's to describe. (One second of slack for file systems that store
  // whole seconds.)
  if (ModifiedAt(st) < run.started - std::chrono::seconds(1)) return;
  io::OutputFile::Options options;
  options.inputs = InputFilesOf(command, {"--output"});
  io::OutputFile out(ProvenancePath(path), options);
  out.Write(ProvenanceJson(command, run, exit_code));
  out.Commit();
}

}  // namespace dualheading::apps
