#include "microsteer/coils/CalibrationFit.h"

#include <Eigen/SVD>

#include <cmath>
#include <sstream>

namespace microsteer::coils {

namespace {

constexpr int kCoils = static_cast<int>(kCoilCount);

Error refuse(const std::string& what) {
    return makeError(ErrorCategory::InvalidArgument, "calibration fit refused: " + what);
}

}  // namespace

Result<FitReport> fitActuationMatrix(const std::vector<CalibrationRow>& rows,
                                     const CalibrationFitOptions& options) {
    const std::size_t n = rows.size();
    if (n < options.min_rows || n < kCoilCount) {
        std::ostringstream msg;
        msg << "only " << n << " measurement rows; at least " << options.min_rows
            << " are needed (six unknowns per axis, and redundancy to estimate the noise)";
        return refuse(msg.str());
    }
    Eigen::MatrixXd currents(static_cast<Eigen::Index>(n), kCoils);
    Eigen::MatrixXd fields(static_cast<Eigen::Index>(n), 3);
    for (std::size_t r = 0; r < n; ++r) {
        const auto row = static_cast<Eigen::Index>(r);
        for (int c = 0; c < kCoils; ++c)
            currents(row, c) = rows[r].currents_A[static_cast<std::size_t>(c)];
        fields(row, 0) = rows[r].field_mT.x;
        fields(row, 1) = rows[r].field_mT.y;
        fields(row, 2) = rows[r].field_mT.z;
        if (!currents.row(row).allFinite() || !fields.row(row).allFinite())
            return refuse("row " + std::to_string(r + 1) + " has a NaN or infinite value");
    }

    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(currents,
                                                Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd& sigma = svd.singularValues();
    const double design_condition =
        sigma(kCoils - 1) > 0.0 ? sigma(0) / sigma(kCoils - 1) : INFINITY;
    if (!(sigma(0) > 0.0) || !(design_condition <= options.max_design_condition)) {
        std::ostringstream msg;
        msg << "the applied currents do not drive the six coils independently (condition "
               "number "
            << design_condition << " > " << options.max_design_condition
            << "): vary each coil's current on its own, not only in pairs or in fixed ratios";
        return refuse(msg.str());
    }

    const Eigen::MatrixXd mt = svd.solve(fields);  // 6×3 = Mᵀ
    FitReport report;
    report.rows = n;
    report.matrix_mT_per_A = mt.transpose();
    report.design_condition_number = design_condition;
    const Eigen::MatrixXd residual = currents * mt - fields;
    for (int a = 0; a < 3; ++a)
        report.residual_rms_mT[static_cast<std::size_t>(a)] =
            std::sqrt(residual.col(a).squaredNorm() / static_cast<double>(n));
    report.field_rms_mT = std::sqrt(fields.squaredNorm() / static_cast<double>(n));

    const Eigen::JacobiSVD<ActuationMatrix_mT_per_A> msvd(report.matrix_mT_per_A);
    const Eigen::Vector3d ms = msvd.singularValues();
    report.condition_number = ms(2) > 0.0 ? ms(0) / ms(2) : INFINITY;

    std::ostringstream figures;
    figures << "RMS residuals Bx " << report.residual_rms_mT[0] << ", By "
            << report.residual_rms_mT[1] << ", Bz " << report.residual_rms_mT[2]
            << " mT; RMS field " << report.field_rms_mT << " mT; condition number "
            << report.condition_number << "; " << n << " rows";

    const double allowed_mT = options.max_residual_mT
                                  ? *options.max_residual_mT
                                  : options.max_relative_residual * report.field_rms_mT;
    static constexpr const char* kAxis[3] = {"Bx", "By", "Bz"};
    for (std::size_t a = 0; a < 3; ++a) {
        if (!(report.residual_rms_mT[a] <= allowed_mT)) {
            std::ostringstream msg;
            msg << "the " << kAxis[a] << " residual " << report.residual_rms_mT[a]
                << " mT exceeds the allowed " << allowed_mT << " mT";
            if (!options.max_residual_mT)
                msg << " (" << options.max_relative_residual * 100.0 << " % of the RMS field)";
            msg << ": the field is not linear in the currents or a measurement is wrong ("
                << figures.str() << ")";
            return refuse(msg.str());
        }
    }
    if (!(report.condition_number <= options.max_condition)) {
        std::ostringstream msg;
        msg << "the fitted matrix is ill-conditioned (condition number " << report.condition_number
            << " > " << options.max_condition
            << "): some field direction would need far more current than others; check for a "
               "dead or swapped coil ("
            << figures.str() << ")";
        return refuse(msg.str());
    }
    return report;
}

}  // namespace microsteer::coils
