#include "client/merged_view_image.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

// A 40 m x 40 m view (radius 20 m) at 0.2 m: 200 x 200 cells, free but for a wall 10 m ahead (x 10.0-10.2).
v1::GetMergedViewResponse View() {
  v1::GetMergedViewResponse v;
  v1::OccupancyGrid* g = v.mutable_grid();
  g->set_resolution_m(0.2);
  g->set_origin_x_m(-20.0);
  g->set_origin_y_m(-20.0);
  g->set_width(200);
  g->set_height(200);
  std::string cells(200 * 200, '\0');
  for (int row = 0; row < 200; ++row) cells[static_cast<std::size_t>(row * 200 + 150)] = 100;  // cell x 150
  g->set_cells(cells);
  v.set_radius_m(20.0);
  v.add_vehicles()->set_vehicle_id("ego");
  v.add_vehicles()->set_vehicle_id("b");
  v1::MergedObject* b = v.add_merged_objects();  // vehicle b, 8 m ahead, 3 m to the left
  b->set_source_vehicle_id("b");
  b->set_is_vehicle(true);
  b->mutable_t_ego_object()->set_x_m(8.0);
  b->mutable_t_ego_object()->set_y_m(3.0);
  b->set_length_m(4.6);
  b->set_width_m(1.8);
  v1::MergedObject* hidden = v.add_merged_objects();  // what b sees, 15 m ahead, 5 m to the right
  hidden->set_source_vehicle_id("b");
  hidden->set_object_id(4);
  hidden->mutable_t_ego_object()->set_x_m(15.0);
  hidden->mutable_t_ego_object()->set_y_m(-5.0);
  hidden->set_length_m(4.0);
  hidden->set_width_m(2.0);
  v1::CollisionWarning* w = v.add_warnings();
  w->set_object_index(1);
  w->set_level(v1::WARNING_LEVEL_WARNING);
  return v;
}

Rgb PixelAt(const RgbImage& image, uint32_t col, uint32_t row) {
  const std::size_t k = (static_cast<std::size_t>(row) * image.width + col) * 3;
  return {image.rgb[k], image.rgb[k + 1], image.rgb[k + 2]};
}

// Heading up at scale 3 (600 px for 200 cells): ego-frame (x, y) is at column (20 - y) * 15, row (20 - x) * 15.
Rgb At(const RgbImage& image, double x_m, double y_m) {
  return PixelAt(image, static_cast<uint32_t>((20.0 - y_m) * 15.0), static_cast<uint32_t>((20.0 - x_m) * 15.0));
}

TEST(MergedViewImageTest, HeadingUpWithTheGridVehiclesObjectsAndTheWarning) {
  const RgbImage image = DrawMergedView(View(), 600);
  ASSERT_EQ(image.width, 600u);
  ASSERT_EQ(image.height, 600u);
  EXPECT_EQ(At(image, 10.1, -12.0), (Rgb{0, 0, 0}));        // the wall 10 m ahead: occupied, black
  EXPECT_EQ(At(image, -10.0, 12.0), (Rgb{255, 255, 255}));  // free
  EXPECT_EQ(At(image, 1.4, 0.0), MergedViewColor(0));       // the ego's box around its centre
  EXPECT_EQ(At(image, 8.0, 3.0), MergedViewColor(1));       // b, to the upper left
  EXPECT_EQ(At(image, 15.0, -5.0), MergedViewColor(1));     // what b sees, in b's colour
  EXPECT_EQ(At(image, 8.0, -3.0), (Rgb{255, 255, 255}));    // nothing on the right of b's mirror image
  // The warned object has a red ring round it: on the line from its centre to the right, a red pixel.
  bool ring = false;
  for (double y = -5.0; y > -9.0; y -= 0.02) ring = ring || At(image, 15.0, y) == (Rgb{214, 39, 40});
  EXPECT_TRUE(ring);
  EXPECT_NE(MergedViewColorName(0), MergedViewColorName(1));
}

TEST(MergedViewImageTest, AnEmptyResponseStillGivesAPicture) {
  const RgbImage image = DrawMergedView(v1::GetMergedViewResponse(), 100);
  EXPECT_GE(image.width, 100u);
  EXPECT_EQ(image.rgb.size(), static_cast<std::size_t>(image.width) * image.height * 3);
}

}  // namespace
}  // namespace fleetslam
