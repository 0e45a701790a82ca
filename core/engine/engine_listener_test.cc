#include "core/engine/engine_listener.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

namespace fleetslam {
namespace {

using namespace std::chrono_literals;

class Recorder : public EngineListener {
 public:
  void OnPose(const PoseEvent& e) override { log += "pose:" + e.vehicle_id + " "; }
  void OnMap(const MapEvent& e) override { log += "map:" + std::to_string(e.map_version) + " "; }
  void OnBoundaries(const BoundaryEvent& e) override { log += "boundaries:" + e.vehicle_id + " "; }
  std::string log;
};

EngineEvents Step() {
  EngineEvents events;
  events.pose = PoseEvent{"car-1", {}, 1};
  events.maps = {MapEvent{"default", {}, 4}, MapEvent{"default", {}, 5}};
  events.boundaries = BoundaryEvent{"car-1", {}};
  return events;
}

TEST(ListenerSetTest, EachListenerGetsAStepsEventsInOrder) {
  ListenerSet set;
  Recorder a, b;
  set.Add(&a);
  set.Add(&b);
  set.Dispatch(Step());
  EXPECT_EQ(a.log, "pose:car-1 map:4 map:5 boundaries:car-1 ");
  EXPECT_EQ(b.log, a.log);
  set.Remove(&a);
  set.Dispatch(Step());
  EXPECT_EQ(a.log, "pose:car-1 map:4 map:5 boundaries:car-1 ") << "removed: no more events";
  EXPECT_EQ(b.log.size(), 2 * a.log.size());
}

// A listener is called without the set's lock: it may add and remove listeners itself.
class Reentrant : public EngineListener {
 public:
  explicit Reentrant(ListenerSet* set) : set_(set) {}
  void OnPose(const PoseEvent&) override {
    set_->Add(&other);
    set_->Remove(&other);
    ++calls;
  }
  void OnMap(const MapEvent&) override {}
  Recorder other;
  int calls = 0;

 private:
  ListenerSet* set_;
};

TEST(ListenerSetTest, AListenerMayCallBackIntoTheSet) {
  ListenerSet set;
  Reentrant r(&set);
  set.Add(&r);
  set.Dispatch(Step());
  EXPECT_EQ(r.calls, 1);
}

// Blocks in OnPose until released: a dispatch in flight.
class Blocking : public EngineListener {
 public:
  void OnPose(const PoseEvent&) override {
    entered.set_value();
    release.get_future().wait();
  }
  void OnMap(const MapEvent&) override {}
  std::promise<void> entered, release;
};

TEST(ListenerSetTest, RemoveWaitsForADispatchThatCanStillReachTheListener) {
  ListenerSet set;
  Blocking blocking;
  set.Add(&blocking);
  std::thread worker([&] { set.Dispatch(Step()); });
  blocking.entered.get_future().wait();
  std::atomic<bool> removed{false};
  std::thread remover([&] {
    set.Remove(&blocking);
    removed = true;
  });
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(removed) << "Remove returned while the listener was still being called";
  blocking.release.set_value();
  worker.join();
  remover.join();
  EXPECT_TRUE(removed);
}

// Blocks in OnPose for car-1's events only; counts the others.
class BlockingForCar1 : public EngineListener {
 public:
  void OnPose(const PoseEvent& e) override {
    if (e.vehicle_id != "car-1") {
      ++others;
      return;
    }
    entered.set_value();
    release.get_future().wait();
  }
  void OnMap(const MapEvent&) override {}
  std::promise<void> entered, release;
  std::atomic<int> others{0};
};

TEST(ListenerSetTest, OneVehiclesSlowDeliveryDoesNotHoldUpAnothers) {
  ListenerSet set;
  BlockingForCar1 listener;
  set.Add(&listener);
  std::thread car1([&] { set.Dispatch(Step()); });
  listener.entered.get_future().wait();
  EngineEvents car2;
  car2.pose = PoseEvent{"car-2", {}, 1};
  set.Dispatch(car2);  // returns while car-1's delivery is still in OnPose
  EXPECT_EQ(listener.others, 1);
  listener.release.set_value();
  car1.join();
}

}  // namespace
}  // namespace fleetslam
