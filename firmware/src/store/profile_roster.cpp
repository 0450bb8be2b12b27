#include "store/profile_roster.hpp"

#include <algorithm>

namespace tandem::store {

ProfileRoster::ProfileRoster(std::vector<Profile> profiles) : profiles_(std::move(profiles)) {
  const auto guest = std::ranges::find(profiles_, kGuestProfileId, &Profile::id);
  if (guest == profiles_.end()) {
    profiles_.insert(profiles_.begin(), Profile{kGuestProfileId, std::string(kGuestProfileName)});
  } else if (guest != profiles_.begin()) {
    std::rotate(profiles_.begin(), guest, guest + 1);
  }
}

Result<ProfileRoster> ProfileRoster::load(SessionDb& db) {
  auto p = db.profiles();
  if (!p) return std::unexpected(p.error());
  return ProfileRoster(std::move(*p));
}

const Profile& ProfileRoster::next() noexcept {
  current_ = (current_ + 1) % profiles_.size();
  return profiles_[current_];
}

void ProfileRoster::resetToGuest() noexcept {
  current_ = 0;
}

bool ProfileRoster::select(std::int64_t profileId) noexcept {
  for (std::size_t i = 0; i < profiles_.size(); ++i) {
    if (profiles_[i].id == profileId) {
      current_ = i;
      return true;
    }
  }
  return false;
}

}  // namespace tandem::store
