#include "microsteer/coils/ActuationModel.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "RandomCoils.h"

namespace microsteer::coils {
namespace {

using testing::randomField;
using testing::randomWellConditionedMatrix;
using testing::vec;

TEST(ActuationModel, IdealHelmholtzPairsAddAlongTheirAxis) {
    const ActuationModel model = ActuationModel::idealHelmholtz(0.5);
    const FieldVector_mT b = model.fieldFor(CoilCurrents_A{1.0, 1.0, 0.0, 0.0, 0.0, 0.0});
    EXPECT_DOUBLE_EQ(b.x, 1.0);  // 0.5 mT/A from each coil of the x pair
    EXPECT_DOUBLE_EQ(b.y, 0.0);
    EXPECT_DOUBLE_EQ(b.z, 0.0);
    EXPECT_NEAR(model.conditionNumber(), 1.0, 1e-12);
    // Minimum norm splits the field equally over the pair: 1 mT needs 1 A in each x coil.
    const CoilCurrents_A i = model.currentsFor(FieldVector_mT{1.0, -2.0, 0.5});
    const CoilCurrents_A expected{1.0, 1.0, -2.0, -2.0, 0.5, 0.5};
    for (std::size_t k = 0; k < kCoilCount; ++k)
        EXPECT_NEAR(i[k], expected[k], 1e-12) << k;
}

TEST(ActuationModel, PseudoInverseReproducesTheFieldAndIsMinimumNorm) {
    std::mt19937_64 rng(20261213);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int trial = 0; trial < 500; ++trial) {
        const ActuationMatrix_mT_per_A m = randomWellConditionedMatrix(rng);
        const auto model = ActuationModel::fromMatrix(m);
        ASSERT_TRUE(model.ok()) << model.error().message;
        const FieldVector_mT b = randomField(rng);
        const Eigen::Matrix<double, 6, 1> i = vec(model->currentsFor(b));
        // Exact reproduction up to rounding: relative 1e-9 is ~1e6 ulp, far above the error of
        // a condition-20 solve and far below any physically meaningful difference.
        EXPECT_LE((m * i - vec(b)).norm(), 1e-9 * vec(b).norm()) << trial;
        EXPECT_LE((vec(model->fieldFor(model->currentsFor(b))) - vec(b)).norm(),
                  1e-9 * vec(b).norm());

        // Any other solution is i + n with M n = 0; none has a smaller norm.
        const Eigen::JacobiSVD<ActuationMatrix_mT_per_A> svd(m, Eigen::ComputeFullV);
        const Eigen::Matrix<double, 6, 3> null_space = svd.matrixV().rightCols<3>();
        const Eigen::Vector3d coeff(normal(rng), normal(rng), normal(rng));
        const Eigen::Matrix<double, 6, 1> other = i + null_space * coeff * i.norm();
        ASSERT_LE((m * other - vec(b)).norm(), 1e-8 * vec(b).norm());  // truly another solution
        EXPECT_GT(other.norm(), i.norm()) << trial;
        // Minimum norm <=> orthogonal to the null space.
        EXPECT_LE((null_space.transpose() * i).norm(), 1e-9 * i.norm()) << trial;
    }
}

TEST(ActuationModel, RejectsMatricesThatCannotMakeEveryDirection) {
    ActuationMatrix_mT_per_A m = ActuationModel::idealHelmholtz().matrix();
    m.row(2).setZero();  // z pair not wired
    const auto model = ActuationModel::fromMatrix(m, "test matrix");
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().message.find("test matrix"), std::string::npos);
    EXPECT_NE(model.error().message.find("every direction"), std::string::npos);

    m = ActuationModel::idealHelmholtz().matrix();
    m(0, 0) = std::nan("");
    const auto nan_model = ActuationModel::fromMatrix(m);
    ASSERT_FALSE(nan_model.ok());
    EXPECT_NE(nan_model.error().message.find("NaN"), std::string::npos);
}

TEST(ActuationModel, JsonRoundTripIsExact) {
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        const auto model = ActuationModel::fromMatrix(randomWellConditionedMatrix(rng));
        ASSERT_TRUE(model.ok());
        const auto back = ActuationModel::fromJson(model->toJson());
        ASSERT_TRUE(back.ok()) << back.error().message;
        EXPECT_EQ(back->matrix(), model->matrix());  // doubles are written round-trippably
    }
}

TEST(ActuationModel, ShippedIdealHelmholtzFileMatchesTheBuiltInModel) {
    const auto model = ActuationModel::fromJsonFile(std::filesystem::path(MICROSTEER_SOURCE_DIR) /
                                                    "resources/calibration/ideal_helmholtz.json");
    ASSERT_TRUE(model.ok()) << model.error().message;
    EXPECT_EQ(model->matrix(), ActuationModel::idealHelmholtz(0.5).matrix());
}

struct BadJson {
    const char* text;
    const char* expected_in_message;
};

class ActuationModelBadJson : public ::testing::TestWithParam<BadJson> {};

TEST_P(ActuationModelBadJson, ErrorNamesTheFileTheKeyAndTheProblem) {
    const auto dir = std::filesystem::temp_directory_path() / "microsteer_coils_model_test";
    std::filesystem::create_directories(dir);
    const auto path = dir / "bad_calibration.json";
    std::ofstream(path) << GetParam().text;
    const auto model = ActuationModel::fromJsonFile(path);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error().category, ErrorCategory::InvalidArgument);
    EXPECT_NE(model.error().message.find("bad_calibration.json"), std::string::npos)
        << model.error().message;
    EXPECT_NE(model.error().message.find(GetParam().expected_in_message), std::string::npos)
        << model.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ActuationModelBadJson,
    ::testing::Values(
        BadJson{"{ not json", "not valid JSON"}, BadJson{"[1, 2]", "JSON object"},
        BadJson{"{}", "missing key \"matrix_mT_per_A\""},
        BadJson{R"({"matrix_mT_per_A": [[1,1,0,0,0,0],[0,0,1,1,0,0]]})", "array of 3 rows"},
        BadJson{R"({"matrix_mT_per_A": [[1,1,0,0,0,0],[0,0,1,1,0],[0,0,0,0,1,1]]})",
                "row 1 must be an array of 6 numbers"},
        BadJson{R"({"matrix_mT_per_A": [[1,1,0,0,0,0],[0,0,1,1,0,0],[0,0,0,0,null,1]]})",
                "row 2 column 4 is not a number"},
        BadJson{R"({"matrix_mT_per_A": [[1,1,0,0,0,0],[0,0,1,1,0,0],[0,0,0,0,"NaN",1]]})",
                "row 2 column 4 is not a number"},
        BadJson{R"({"matrix_mT_per_A": [[1,1,0,0,0,0],[0,0,1,1,0,0],[0,0,0,0,0,0]]})",
                "every direction"},
        BadJson{R"({"format": "something.else", "matrix_mT_per_A": []})", "key \"format\""},
        BadJson{R"({"version": 2, "matrix_mT_per_A": []})", "key \"version\""}));

TEST(ActuationModel, MissingFileIsNamed) {
    const auto model = ActuationModel::fromJsonFile("/nonexistent/dir/calibration.json");
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().message.find("/nonexistent/dir/calibration.json"), std::string::npos);
    EXPECT_NE(model.error().message.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace microsteer::coils
