// Evaluates both generated controllers once and prints a line the test compares across builds.
#include <cstdio>

#include "plant_controller.hpp"  // namespace consumer::plant, float
#include "plant_planner.hpp"     // namespace plant_planner (the target's name), double

int main() {
  const float x_o[consumer::plant::kStates] = {1.0f, -0.5f};
  const float x_r[consumer::plant::kReferenced] = {0.25f};
  consumer::plant::Output a;
  consumer::plant::Evaluate(0.0f, x_o, x_r, &a);
  if (a.state[0] != x_o[0] || a.state[1] != x_o[1]) return 1;  // x_h(0) = x_o exactly
  consumer::plant::Evaluate(0.5f, x_o, x_r, &a);

  const double xd[plant_planner::kStates] = {1.0, -0.5};
  const double rd[plant_planner::kReferenced] = {0.25};
  plant_planner::Output b;
  plant_planner::Evaluate(0.5, xd, rd, &b);
  const double difference = static_cast<double>(a.control[0][0]) - b.control[0][0];
  if (!(difference < 1e-3 && difference > -1e-3)) return 2;  // float and double agree
  std::printf("%s u=%.9g jerk=%.9g lambda=%.9g\n", plant_planner::kSystemName, b.control[0][0],
              b.state_derivative[3][0], b.costate[0][0]);
  return 0;
}
