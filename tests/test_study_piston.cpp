// The finite-piston-mass study (`compacta study piston`, issue 15; docs/studies.md) with this
// build's compacta, through analysis/tests/test_piston.py: the exact profile at rest of hand-made
// lattice packings, and the quick size end to end (12 shocks of N = 40 at three piston masses
// and two stresses, 2 V_min runs; ~10 CPU-seconds): report, figures and summary are written, the
// profiles average to each run's solid fraction, the paired amplitudes and verdicts are there.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace compacta {
namespace {

int run_piston_test(const std::string& name) {
  const std::filesystem::path analysis = std::filesystem::path(COMPACTA_SOURCE_DIR) / "analysis";
  const std::string command = "cd \"" + analysis.string() + "\" && COMPACTA=\"" + COMPACTA_EXE +
                              "\" PYTHONPATH=\"" + analysis.string() +
                              "\" PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg \"" + COMPACTA_PYTHON +
                              "\" -m unittest -v tests.test_piston." + name + " 2>&1";
  return std::system(command.c_str());
}

// A missing package is a broken installation, not a reason to skip (as in test_analysis.cpp).
class AnalysisPackage : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string command = std::string("\"") + COMPACTA_PYTHON +
                                "\" -c 'import numpy, scipy, matplotlib' >/dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0)
        << COMPACTA_PYTHON << " lacks numpy, scipy or matplotlib (scripts/install-deps.sh)";
  }
};

TEST_F(AnalysisPackage, PistonStudyRestProfileOfLatticePackings) {
  EXPECT_EQ(run_piston_test("RestProfile"), 0);
}

TEST_F(AnalysisPackage, PistonStudyQuickSizeWritesASaneReport) {
  EXPECT_EQ(run_piston_test("QuickStudy"), 0);
}

}  // namespace
}  // namespace compacta
