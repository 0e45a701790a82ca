#include "core/radar/detection_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/radar/testing/simulated_radar.h"

namespace fleetslam {
namespace {

RadarDetection Det(double range_m, double azimuth_rad, std::optional<double> range_rate_mps = 0.0) {
  RadarDetection d;
  d.range_m = range_m;
  d.azimuth_rad = azimuth_rad;
  d.range_rate_mps = range_rate_mps;
  d.rcs_dbsm = 10.0;
  return d;
}

RadarDetection Ars(uint32_t ambig, uint32_t invalid, uint32_t pdh0 = 1) {
  RadarDetection d = Det(20.0, 0.0);
  d.ars408 = Ars408Cluster{};
  d.ars408->ambig_state = ambig;
  d.ars408->invalid_state = invalid;
  d.ars408->pdh0 = pdh0;
  return d;
}

TEST(DetectionFilterTest, GatesCountEveryReason) {
  const RadarMount mount = testing::MakeMount("front", 3.4, 0.0, 0.0, RadarModel::kGenericRadar);
  DetectionFilterOptions options;
  options.generic_radar_rules.min_rcs_dbsm = 0.0;
  RadarScan scan;
  scan.detections = {Det(10.0, 0.1), Det(300.0, 0.0), Det(0.1, 0.0), Det(10.0, 1.2), Det(10.0, 0.0)};
  scan.detections[4].rcs_dbsm = -3.0;
  scan.detections.push_back(Det(std::numeric_limits<double>::quiet_NaN(), 0.0));
  scan.detections.push_back(Det(10.0, 0.0, 250.0));  // faster than any ego + target speed
  const ScanFilterResult r = FilterScan(scan, mount, options);
  EXPECT_EQ(r.verdict[0], RejectReason::kKept);
  EXPECT_EQ(r.verdict[1], RejectReason::kRange);
  EXPECT_EQ(r.verdict[2], RejectReason::kRange);
  EXPECT_EQ(r.verdict[3], RejectReason::kAzimuth);
  EXPECT_EQ(r.verdict[4], RejectReason::kRcs);
  EXPECT_EQ(r.verdict[5], RejectReason::kNonFinite);
  EXPECT_EQ(r.verdict[6], RejectReason::kRangeRateBound);
  EXPECT_EQ(r.counts.input, 7);
  EXPECT_EQ(r.counts.kept(), 1);
  EXPECT_EQ(r.counts.by_reason[static_cast<int>(RejectReason::kRange)], 2);
  EXPECT_EQ(r.counts.rejected(), 6);
}

TEST(DetectionFilterTest, Ars408KeepsExactlyTheSeed000States) {
  const RadarMount mount = testing::MakeMount("front", 3.4, 0.0, 0.0);
  RadarScan scan;
  for (uint32_t ambig = 0; ambig <= 4; ++ambig) scan.detections.push_back(Ars(ambig, 0));
  for (uint32_t invalid = 0; invalid <= 0x11; ++invalid) scan.detections.push_back(Ars(3, invalid));
  for (size_t i = 0; i < scan.detections.size(); ++i) scan.detections[i].azimuth_rad = 0.05 * static_cast<double>(i) - 0.5;
  const ScanFilterResult r = FilterScan(scan, mount, DetectionFilterOptions{});
  for (uint32_t ambig = 0; ambig <= 4; ++ambig) {
    EXPECT_EQ(r.kept(ambig), ambig == 3 || ambig == 4) << ars408::ClusterAmbigStateName(ambig);
  }
  for (uint32_t invalid = 0; invalid <= 0x11; ++invalid) {
    const bool keep = invalid == 0x00 || invalid == 0x04 || invalid == 0x0B || invalid == 0x10;
    EXPECT_EQ(r.kept(5 + invalid), keep) << ars408::ClusterInvalidStateName(invalid);
  }
  EXPECT_EQ(r.counts.by_reason[static_cast<int>(RejectReason::kAmbigState)], 3);
  EXPECT_EQ(r.counts.by_reason[static_cast<int>(RejectReason::kInvalidState)], 14);
}

TEST(DetectionFilterTest, KeepSetsAndFalseAlarmAreConfigurable) {
  const RadarMount mount = testing::MakeMount("front", 3.4, 0.0, 0.0);
  DetectionFilterOptions options;
  options.ars408_keep_ambig = ars408::StateSet::Of({ars408::ClusterAmbigState::kUnambiguous});
  options.ars408_max_pdh0 = 2;
  RadarScan scan;
  scan.detections = {Ars(4, 0), Ars(3, 0, 3), Ars(3, 0, 2)};
  scan.detections[1].azimuth_rad = 0.3;
  scan.detections[2].azimuth_rad = -0.3;
  const ScanFilterResult r = FilterScan(scan, mount, options);
  EXPECT_EQ(r.verdict[0], RejectReason::kAmbigState);
  EXPECT_EQ(r.verdict[1], RejectReason::kFalseAlarm);
  EXPECT_EQ(r.verdict[2], RejectReason::kKept);
  // Other models ignore cluster states.
  const RadarMount delphi = testing::MakeMount("srr", 0.0, 1.0, kPi / 2, RadarModel::kDelphiSrr);
  EXPECT_EQ(FilterScan(scan, delphi, options).counts.kept(), 3);
}

TEST(DetectionFilterTest, DoubleBounceAtIntegerMultipleIsRejected) {
  const RadarMount mount = testing::MakeMount("front", 3.4, 0.0, 0.0, RadarModel::kDelphiSrr);
  RadarScan scan;
  scan.detections = {Det(10.0, 0.2, -2.0),     // true target
                     Det(20.1, 0.21, -4.05),   // its double bounce: 2 r, 2 r_dot
                     Det(30.2, 0.19, -5.9),    // triple bounce
                     Det(20.0, 0.2, 3.0),      // same range and bearing, inconsistent Doppler: a real target
                     Det(20.0, -0.4, -4.0)};   // other bearing
  const ScanFilterResult r = FilterScan(scan, mount, DetectionFilterOptions{});
  EXPECT_EQ(r.verdict[0], RejectReason::kKept);
  EXPECT_EQ(r.verdict[1], RejectReason::kDoubleBounce);
  EXPECT_EQ(r.verdict[2], RejectReason::kDoubleBounce);
  EXPECT_EQ(r.verdict[3], RejectReason::kKept);
  EXPECT_EQ(r.verdict[4], RejectReason::kKept);
  // A range-only sensor checks range and bearing only.
  RadarMount range_only = mount;
  range_only.model = RadarModel::kGenericRange;
  const ScanFilterResult g = FilterScan(scan, range_only, DetectionFilterOptions{});
  EXPECT_EQ(g.verdict[3], RejectReason::kDoubleBounce);
}

TEST(DetectionFilterTest, InterferenceIsInconsistentWithAnyPlausibleTarget) {
  const RadarMount mount = testing::MakeMount("front", 3.4, 0.0, 0.0, RadarModel::kGenericRadar);
  RadarScan scan;
  scan.detections = {Det(30.0, 0.0, -10.0),   // static, radar moving at 10 m/s
                     Det(40.0, 0.3, -40.0),   // oncoming car at ~30 m/s: plausible
                     Det(50.0, -0.3, 55.0)};  // would need a target receding at 65 m/s
  ScanFilterResult r = FilterScan(scan, mount, DetectionFilterOptions{});
  ASSERT_EQ(r.counts.kept(), 3);
  RejectInterference(scan, mount, Eigen::Vector2d(10.0, 0.0), DetectionFilterOptions{}, &r);
  EXPECT_EQ(r.verdict[0], RejectReason::kKept);
  EXPECT_EQ(r.verdict[1], RejectReason::kKept);
  EXPECT_EQ(r.verdict[2], RejectReason::kInterference);
  EXPECT_EQ(r.counts.by_reason[static_cast<int>(RejectReason::kInterference)], 1);
  EXPECT_EQ(r.counts.kept(), 2);
}

TEST(DetectionFilterTest, OptionsValidation) {
  DetectionFilterOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.double_bounce_max_multiple = 1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("double_bounce_max_multiple"), std::string::npos);
  EXPECT_STREQ(RejectReasonName(RejectReason::kDoubleBounce), "double_bounce");
}

}  // namespace
}  // namespace fleetslam
