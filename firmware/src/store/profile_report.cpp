#include "store/profile_report.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdio>

#include "core/coaching/session_score.hpp"
#include "core/range_of_motion.hpp"
#include "store/csv_text.hpp"

namespace tandem::store {
namespace {

std::string number(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

const char* verdictWords(TrendVerdict v) {
  switch (v) {
    case TrendVerdict::Improving: return "improving";
    case TrendVerdict::NoClearTrend: return "no clear trend";
    case TrendVerdict::GettingWorse: return "getting worse";
    case TrendVerdict::NotEnoughData: break;
  }
  return "not enough sessions for a trend";
}

}  // namespace

Result<Profile> findProfile(SessionDb& db, std::string_view name) {
  auto profiles = db.profiles();
  if (!profiles) return std::unexpected(profiles.error());
  const auto same = [&](const Profile& p) {
    return std::ranges::equal(p.name, name, [](char a, char b) {
      return std::tolower(static_cast<unsigned char>(a)) ==
             std::tolower(static_cast<unsigned char>(b));
    });
  };
  const auto it = std::ranges::find_if(*profiles, same);
  if (it == profiles->end())
    return fail(ErrorCode::NotFound, "no profile named \"" + std::string(name) + "\"");
  return *it;
}

Result<ProfileReport> profileReport(SessionDb& db, const Profile& profile,
                                    const RoutineBook& routines) {
  auto stored = db.sessions(profile.id);
  if (!stored) return std::unexpected(stored.error());
  ProfileReport r;
  r.profile = profile;
  r.sessions.reserve(stored->size());
  for (StoredSession& s : *stored) {
    ReportSession rs{std::move(s), std::nullopt};
    // The score the result showed; for a session stored before scores were kept, its cost mapped
    // as a session from skeletons would be (no floor: the store does not know its source).
    if (rs.stored.record.score != kScoreUnknown)
      rs.score = rs.stored.record.score;
    else if (const auto f = routines.find(rs.stored.record.routine()); f != routines.end())
      rs.score = coaching::sessionScore(rs.stored.record.sessionCost, f->second.stillCost);
    r.sessions.push_back(std::move(rs));
  }
  // sessions() orders by routine, then start: each run of one routine is one trend.
  for (const ReportSession& s : r.sessions) {
    const std::string_view id = s.stored.record.routine();
    if (r.routines.empty() || r.routines.back().routine != id) {
      RoutineTrend t;
      t.routine = std::string(id);
      const auto f = routines.find(id);
      t.name = f != routines.end() ? f->second.name : t.routine;
      r.routines.push_back(std::move(t));
    }
    r.routines.back().sessions.push_back(&s);
  }
  for (RoutineTrend& t : r.routines) {
    std::vector<double> costs;
    for (const ReportSession* s : t.sessions)
      costs.push_back(static_cast<double>(s->stored.record.sessionCost));
    t.progress = progressOf(costs);
  }
  std::ranges::stable_sort(r.routines, [](const RoutineTrend& a, const RoutineTrend& b) {
    return a.sessions.size() > b.sessions.size();
  });
  return r;
}

std::string trendHeadline(const RoutineTrend& t) {
  const Progress& p = t.progress;
  const std::size_t n = p.costHistory.size();  // the latest kTrendHistoryMax, as on the box
  std::string s = t.name + ": " + verdictWords(p.verdict) + " over " + std::to_string(n) +
                  (n == 1 ? " session" : " sessions");
  if (n < 2) return s;
  const ReportSession* first = *(t.sessions.end() - static_cast<std::ptrdiff_t>(n));
  const ReportSession* last = t.sessions.back();
  if (first->score && last->score)
    s += ", score " + std::to_string(*first->score) + " to " + std::to_string(*last->score);
  return s;
}

std::string trendFigures(const RoutineTrend& t) {
  const Progress& p = t.progress;
  if (p.costHistory.size() < 2) return {};
  return "Mann-Kendall p = " + number(p.stats.p, 3) + ", Sen's slope " +
         number(static_cast<double>(p.slope), 2) + " cost per session";
}

std::string trendSentence(const RoutineTrend& t) {
  const std::string figures = trendFigures(t);
  return figures.empty() ? trendHeadline(t) : trendHeadline(t) + " (" + figures + ")";
}

std::string profileReportStem(const Profile& p) {
  std::string name = std::to_string(p.id) + "-" + p.name + "-report";
  for (char& c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) c = '_';
  }
  return name;
}

std::string profileReportCsv(const ProfileReport& r) {
  std::string csv = "session,profile,routine,start_utc,score,session_cost,reps,reps_target";
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    const std::string n = csvColumnName(motionAngleName(a));
    csv += ",rom_" + n + "_reached,rom_" + n + "_target";
  }
  csv += ",trend\r\n";
  for (const RoutineTrend& t : r.routines) {
    const std::string trend = trendSentence(t);
    for (const ReportSession* s : t.sessions) {
      const SessionRecord& rec = s->stored.record;
      csv += std::to_string(s->stored.id) + "," + csvCell(r.profile.name) + "," + csvCell(t.name) + "," +
             utcText(rec.startUnixMs, "%Y-%m-%d %H:%M") + "," + (s->score ? std::to_string(*s->score) : "") + "," +
             number(static_cast<double>(rec.sessionCost), 3) + ",";
      csv += rec.reps.known() ? std::to_string(rec.reps.counted) + "," +
                                    std::to_string(rec.reps.target)
                              : std::string(",");
      for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
        const bool worked = rec.reps.known() && rec.reps.worked(a);
        csv += worked ? "," + number(static_cast<double>(rec.reps.reached[a]), 1) + "," +
                            number(static_cast<double>(rec.reps.rangeTarget[a]), 1)
                      : std::string(",,");
      }
      // The trend on the routine's latest row: the verdict over all the sessions before it.
      csv += "," + (s == t.sessions.back() ? csvCell(trend) : std::string()) + "\r\n";
    }
  }
  return csv;
}

}  // namespace tandem::store
