// tandem trend [--json] [--alpha A] X1 X2 ...   (or the numbers on standard input)
// The Mann-Kendall trend of a series of session costs with Sen's slope (SPEC §8).

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "cli/number.hpp"
#include "core/trend.hpp"

namespace tandem::cli {
namespace {

// Numbers separated by white space or commas.
Result<void> appendNumbers(std::string_view text, std::vector<double>& out,
                           std::string_view where) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto start = text.find_first_not_of(" \t\r\n,", pos);
    if (start == std::string_view::npos) break;
    auto end = text.find_first_of(" \t\r\n,", start);
    if (end == std::string_view::npos) end = text.size();
    auto v = parseNumber(text.substr(start, end - start), where);
    if (!v) return std::unexpected(v.error());
    out.push_back(*v);
    pos = end;
  }
  return {};
}

}  // namespace

int runTrend(std::span<const std::string_view> argv) {
  CommandLine line("trend",
                   "The Mann-Kendall trend of a series of session costs, with Sen's slope.");
  std::optional<std::string> alphaText;
  std::vector<std::string> numbers;
  bool json = false;
  line.value("alpha", "A", alphaText, "the significance level (default 0.05)")
      .flag("json", json, "print JSON")
      .positionals("X", numbers, "session costs, oldest first (default: read from standard input)")
      .notes("Numbers are separated by white space or commas.");
  if (auto exit = line.parse(argv)) return *exit;
  double alpha = 0.05;
  if (auto& a = alphaText) {
    auto v = parseNumber(*a, "--alpha");
    if (!v || *v <= 0 || *v >= 1) return line.usageError("--alpha must lie between 0 and 1");
    alpha = *v;
  }
  std::vector<double> x;
  for (const std::string& p : numbers) {
    if (auto r = appendNumbers(p, x, "argument"); !r) {
      std::fprintf(stderr, "tandem trend: %s\n", r.error().message.c_str());
      return kExitBadInput;
    }
  }
  if (numbers.empty()) {
    std::string input;
    char buf[4096];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, stdin)) > 0 && input.size() < (1u << 24)) {
      input.append(buf, got);
    }
    if (auto r = appendNumbers(input, x, "standard input"); !r) {
      std::fprintf(stderr, "tandem trend: %s\n", r.error().message.c_str());
      return kExitBadInput;
    }
  }
  if (x.size() < 2) {
    std::fprintf(stderr, "tandem trend: need at least two session costs, got %zu\n", x.size());
    return kExitBadInput;
  }
  const TrendResult r = mannKendall(x, alpha);
  if (json) {
    JsonWriter j;
    j.beginObject()
        .key("n")
        .value(r.n)
        .key("s")
        .value(r.s)
        .key("var_s")
        .value(r.varS)
        .key("z")
        .value(r.z)
        .key("p")
        .value(r.p)
        .key("sen_slope")
        .value(r.senSlope)
        .key("verdict")
        .value(verdictText(r.verdict))
        .endObject();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "%.*s: Mann-Kendall S = %ld over %zu sessions, z = %.3f, p = %.4f; Sen's slope %.4g "
        "per session\n",
        static_cast<int>(verdictText(r.verdict).size()), verdictText(r.verdict).data(), r.s, r.n,
        r.z, r.p, r.senSlope);
  }
  return kExitOk;
}

}  // namespace tandem::cli
