// The control loop's options: every user value range-checked with its field named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "aerorom/error.hpp"
#include "aerorom/hhc.hpp"

namespace aerorom {
namespace {

template <class F>
std::string message_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ControlOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(PhaseSweepOptions{}.validate());
  EXPECT_NO_THROW(RotorHhcOptions{}.validate());
  EXPECT_NO_THROW(ControlLimits{}.validate());
}

TEST(ControlOptions, SweepFieldsNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto sweep = [](auto edit) {
    PhaseSweepOptions o;
    edit(o);
    return message_of([&] { o.validate(); });
  };
  EXPECT_NE(sweep([](auto& o) { o.phase_step_deg = 0.5; }).find("phase_step_deg"), std::string::npos);
  EXPECT_NE(sweep([](auto& o) { o.phase_step_deg = 200; }).find("phase_step_deg"), std::string::npos);
  EXPECT_NE(sweep([&](auto& o) { o.amplitude = nan; }).find("amplitude"), std::string::npos);
  EXPECT_NE(sweep([](auto& o) { o.amplitude = 0; }).find("amplitude"), std::string::npos);
  EXPECT_NE(sweep([](auto& o) { o.harmonics = {1}; }).find("harmonics"), std::string::npos);
  EXPECT_NE(sweep([](auto& o) { o.harmonics = {3, 3}; }).find("twice"), std::string::npos);
  EXPECT_NE(sweep([](auto& o) { o.harmonics.clear(); }).find("harmonics"), std::string::npos);
  EXPECT_NE(sweep([](auto& o) { o.limits.microflap_height = -1; }).find("microflap_height"), std::string::npos);
}

TEST(ControlOptions, HhcFieldsNamed) {
  auto hhc = [](auto edit) {
    RotorHhcOptions o;
    edit(o);
    return message_of([&] { o.validate(); });
  };
  EXPECT_NE(hhc([](auto& o) { o.relaxation = 1.5; }).find("relaxation"), std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.relaxation = 0; }).find("relaxation"), std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.max_updates = 0; }).find("max_updates"), std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.j_tolerance = 1; }).find("j_tolerance"), std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.perturbation = 0; }).find("perturbation"), std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.reidentify_every = -1; }).find("reidentify_every"), std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.input_weight = 2e6; }).find("input_weight"), std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.input_weight = std::numeric_limits<double>::infinity(); }).find("input_weight"),
            std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.harmonics = {6}; }).find("harmonics"), std::string::npos);
  EXPECT_NE(hhc([](auto& o) { o.limits.plain_flap_limit_deg = 30; }).find("plain_flap_limit_deg"), std::string::npos);
}

}  // namespace
}  // namespace aerorom
