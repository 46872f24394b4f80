// The Python analysis package (analysis/compacta_analysis, docs/studies.md) is part of the
// specification of compacta's results: its unit tests check that the fits recover known
// exponents and crossovers from noisy synthetic data, the front-theory helpers (paper Eqs. 8,
// 11, 13-17, 20, 24) reproduce hand values, fronts are found in synthetic profiles, the
// 45°-rotated fractal packing is a valid lattice packing, the study runner skips finished runs
// and resumes interrupted ones, the package's defaults and constants are compacta's
// (`compacta settings --json`), and shock and quasi-static studies recover the laws of a fake
// compacta end to end. No simulation is run here.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace compacta {
namespace {

// Runs `python -m unittest discover` on analysis/tests with the package on PYTHONPATH;
// returns the exit status of the shell command.
int run_python_unit_tests(const std::string& pattern) {
  const std::filesystem::path source = COMPACTA_SOURCE_DIR;
  const std::filesystem::path analysis = source / "analysis";
  const std::string command = "cd \"" + analysis.string() + "\" && PYTHONPATH=\"" +
                              analysis.string() + "\" PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg \"" +
                              COMPACTA_PYTHON + "\" -m unittest discover -s tests -t tests -p '" +
                              pattern + "' 2>&1";
  return std::system(command.c_str());
}

bool python_has_the_packages() {
  const std::string command = std::string("\"") + COMPACTA_PYTHON +
                              "\" -c 'import numpy, scipy, matplotlib' >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

// A missing package is a broken installation, not a reason to skip: the studies need them.
class AnalysisPackage : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(python_has_the_packages())
        << COMPACTA_PYTHON
        << " lacks numpy, scipy or matplotlib (Debian: python3-numpy python3-scipy "
           "python3-matplotlib, see scripts/install-deps.sh)";
  }
};

TEST_F(AnalysisPackage, FitsRecoverKnownExponentsAndCrossovers) {
  EXPECT_EQ(run_python_unit_tests("test_fits.py"), 0);
}

TEST_F(AnalysisPackage, FrontTheoryHelpersMatchHandValues) {
  EXPECT_EQ(run_python_unit_tests("test_theory.py"), 0);
}

TEST_F(AnalysisPackage, FrontsAreFoundInSyntheticProfiles) {
  EXPECT_EQ(run_python_unit_tests("test_fronts.py"), 0);
}

TEST_F(AnalysisPackage, RotatedFractalTouchesOnlyAtFortyFiveDegrees) {
  EXPECT_EQ(run_python_unit_tests("test_packings.py"), 0);
}

TEST_F(AnalysisPackage, RunnerSkipsFinishedAndResumesInterruptedRuns) {
  EXPECT_EQ(run_python_unit_tests("test_runs.py"), 0);
}

TEST_F(AnalysisPackage, RollingStudyFeaturesRecoverPlateauCrossoverExponentAndFloor) {
  EXPECT_EQ(run_python_unit_tests("test_rolling.py"), 0);
}

TEST_F(AnalysisPackage, DefaultsAndConstantsAreCompactasOwn) {
  EXPECT_EQ(run_python_unit_tests("test_defaults.py"), 0);
}

TEST_F(AnalysisPackage, ShockStudyRecoversTheLawOfAFakeCompacta) {
  EXPECT_EQ(run_python_unit_tests("test_pipeline.py"), 0);
}

// The crossover study (issue 15) on synthetic curves that share one scaling function: the
// collapse measures see the collapse and recover the master curve; wrong scales do not collapse.
TEST_F(AnalysisPackage, CrossoverStudyCollapsesCurvesOfOneScalingFunction) {
  EXPECT_EQ(run_python_unit_tests("test_crossover.py"), 0);
}

// The 3D studies (issue 14, point 6): their plans are 3D scenarios with the 2D studies'
// numerics, the 2D scenarios carry no 3D key, and shock3d, quasistatic3d and torque3d recover
// the fake compacta's laws (β = 3/4, α = 1/2, additive and non-additive torque effects).
TEST_F(AnalysisPackage, ThreeDimensionalStudiesPlanAndRecoverTheFakeLaws) {
  EXPECT_EQ(run_python_unit_tests("test_studies_3d.py"), 0);
}

// `compacta study NAME --out DIR ...` hands its words to the analysis package unchanged and in
// order (an earlier command line put the name behind the flags). --analyse-only on an empty
// folder runs nothing and writes the (empty) report; an unknown name is refused by name.
TEST_F(AnalysisPackage, StudyCommandHandsItsArgumentsOverInOrder) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "study_command";
  std::filesystem::remove_all(dir);
  const std::string exe = COMPACTA_EXE;
  const std::string ok =
      "\"" + exe + "\" study shock --out \"" + dir.string() + "\" --analyse-only >/dev/null 2>&1";
  EXPECT_EQ(std::system(ok.c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "report.md"));
  const std::string bad = "\"" + exe + "\" study nosuch --out \"" + dir.string() +
                          "_bad\" 2>&1 | grep -q \"invalid choice: 'nosuch'\"";
  EXPECT_EQ(std::system(bad.c_str()), 0);
}

}  // namespace
}  // namespace compacta
