// The geodesic extrema of the person's surface (limb_search.hpp): where hands and feet are looked
// for when the fit has nothing to go on.

#include <algorithm>
#include <cstdint>
#include <limits>

#include "body_tracker_parts.hpp"
#include "core/tracking/limb_search.hpp"
#include "core/tracking/model_fit.hpp"
#include "core/tracking/segmentation.hpp"

namespace tandem::tracking {

using namespace detail;

// Plagemann et al. (ICRA 2010): geodesic distances over the surface graph from the body's centre;
// the farthest cell is an extremum; it joins the sources and the next farthest is found. Here on
// the person's grid cells, 4-neighbours joined when their depths differ by less than 10 cm.
void LimbSearch::geodesicExtrema(const ModelFit& fit, const Segmenter& seg) noexcept {
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();

  extremaCount_ = 0;
  const int w = seg.gridWidth(), h = seg.gridHeight();
  const auto cells = seg.personCells();
  if (cells.empty()) return;
  constexpr float kInf = 1e30f;
  for (std::int32_t c : cells) {
    geo_[static_cast<std::size_t>(c)] = kInf;
    heapPos_[static_cast<std::size_t>(c)] = -1;
  }
  // The graph's edges, once for all passes: per person cell the surface step to its left, right,
  // upper and lower neighbour, infinite where that is no person cell (or off the grid). A step is
  // the same length from either end (the difference negated), so each is computed once.
  const auto edge = [this](std::int32_t c, int dir) -> float& {
    return edge_[4 * static_cast<std::size_t>(c) + static_cast<std::size_t>(dir)];
  };
  const auto hop = [this](std::int32_t c, int dir) -> std::uint8_t& {
    return hop_[4 * static_cast<std::size_t>(c) + static_cast<std::size_t>(dir)];
  };
  for (std::int32_t c : cells)
    for (int dir = 0; dir < 4; ++dir) {
      edge(c, dir) = std::numeric_limits<float>::infinity();
      hop(c, dir) = 1;
    }
  for (std::int32_t c : cells) {
    const std::int32_t x = c % w, y = c / w;
    const Vec3& p = seg.point(c);
    if (x + 1 < w && seg.isPerson(c + 1)) {
      const float step = (seg.point(c + 1) - p).norm();
      edge(c, 1) = step;
      edge(c + 1, 0) = step;
    }
    if (y + 1 < h && seg.isPerson(c + w)) {
      const float step = (seg.point(c + w) - p).norm();
      edge(c, 3) = step;
      edge(c + w, 2) = step;
    }
  }
  const std::int32_t offset[4] = {-1, 1, -w, w};
  constexpr float kMaxStep = 0.10f;  // a longer step crosses a depth jump: no edge
  // Pieces of the surface that no step joins (an arm cut off by the sensor's missing pixels at the
  // shoulder, which the segmentation joined across the gap: SegmentationOptions::bridgePx) are
  // joined by a step across the gap, to the person cell beyond it. Only between pieces: within one
  // piece a step across a gap (a hand in front of the chest, outlined by missing pixels) would be a
  // shortcut that the surface does not have.
  std::int32_t pieces = 0;
  for (std::int32_t c : cells) piece_[static_cast<std::size_t>(c)] = -1;
  for (std::int32_t c : cells) {
    if (piece_[static_cast<std::size_t>(c)] >= 0) continue;
    std::size_t top = 0;
    stack_[top++] = c;
    piece_[static_cast<std::size_t>(c)] = pieces;
    while (top) {
      const std::int32_t q = stack_[--top];
      for (int dir = 0; dir < 4; ++dir) {
        if (!(edge(q, dir) <= kMaxStep)) continue;
        const std::int32_t n = q + offset[dir];
        if (piece_[static_cast<std::size_t>(n)] >= 0) continue;
        piece_[static_cast<std::size_t>(n)] = pieces;
        stack_[top++] = n;
      }
    }
    ++pieces;
  }
  // The main piece (the most cells) and each piece's size: only a piece of at least a twentieth of
  // the body (an arm; not a few stray cells, which would join other pieces as stepping stones)
  // joins, and only to the main piece.
  std::int32_t main = 0;
  if (pieces > 1) {
    const auto np = static_cast<std::size_t>(pieces);
    for (std::size_t k = 0; k < np; ++k) pieceSize_[k] = 0;
    for (std::int32_t c : cells)
      ++pieceSize_[static_cast<std::size_t>(piece_[static_cast<std::size_t>(c)])];
    for (std::size_t k = 1; k < np; ++k)
      if (pieceSize_[k] > pieceSize_[static_cast<std::size_t>(main)])
        main = static_cast<std::int32_t>(k);
  }
  const std::size_t minPiece = cells.size() / 20;
  auto joins = [&](std::int32_t a, std::int32_t b) {
    const std::int32_t pa = piece_[static_cast<std::size_t>(a)],
                       pb = piece_[static_cast<std::size_t>(b)];
    if (pa == pb || (pa != main && pb != main)) return false;
    return pieceSize_[static_cast<std::size_t>(pa == main ? pb : pa)] >= minPiece;
  };
  if (pieces > 1) {
    const int gap =
        std::min(254, std::max(1, (options_.bridgePx + seg.stride() - 1) / seg.stride()));
    for (std::int32_t c : cells) {
      const std::int32_t x = c % w, y = c / w;
      const Vec3& p = seg.point(c);
      for (const int dir : {1, 3}) {
        if (edge(c, dir) <= kMaxStep) continue;
        const std::int32_t dx = dir == 1 ? 1 : 0, dy = dir == 3 ? 1 : 0;
        for (int k = 2; k <= gap + 1; ++k) {
          const std::int32_t nx = x + dx * k, ny = y + dy * k;
          if (nx >= w || ny >= h) break;
          const std::int32_t n = ny * w + nx;
          if (seg.isPerson(n)) {
            const float step = (seg.point(n) - p).norm();
            if (joins(c, n) && step <= kMaxStep && !(edge(n, dir - 1) <= kMaxStep)) {
              edge(c, dir) = step;
              edge(n, dir - 1) = step;
              hop(c, dir) = hop(n, dir - 1) = static_cast<std::uint8_t>(k);
            }
            break;
          }
          if (seg.point(n).z() > 0) break;  // not a gap: some other surface
        }
      }
    }
  }
  // Source: the person cell nearest to the Spine joint's image position.
  const Vec3 spine = pose.joint[idx(J::Spine)];
  std::int32_t source = cells[0];
  float bestD = kInf;
  for (std::int32_t c : cells) {
    const float d = (seg.point(c) - spine).squaredNorm();
    if (d < bestD) {
      bestD = d;
      source = c;
    }
  }
  // A 4-ary heap (half the levels of a binary one) of (distance, cell) with each cell's place in it
  // (decrease-key); the distance is kept in the entry (it equals geo_ of the cell) so that sifting
  // reads the heap alone. Cells of equal distance may leave it in another order than from a binary
  // heap; the distances found do not depend on that order (each is its neighbours' least sum).
  std::size_t heapSize = 0;
  auto place = [&](std::size_t i, const HeapEntry& e) {
    heap_[i] = e;
    heapPos_[static_cast<std::size_t>(e.cell)] = static_cast<std::int32_t>(i);
  };
  auto siftUp = [&](std::size_t i) {
    const HeapEntry e = heap_[i];
    while (i > 0) {
      const std::size_t p = (i - 1) / 4;
      if (!(e.key < heap_[p].key)) break;
      place(i, heap_[p]);
      i = p;
    }
    place(i, e);
  };
  auto siftDown = [&](std::size_t i) {
    const HeapEntry e = heap_[i];
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= heapSize) break;
      std::size_t l = first;
      for (std::size_t j = first + 1; j < std::min(first + 4, heapSize); ++j)
        if (heap_[j].key < heap_[l].key) l = j;
      if (!(heap_[l].key < e.key)) break;
      place(i, heap_[l]);
      i = l;
    }
    place(i, e);
  };
  auto run = [&](std::int32_t from) {
    geo_[static_cast<std::size_t>(from)] = 0;
    heapSize = 0;
    place(heapSize++, {0.0f, from});
    while (heapSize) {
      const std::int32_t c = heap_[0].cell;
      heapPos_[static_cast<std::size_t>(c)] = -1;
      --heapSize;
      if (heapSize) {
        place(0, heap_[heapSize]);
        siftDown(0);
      }
      for (int dir = 0; dir < 4; ++dir) {
        const float step = edge(c, dir);
        if (step > kMaxStep) continue;  // no neighbour there, or across a depth jump
        const std::int32_t k = c + offset[dir] * hop(c, dir);
        const float nd = geo_[static_cast<std::size_t>(c)] + step;
        if (nd >= geo_[static_cast<std::size_t>(k)]) continue;
        geo_[static_cast<std::size_t>(k)] = nd;
        const std::int32_t pos = heapPos_[static_cast<std::size_t>(k)];
        if (pos < 0) {
          place(heapSize++, {nd, k});
          siftUp(heapSize - 1);
        } else {
          heap_[static_cast<std::size_t>(pos)].key = nd;
          siftUp(static_cast<std::size_t>(pos));
        }
      }
    }
  };
  run(source);
  for (std::size_t e = 0; e < 5; ++e) {
    float far = 0;
    std::int32_t at = -1;
    for (std::int32_t c : cells) {
      const float g = geo_[static_cast<std::size_t>(c)];
      if (g < kInf && g > far) {
        far = g;
        at = c;
      }
    }
    // An extremum is at least a forearm's length of surface away from everything found so far.
    if (at < 0 || far < 0.25f * model.stature) break;
    extrema_[extremaCount_++] = seg.point(at);
    run(at);
  }
}

}  // namespace tandem::tracking
