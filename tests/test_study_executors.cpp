// How `compacta study` executes a study's runs (docs/studies.md, docs/cluster.md), with this
// build's compacta on the `tiny` study (8 shocks of 40 disks, about a second each), through
// analysis/tests/test_executors.py: the MPI executor (mpiexec on localhost, as root in CI with
// --allow-run-as-root via OMPI_ALLOW_RUN_AS_ROOT and --oversubscribe) gives the bits of the local
// one; a killed worker rank costs only its run, which the next call resumes from its checkpoint;
// SIGTERM to a study (local, or to mpiexec) leaves no compacta running and the next call, on the
// other executor, finishes it to the same bits; a second call on a running folder is refused.
// The MPI cases are skipped, saying why, only where mpiexec is not installed
// (scripts/install-deps.sh installs openmpi-bin and python3-mpi4py).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace compacta {
namespace {

int run_executor_test(const std::string& name) {
  const std::filesystem::path analysis = std::filesystem::path(COMPACTA_SOURCE_DIR) / "analysis";
  const std::string command = "cd \"" + analysis.string() + "\" && COMPACTA=\"" + COMPACTA_EXE +
                              "\" COMPACTA_TEST_CACHE=\"" + COMPACTA_BINARY_DIR +
                              "/test_cache\" PYTHONPATH=\"" + analysis.string() +
                              "\" PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg \"" + COMPACTA_PYTHON +
                              "\" -m unittest -v tests.test_executors.Executors." + name + " 2>&1";
  return std::system(command.c_str());
}

bool have_mpiexec() {
  return std::system("command -v mpiexec >/dev/null 2>&1") == 0;
}

#define SKIP_WITHOUT_MPIEXEC()                                                          \
  if (!have_mpiexec())                                                                  \
  GTEST_SKIP() << "mpiexec not found: install openmpi-bin and python3-mpi4py (Debian; " \
                  "scripts/install-deps.sh does)"

TEST(StudyExecutors, LocalStudyStatusFileCountsRunsAndCoreTime) {
  EXPECT_EQ(run_executor_test("test_local_study_status_file_counts_runs_and_core_time"), 0);
}

TEST(StudyExecutors, MpiStudyOnThreeRanksGivesTheBitsOfTheLocalStudy) {
  SKIP_WITHOUT_MPIEXEC();
  EXPECT_EQ(run_executor_test("test_mpi_study_on_three_ranks_gives_the_bits_of_the_local_study"),
            0);
}

TEST(StudyExecutors, MpiKilledRankCostsOnlyItsRunAndTheNextCallResumesIt) {
  SKIP_WITHOUT_MPIEXEC();
  EXPECT_EQ(
      run_executor_test("test_mpi_killed_rank_costs_only_its_run_and_the_next_call_resumes_it"), 0);
}

TEST(StudyExecutors, SigtermToALocalStudyStopsItsChildrenAndTheMpiExecutorFinishesIt) {
  // Without mpiexec the Python test finishes the study locally instead.
  EXPECT_EQ(
      run_executor_test(
          "test_sigterm_to_a_local_study_stops_its_children_and_the_mpi_executor_finishes_it"),
      0);
}

TEST(StudyExecutors, MpiSigtermToMpiexecStopsEveryRankAndChildAndTheNextCallResumes) {
  SKIP_WITHOUT_MPIEXEC();
  EXPECT_EQ(run_executor_test(
                "test_mpi_sigterm_to_mpiexec_stops_every_rank_and_child_and_the_next_call_resumes"),
            0);
}

TEST(StudyExecutors, SecondCallOnARunningFolderIsRefused) {
  EXPECT_EQ(run_executor_test("test_second_call_on_a_running_folder_is_refused"), 0);
}

}  // namespace
}  // namespace compacta
