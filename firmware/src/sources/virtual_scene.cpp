#include "sources/virtual_scene.hpp"

namespace tandem::sources {

Result<std::unique_ptr<Scene>> Scene::create(loop::Clock& clock, const SceneOptions& o) {
  auto perf = std::make_shared<virt::Performance>(virt::exerciseClip(o.exercise, o.mistake),
                                                  virt::PersonVariation::fromSeed(o.person));
  auto person = std::make_shared<WaitingPerson>(perf);
  auto s = create(clock, o, person);
  if (s) (*s)->person_ = std::move(person);
  return s;
}

Result<std::unique_ptr<Scene>> Scene::create(loop::Clock& clock, const SceneOptions& o,
                                             std::shared_ptr<const virt::MotionSource> person) {
  std::unique_ptr<Scene> s(new Scene());
  s->room_ = std::make_unique<virt::VirtualRoom>(std::move(person), clock);  // loop time
  for (std::size_t i = 0; i < o.placements.size(); ++i) {
    const auto p = virt::namedPlacement(o.placements[i]);
    if (!p) return fail(ErrorCode::InvalidArgument, "unknown placement '" + o.placements[i] + "'");
    virt::VirtualKinectOptions k;
    k.placement = *p;
    k.intrinsics = o.intrinsics;
    k.seed = o.person * 131 + i + 1;
    s->sensors_.push_back(std::make_unique<VirtualSource>(*s->room_, k, o.level, clock));
    s->pointers_.push_back(s->sensors_.back().get());
  }
  return s;
}

}  // namespace tandem::sources
