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

// The least-squares system currents · Mᵀ = fields, one row per measurement.
struct Measurements {
    Eigen::MatrixXd currents_A;  // n×6
    Eigen::MatrixXd fields_mT;   // n×3
};

Result<Measurements> measurementMatrices(const std::vector<CalibrationRow>& rows) {
    const std::size_t n = rows.size();
    Measurements m{Eigen::MatrixXd(static_cast<Eigen::Index>(n), kCoils),
                   Eigen::MatrixXd(static_cast<Eigen::Index>(n), 3)};
    for (std::size_t r = 0; r < n; ++r) {
        const auto row = static_cast<Eigen::Index>(r);
        for (int c = 0; c < kCoils; ++c)
            m.currents_A(row, c) = rows[r].currents_A[static_cast<std::size_t>(c)];
        m.fields_mT(row, 0) = rows[r].field_mT.x;
        m.fields_mT(row, 1) = rows[r].field_mT.y;
        m.fields_mT(row, 2) = rows[r].field_mT.z;
        if (!m.currents_A.row(row).allFinite() || !m.fields_mT.row(row).allFinite())
            return refuse("row " + std::to_string(r + 1) + " has a NaN or infinite value");
    }
    return m;
}

// The design's condition number, or why the currents cannot separate the six coils.
Result<double> designCondition(const Eigen::VectorXd& sigma, const CalibrationFitOptions& options) {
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
    return design_condition;
}

// The fitted matrix with its residuals and condition numbers, not yet judged.
FitReport fitReport(const Measurements& m, const Eigen::MatrixXd& mt, double design_condition) {
    const auto n = static_cast<double>(m.currents_A.rows());
    FitReport report;
    report.rows = static_cast<std::size_t>(m.currents_A.rows());
    report.matrix_mT_per_A = mt.transpose();
    report.design_condition_number = design_condition;
    const Eigen::MatrixXd residual = m.currents_A * mt - m.fields_mT;
    for (int a = 0; a < 3; ++a)
        report.residual_rms_mT[static_cast<std::size_t>(a)] =
            std::sqrt(residual.col(a).squaredNorm() / n);
    report.field_rms_mT = std::sqrt(m.fields_mT.squaredNorm() / n);

    const Eigen::JacobiSVD<ActuationMatrix_mT_per_A> msvd(report.matrix_mT_per_A);
    const Eigen::Vector3d ms = msvd.singularValues();
    report.condition_number = ms(2) > 0.0 ? ms(0) / ms(2) : INFINITY;
    return report;
}

// Refuses a fit whose residuals show a non-linear field or a wrong measurement, or whose
// matrix cannot reach every field direction; the message carries the fit's figures.
Result<void> judgeFit(const FitReport& report, const CalibrationFitOptions& options) {
    std::ostringstream figures;
    figures << "RMS residuals Bx " << report.residual_rms_mT[0] << ", By "
            << report.residual_rms_mT[1] << ", Bz " << report.residual_rms_mT[2]
            << " mT; RMS field " << report.field_rms_mT << " mT; condition number "
            << report.condition_number << "; " << report.rows << " rows";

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
    return {};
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
    Result<Measurements> measurements = measurementMatrices(rows);
    if (!measurements)
        return measurements.error();
    const Measurements& m = measurements.value();

    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m.currents_A,
                                                Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Result<double> design_condition = designCondition(svd.singularValues(), options);
    if (!design_condition)
        return design_condition.error();

    const Eigen::MatrixXd mt = svd.solve(m.fields_mT);  // 6×3 = Mᵀ
    FitReport report = fitReport(m, mt, design_condition.value());
    if (const Result<void> judged = judgeFit(report, options); !judged)
        return judged.error();
    return report;
}

}  // namespace microsteer::coils
