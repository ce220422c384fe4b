#pragma once
// Seeded generators shared by the property tests of the field-to-current path.

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <random>

#include "microsteer/core/Coils.h"

namespace microsteer::coils::testing {

// A random 3×6 matrix with condition number <= max_condition: entries N(0, 0.5) mT/A, the
// spread of gains of real, imperfect coil systems and of none in particular.
inline ActuationMatrix_mT_per_A randomWellConditionedMatrix(std::mt19937_64& rng,
                                                            double max_condition = 20.0) {
    std::normal_distribution<double> gain(0.0, 0.5);
    while (true) {
        ActuationMatrix_mT_per_A m;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 6; ++c)
                m(r, c) = gain(rng);
        const Eigen::Vector3d s = Eigen::JacobiSVD<ActuationMatrix_mT_per_A>(m).singularValues();
        if (s(0) / s(2) <= max_condition)
            return m;
    }
}

// A random direction with a magnitude spread over five decades (1e-3 .. 1e2 mT), so both
// requests far within and far beyond the limits occur.
inline FieldVector_mT randomField(std::mt19937_64& rng) {
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> decade(-3.0, 2.0);
    Eigen::Vector3d d(normal(rng), normal(rng), normal(rng));
    while (d.norm() < 1e-6)
        d = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    d = d.normalized() * std::pow(10.0, decade(rng));
    return FieldVector_mT{d.x(), d.y(), d.z()};
}

inline Eigen::Vector3d vec(const FieldVector_mT& f) {
    return Eigen::Vector3d(f.x, f.y, f.z);
}

inline Eigen::Matrix<double, 6, 1> vec(const CoilCurrents_A& i) {
    return Eigen::Map<const Eigen::Matrix<double, 6, 1>>(i.data());
}

// Angle between two vectors in radians, accurate for small angles (atan2 of |a×b| and a·b).
inline double angleBetween_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace microsteer::coils::testing
