#include "cli/command_line.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>

#include "cli/command.hpp"

namespace tandem::cli {
namespace {

// `--NAME META` into a typed value: the shape the typed options share.
template <typename T>
CLI::Option* typedOption(CLI::App* app, std::string_view name, std::string_view meta, T& into,
                         std::string_view help) {
  return app->add_option("--" + std::string(name), into, std::string(help))
      ->type_name(std::string(meta));
}

}  // namespace

CommandLine::CommandLine(std::string_view path, std::string_view summary)
    : owned_(std::make_unique<CLI::App>(std::string(summary), "tandem " + std::string(path))),
      app_(owned_.get()),
      path_(path) {
  // As the shell scripts that append an override expect: a value option given twice keeps the
  // last value.
  app_->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

CommandLine::CommandLine(CLI::App* app, std::string path) : app_(app), path_(std::move(path)) {}

CommandLine::~CommandLine() = default;

CommandLine& CommandLine::value(std::string_view name, std::string_view meta,
                                std::optional<std::string>& into, std::string_view help) {
  app_->add_option("--" + std::string(name), into, std::string(help))->type_name(std::string(meta));
  return *this;
}

CommandLine& CommandLine::requiredValue(std::string_view name, std::string_view meta,
                                        std::string& into, std::string_view help) {
  app_->add_option("--" + std::string(name), into, std::string(help))
      ->type_name(std::string(meta))
      ->required();
  return *this;
}

CommandLine& CommandLine::values(std::string_view name, std::string_view meta,
                                 std::vector<std::string>& into, std::string_view help) {
  // One value per occurrence, so that a positional after `--mark 2` stays a positional.
  app_->add_option("--" + std::string(name), into, std::string(help))
      ->type_name(std::string(meta))
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return *this;
}

CommandLine& CommandLine::number(std::string_view name, std::string_view meta,
                                 std::optional<double>& into, std::string_view help, double lo,
                                 double hi) {
  typedOption(app_, name, meta, into, help)->check(CLI::Range(lo, hi));
  return *this;
}

CommandLine& CommandLine::whole(std::string_view name, std::string_view meta,
                                std::optional<long long>& into, std::string_view help,
                                long long lo, long long hi) {
  typedOption(app_, name, meta, into, help)->check(CLI::Range(lo, hi));
  return *this;
}

CommandLine& CommandLine::wholeList(std::string_view name, std::string_view meta,
                                    std::vector<int>& into, std::string_view help, int lo,
                                    int hi) {
  typedOption(app_, name, meta, into, help)
      ->delimiter(',')
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::Range(lo, hi));
  return *this;
}

CommandLine& CommandLine::numbers(std::string_view name, std::string_view meta,
                                  std::vector<double>& into, std::string_view help) {
  typedOption(app_, name, meta, into, help)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return *this;
}

CommandLine& CommandLine::numberList(std::string_view name, std::string_view meta,
                                     std::vector<double>& into, std::string_view help,
                                     std::size_t count) {
  // Every value kept (not the last count), so that the command sees a longer list and refuses it.
  typedOption(app_, name, meta, into, help)
      ->delimiter(',')
      ->expected(static_cast<int>(count))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return *this;
}

CommandLine& CommandLine::flag(std::string_view name, bool& into, std::string_view help) {
  app_->add_flag("--" + std::string(name), into, std::string(help));
  return *this;
}

CommandLine& CommandLine::positional(std::string_view meta, std::optional<std::string>& into,
                                     std::string_view help) {
  app_->add_option(std::string(meta), into, std::string(help))->type_name("");
  return *this;
}

CommandLine& CommandLine::requiredPositional(std::string_view meta, std::string& into,
                                             std::string_view help) {
  app_->add_option(std::string(meta), into, std::string(help))->type_name("")->required();
  return *this;
}

CommandLine& CommandLine::positionals(std::string_view meta, std::vector<std::string>& into,
                                      std::string_view help, bool required) {
  app_->add_option(std::string(meta), into, std::string(help))
      ->type_name("")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->required(required);
  return *this;
}

CommandLine& CommandLine::notes(std::string_view text) {
  app_->footer(std::string(text) + (inherited_.empty() ? "" : "\n" + inherited_));
  return *this;
}

CommandLine& CommandLine::subcommand(std::string_view name, std::string_view summary) {
  CLI::App* sub = app_->add_subcommand(std::string(name), std::string(summary));
  sub->fallthrough();  // what the sub-command does not know, its parent may
  subcommands_.push_back(
      std::unique_ptr<CommandLine>(new CommandLine(sub, path_ + " " + std::string(name))));
  CommandLine& line = *subcommands_.back();
  if (app_->get_options().size() > 1) {  // beside --help
    line.inherited_ = "It also takes the options of 'tandem " + path_ + "' (see its --help).";
  }
  sub->footer(line.inherited_);
  return line;
}

CommandLine& CommandLine::requireSubcommand() {
  app_->require_subcommand(1);
  return *this;
}

bool CommandLine::given() const {
  return app_->parsed();
}

std::optional<int> CommandLine::parse(std::span<const std::string_view> args) {
  // CLI11 takes the arguments last first.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app_->parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app_->help().c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app_->help("", CLI::AppFormatMode::All).c_str(), stdout);
    return kExitOk;
  } catch (const CLI::RequiredError& e) {
    // CLI11 checks what is required before what is left over; an unknown option is the more
    // useful message (a misspelt required option would otherwise read as a missing one).
    const std::vector<std::string> extra = app_->remaining(true);
    if (!extra.empty()) return usageError("The following argument was not expected: " + extra[0]);
    return usageError(e.what());
  } catch (const CLI::ParseError& e) {
    return usageError(e.what());
  }
  return std::nullopt;
}

int CommandLine::usageError(std::string_view message) const {
  std::fprintf(stderr, "tandem %s: %.*s\nRun 'tandem %s --help' for its usage.\n", path_.c_str(),
               static_cast<int>(message.size()), message.data(), path_.c_str());
  return kExitBadInput;
}

}  // namespace tandem::cli
