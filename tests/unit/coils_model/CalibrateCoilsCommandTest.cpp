// The calibrate-coils command on files written here. Exit 2 (bad usage) is main()'s answer to
// a UsageError, so the tests check that the command throws one.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "ArgParser.h"
#include "Commands.h"
#include "RandomCoils.h"
#include "microsteer/coils/ActuationModel.h"

namespace microsteer::cli {
namespace {

class CalibrateCoilsCommandTest : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() /
               ("microsteer_calibrate_coils_" +
                std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    // Writes rows of the ideal 0.5 mT/A system plus noise; returns the path.
    std::filesystem::path writeCsv(const std::string& header, int rows, double noise_mT) {
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> current(-2.0, 2.0);
        std::normal_distribution<double> noise(0.0, noise_mT);
        const auto path = dir_ / "measurements.csv";
        std::ofstream csv(path);
        csv << "# Hall probe session, probe at the workspace centre\n" << header << "\n";
        for (int n = 0; n < rows; ++n) {
            CoilCurrents_A i;
            for (double& v : i)
                v = current(rng);
            csv.precision(17);
            for (double v : i)
                csv << v << ",";
            csv << 0.5 * (i[0] + i[1]) + noise(rng) << "," << 0.5 * (i[2] + i[3]) + noise(rng)
                << "," << 0.5 * (i[4] + i[5]) + noise(rng) << "\n";
        }
        return path;
    }

    int run(const CommandArgs& args) { return calibrateCoilsCommand(args, out_, err_); }

    std::filesystem::path dir_;
    std::ostringstream out_;
    std::ostringstream err_;
};

TEST_F(CalibrateCoilsCommandTest, WritesACalibrationTheModelReads) {
    const auto csv = writeCsv("i1_A,i2_A,i3_A,i4_A,i5_A,i6_A,bx_mT,by_mT,bz_mT", 40, 0.002);
    const auto json = dir_ / "calibration.json";
    ASSERT_EQ(run({csv.string(), "--out", json.string()}), 0) << err_.str();
    EXPECT_NE(out_.str().find("RMS residual"), std::string::npos);
    EXPECT_NE(out_.str().find("Bz"), std::string::npos);
    const auto model = coils::ActuationModel::fromJsonFile(json);
    ASSERT_TRUE(model.ok()) << model.error().message;
    // 0.002 mT noise over 40 rows: entries within 2e-3 mT/A of 0.5 / 0 (≥ 5 standard errors).
    EXPECT_LT((model->matrix() - coils::ActuationModel::idealHelmholtz(0.5).matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              2e-3);
}

TEST_F(CalibrateCoilsCommandTest, AcceptsBareColumnNamesInAnyOrder) {
    std::filesystem::path csv = writeCsv("i1,i2,i3,i4,i5,i6,bx,by,bz", 40, 0.002);
    ASSERT_EQ(run({csv.string(), "--out", (dir_ / "c.json").string()}), 0) << err_.str();
}

TEST_F(CalibrateCoilsCommandTest, RefusesANoisyFitWithExit1AndWritesNothing) {
    const auto csv = writeCsv("i1_A,i2_A,i3_A,i4_A,i5_A,i6_A,bx_mT,by_mT,bz_mT", 40, 0.3);
    const auto json = dir_ / "calibration.json";
    EXPECT_EQ(run({csv.string(), "--out", json.string()}), 1);
    EXPECT_NE(err_.str().find("refused"), std::string::npos) << err_.str();
    EXPECT_FALSE(std::filesystem::exists(json));
}

TEST_F(CalibrateCoilsCommandTest, MaxResidualFlagTightensTheTest) {
    const auto csv = writeCsv("i1_A,i2_A,i3_A,i4_A,i5_A,i6_A,bx_mT,by_mT,bz_mT", 40, 0.002);
    EXPECT_EQ(
        run({csv.string(), "--out", (dir_ / "c.json").string(), "--max-residual-mT", "0.0005"}), 1);
    EXPECT_NE(err_.str().find("0.0005 mT"), std::string::npos) << err_.str();
}

TEST_F(CalibrateCoilsCommandTest, BadFilesExit1NamingTheProblem) {
    EXPECT_EQ(run({(dir_ / "missing.csv").string(), "--out", (dir_ / "c.json").string()}), 1);
    EXPECT_NE(err_.str().find("missing.csv"), std::string::npos);

    const auto no_bz = dir_ / "no_bz.csv";
    std::ofstream(no_bz) << "i1,i2,i3,i4,i5,i6,bx,by\n1,1,1,1,1,1,1,1\n";
    err_.str("");
    EXPECT_EQ(run({no_bz.string(), "--out", (dir_ / "c.json").string()}), 1);
    EXPECT_NE(err_.str().find("'bz'"), std::string::npos) << err_.str();

    const auto bad_number = dir_ / "bad_number.csv";
    std::ofstream(bad_number)
        << "i1,i2,i3,i4,i5,i6,bx,by,bz\n1,1,1,1,1,1,1,1,1\n1,1,x,1,1,1,1,1,1\n";
    err_.str("");
    EXPECT_EQ(run({bad_number.string(), "--out", (dir_ / "c.json").string()}), 1);
    EXPECT_NE(err_.str().find("bad_number.csv:3"), std::string::npos) << err_.str();
    EXPECT_NE(err_.str().find("'i3'"), std::string::npos) << err_.str();
}

TEST_F(CalibrateCoilsCommandTest, BadUsageThrowsUsageErrorWhichMainTurnsIntoExit2) {
    const auto csv = writeCsv("i1,i2,i3,i4,i5,i6,bx,by,bz", 40, 0.002);
    EXPECT_THROW(run({csv.string()}), UsageError);  // no --out
    EXPECT_THROW(run({csv.string(), "--out", "c.json", "--max-condition", "abc"}), UsageError);
    EXPECT_THROW(run({csv.string(), "--out", "c.json", "--max-condition", "-1"}), UsageError);
    EXPECT_THROW(run({csv.string(), "--out", "c.json", "--bogus"}), UsageError);
    EXPECT_THROW(run({}), UsageError);
    EXPECT_EQ(run({"--help"}), 0);
    EXPECT_NE(out_.str().find("--max-residual-mT"), std::string::npos);
}

}  // namespace
}  // namespace microsteer::cli
