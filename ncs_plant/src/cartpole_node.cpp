// cartpole_node: the example lab plant (docs/lab.md "Your own plant"). A plain ROS node that knows
// nothing of ncs: it integrates the nonlinear cart-pole (cartpole.h) with RK4 at ~step_hz against
// the ROS clock (sim time works), publishes sensor_msgs/JointState on `joint_states` at
// ~publish_hz (joints `slider`: cart, `hinge`: pole angle from upright) and takes the cart force
// as std_msgs/Float64MultiArray on `command` (the ros_control JointGroupEffortController
// convention: data[0] = force, N), held until the next command.
//
// Private parameters (defaults): cart_mass_kg (1.0), pole_mass_kg (0.1), half_length_m (0.5),
// gravity_m_s2 (9.81), step_hz (1000), publish_hz (500), initial_angle_rad (0.0), and a
// disturbance force pulse disturbance_force_n (0: none) for disturbance_duration_s (0.1) starting
// disturbance_after_s (2.0) after the first command, publish_velocities (true; false: the
// JointState's velocity array is empty, a plant that measures positions only, for the scenario's
// estimator block, docs/lab.md "Only positions measured"), noise_std ([]: none; else one
// standard deviation per published position, m and rad, each finite and >= 0: Gaussian noise on
// the published positions only, drawn from (noise_seed (1), publish index) so a run is
// repeatable; the physics stays noise-free). A command that is not one finite value
// is refused, logged (throttled) and counted; the counts are logged at shutdown.
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include <cmath>
#include <mutex>
#include <vector>

#include "ncs_compensation/model/process_noise.h"
#include "ncs_plant/cartpole.h"

namespace {

double positiveParam(ros::NodeHandle& pnh, const std::string& name, double fallback) {
  double v = fallback;
  pnh.param(name, v, fallback);
  if (!(v > 0.0) || !std::isfinite(v)) {
    ROS_FATAL("param %s: value %g is invalid: must be a finite number > 0",
              pnh.resolveName(name).c_str(), v);
    std::exit(3);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "cartpole");
  ros::NodeHandle nh, pnh("~");
  ncs::CartPoleParams p;
  p.cart_mass_kg = positiveParam(pnh, "cart_mass_kg", p.cart_mass_kg);
  p.pole_mass_kg = positiveParam(pnh, "pole_mass_kg", p.pole_mass_kg);
  p.half_length_m = positiveParam(pnh, "half_length_m", p.half_length_m);
  p.gravity_m_s2 = positiveParam(pnh, "gravity_m_s2", p.gravity_m_s2);
  const double step_hz = positiveParam(pnh, "step_hz", 1000.0);
  const double publish_hz = positiveParam(pnh, "publish_hz", 500.0);
  const double disturbance_after_s = positiveParam(pnh, "disturbance_after_s", 2.0);
  const double disturbance_duration_s = positiveParam(pnh, "disturbance_duration_s", 0.1);
  double disturbance_force_n = 0.0, initial_angle_rad = 0.0;
  pnh.param("disturbance_force_n", disturbance_force_n, 0.0);
  pnh.param("initial_angle_rad", initial_angle_rad, 0.0);
  bool publish_velocities = true;
  pnh.param("publish_velocities", publish_velocities, true);
  std::vector<double> noise_std;
  pnh.param("noise_std", noise_std, std::vector<double>{});
  int noise_seed = 1;
  pnh.param("noise_seed", noise_seed, 1);
  bool noise_ok = noise_std.empty() || noise_std.size() == 2;
  for (double s : noise_std) noise_ok = noise_ok && std::isfinite(s) && s >= 0.0;
  if (!noise_ok || noise_seed < 0) {
    ROS_FATAL(
        "param %s: value of %zu entries (seed %d) is invalid: one finite std >= 0 per "
        "published position (slider, hinge), and noise_seed >= 0",
        pnh.resolveName("noise_std").c_str(), noise_std.size(), noise_seed);
    return 3;
  }
  if (!std::isfinite(disturbance_force_n) || !(std::abs(initial_angle_rad) < M_PI)) {
    ROS_FATAL("params disturbance_force_n %g / initial_angle_rad %g: must be finite, |angle| < pi",
              disturbance_force_n, initial_angle_rad);
    return 3;
  }

  std::mutex mutex;
  double force_n = 0.0;
  ros::Time first_command;
  uint64_t commands = 0, refused = 0;
  ros::Subscriber sub = nh.subscribe<std_msgs::Float64MultiArray>(
      "command", 10,
      [&](const std_msgs::Float64MultiArray::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        if (msg->data.size() != 1 || !std::isfinite(msg->data[0])) {
          ++refused;
          ROS_WARN_THROTTLE(1.0,
                            "cartpole: refused a command with %zu entries (needs one finite force)",
                            msg->data.size());
          return;
        }
        ++commands;
        force_n = msg->data[0];
        if (first_command.isZero()) first_command = ros::Time::now();
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Publisher pub = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  ros::AsyncSpinner spinner(1);
  spinner.start();

  while (ros::ok() && ros::Time::now().isZero())
    ros::WallDuration(0.001).sleep();  // sim time: wait for /clock
  const double dt = 1.0 / step_hz;
  const int publish_every = std::max(1, static_cast<int>(std::lround(step_hz / publish_hz)));
  Eigen::Vector4d x(0.0, initial_angle_rad, 0.0, 0.0);
  const ros::Time start = ros::Time::now();
  int64_t step = 0;
  bool fallen = false;
  while (ros::ok()) {
    const ros::Time target = start + ros::Duration(static_cast<double>(step + 1) * dt);
    while (ros::ok() && ros::Time::now() < target) ros::WallDuration(0.0002).sleep();
    double u;
    {
      std::lock_guard<std::mutex> lock(mutex);
      u = force_n;
      const double since = first_command.isZero() ? -1.0 : (target - first_command).toSec();
      if (since >= disturbance_after_s && since < disturbance_after_s + disturbance_duration_s) {
        u += disturbance_force_n;
      }
    }
    // Late wake-ups (a loaded machine) are caught up step by step: the physics stays on ROS time.
    x = ncs::cartPoleRk4(p, x, u, dt);
    ++step;
    if (!fallen && std::abs(x(1)) > M_PI / 2) {
      fallen = true;
      ROS_WARN("cartpole: the pole fell (angle %.2f rad at t = %.3f s)", x(1),
               (target - start).toSec());
    }
    if (step % publish_every == 0) {
      sensor_msgs::JointState js;
      js.header.stamp = target;
      js.name = {"slider", "hinge"};
      js.position = {x(0), x(1)};
      if (!noise_std.empty()) {
        const Eigen::VectorXd z = ncs::standardNormal(
            static_cast<uint64_t>(noise_seed), static_cast<uint64_t>(step / publish_every), 2);
        for (int i = 0; i < 2; ++i) js.position[i] += noise_std[i] * z(i);
      }
      if (publish_velocities) js.velocity = {x(2), x(3)};
      js.effort = {u, 0.0};
      pub.publish(js);
    }
  }
  ROS_INFO("cartpole: %lu commands, %lu refused", static_cast<unsigned long>(commands),
           static_cast<unsigned long>(refused));
  return 0;
}
