#include "store/csv_text.hpp"

#include <ctime>

namespace tandem::store {

std::string csvCell(std::string_view text) {
  const bool formula =
      !text.empty() && (text[0] == '=' || text[0] == '+' || text[0] == '-' || text[0] == '@');
  const bool quoted = text.find_first_of(",\"\r\n") != std::string_view::npos;
  std::string cell;
  cell.reserve(text.size() + 4);
  if (quoted) cell += '"';
  if (formula) cell += '\'';
  for (char c : text) {
    if (quoted && c == '"') cell += '"';
    cell += c;
  }
  if (quoted) cell += '"';
  return cell;
}

std::string csvColumnName(std::string_view words) {
  std::string name(words);
  for (char& c : name) c = c == ' ' ? '_' : c;
  return name;
}

std::string utcText(std::int64_t unixMs, const char* format) {
  const auto t = static_cast<std::time_t>(unixMs / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  const std::size_t n = std::strftime(buf, sizeof buf, format, &tm);
  return std::string(buf, n);
}

}  // namespace tandem::store
