#pragma once
// A command's arguments, read by CLI11: `--name VALUE` and `--name=VALUE`, flags, positionals,
// sub-commands, `--` before positionals that start with '-', and a generated `--help`. Only
// command_line.cpp includes CLI11 (its header costs about 12 s of compiler time per file on the
// build machine), so a command file declares its options through this class.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
}

namespace tandem::cli {

class CommandLine {
 public:
  // path: the words after `tandem` ("score", "eval grading"); summary: the first line of --help.
  CommandLine(std::string_view path, std::string_view summary);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  // `--NAME VALUE`; given twice, the last counts. meta names the value in --help.
  CommandLine& value(std::string_view name, std::string_view meta, std::optional<std::string>& into,
                     std::string_view help);
  // The same, and the command refuses to run without it.
  CommandLine& requiredValue(std::string_view name, std::string_view meta, std::string& into,
                             std::string_view help);
  // `--NAME VALUE`, repeatable: every value in the order given.
  CommandLine& values(std::string_view name, std::string_view meta, std::vector<std::string>& into,
                      std::string_view help);
  // `--NAME NUMBER`: a decimal number within lo..hi (CLI11 refuses another word or a value
  // outside the range, naming the option).
  CommandLine& number(std::string_view name, std::string_view meta, std::optional<double>& into,
                      std::string_view help, double lo, double hi);
  // `--NAME N`: a whole number within lo..hi.
  CommandLine& whole(std::string_view name, std::string_view meta, std::optional<long long>& into,
                     std::string_view help, long long lo, long long hi);
  // `--NAME N,N,...`: whole numbers within lo..hi separated by commas.
  CommandLine& wholeList(std::string_view name, std::string_view meta, std::vector<int>& into,
                         std::string_view help, int lo, int hi);
  // `--NAME NUMBER`, repeatable: every value in the order given.
  CommandLine& numbers(std::string_view name, std::string_view meta, std::vector<double>& into,
                       std::string_view help);
  // `--NAME X,Y,...`: count decimal numbers separated by commas.
  CommandLine& numberList(std::string_view name, std::string_view meta, std::vector<double>& into,
                          std::string_view help, std::size_t count);
  CommandLine& flag(std::string_view name, bool& into, std::string_view help);
  // Positionals, in the order declared: one, one that must be given, or all the rest.
  CommandLine& positional(std::string_view meta, std::optional<std::string>& into,
                          std::string_view help);
  CommandLine& requiredPositional(std::string_view meta, std::string& into, std::string_view help);
  CommandLine& positionals(std::string_view meta, std::vector<std::string>& into,
                           std::string_view help, bool required = false);
  // Text below the options in --help (formats, defaults, exit codes).
  CommandLine& notes(std::string_view text);

  // A sub-command (`tandem users add`) with its own options and --help; this command's options
  // are taken after it too. The returned object lives as long as this one.
  CommandLine& subcommand(std::string_view name, std::string_view summary);
  // At least one sub-command must be named (otherwise the command itself runs).
  CommandLine& requireSubcommand();
  // Whether this sub-command was named on the command line (after parse()).
  bool given() const;

  // Reads the arguments. nullopt: run the command. Otherwise the exit code to return: kExitOk
  // after --help (printed to standard output), kExitBadInput after a usage error (printed with
  // usageError()).
  std::optional<int> parse(std::span<const std::string_view> args);
  // "tandem PATH: message" and a hint to read --help on standard error; returns kExitBadInput.
  int usageError(std::string_view message) const;

 private:
  CommandLine(CLI::App* app, std::string path);

  std::unique_ptr<CLI::App> owned_;  // the top of the tree; sub-commands belong to it
  CLI::App* app_;
  std::string path_;
  std::string inherited_;  // a sub-command's note: the options it takes from its parent
  std::vector<std::unique_ptr<CommandLine>> subcommands_;
};

}  // namespace tandem::cli
