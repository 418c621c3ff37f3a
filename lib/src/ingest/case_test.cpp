#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "aerorom/case.hpp"
#include "aerorom/error.hpp"

using namespace aerorom;
namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(AEROROM_SOURCE_DIR) + "/tests/data";

// A scratch directory holding a manifest and an (empty-content) run file it can point at.
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() /
          ("aerorom_case_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "a.csv") << "time_s,alpha_deg,plunge_c,cl,cm,cd\n";
    std::ofstream(dir / "b.dat") << "# x\n";
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string manifest() const { return (dir / "case.json").string(); }
};

std::string with_runs(const std::string& runs, const std::string& extra = "") {
  return R"({"format": "aerorom-case/1", "name": "t", "chord_m": 0.5, "speed_of_sound_mps": 340,)" + extra +
         R"( "runs": [)" + runs + "]}";
}

// Parses `text` and returns the InputError (fails the test when none is thrown).
InputError error_of(const std::string& text, const Scratch& s) {
  try {
    parse_case(text, s.manifest());
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for: " << text;
  return InputError("", "", "");
}

const char* kPitch = R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "pitch"})";

}  // namespace

TEST(IngestCase, Sha256KnownVectors) {
  // FIPS 180-2 examples.
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");  // 56 bytes: two-block pad
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(IngestCase, LoadsRepoManifest) {
  Case c = load_case(kData + "/case_foreign.json");
  EXPECT_EQ(c.name, "io-test-foreign");
  EXPECT_EQ(c.chord_m, 0.5);
  EXPECT_EQ(c.control_surface, ControlSurfaceType::none);
  EXPECT_EQ(c.loads, (std::vector<Load>{Load::cl, Load::cm, Load::cd}));  // default
  ASSERT_EQ(c.runs.size(), 4u);
  EXPECT_EQ(c.runs[0].format, RunFormat::openfoam);
  EXPECT_EQ(c.runs[1].format, RunFormat::openfoam_foundation);
  EXPECT_EQ(c.runs[1].motion, MotionKind::plunge);
  EXPECT_EQ(*c.runs[1].amplitude_c, 0.01);
  EXPECT_EQ(*c.runs[1].phase_deg, 90);
  EXPECT_TRUE(c.runs[2].moment_ref_c_given);
  EXPECT_FALSE(c.runs[0].moment_ref_c_given);
  EXPECT_EQ(c.runs[3].format, RunFormat::polar);
  EXPECT_EQ(c.runs[2].index, 2u);
  EXPECT_TRUE(fs::exists(c.runs[0].path));
  EXPECT_EQ(c.manifest_sha256.size(), 64u);
  Case m = load_case(kData + "/case_microflap.json");
  EXPECT_EQ(m.control_surface, ControlSurfaceType::microflap);
  EXPECT_EQ(m.control_x_c, 0.94);
  EXPECT_EQ(m.runs[0].delta_mean, 0.0075);
}

TEST(IngestCase, ManifestHashChangesWithContent) {
  Scratch s;
  auto a = parse_case(with_runs(kPitch), s.manifest());
  auto b = parse_case(with_runs(kPitch) + " ", s.manifest());
  EXPECT_NE(a.manifest_sha256, b.manifest_sha256);
  EXPECT_EQ(a.manifest_sha256, sha256_hex(with_runs(kPitch)));
}

TEST(IngestCase, RejectsBadManifests) {
  Scratch s;
  struct Bad {
    std::string text, where, says;
  };
  const std::vector<Bad> bad = {
      {R"({"format": "aerorom-case/2", "name": "t", "chord_m": 1, "speed_of_sound_mps": 340, "runs": []})", "format",
       "expected \"aerorom-case/1\""},
      {R"({"name": "t"})", "format", "expected \"aerorom-case/1\""},
      {with_runs(kPitch, R"( "colour": "red",)"), "colour", "unknown field \"colour\""},
      {R"({"format": "aerorom-case/1", "name": "t", "speed_of_sound_mps": 340, "runs": []})", "chord_m",
       "missing required field"},
      {with_runs(R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "pitch", "amp": 1})"),
       "runs[0].amp", "unknown field \"amp\""},
      {with_runs(R"({"file": "a.csv", "alpha_deg": 2, "k": 0.1, "motion": "pitch"})"), "runs[0].mach",
       "missing required field"},
      {with_runs(std::string(kPitch) +
                 R"(, {"file": "a.csv", "mach": 1.2, "alpha_deg": 2, "k": 0.2, "motion": "pitch"})"),
       "runs[1].mach", "outside (0, 1)"},
      {with_runs(R"({"file": "a.csv", "mach": 0, "alpha_deg": 2, "motion": "steady"})"), "runs[0].mach",
       "outside (0, 1)"},
      {with_runs(R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "twist"})"), "runs[0].motion",
       "unknown motion 'twist'"},
      {with_runs(R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "motion": "plunge"})"), "runs[0].k",
       "missing reduced frequency k"},
      {with_runs(R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": -0.1, "motion": "W1"})"), "runs[0].k",
       "expected k > 0"},
      {with_runs(R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "steady"})"), "runs[0].k",
       "steady"},
      {with_runs(R"({"file": "nothere.csv", "mach": 0.5, "alpha_deg": 2, "motion": "steady"})"), "runs[0].file",
       "not found"},
      {with_runs(std::string(kPitch) + ", " + R"({"file": "b.dat", "mach": 0.5, "alpha_deg": 0, "motion": "steady"})" +
                 ", " + kPitch),
       "runs[2]", "duplicate of runs[0]"},
      {with_runs(R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "microflap"})"),
       "runs[0].motion", "needs control_surface.type \"microflap\""},
      {with_runs(R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "flap"})",
                 R"( "control_surface": {"type": "microflap", "x_c": 0.9},)"),
       "runs[0].motion", "needs control_surface.type \"plain_flap\""},
      {with_runs(kPitch, R"( "control_surface": {"type": "gurney", "x_c": 0.9},)"), "control_surface.type",
       "unknown control surface"},
      {with_runs(kPitch, R"( "control_surface": {"type": "plain_flap"},)"), "control_surface.x_c", "missing"},
      {with_runs(kPitch, R"( "loads": ["cl", "cx"],)"), "loads[1]", "unknown load 'cx'"},
      {with_runs(
           R"({"file": "b.dat", "format": "openfoam", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "pitch"})"),
       "runs[0].amplitude_deg", "missing amplitude_deg"},
      {with_runs(R"({"file": "b.dat", "format": "su2", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "plunge"})"),
       "runs[0].amplitude_c", "missing amplitude_c"},
      {with_runs(R"({"file": "b.dat", "format": "openfoam", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "W0"})"),
       "runs[0].motion", "needs recorded motion columns"},
      {with_runs(R"({"file": "b.dat", "format": "foam", "mach": 0.5, "alpha_deg": 2, "motion": "steady"})"),
       "runs[0].format", "unknown format 'foam'"},
      {with_runs(R"({"file": "a.csv", "mach": "0.5", "alpha_deg": 2, "motion": "steady"})"), "runs[0].mach",
       "expected a number"},
      {with_runs(R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "motion": "steady", "delta_mean": 1})"),
       "runs[0].delta_mean", "no control_surface"},
      {"{\"format\": \"aerorom-case/1\",\n \"name\": }", "line 2", "not valid JSON"},
  };
  for (const auto& b : bad) {
    InputError e = error_of(b.text, s);
    EXPECT_EQ(e.file(), s.manifest()) << b.text;
    EXPECT_EQ(e.where(), b.where) << e.what();
    EXPECT_NE(e.problem().find(b.says), std::string::npos) << e.what();
  }
}

TEST(IngestCase, DuplicateMessageNamesBothRuns) {
  Scratch s;
  InputError e = error_of(with_runs(std::string(kPitch) + ", " + kPitch), s);
  EXPECT_EQ(e.where(), "runs[1]");
  EXPECT_NE(e.problem().find("runs[0]"), std::string::npos);
}

TEST(IngestCase, MissingManifestFile) { EXPECT_THROW(load_case("/nonexistent/dir/case.json"), InputError); }

// Duplicates are only true ones: the same file, or the same described motion (amplitude and
// phase) at one condition. Several recorded general motions, or pitch runs at two amplitudes, at
// one condition are distinct runs.
TEST(IngestCase, DuplicateRunsAreOnlyTrueDuplicates) {
  Scratch s;
  std::ofstream(s.dir / "c.csv") << "time_s,alpha_deg,plunge_c,cl,cm,cd\n";
  std::ofstream(s.dir / "d.dat") << "# x\n";
  const std::string g1 = R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "general"})";
  const std::string g2 = R"({"file": "c.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "general"})";
  EXPECT_EQ(parse_case(with_runs(g1 + ", " + g2), s.manifest()).runs.size(), 2u);
  const auto foam = [](const char* file, double amp, double phase) {
    return fmt::format(
        R"({{"file": "{}", "format": "openfoam", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "pitch", )"
        R"("amplitude_deg": {}, "phase_deg": {}}})",
        file, amp, phase);
  };
  EXPECT_EQ(parse_case(with_runs(foam("b.dat", 1, 0) + ", " + foam("d.dat", 2, 0)), s.manifest()).runs.size(), 2u);
  const InputError same_motion = error_of(with_runs(foam("b.dat", 1, 0) + ", " + foam("d.dat", 1, 0)), s);
  EXPECT_EQ(same_motion.where(), "runs[1]");
  EXPECT_NE(std::string(same_motion.what()).find("duplicate of runs[0]"), std::string::npos) << same_motion.what();
  const InputError same_file = error_of(with_runs(g1 + ", " + g1), s);
  EXPECT_NE(std::string(same_file.what()).find("the same file a.csv"), std::string::npos) << same_file.what();
  // two steady runs at one condition are the same static point
  const std::string st = R"({"file": "a.csv", "mach": 0.5, "alpha_deg": 0, "motion": "steady"})";
  const std::string st2 = R"({"file": "c.csv", "mach": 0.5, "alpha_deg": 0, "motion": "steady"})";
  EXPECT_NE(std::string(error_of(with_runs(st + ", " + st2), s).what()).find("duplicate of runs[0]"),
            std::string::npos);
}

// Every problem of a manifest is found before any is reported (each run's first one); with a
// collector the runs' problems go there and those runs are left out, so that the caller can check
// the others; a problem of the manifest as a whole is always thrown, with the runs' problems.
TEST(IngestCase, EveryProblemAtOnce) {
  Scratch s;
  const std::string runs = std::string(kPitch) +
                           R"(, {"file": "none1.csv", "mach": 0.5, "alpha_deg": 3, "k": 0.1, "motion": "pitch"},
                              {"file": "b.dat", "format": "openfoam", "mach": 7, "alpha_deg": 3, "motion": "steady"},
                              {"file": "none2.csv", "mach": 0.5, "alpha_deg": 4, "k": 0.1, "motion": "pitch"})";
  try {
    parse_case(with_runs(runs), s.manifest());
    ADD_FAILURE() << "nothing thrown";
  } catch (const ErrorList& e) {
    ASSERT_EQ(e.problems().size(), 3u) << e.what();
    EXPECT_NE(e.problems()[0].find("runs[1].file"), std::string::npos) << e.problems()[0];
    EXPECT_NE(e.problems()[0].find("file not found"), std::string::npos) << e.problems()[0];
    EXPECT_NE(e.problems()[1].find("runs[2].mach"), std::string::npos) << e.problems()[1];
    EXPECT_NE(e.problems()[2].find("runs[3].file"), std::string::npos) << e.problems()[2];
    EXPECT_EQ(std::string(e.what()).rfind("3 problems:\n", 0), 0u) << e.what();
  }
  ErrorCollector problems;
  const Case c = parse_case(with_runs(runs), s.manifest(), &problems);
  ASSERT_EQ(c.runs.size(), 1u);
  EXPECT_EQ(c.runs[0].index, 0u);
  EXPECT_EQ(problems.size(), 3u);

  ErrorCollector more;
  try {
    parse_case(with_runs(runs, R"( "reynolds": 1, )"), s.manifest(), &more);
    ADD_FAILURE() << "nothing thrown";
  } catch (const ErrorList& e) {
    ASSERT_EQ(e.problems().size(), 4u) << e.what();
    EXPECT_NE(e.problems()[0].find("reynolds"), std::string::npos) << e.problems()[0];
  }
  EXPECT_TRUE(more.empty());
  // one problem keeps its type
  EXPECT_NE(error_of(with_runs(std::string(kPitch) + R"(, {"file": "none1.csv", "mach": 0.5, "alpha_deg": 3,
                                                           "k": 0.1, "motion": "pitch"})"),
                     s)
                .where()
                .find("runs[1].file"),
            std::string::npos);
}
