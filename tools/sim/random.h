// The simulator's random numbers: one engine per simulated vehicle, seeded from the run's seed.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace fleetslam::sim {

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  double Normal(double sigma) { return std::normal_distribution<double>(0.0, sigma)(engine_); }
  double Uniform() { return std::uniform_real_distribution<double>(0.0, 1.0)(engine_); }
  int Poisson(double mean) { return mean > 0.0 ? std::poisson_distribution<int>(mean)(engine_) : 0; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace fleetslam::sim
