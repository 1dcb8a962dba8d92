/**
 * @file lmi_reference.h
 * @brief (18) itself as an SDP in (P_i, ε_i): the matrix M_i, the margin SDP of t* (eq. (18) and
 *        its normalization in lmi_condition.h), the decoding of its point and its solve, kept as
 *        the reference the compact and reduced forms are tested against.
 */
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "ncs_compensation/stability/csdp_solver.h"
#include "ncs_compensation/stability/lmi_certificate.h"

namespace ncs {

struct LmiData;
struct LmiSolution;
struct LmiVerdictOptions;

/// M_i of (18) for mode index @p i (symmetric when the P_j are).
Eigen::MatrixXd lmiMatrix(const LmiData& data, int i, const std::vector<Eigen::MatrixXd>& P,
                          double epsilon);

/// The SDP of t*, in CSDP's LMI form (variables t, ε_1..ε_s, the P_j entries but P_1(0,0)).
SdpProblem buildMarginSdp(const LmiData& data);
/// Inverse of buildMarginSdp()'s variable layout: t, and the (P_j, ε_j) of a point y.
Certificate decodeMarginPoint(const LmiData& data, const Eigen::VectorXd& y, double* t);

/**
 * @brief solveLmiMargin() with (18) itself: kFeasible only when the returned point verifies
 *        (checkCertificate); margin and lower_bound are t*.
 * @throws SolverError from solveSdp()
 */
LmiSolution solveReferenceMargin(const LmiData& data, const SdpSettings& settings,
                                 const LmiVerdictOptions& verdict);

}  // namespace ncs
