#include "cli/args.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace tandem::cli {
namespace {
bool contains(std::span<const std::string_view> keys, std::string_view key) {
  return std::ranges::find(keys, key) != keys.end();
}
}  // namespace

Result<Args> Args::parse(std::span<const std::string_view> args,
                         std::span<const std::string_view> valueKeys,
                         std::span<const std::string_view> flagKeys) {
  Args out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string_view a = args[i];
    if (!a.starts_with("--") || a == "--") {
      out.positionals_.emplace_back(a);
      continue;
    }
    std::string_view key = a.substr(2);
    std::optional<std::string_view> inlineValue;
    if (auto eq = key.find('='); eq != std::string_view::npos) {
      inlineValue = key.substr(eq + 1);
      key = key.substr(0, eq);
    }
    if (contains(flagKeys, key) && !inlineValue) {
      out.flags_.emplace_back(key);
    } else if (contains(valueKeys, key)) {
      if (inlineValue) {
        out.values_.emplace_back(key, *inlineValue);
      } else if (i + 1 < args.size()) {
        out.values_.emplace_back(key, args[++i]);
      } else {
        return fail(ErrorCode::InvalidArgument, "option --" + std::string(key) + " needs a value");
      }
    } else {
      return fail(ErrorCode::InvalidArgument, "unknown option --" + std::string(key));
    }
  }
  return out;
}

bool Args::flag(std::string_view key) const { return std::ranges::find(flags_, key) != flags_.end(); }

std::optional<std::string> Args::value(std::string_view key) const {
  for (auto it = values_.rbegin(); it != values_.rend(); ++it) {
    if (it->first == key) return it->second;
  }
  return std::nullopt;
}

Result<double> parseNumber(std::string_view text, std::string_view what) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
    return fail(ErrorCode::InvalidArgument,
                std::string(what) + ": '" + std::string(text) + "' is not a number");
  }
  return v;
}

std::vector<std::string> Args::values(std::string_view key) const {
  std::vector<std::string> out;
  for (const auto& [k, v] : values_) {
    if (k == key) out.push_back(v);
  }
  return out;
}

}  // namespace tandem::cli
