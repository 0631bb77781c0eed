// AddConfigOptions, EffectiveConfig, WriteConfigIfAsked: --config and
// --write-config for every subcommand.
#include "apps/command_config.h"

#include <sys/stat.h>

#include <memory>
#include <set>
#include <sstream>

#include "dualheading/io/output/output_file.h"

namespace dualheading::apps {
namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// CLI11 reads the main app's config file after the whole command line and
// before it checks required options and runs any callback: the one moment a
// file can fill in options of the subcommand. This formatter applies the
// items itself (instead of handing them back to CLI11) so that keys outside
// a section go to the subcommand that runs and every error names the file
// and the key.
class CommandConfig : public CLI::ConfigBase {
 public:
  // Largest configuration file read [bytes]; a few kB in practice.
  static constexpr std::size_t kMaxConfigBytes = 1u << 20;

  explicit CommandConfig(CLI::App* app) : app_(app) {}

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    const std::string path = app_->get_config_ptr()->as<std::string>();
    std::unique_ptr<CLI::ConfigBase> parser;
    if (EndsWith(path, ".ini"))
      parser = std::make_unique<CLI::ConfigINI>();
    else
      parser = std::make_unique<CLI::ConfigTOML>();
    // Bounded: --config /dev/zero or an endless FIFO must not fill memory.
    std::string text(kMaxConfigBytes + 1, '\0');
    input.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(input.gcount()));
    if (text.size() > kMaxConfigBytes)
      throw CLI::ConfigError(path + ": larger than 1 MiB, not a configuration file");
    if (text.find('\0') != std::string::npos)
      throw CLI::ConfigError(path + ": holds NUL bytes, not a configuration file");
    std::istringstream bounded(text);
    const std::vector<CLI::ConfigItem> items = parser->from_config(bounded);
    CLI::App* command = RunningCommand(*app_);
    if (command == app_) throw CLI::ConfigError(path + ": --config needs a subcommand");
    const std::vector<std::string> own_section = CommandPath(*command);
    std::set<const CLI::Option*> seen;
    for (const CLI::ConfigItem& item : items) {
      if (item.name == "++" || item.name == "--") continue;  // section markers
      if (!item.parents.empty() && item.parents != own_section) {
        if (IsCommandPath(item.parents)) continue;  // another subcommand's section
        throw CLI::ConfigError(path + ": section [" + CLI::detail::join(item.parents, ".") +
                               "] (key '" + item.name + "') is no subcommand of " +
                               app_->get_name());
      }
      Apply(command, item, path, &seen);
    }
    return {};
  }

 private:
  void Apply(CLI::App* command, const CLI::ConfigItem& item, const std::string& path,
             std::set<const CLI::Option*>* seen) const {
    const std::string where = path + ": key '" + item.name + "'";
    CLI::Option* op = command->get_option_no_throw("--" + item.name);
    if (op == nullptr && item.name.size() == 1) op = command->get_option_no_throw("-" + item.name);
    if (op == nullptr) op = command->get_option_no_throw(item.name);  // a positional
    if (op == nullptr)
      throw CLI::ConfigError(where + " is no option of " + app_->get_name() + " " +
                             CLI::detail::join(CommandPath(*command), " "));
    if (!op->get_configurable())
      throw CLI::ConfigError(where + " cannot be set in a configuration file");
    if (!seen->insert(op).second) throw CLI::ConfigError(where + ": option set twice in the file");
    if (!op->empty()) return;  // the command line overrides the file
    try {
      if (op->get_expected_min() == 0) {
        op->add_result(op->get_flag_value(item.name, to_flag(item)));
      } else {
        op->add_result(item.inputs);
      }
      // Converts and validates now, so that a refusal is reported as the
      // file's and not as the command line's.
      op->run_callback();
    } catch (const CLI::Error& e) {
      throw CLI::ConfigError(where + ": " + e.what());
    }
  }

  // Whether `names` lead from the main app through subcommands.
  bool IsCommandPath(const std::vector<std::string>& names) const {
    const CLI::App* at = app_;
    for (const std::string& name : names) {
      const CLI::App* next = nullptr;
      for (const CLI::App* sub : at->get_subcommands({}))
        if (sub->get_name() == name) next = sub;
      if (next == nullptr) return false;
      at = next;
    }
    return true;
  }

  CLI::App* app_;
};

// "# " before every line of `text`.
std::string Commented(const std::string& text) {
  std::string out = "# ";
  for (char c : text) {
    out += c;
    if (c == '\n') out += "# ";
  }
  return out;
}

bool IsRegularFile(const std::string& path) {
  struct stat st {};
  return !path.empty() && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Every subcommand below `app` that has none of its own (`solve`, `plot heading`).
void LeafCommands(CLI::App* app, std::vector<CLI::App*>* leaves) {
  for (CLI::App* sub : app->get_subcommands({})) {
    if (sub->get_subcommands({}).empty())
      leaves->push_back(sub);
    else
      LeafCommands(sub, leaves);
  }
}

}  // namespace

CLI::App* RunningCommand(CLI::App& app) {
  CLI::App* at = &app;
  while (!at->get_subcommands().empty()) at = at->get_subcommands().front();
  return at;
}

std::vector<std::string> CommandPath(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::App* at = &command; at->get_parent() != nullptr; at = at->get_parent())
    names.insert(names.begin(), at->get_name());
  return names;
}

void AddConfigOptions(CLI::App& app) {
  CLI::Option* main_config =
      app.set_config("--config", "", "Read the subcommand's options from a TOML or INI file");
  app.config_formatter(std::make_shared<CommandConfig>(&app));
  std::vector<CLI::App*> leaves;
  LeafCommands(&app, &leaves);
  for (CLI::App* sub : leaves) {
    if (sub->get_prefix_command()) continue;
    // The subcommand's own --config (shown in its --help) hands the file to
    // the main app's, which CLI11 reads at the right moment.
    sub->add_option_function<std::string>(
           "--config",
           [main_config](const std::string& path) {
             main_config->clear();
             main_config->add_result(path);
           },
           "Read options from this TOML (or *.ini INI) file: key = value per long option "
           "without the dashes; the command line overrides it")
        ->check(CLI::Validator(CLI::ExistingFile).description(""))
        ->type_name("FILE")
        ->configurable(false)
        ->trigger_on_parse();
    sub->add_option("--write-config",
                    "Write the options of this run to this file (for --config), then run")
        ->type_name("FILE")
        ->configurable(false);
  }
}

std::string EffectiveConfig(const CLI::App& command) {
  std::ostringstream out;
  const std::vector<std::string> path = CommandPath(command);
  out << "# dualheading " << CLI::detail::join(path, " ")
      << " options (read them with --config FILE); defaults as comments\n["
      << CLI::detail::join(path, ".") << "]\n";
  for (const CLI::Option* opt : command.get_options({})) {
    if (!opt->get_configurable() || opt->get_single_name().empty()) continue;
    const std::string& name = opt->get_single_name();
    if (name == "help" || name == "help-all") continue;
    out << "\n";
    if (opt->has_description()) out << Commented(opt->get_description()) << "\n";
    if (opt->count() > 0) {
      out << name << " = " << CLI::detail::ini_join(opt->reduced_results()) << "\n";
    } else if (!opt->get_default_str().empty()) {
      out << "# " << name << " = " << CLI::detail::convert_arg_for_ini(opt->get_default_str())
          << "\n";
    } else if (opt->get_expected_min() == 0) {
      out << "# " << name << " = false\n";
    } else {
      out << "# " << name << " =\n";
    }
  }
  return out.str();
}

std::vector<std::pair<std::string, std::vector<std::string>>> GivenOptions(
    const CLI::App& command) {
  std::vector<std::pair<std::string, std::vector<std::string>>> given;
  for (const CLI::Option* opt : command.get_options({})) {
    if (opt->count() == 0 || opt->get_single_name().empty()) continue;
    given.emplace_back(opt->get_single_name(), opt->reduced_results());
  }
  return given;
}

std::vector<std::string> InputFilesOf(const CLI::App& command,
                                      const std::vector<std::string>& outputs) {
  std::vector<std::string> inputs;
  for (const CLI::Option* opt : command.get_options({})) {
    bool is_output = opt->check_name("--write-config");
    for (const auto& name : outputs) is_output = is_output || opt->check_name(name);
    if (is_output) continue;
    for (const std::string& value : opt->results())
      if (IsRegularFile(value)) inputs.push_back(value);
  }
  return inputs;
}

void WriteConfigIfAsked(const CLI::App& command) {
  const CLI::Option* write = command.get_option_no_throw("--write-config");
  if (write == nullptr || write->count() == 0) return;
  const std::string path = write->as<std::string>();
  io::OutputFile::Options options;
  options.inputs = InputFilesOf(command, {"--output"});
  if (const CLI::Option* output = command.get_option_no_throw("--output");
      output != nullptr && output->count() > 0 && output->as<std::string>() == path)
    throw io::OutputError(path, "--write-config and --output name the same file");
  io::OutputFile out(path, options);
  out.Write(EffectiveConfig(command));
  out.Commit();
}

}  // namespace dualheading::apps
