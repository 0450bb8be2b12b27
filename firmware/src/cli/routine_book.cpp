#include "cli/routine_book.hpp"

#include <set>

#include "core/coaching/session_score.hpp"
#include "routines/library.hpp"

namespace tandem::cli {

store::RoutineBook routineBook(const StateOptions& options, store::SessionDb& db) {
  store::RoutineBook book;
  auto sessions = db.sessions();
  if (!sessions) return book;
  std::set<std::string, std::less<>> trained;
  for (const store::StoredSession& s : *sessions) trained.emplace(s.record.routine());
  const routines::Library lib = routines::loadLibrary(
      routines::libraryFolders(options.config.paths.routinesDir, options.config.paths.stateDir));
  for (const routines::LibraryEntry& e : lib.routines) {
    if (!trained.contains(e.routine.id)) continue;  // grading a still session costs a second
    if (auto still = coaching::scoreYardstick(e.routine))
      book[e.routine.id] = {e.routine.name, *still};
  }
  return book;
}

}  // namespace tandem::cli
