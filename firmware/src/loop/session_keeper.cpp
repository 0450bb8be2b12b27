#include "loop/session_keeper.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "core/routine_file.hpp"
#include "io/sha256.hpp"

namespace tandem::loop {

void SessionKeeper::configure(LoopContext& loop) {
  costHistory_.reserve(256);
  routineHashes_.clear();
  for (const Routine& r : loop.routines) routineHashes_.push_back(contentHash(r, io::sha256Hex));
  SessionContext& session = loop.session;
  session.profileId = loop.ports.profileId;
  if (loop.ports.roster) {
    // Loaded before the roster watch returned from start(); the lock is only held while it
    // replaces the snapshot, so a few tries see it.
    for (int i = 0; i < 1000 && !loop.ports.roster->latest(roster_, 0); ++i)
      std::this_thread::yield();
    const std::size_t at = roster_.indexOf(roster_.lastPicked);
    session.profileId = roster_.count > 0 ? roster_.profiles[at].id : store::kGuestProfileId;
    loop.kiosk.setProfiles(roster_.count, at);
  }
}

void SessionKeeper::takeRoster(LoopContext& loop) noexcept {
  store::RosterWatch* watch = loop.ports.roster;
  if (!watch || watch->version() == roster_.version) return;
  if (!watch->latest(roster_, roster_.version)) return;
  // The pick kept by its id (the guest when it is gone).
  const std::size_t at = roster_.indexOf(loop.session.profileId);
  loop.session.profileId = roster_.count > 0 ? roster_.profiles[at].id : store::kGuestProfileId;
  loop.kiosk.setProfiles(roster_.count, at);
  loop.dirty = true;
}

void SessionKeeper::onActions(kiosk::Actions a, std::int64_t nowUs, LoopContext& loop) noexcept {
  using kiosk::Action;
  SessionContext& session = loop.session;
  if (a.has(Action::NextRoutine)) {
    session.selected = loop.kiosk.selected();
    loop.kiosk.setRoutineLength(
        static_cast<std::int64_t>(loop.routines[session.selected].frames.size()) *
        loop.settings.framePeriodUs);
  }
  if (a.has(Action::NextProfile) && roster_.count > 0) {
    session.profileId = roster_.profiles[std::min(loop.kiosk.profile(), roster_.count - 1)].id;
    if (loop.ports.roster) loop.ports.roster->remember(session.profileId);
  }
  if (a.has(Action::BeginSession)) {
    session.outcome = SessionOutcome{};
    session.outcome.feedback = loop.kiosk.sessionFeedback();
    session.startUs = nowUs;
    session.personSeenUs = nowUs;  // who pressed start gets the absence's time to step into view
    session.startUnixMs = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
    session.outcome.sensorsLost = loop.allSensors() & ~loop.kiosk.present();
  }
  if (a.has(Action::EndSession)) session.endUs = loop.clock.nowUs();
  if (a.has(Action::AbandonSession)) {
    session.outcome = SessionOutcome{};  // nothing scored, nothing stored
    ++loop.counters.abandoned;
    loop.log(service::LogLevel::Notice, "session ended unstored: nobody in view for {} s",
             loop.settings.absentEndUs / 1'000'000);
  }
}

void SessionKeeper::scored(const GradingStage& grading, LoopContext& loop) noexcept {
  SessionOutcome& outcome = loop.session.outcome;
  outcome.sessionCost = grading.sessionCost();
  grading.worstLimbs(outcome.worstLimbs);
  for (std::size_t i = 0; i < outcome.worstLimbs.size(); ++i)
    outcome.worstScores[i] = grading.limbScores()[outcome.worstLimbs[i]];
  if (scorer_) outcome.score = scorer_->scoreClosedSession(grading, loop);
  if (outcome.valid && costHistory_.size() < costHistory_.capacity())
    costHistory_.push_back(outcome.sessionCost);
  if (outcome.valid && loop.ports.sessions) store(grading, loop);
}

// A fixed-size record, queued without allocating or waiting; the writer thread commits it and
// computes the trend.
void SessionKeeper::store(const GradingStage& grading, LoopContext& loop) noexcept {
  const SessionContext& session = loop.session;
  store::SessionRecord r;
  r.profileId = session.profileId;
  (void)store::SessionRecord::setText(r.routineId, loop.routines[session.selected].id);
  (void)store::SessionRecord::setText(r.routineHash, routineHashes_[session.selected]);
  r.startUnixMs = session.startUnixMs;
  r.feedback = session.outcome.feedback;
  r.durationS = static_cast<float>(session.endUs - session.startUs) * 1e-6f;
  r.sessionCost = session.outcome.sessionCost;
  r.score = scorer_ ? static_cast<std::int16_t>(session.outcome.score) : store::kScoreUnknown;
  r.jointCosts = grading.jointCosts();
  r.limbScores = grading.limbScores();
  r.reps = session.outcome.reps;  // counted by the repetition stage at the session's end
  if (!loop.ports.sessions->submit(r))
    loop.log(service::LogLevel::Warning, "session not stored: the writer's queue is full");
}

const store::ProgressSnapshot* SessionKeeper::storedTrend(const LoopContext& loop) noexcept {
  const SessionContext& session = loop.session;
  if (loop.ports.sessions && loop.ports.sessions->latestProgress(progress_) &&
      progress_.profileId == session.profileId &&
      std::string_view(progress_.routineId.data()) == loop.routines[session.selected].id)
    return &progress_;
  return nullptr;
}

}  // namespace tandem::loop
