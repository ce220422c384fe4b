#include "microsteer/coils/ActuationModel.h"

#include <Eigen/SVD>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace microsteer::coils {

namespace {

constexpr int kCoils = static_cast<int>(kCoilCount);
using PseudoInverse = Eigen::Matrix<double, kCoils, 3>;

constexpr const char* kFormat = "microsteer.actuation_model";
constexpr int kFormatVersion = 1;
constexpr const char* kMatrixKey = "matrix_mT_per_A";

Error invalid(const std::string& source, const std::string& what) {
    return makeError(ErrorCategory::InvalidArgument, source + ": " + what);
}

}  // namespace

ActuationModel::ActuationModel(const ActuationMatrix_mT_per_A& matrix, const PseudoInverse& pinv,
                               double condition_number)
    : matrix_(matrix), pinv_(pinv), condition_number_(condition_number) {}

ActuationModel ActuationModel::idealHelmholtz(double mT_per_A_per_coil) {
    ActuationMatrix_mT_per_A m = ActuationMatrix_mT_per_A::Zero();
    for (int axis = 0; axis < 3; ++axis) {
        m(axis, 2 * axis) = mT_per_A_per_coil;
        m(axis, 2 * axis + 1) = mT_per_A_per_coil;
    }
    auto model = fromMatrix(m, "ideal Helmholtz model");
    // Only a zero or non-finite gain can fail, which is a programming error at start-up.
    if (!model)
        throw std::invalid_argument(model.error().message);
    return std::move(model).value();
}

Result<ActuationModel> ActuationModel::fromMatrix(const ActuationMatrix_mT_per_A& m,
                                                  const std::string& source) {
    if (!m.allFinite())
        return invalid(source, "the matrix contains NaN or infinite entries");
    const Eigen::JacobiSVD<ActuationMatrix_mT_per_A> svd(m,
                                                         Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d sigma = svd.singularValues();  // descending
    if (!(sigma(0) > 0.0))
        return invalid(source, "the matrix is all zeros");
    const double condition = sigma(0) / sigma(2);
    if (!(sigma(2) > 0.0) || !(condition <= kMaxConditionNumber)) {
        std::ostringstream msg;
        msg << "the matrix cannot produce a field in every direction (singular values " << sigma(0)
            << ", " << sigma(1) << ", " << sigma(2) << " mT/A; condition number above "
            << kMaxConditionNumber << "): check that every coil is wired and calibrated";
        return invalid(source, msg.str());
    }
    const Eigen::Matrix<double, kCoils, kCoils>& v = svd.matrixV();
    const Eigen::Matrix3d& u = svd.matrixU();
    const PseudoInverse pinv = v.leftCols<3>() * sigma.cwiseInverse().asDiagonal() * u.transpose();
    return ActuationModel(m, pinv, condition);
}

Result<ActuationModel> ActuationModel::fromJsonFile(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in)
        return makeError(ErrorCategory::InvalidArgument,
                         path.string() + ": cannot open the calibration file");
    std::ostringstream text;
    text << in.rdbuf();
    return fromJson(text.str(), path.string());
}

Result<ActuationModel> ActuationModel::fromJson(const std::string& text,
                                                const std::string& source) {
    const nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded())
        return invalid(source, "not valid JSON");
    if (!doc.is_object())
        return invalid(source, "expected a JSON object at the top level");
    if (doc.contains("format") &&
        (!doc["format"].is_string() || doc["format"].get<std::string>() != kFormat))
        return invalid(source, std::string("key \"format\" must be \"") + kFormat + "\"");
    if (doc.contains("version") &&
        (!doc["version"].is_number_integer() || doc["version"].get<int>() != kFormatVersion))
        return invalid(source, "key \"version\" must be 1 (the only version this build reads)");
    if (!doc.contains(kMatrixKey))
        return invalid(source, std::string("missing key \"") + kMatrixKey +
                                   "\" (3 rows Bx, By, Bz of 6 numbers in mT/A)");
    const nlohmann::json& rows = doc[kMatrixKey];
    if (!rows.is_array() || rows.size() != 3)
        return invalid(source, std::string("key \"") + kMatrixKey +
                                   "\" must be an array of 3 rows (Bx, By, Bz)");
    ActuationMatrix_mT_per_A m;
    for (int r = 0; r < 3; ++r) {
        const nlohmann::json& row = rows[static_cast<std::size_t>(r)];
        const std::string where =
            std::string("key \"") + kMatrixKey + "\" row " + std::to_string(r);
        if (!row.is_array() || row.size() != kCoilCount)
            return invalid(source, where +
                                       " must be an array of 6 numbers (one per coil, "
                                       "order +x,-x,+y,-y,+z,-z)");
        for (int c = 0; c < kCoils; ++c) {
            const nlohmann::json& v = row[static_cast<std::size_t>(c)];
            // JSON has no NaN; a writer that emits NaN usually writes null or a string.
            if (!v.is_number())
                return invalid(source, where + " column " + std::to_string(c) +
                                           " is not a number (" + v.dump() + ")");
            m(r, c) = v.get<double>();
            if (!std::isfinite(m(r, c)))
                return invalid(source, where + " column " + std::to_string(c) + " is not finite");
        }
    }
    return fromMatrix(m, source);
}

std::string ActuationModel::toJson() const {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int r = 0; r < 3; ++r) {
        nlohmann::ordered_json row = nlohmann::ordered_json::array();
        for (int c = 0; c < kCoils; ++c)
            row.push_back(matrix_(r, c));
        rows.push_back(row);
    }
    nlohmann::ordered_json doc;
    doc["format"] = kFormat;
    doc["version"] = kFormatVersion;
    doc["units"] = "mT/A";
    doc["channel_order"] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    doc["rows"] = {"Bx", "By", "Bz"};
    doc[kMatrixKey] = rows;
    doc["condition_number"] = condition_number_;
    return doc.dump(2) + "\n";
}

CoilCurrents_A ActuationModel::currentsFor(const FieldVector_mT& field) const {
    const Eigen::Matrix<double, kCoils, 1> i = pinv_ * Eigen::Vector3d(field.x, field.y, field.z);
    CoilCurrents_A out{};
    for (int c = 0; c < kCoils; ++c)
        out[static_cast<std::size_t>(c)] = i(c);
    return out;
}

FieldVector_mT ActuationModel::fieldFor(const CoilCurrents_A& currents_A) const {
    const Eigen::Vector3d b =
        matrix_ * Eigen::Map<const Eigen::Matrix<double, kCoils, 1>>(currents_A.data());
    return FieldVector_mT{b.x(), b.y(), b.z()};
}

}  // namespace microsteer::coils
