#pragma once
// One finished session as the kiosk hands it to the database (SPEC §8): a fixed-size, trivially
// copyable value, so that the frame loop can queue it without allocating.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "core/joints.hpp"
#include "core/routine_file.hpp"
#include "store/session_reps.hpp"

namespace tandem::store {

// Every legal routine id whole (a truncated one would find no trend on the result screen).
inline constexpr std::size_t kRoutineIdCapacity = kMaxRoutineIdLength + 1;  // bytes, NUL included
inline constexpr std::size_t kRoutineHashCapacity = 72;  // hex digest, NUL included

inline constexpr std::int16_t kScoreUnknown = -1;  // a session stored before scores were kept

struct SessionRecord {
  std::int64_t profileId = 0;
  std::array<char, kRoutineIdCapacity> routineId{};      // NUL-terminated routine name
  std::array<char, kRoutineHashCapacity> routineHash{};  // the routine's content hash (hex)
  std::int64_t startUnixMs = 0;                          // wall clock at the start
  bool feedback = true;                                  // limbs coloured (false: control)
  float durationS = 0;
  float sessionCost = 0;                        // sum of the joints' D_i (SPEC §7)
  std::int16_t score = kScoreUnknown;           // 0-100 as the result showed it
  std::array<float, kJointCount> jointCosts{};  // D_i per joint, root 0
  std::array<float, kLimbCount> limbScores{};   // final Z per limb, in [0, 1]
  SessionReps reps;                             // repetitions and range of motion

  std::string_view routine() const { return view(routineId); }
  std::string_view hash() const { return view(routineHash); }
  // Copies text into a fixed field, truncated to fit; false when it did not fit whole.
  static bool setText(std::span<char> field, std::string_view text) noexcept;

 private:
  template <std::size_t N>
  static std::string_view view(const std::array<char, N>& a) {
    std::size_t n = 0;
    while (n < N && a[n] != '\0') ++n;
    return {a.data(), n};
  }
};

inline bool SessionRecord::setText(std::span<char> field, std::string_view text) noexcept {
  if (field.empty()) return text.empty();
  const std::size_t n = text.size() < field.size() ? text.size() : field.size() - 1;
  for (std::size_t i = 0; i < field.size(); ++i) field[i] = i < n ? text[i] : '\0';
  return n == text.size();
}

bool operator==(const SessionRecord& a, const SessionRecord& b);

}  // namespace tandem::store
