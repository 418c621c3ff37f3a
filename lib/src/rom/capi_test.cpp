// C API (aerorom.h): status codes, thread-local messages, and the same loads as SectionRom.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <thread>

#include "aerorom/aerorom.h"
#include "aerorom/rom.hpp"
#include "rom/rom_test_models.hpp"

namespace aerorom {
namespace {

class RomCApi : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("aerorom_capi_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".h5"))
                .string();
    write_model(path_, romtest::synthetic_model());
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_;
};

TEST_F(RomCApi, StepsLikeSectionRom) {
  aerorom_model* m = nullptr;
  ASSERT_EQ(aerorom_model_open(path_.c_str(), &m), AEROROM_OK) << aerorom_last_error();
  int np = 0, nl = 0, nm = 0;
  double chord = 0, a = 0;
  ASSERT_EQ(aerorom_model_info(m, &np, &nl, &nm, &chord, &a), AEROROM_OK);
  EXPECT_EQ(np, 3);
  EXPECT_EQ(nl, 3);
  EXPECT_EQ(nm, 3);
  EXPECT_EQ(chord, 0.5);
  aerorom_section* s = nullptr;
  ASSERT_EQ(aerorom_section_create(m, nullptr, &s), AEROROM_OK) << aerorom_last_error();
  aerorom_model_close(m);  // the section keeps the table

  SectionRom ref(std::make_shared<const ModelTable>(read_model(path_)));
  aerorom_inputs in{130, 0.02, 0.5, 0.3, 0.005, 0.1};
  SectionInputs rin{130, 0.02, 0.5, 0.3, 0.005, 0.1};
  ASSERT_EQ(aerorom_section_reset(s, &in), AEROROM_OK);
  ref.reset(rin);
  for (int j = 1; j <= 200; ++j) {
    in.alpha = rin.alpha = 0.02 + 0.03 * std::sin(0.05 * j);
    in.alphadot = rin.alphadot = 0.03 * 0.05 / 1e-3 * std::cos(0.05 * j);
    aerorom_loads L;
    SectionLoads R;
    ASSERT_EQ(aerorom_section_step(s, 1e-3, &in, &L), AEROROM_OK);
    ref.step(1e-3, rin, R);
    EXPECT_EQ(L.cl, R[Load::cl]);
    EXPECT_EQ(L.cm, R[Load::cm]);
    EXPECT_EQ(L.cd, R[Load::cd]);
    EXPECT_EQ(L.chm, 0.0);
    EXPECT_EQ(L.out_of_grid, 0);
  }
  aerorom_loads last;
  ASSERT_EQ(aerorom_section_loads(s, &last), AEROROM_OK);
  EXPECT_TRUE(std::isfinite(last.cl));
  aerorom_section_destroy(s);
}

TEST_F(RomCApi, StatusCodesAndThreadLocalMessages) {
  aerorom_model* m = nullptr;
  EXPECT_EQ(aerorom_model_open("/nonexistent/model.h5", &m), AEROROM_E_IO);
  EXPECT_EQ(m, nullptr);
  EXPECT_NE(std::string(aerorom_last_error()).find("/nonexistent/model.h5"), std::string::npos);
  EXPECT_EQ(aerorom_model_open(nullptr, &m), AEROROM_E_INPUT);

  ASSERT_EQ(aerorom_model_open(path_.c_str(), &m), AEROROM_OK);
  aerorom_section_options o{0, 1, 0, 0};  // out-of-grid: error
  aerorom_section* s = nullptr;
  ASSERT_EQ(aerorom_section_create(m, &o, &s), AEROROM_OK);
  aerorom_inputs in{0.9 * 340, 0, 0, 0, 0.005, 0};  // Mach 0.9: outside 0.3..0.5
  EXPECT_EQ(aerorom_section_reset(s, &in), AEROROM_E_RANGE);
  EXPECT_NE(std::string(aerorom_last_error()).find("outside the model grid"), std::string::npos);
  in.U = 0.4 * 340;
  ASSERT_EQ(aerorom_section_reset(s, &in), AEROROM_OK);
  aerorom_loads L;
  EXPECT_EQ(aerorom_section_step(s, -1.0, &in, &L), AEROROM_E_INPUT);
  const std::string main_msg = aerorom_last_error();
  EXPECT_NE(main_msg.find("dt"), std::string::npos);
  // another thread has its own message
  std::string other;
  std::thread([&] { other = aerorom_last_error(); }).join();
  EXPECT_EQ(other, "");
  EXPECT_EQ(std::string(aerorom_last_error()), main_msg);
  in.alpha = std::nan("");
  EXPECT_EQ(aerorom_section_step(s, 1e-3, &in, &L), AEROROM_E_INPUT);
  EXPECT_EQ(aerorom_section_step(nullptr, 1e-3, &in, &L), AEROROM_E_INPUT);

  // clamp policy: flagged, finite
  aerorom_section* c = nullptr;
  ASSERT_EQ(aerorom_section_create(m, nullptr, &c), AEROROM_OK);
  in = {0.9 * 340, 0, 0, 0, 0.005, 0};
  ASSERT_EQ(aerorom_section_step(c, 1e-3, &in, &L), AEROROM_OK);
  EXPECT_TRUE(L.out_of_grid & AEROROM_OOG_MACH);
  EXPECT_TRUE(L.out_of_grid & AEROROM_OOG_POLAR_MACH);
  EXPECT_TRUE(std::isfinite(L.cl));
  aerorom_section_destroy(c);
  aerorom_section_destroy(s);
  aerorom_model_close(m);
}

}  // namespace
}  // namespace aerorom
