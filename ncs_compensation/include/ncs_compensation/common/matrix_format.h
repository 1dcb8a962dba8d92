/**
 * @file matrix_format.h
 * @brief Small formatting and norm helpers shared by validation messages and writers.
 */
#pragma once

#include <Eigen/Dense>
#include <string>

namespace ncs {

/// "3x2" for a 3-by-2 matrix.
std::string shapeString(const Eigen::MatrixXd& m);
/// "[[1, 2], [3, 4]]" with full precision (%.17g), as YAML would accept it back.
std::string matrixString(const Eigen::MatrixXd& m);
/// "[1, 2, 3]".
std::string vectorString(const Eigen::VectorXd& v);
/// Shortest round-trip decimal representation of a double ("0.1", "1e-09", "nan", "inf").
std::string formatDouble(double value);
/// Largest singular value.
double spectralNorm(const Eigen::MatrixXd& m);
/// Largest absolute eigenvalue.
double spectralRadius(const Eigen::MatrixXd& m);
/**
 * @brief Refuses a matrix that is not square, symmetric (to 1e-12 relative) with finite entries,
 *        and positive semidefinite (smallest eigenvalue ≥ −1e-12), or definite when @p definite.
 * @throws ConfigError naming @p where, the matrix and the rule
 */
void requireSymmetricSemidefinite(const Eigen::MatrixXd& m, const std::string& where,
                                  bool definite = false);

}  // namespace ncs
