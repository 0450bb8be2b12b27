#include "store/report_export.hpp"

#include <cstdio>
#include <map>

#include "core/joints.hpp"
#include "core/range_of_motion.hpp"
#include "store/csv_text.hpp"
#include "store/report_seal.hpp"

namespace tandem::store {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::string reportFileName(const Profile& p, std::string_view routine) {
  std::string name = std::to_string(p.id) + "-" + p.name + "-" + std::string(routine);
  for (char& c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) c = '_';
  }
  return name + ".csv";
}

std::string reportHeader() {
  std::string h = "session,profile,routine,routine_hash,start_utc,feedback,duration_s,session_cost";
  for (std::size_t j = 0; j < kJointCount; ++j) h += ",cost_" + std::string(jointName(j));
  for (std::size_t l = 0; l < kLimbCount; ++l) {
    h += ",score_" + csvColumnName(limbName(l));
  }
  h += ",reps,reps_target";
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    const std::string n = csvColumnName(motionAngleName(a));
    h += ",rom_" + n + "_reached,rom_" + n + "_target";
  }
  for (std::size_t a = 0; a < kMotionAngleCount; ++a)
    h += ",rom_" + csvColumnName(motionAngleName(a)) + "_per_repetition";
  return h + "\r\n";
}

std::string reportRow(const StoredSession& s, const Profile& p) {
  const SessionRecord& r = s.record;
  std::string row = std::to_string(s.id) + "," + csvCell(p.name) + "," + csvCell(r.routine()) + "," +
                    csvCell(r.hash()) + "," + utcText(r.startUnixMs, "%Y-%m-%dT%H:%M:%SZ") + "," +
                    (r.feedback ? "on" : "off") + "," + number(r.durationS) + "," +
                    number(r.sessionCost);
  for (float c : r.jointCosts) row += "," + number(c);
  for (float z : r.limbScores) row += "," + number(z);
  // Empty where not known: a routine without repetitions, an angle it does not work.
  const SessionReps& reps = r.reps;
  row += reps.known() ? "," + std::to_string(reps.counted) + "," + std::to_string(reps.target)
                      : std::string(",,");
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    const bool worked = reps.known() && reps.worked(a);
    row += worked ? "," + number(reps.reached[a]) + "," + number(reps.rangeTarget[a])
                  : std::string(",,");
  }
  // Each repetition's range, in the order done, separated by ';'.
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    row += ",";
    if (!(reps.known() && reps.worked(a))) continue;
    for (std::size_t k = 0; k < reps.kept; ++k)
      row += (k ? ";" : "") + number(reps.perRepetition[k][a]);
  }
  return row + "\r\n";
}

std::string reportReadme() {
  return "Tandem session reports\r\n"
         "======================\r\n\r\n"
         "One CSV file per person (profile) and routine, named <profile "
         "id>-<profile>-<routine>.csv,\r\n"
         "with one row per session, oldest first. Columns:\r\n\r\n"
         "  session       the session's number on this box\r\n"
         "  profile       who trained (Guest: anyone who did not pick a name)\r\n"
         "  routine       the expert routine followed\r\n"
         "  routine_hash  the routine file's content hash: rows with different hashes were "
         "graded\r\n"
         "                against different versions of the routine\r\n"
         "  start_utc     when the session started (UTC)\r\n"
         "  feedback      on: limbs were coloured during the session; off: no live feedback\r\n"
         "  duration_s    length of the session in seconds\r\n"
         "  session_cost  how far the movement was from the expert's: the sum of the joint "
         "costs;\r\n"
         "                lower is better, 0 is a perfect copy\r\n"
         "  cost_<joint>  the same per joint (the distance, after time alignment, between the\r\n"
         "                person's and the expert's direction of the bone ending at that joint)\r\n"
         "  score_<limb>  the final score of each limb, from 0 (wrong) to 1 (like the expert)\r\n"
         "  reps          repetitions counted (a half-done one is not counted)\r\n"
         "  reps_target   the expert's repetitions in the routine; both empty where the routine\r\n"
         "                does not repeat a movement or the session was stored before counting\r\n"
         "  rom_<angle>_reached  the range of motion of that joint angle in degrees, the mean\r\n"
         "                over the counted repetitions (0 where none was counted)\r\n"
         "  rom_<angle>_target   the expert's range of that angle; both empty where the routine\r\n"
         "                does not work the angle\r\n"
         "  rom_<angle>_per_repetition  the range reached in each counted repetition, in the\r\n"
         "                order done, separated by ';' (the first " +
         std::to_string(kRepetitionsKept) +
         "; empty for sessions\r\n"
         "                stored before they were kept)\r\n";
}

namespace {

struct Report {
  std::string name;  // reportFileName()
  std::string text;  // header and rows
  std::size_t sessions = 0;
};

// sessions() orders by profile, routine, start: each run of equal keys is one report.
Result<std::vector<Report>> collectReports(SessionDb& db) {
  auto profiles = db.profiles();
  if (!profiles) return std::unexpected(profiles.error());
  auto sessions = db.sessions();
  if (!sessions) return std::unexpected(sessions.error());
  std::map<std::int64_t, const Profile*> byId;
  for (const Profile& p : *profiles) byId[p.id] = &p;
  std::vector<Report> out;
  Report r;
  for (std::size_t i = 0; i < sessions->size(); ++i) {
    const StoredSession& s = (*sessions)[i];
    const auto p = byId.find(s.record.profileId);
    if (p == byId.end()) {
      return fail(ErrorCode::BadInput, "session row " + std::to_string(s.id) + ": profile " +
                                           std::to_string(s.record.profileId) + " does not exist");
    }
    if (r.text.empty()) r.text = reportHeader();
    r.text += reportRow(s, *p->second);
    ++r.sessions;
    const bool last = i + 1 == sessions->size() ||
                      (*sessions)[i + 1].record.profileId != s.record.profileId ||
                      (*sessions)[i + 1].record.routine() != s.record.routine();
    if (last) {
      r.name = reportFileName(*p->second, s.record.routine());
      out.push_back(std::move(r));
      r = Report{};
    }
  }
  return out;
}

}  // namespace

Result<ExportSummary> exportReports(SessionDb& db, const io::DirFd& target) {
  auto reports = collectReports(db);
  if (!reports) return std::unexpected(reports.error());
  ExportSummary out;
  for (const Report& r : *reports) {
    if (auto w = io::writeFileAtomically(target, r.name, r.text); !w)
      return std::unexpected(w.error());
    out.files.push_back(r.name);
    out.sessions += r.sessions;
  }
  if (auto w = io::writeFileAtomically(target, "README.txt", reportReadme()); !w) {
    return std::unexpected(w.error());
  }
  if (auto s = io::syncFileSystem(target); !s) return std::unexpected(s.error());
  return out;
}

std::string sealedReadme() {
  return "Tandem session reports, sealed\r\n"
         "==============================\r\n\r\n"
         "Each report-NNN.sealed file holds one report (one person and routine), encrypted to\r\n"
         "the clinic's keys: nothing in these files can be read without one of their secret\r\n"
         "keys. Open them on the clinic's computer:\r\n\r\n"
         "  tandem unseal --secret clinic.secret report-*.sealed\r\n\r\n"
         "which writes each report as a CSV under its own name.\r\n";
}

Result<ExportSummary> exportSealedReports(SessionDb& db, const io::DirFd& target,
                                          std::span<const bundle::PublicKeyBytes> recipients) {
  if (recipients.empty()) return fail(ErrorCode::InvalidArgument, "no recipient to seal to");
  auto reports = collectReports(db);
  if (!reports) return std::unexpected(reports.error());
  ExportSummary out;
  for (std::size_t i = 0; i < reports->size(); ++i) {
    const Report& r = (*reports)[i];
    auto sealed = sealReport(r.name, r.text, recipients);
    if (!sealed) return std::unexpected(sealed.error());
    char name[48];
    std::snprintf(name, sizeof name, "report-%03zu.sealed", i + 1);
    if (auto w = io::writeFileAtomically(target, name, *sealed); !w)
      return std::unexpected(w.error());
    out.files.push_back(name);
    out.sessions += r.sessions;
  }
  if (auto w = io::writeFileAtomically(target, "README.txt", sealedReadme()); !w) {
    return std::unexpected(w.error());
  }
  if (auto s = io::syncFileSystem(target); !s) return std::unexpected(s.error());
  return out;
}

}  // namespace tandem::store
