#pragma once
// Pictures of the virtual Kinect's depth for a person to look at (`tandem simulate`'s colour
// images): false colour by distance and the true skeleton drawn over it.

#include <cstdint>
#include <span>

#include "core/depth_frame.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::virt {

// RGB8 per pixel of mm: near (0.5 m) red .. far (4 m) blue on the score colour map, black where
// there is no reading. rgb holds 3 bytes per pixel.
void falseColour(std::span<const std::uint16_t> mm, std::span<std::uint8_t> rgb);

// The true skeleton on an RGB8 image of the sensor's size: white bones, each joint a 7x7 square,
// green where the sensor sees it, red where not.
void drawTruthOverlay(std::span<std::uint8_t> rgb, const Intrinsics& in, const FrameTruth& truth);

}  // namespace tandem::virt
