// VehicleTrajectory: a 2-D city loop (rounded rectangle) with a smooth,
// acceleration-limited speed profile, stops at intersections, heading along
// the path tangent and pitch from an optional road grade (io::ScenarioVehicle
// describes it; the defaults are the paper's 1600 m / 275 s / 505 m loop).
// Plus the vehicle sensors derived from it: a 200 Hz IMU (gyro angle random
// walk and Gauss-Markov bias, accelerometer with gravity) and 50 Hz rear-wheel
// ticks, both as the io CSV sample types.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "dualheading/io/scenario.h"
#include "dualheading/solver/sim/scenario.h"

namespace dualheading::solver {

// The vehicle reference point (middle of the rear axle) at one instant.
struct VehicleState {
  double t_s = 0.0;                                     // seconds after the scenario start
  Eigen::Vector3d pos_enu_m = Eigen::Vector3d::Zero();  // from the start point
  double heading_deg = 0.0;  // path tangent, clockwise from north, [0, 360)
  // Heading change since the start, unwrapped [rad] (clockwise positive).
  double heading_change_rad = 0.0;
  double pitch_deg = 0.0;
  double distance_m = 0.0;     // horizontal distance along the path
  double speed_mps = 0.0;      // horizontal speed
  double accel_mps2 = 0.0;     // horizontal along-track acceleration
  double curvature_1pm = 0.0;  // d heading / ds, clockwise positive
  double pitch_rate_radps = 0.0;
  bool moving = false;
};

class VehicleTrajectory {
 public:
  using Options = io::ScenarioVehicle;

  // Builds the loop; check ok() (the loop length, farthest distance, corner
  // radius, stops and drive time must be compatible).
  VehicleTrajectory(const Options& options, double initial_heading_deg);

  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }

  // State at `t_s` seconds after the start; standing at the start before
  // start_wait_s and at the end after duration_s().
  VehicleState StateAt(double t_s) const;

  // start_wait_s + drive time: the instant the vehicle is back.
  double duration_s() const { return duration_s_; }
  double path_length_m() const { return length_m_; }
  // Three-dimensional distance travelled at horizontal distance `s_m` (grade).
  double TravelledDistance_m(double s_m) const;
  // The rectangle's side lengths (the start is in the middle of side_a).
  double side_a_m() const { return side_a_m_; }
  double side_b_m() const { return side_b_m_; }
  double cruise_speed_mps() const { return cruise_mps_; }

 private:
  struct Segment {
    double s0_m = 0.0, length_m = 0.0, curvature_1pm = 0.0;
    double heading0_rad = 0.0;  // unwrapped change at s0
    Eigen::Vector2d p0_en_m = Eigen::Vector2d::Zero();
  };
  void BuildPath(double side_a_m, double side_b_m);
  double MaxDistance_m() const;
  void PathAt(double s_m, Eigen::Vector2d* p_en_m, double* dpsi_rad, double* kappa) const;
  // Moving time for a cruise speed; fills the node speeds.
  double ProfileTime_s(double cruise_mps, std::vector<double>* v) const;

  Options options_;
  bool ok_ = false;
  std::string message_;
  double heading0_rad_ = 0.0, turn_ = 1.0;
  double length_m_ = 0.0, side_a_m_ = 0.0, side_b_m_ = 0.0, cruise_mps_ = 0.0;
  double duration_s_ = 0.0;
  std::vector<Segment> segments_;
  // Speed profile on nodes s_i = i ds: speed, arrival and departure time
  // (departure = arrival + dwell at a stop), 3-D distance travelled.
  double ds_m_ = 0.25;
  std::vector<double> node_v_, node_arrive_s_, node_depart_s_, node_dist3_m_;
  std::vector<bool> stop_nodes_;
};

// Antenna-axis pose of a scenario at a vehicle state: path heading +
// mounting yaw, grade pitch + motion.pitch_deg + mounting pitch.
ScenarioPose VehiclePose(const io::Scenario& scenario, const VehicleState& state);

// IMU samples from start to start + duration_s at imu.rate_hz; time_s is the
// GPS seconds of week of the start `start_tow_s` plus the offset. lat_deg is
// used for the Earth rate (when imu.earth_rate).
std::vector<io::ImuSample> SimulateImu(const VehicleTrajectory& trajectory,
                                       const io::ScenarioImu& imu, double start_tow_s,
                                       double duration_s, double lat_deg, std::uint64_t seed);

// Cumulative rear-wheel ticks (left, right) at wheels.rate_hz.
std::vector<io::WheelSample> SimulateWheels(const VehicleTrajectory& trajectory,
                                            const io::ScenarioWheels& wheels, double start_tow_s,
                                            double duration_s);

}  // namespace dualheading::solver
