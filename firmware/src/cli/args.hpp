#pragma once
// A small argument reader for the commands: `--flag`, `--key value`, `--key=value`, positionals.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"

namespace tandem::cli {

class Args {
 public:
  // valueKeys: the options that take a value; flagKeys: the options that do not.
  static Result<Args> parse(std::span<const std::string_view> args,
                            std::span<const std::string_view> valueKeys,
                            std::span<const std::string_view> flagKeys);

  bool flag(std::string_view key) const;
  std::optional<std::string> value(std::string_view key) const;
  // Every value given for a repeatable option, in order.
  std::vector<std::string> values(std::string_view key) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> flags_;
  std::vector<std::string> positionals_;
};

// Parses a whole decimal number or reports which option was wrong.
Result<double> parseNumber(std::string_view text, std::string_view what);

}  // namespace tandem::cli
