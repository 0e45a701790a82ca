#include "client/merged_view_image.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "api/translate.h"

namespace fleetslam {
namespace {

// tab10 without its red (warnings) and grey (the grid).
constexpr std::array<Rgb, 8> kPalette = {{{31, 119, 180},
                                          {255, 127, 14},
                                          {44, 160, 44},
                                          {148, 103, 189},
                                          {140, 86, 75},
                                          {227, 119, 194},
                                          {188, 189, 34},
                                          {23, 190, 207}}};
constexpr const char* kPaletteNames[] = {"blue", "orange", "green", "purple", "brown", "pink", "olive", "cyan"};
constexpr Rgb kBlack{0, 0, 0}, kRed{214, 39, 40}, kAmber{255, 191, 0}, kUnknownSource{120, 120, 120};
// The body GetMergedView gives every vehicle by default (engine.merged_view.vehicle_*).
constexpr double kEgoLengthM = 4.6, kEgoWidthM = 1.8, kEgoCenterOffsetM = 1.4;
constexpr double kMinBoxM = 1.0;  // a track of one reflection has no extent

Rgb Darker(const Rgb& c) {
  return {static_cast<uint8_t>(c[0] * 3 / 5), static_cast<uint8_t>(c[1] * 3 / 5), static_cast<uint8_t>(c[2] * 3 / 5)};
}

// The ego frame drawn heading up: pixel column grows with -y, row (from the top) with -x.
class Picture {
 public:
  Picture(const GridRaster& grid, uint32_t scale)
      : grid_(grid),
        scale_(scale),
        px_m_(grid.resolution_m / scale),
        x_max_m_(grid.origin_x_m + grid.width * grid.resolution_m),
        y_max_m_(grid.origin_y_m + grid.height * grid.resolution_m) {
    image_.width = grid.height * scale;
    image_.height = grid.width * scale;
    image_.rgb.resize(static_cast<std::size_t>(image_.width) * image_.height * 3);
    for (uint32_t row = 0; row < image_.height; ++row) {
      for (uint32_t col = 0; col < image_.width; ++col) {
        const uint32_t cell_x = grid.width - 1 - row / scale, cell_y = grid.height - 1 - col / scale;
        const uint8_t g = CellToGrey(grid.at(cell_x, cell_y));
        image_.Set(col, row, g, g, g);
      }
    }
  }

  // The ego-frame point at a pixel's centre.
  Eigen::Vector2d PointOf(int col, int row) const {
    return {x_max_m_ - (row + 0.5) * px_m_, y_max_m_ - (col + 0.5) * px_m_};
  }
  std::pair<int, int> PixelOf(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((y_max_m_ - p.y()) / px_m_)),
            static_cast<int>(std::floor((x_max_m_ - p.x()) / px_m_))};
  }

  void Set(int col, int row, const Rgb& c) {
    if (col < 0 || row < 0 || col >= static_cast<int>(image_.width) || row >= static_cast<int>(image_.height)) return;
    image_.Set(static_cast<uint32_t>(col), static_cast<uint32_t>(row), c[0], c[1], c[2]);
  }

  // Every pixel whose centre is within `reach_m` of `center`: `paint(col, row, point)`.
  template <typename Paint>
  void Around(const Eigen::Vector2d& center, double reach_m, Paint paint) {
    const auto [c0, r0] = PixelOf(center + Eigen::Vector2d(reach_m, reach_m));
    const auto [c1, r1] = PixelOf(center - Eigen::Vector2d(reach_m, reach_m));
    for (int row = std::max(0, r0); row <= std::min(r1, static_cast<int>(image_.height) - 1); ++row) {
      for (int col = std::max(0, c0); col <= std::min(c1, static_cast<int>(image_.width) - 1); ++col) {
        paint(col, row, PointOf(col, row));
      }
    }
  }

  // A box at T_ego_box (length along its x), filled, with an outline `outline_px` pixels wide.
  void Box(const Rigid2d& T_ego_box, double length_m, double width_m, const Rgb& fill, const Rgb& outline,
           double outline_px) {
    const Rigid2d T_box_ego = T_ego_box.inverse();
    const double hl = 0.5 * std::max(length_m, kMinBoxM), hw = 0.5 * std::max(width_m, kMinBoxM);
    const double edge_m = outline_px * px_m_;
    Around(T_ego_box.translation(), std::hypot(hl, hw), [&](int col, int row, const Eigen::Vector2d& p) {
      const Eigen::Vector2d q = T_box_ego * p;
      if (std::abs(q.x()) > hl || std::abs(q.y()) > hw) return;
      Set(col, row, std::abs(q.x()) > hl - edge_m || std::abs(q.y()) > hw - edge_m ? outline : fill);
    });
  }

  void Ring(const Eigen::Vector2d& center, double radius_m, double thickness_px, const Rgb& c) {
    const double half_m = 0.5 * thickness_px * px_m_;
    Around(center, radius_m + half_m, [&](int col, int row, const Eigen::Vector2d& p) {
      if (std::abs((p - center).norm() - radius_m) <= half_m) Set(col, row, c);
    });
  }

  void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Rgb& c) {
    auto [x0, y0] = PixelOf(a);
    const auto [x1, y1] = PixelOf(b);
    const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1, dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    for (int err = dx + dy, guard = 0; guard < 1 << 16; ++guard) {  // Bresenham
      Set(x0, y0, c);
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x0 += sx;
      if (e2 <= dx) err += dx, y0 += sy;
    }
  }

  double pixel_m() const { return px_m_; }
  RgbImage Take() { return std::move(image_); }

 private:
  const GridRaster& grid_;
  const uint32_t scale_;
  const double px_m_;
  const double x_max_m_, y_max_m_;
  RgbImage image_;
};

}  // namespace

Rgb MergedViewColor(std::size_t k) { return kPalette[k % kPalette.size()]; }

std::string MergedViewColorName(std::size_t k) { return kPaletteNames[k % kPalette.size()]; }

RgbImage DrawMergedView(const v1::GetMergedViewResponse& view, uint32_t min_side_px) {
  GridRaster grid = FromProto(view.grid());
  if (grid.width == 0 || grid.height == 0 || grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height ||
      !(grid.resolution_m > 0.0)) {
    grid.width = grid.height = 1;  // nothing to draw on: one unknown cell around the ego
    grid.resolution_m = 2.0 * std::max(view.radius_m(), 10.0);
    grid.origin_x_m = grid.origin_y_m = -0.5 * grid.resolution_m;
    grid.cells = {kUnknownCell};
  }
  const uint32_t side = std::max(grid.width, grid.height);
  const uint32_t scale = std::max<uint32_t>(1, (min_side_px + side - 1) / side);
  Picture picture(grid, scale);
  std::map<std::string, Rgb> color;
  for (int k = 0; k < view.vehicles_size(); ++k) color[view.vehicles(k).vehicle_id()] = MergedViewColor(k);
  const auto color_of = [&](const std::string& id) {
    const auto it = color.find(id);
    return it == color.end() ? kUnknownSource : it->second;
  };
  // Tracks first, the vehicles over them.
  for (const bool vehicles : {false, true}) {
    for (const v1::MergedObject& o : view.merged_objects()) {
      if (o.is_vehicle() != vehicles) continue;
      const Rgb c = color_of(o.source_vehicle_id());
      const Rigid2d T = FromProto(o.t_ego_object());
      picture.Box(T, o.length_m(), o.width_m(), c, vehicles ? kBlack : Darker(c), vehicles ? 1.5 : 1.0);
      const Eigen::Vector2d v(o.velocity_x_mps(), o.velocity_y_mps());
      if (v.norm() > 0.5) picture.Line(T.translation(), T.translation() + v, Darker(c));  // standing: no line
    }
  }
  const Rgb ego = color_of(view.vehicles_size() > 0 ? view.vehicles(0).vehicle_id() : "");
  picture.Box(Rigid2d({kEgoCenterOffsetM, 0.0}, 0.0), kEgoLengthM, kEgoWidthM, ego, kBlack, 2.5);
  for (const v1::CollisionWarning& w : view.warnings()) {
    if (w.level() != v1::WARNING_LEVEL_WARNING && w.level() != v1::WARNING_LEVEL_CAUTION) continue;
    if (static_cast<int>(w.object_index()) >= view.merged_objects_size()) continue;
    const v1::MergedObject& o = view.merged_objects(static_cast<int>(w.object_index()));
    const double radius_m =
        0.5 * std::hypot(std::max(o.length_m(), kMinBoxM), std::max(o.width_m(), kMinBoxM)) + 6.0 * picture.pixel_m();
    picture.Ring(FromProto(o.t_ego_object()).translation(), radius_m, 3.0,
                 w.level() == v1::WARNING_LEVEL_WARNING ? kRed : kAmber);
  }
  // A 10 m scale bar in the lower left corner, left to right.
  const double x0 = grid.origin_x_m + 3.0 * picture.pixel_m() * 8,
               y0 = grid.origin_y_m + grid.height * grid.resolution_m;
  for (int k = 0; k < 3; ++k) {
    const double x = x0 + k * picture.pixel_m();
    picture.Line({x, y0 - 2.0}, {x, y0 - 12.0}, kBlack);
  }
  return picture.Take();
}

}  // namespace fleetslam
