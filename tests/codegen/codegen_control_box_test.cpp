// A bounded problem's generated header carries the control bounds of its weights file
// (kControlMin, kControlMax, Model::ControlMin/ControlMax), hion::RecedingController takes them
// as its default actuator limits (Options::control_limits_from_planner), and a header of an
// unbounded problem has none. Oracle: the weights file as the model reads it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "cg_di_box_f.hpp"
#include "cg_di_k2.hpp"
#include "hion/model/formats.h"
#include "hion/receding_controller.h"

namespace {

TEST(CodegenControlBox, TheHeaderCarriesTheWeightsBounds) {
  hion::model::WeightsFile weights;
  std::string error;
  ASSERT_TRUE(hion::model::LoadWeightsFile(HION_DI_BOX_WEIGHTS, &weights, &error)) << error;
  ASSERT_TRUE(weights.problem.HasControlBounds());
  EXPECT_EQ(cg_di_box_f::kControlMin[0], static_cast<float>(weights.problem.control_min[0]));
  EXPECT_EQ(cg_di_box_f::kControlMax[0], static_cast<float>(weights.problem.control_max[0]));
  static_assert(hion::HasControlBox<cg_di_box_f::Model>::value, "bounded header");
  static_assert(!hion::HasControlBox<cg_di_k2::Model>::value, "unbounded header: no bounds");
}

TEST(CodegenControlBox, TheControllerLimitsTheCommandToThemByDefault) {
  using Controller = hion::RecedingController<cg_di_box_f::Model>;
  const Controller controller(cg_di_box_f::Model{}, Controller::Options(1e-3f));
  ASSERT_TRUE(controller.valid());
  EXPECT_EQ(controller.options().u_min[0], cg_di_box_f::kControlMin[0]);
  EXPECT_EQ(controller.options().u_max[0], cg_di_box_f::kControlMax[0]);

  // Limits given in the options win over the header's; and the header's can be declined.
  Controller::Options tighter(1e-3f);
  tighter.u_max = {1.0f};
  EXPECT_EQ(Controller(cg_di_box_f::Model{}, tighter).options().u_max[0], 1.0f);
  EXPECT_EQ(Controller(cg_di_box_f::Model{}, tighter).options().u_min[0], cg_di_box_f::kControlMin[0]);
  Controller::Options declined(1e-3f);
  declined.control_limits_from_planner = false;
  EXPECT_EQ(Controller(cg_di_box_f::Model{}, declined).options().u_max[0],
            std::numeric_limits<float>::infinity());

  // The same loop with and without the header's limits: without, the random-weights plan asks
  // for more than the bounds (or the case shows nothing); with, every command is within them.
  auto run = [](const Controller::Options& options, float* lowest, float* highest) {
    Controller loop(cg_di_box_f::Model{}, options);
    loop.SetReference({4.0f}, 0.0f);
    *lowest = std::numeric_limits<float>::infinity();
    *highest = -*lowest;
    bool saturated = false;
    for (int k = 0; k < 2000; ++k) {
      const float t = 1e-3f * static_cast<float>(k);
      if (k % 100 == 0) loop.Observe({-4.0f + 0.004f * static_cast<float>(k), 0.5f}, t);
      std::array<float, 1> u;
      const std::uint32_t status = loop.Command(t, &u);
      EXPECT_TRUE(std::isfinite(u[0]));
      *lowest = std::fmin(*lowest, u[0]);
      *highest = std::fmax(*highest, u[0]);
      saturated = saturated || (status & hion::kStatusSaturated);
    }
    return saturated;
  };
  float lowest = 0, highest = 0;
  EXPECT_FALSE(run(declined, &lowest, &highest));
  EXPECT_TRUE(lowest < cg_di_box_f::kControlMin[0] || highest > cg_di_box_f::kControlMax[0])
      << "the plan stays within [" << lowest << ", " << highest << "]: choose other bounds";
  EXPECT_TRUE(run(Controller::Options(1e-3f), &lowest, &highest));
  EXPECT_GE(lowest, cg_di_box_f::kControlMin[0]);
  EXPECT_LE(highest, cg_di_box_f::kControlMax[0]);
}

TEST(CodegenControlBox, AnUnboundedHeadersControllerHasNoLimits) {
  using Controller = hion::RecedingController<cg_di_k2::Model>;
  const Controller controller(cg_di_k2::Model{}, Controller::Options(1e-3));
  EXPECT_EQ(controller.options().u_max[0], std::numeric_limits<double>::infinity());
  EXPECT_EQ(controller.options().u_min[0], -std::numeric_limits<double>::infinity());
}

}  // namespace
