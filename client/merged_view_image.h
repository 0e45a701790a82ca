// The picture `fleetslam merged-view --format png` writes: a GetMergedViewResponse drawn in the ego's vehicle
// frame with the ego's heading up (x forward = up, y left = left), the ego's rear axle at the centre.
// - the fused grid in grey (map_server colours: occupied black, free white, unknown 205);
// - each vehicle's colour (MergedViewColor, in the order of the response's `vehicles`, the ego first) fills the
//   boxes it is the source of: the vehicles themselves (outlined in black) and the objects their radars track
//   (outlined in the colour, darker), with a velocity line (1 s ahead);
// - the ego: its box (engine.merged_view's body is not in the response: the box is 4.6 x 1.8 m, 1.4 m ahead of
//   the rear axle) filled in its colour;
// - warnings: a red ring round a WARNING's object, an amber ring round a CAUTION's;
// - a 10 m scale bar in the lower left corner.
// Pixels are grid cells, enlarged by a whole factor to at least `min_side_px` a side.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/io/map_image.h"
#include "fleetslam/v1/service.pb.h"

namespace fleetslam {

using Rgb = std::array<uint8_t, 3>;

// The colour of the k-th vehicle of a view (repeats after 8; red is kept for warnings).
Rgb MergedViewColor(std::size_t k);
// "blue", "orange", ...: for the legend the CLI prints.
std::string MergedViewColorName(std::size_t k);

RgbImage DrawMergedView(const v1::GetMergedViewResponse& view, uint32_t min_side_px = 600);

}  // namespace fleetslam
