#include "record/routine_recorder.hpp"

#include <ctime>

#include "core/body_frame.hpp"
#include "core/routine_file.hpp"

namespace tandem::record {

inline constexpr std::size_t kMaxMarks = kMaxRoutineSteps;

std::string routineIdFromName(std::string_view name) {
  std::string id;
  for (char c : name) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    const bool keep = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
    if (keep) {
      id += c;
    } else if (!id.empty() && id.back() != '-') {
      id += '-';
    }
  }
  while (!id.empty() && id.back() == '-') id.pop_back();
  if (id.size() > kMaxRoutineIdLength) id.resize(kMaxRoutineIdLength);
  return id;
}

Result<void> RoutineRecorder::configure(std::size_t maxFrames) {
  if (maxFrames == 0 || maxFrames > kMaxRoutineFrames) {
    return fail(ErrorCode::InvalidArgument,
                "a take holds 1 to " + std::to_string(kMaxRoutineFrames) + " frames");
  }
  frames_.assign(maxFrames, Skeleton{});
  marks_.assign(kMaxMarks, 0);
  count_ = markCount_ = 0;
  started_ = stopped_ = overflowed_ = false;
  return {};
}

void RoutineRecorder::start(std::int64_t timestampUs) noexcept {
  count_ = markCount_ = 0;
  startUs_ = timestampUs;
  started_ = true;
  stopped_ = overflowed_ = false;
}

void RoutineRecorder::push(const Skeleton& voted) noexcept {
  if (!recording() || voted.timestampUs < startUs_) return;
  if (count_ == frames_.size()) {
    overflowed_ = true;
    return;
  }
  frames_[count_++] = voted;
}

void RoutineRecorder::markStep(std::int64_t timestampUs) noexcept {
  if (recording() && markCount_ < marks_.size()) marks_[markCount_++] = timestampUs;
}

void RoutineRecorder::stop(std::int64_t timestampUs) noexcept {
  if (!recording()) return;
  stopUs_ = timestampUs;
  stopped_ = true;
  while (count_ > 0 && frames_[count_ - 1].timestampUs > stopUs_) --count_;
}

Result<Routine> RoutineRecorder::finish(const RoutineInfo& info) const {
  if (!stopped_) return fail(ErrorCode::InvalidArgument, "the take was not stopped");
  if (overflowed_) {
    return fail(ErrorCode::Refused, "the take ran past " + std::to_string(frames_.size()) +
                                        " frames; record a shorter one");
  }
  const std::span<const Skeleton> take(frames_.data(), count_);
  if (take.size() < 30) return fail(ErrorCode::Refused, "the take is shorter than a second");
  auto body = bodyFrameOfRecording(take);
  if (!body) {
    return fail(ErrorCode::Refused, "no body frame for the take: " + body.error().message);
  }
  Routine r;
  r.id = info.id.empty() ? routineIdFromName(info.name) : info.id;
  r.version = info.version;
  r.name = info.name;
  r.description = info.description;
  r.author = info.author;
  r.recorded = info.recorded;
  if (r.recorded.empty()) {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char buf[16];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
    r.recorded = buf;
  }
  r.frames.resize(take.size());
  for (std::size_t k = 0; k < take.size(); ++k) toBodyFrame(take[k], *body, r.frames[k]);
  // Steps: from the start (or a mark) to the frame before the next mark, the last to the end.
  std::vector<std::size_t> begins;
  for (std::size_t m = 0; m < markCount_; ++m) {
    std::size_t k = 0;
    while (k < take.size() && take[k].timestampUs < marks_[m]) ++k;
    if (k < take.size() && (begins.empty() || k > begins.back())) begins.push_back(k);
  }
  if (!begins.empty() && begins.front() != 0) begins.insert(begins.begin(), 0);
  for (std::size_t s = 0; s < begins.size(); ++s) {
    const std::size_t last = s + 1 < begins.size() ? begins[s + 1] - 1 : take.size() - 1;
    std::string caption =
        s < info.captions.size() ? info.captions[s] : "Step " + std::to_string(s + 1);
    r.steps.push_back({static_cast<std::uint32_t>(begins[s]), static_cast<std::uint32_t>(last),
                       std::move(caption)});
  }
  if (auto ok = validateRoutine(r); !ok) return std::unexpected(ok.error());
  return r;
}

}  // namespace tandem::record
