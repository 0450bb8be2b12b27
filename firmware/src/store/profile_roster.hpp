#pragma once
// The profiles the kiosk offers on its idle screen (SPEC §0: a gym member's or a resident's trend
// is theirs): the guest first, then the named ones; `next` steps through them, wrapping, `start`
// takes the current one. Loaded from the database when the kiosk enters idle (off the frame loop),
// then read by the loop without allocating.

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "store/session_db.hpp"

namespace tandem::store {

class ProfileRoster {
 public:
  // Always holds at least the guest.
  explicit ProfileRoster(std::vector<Profile> profiles);
  static Result<ProfileRoster> load(SessionDb& db);

  const Profile& current() const noexcept { return profiles_[current_]; }
  std::size_t currentIndex() const noexcept { return current_; }
  std::span<const Profile> all() const noexcept { return profiles_; }
  // The next button on the idle screen: the following profile, wrapping to the guest.
  const Profile& next() noexcept;
  // Back to the guest (after a session, so that the next person does not train as someone else).
  void resetToGuest() noexcept;
  // Selects a profile by id; false when it is not in the roster.
  bool select(std::int64_t profileId) noexcept;

 private:
  std::vector<Profile> profiles_;
  std::size_t current_ = 0;
};

}  // namespace tandem::store
