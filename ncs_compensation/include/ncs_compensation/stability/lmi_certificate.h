/**
 * @file lmi_certificate.h
 * @brief A given certificate (P_i, ε_i) of (18): reading it from YAML and checking it with Eigen.
 */
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace ncs {

class YamlReader;
struct LmiData;

/// P_i and ε_i for every mode, e.g. the paper's printed P1, P2, P3, ε1..ε3.
struct Certificate {
  std::vector<int> states;         ///< ages the P_i belong to
  std::vector<Eigen::MatrixXd> P;  ///< P_i, N×N
  Eigen::VectorXd epsilon;         ///< ε_i
};

/**
 * @brief Reads a certificate file: `modes: [{age: 1, epsilon: 0.0973, P: [[...], ...]}, ...]`
 *        (see config/paper_certificate.yaml).
 * @throws ConfigError naming file and key for missing keys, non-square P or bad values
 */
Certificate readCertificate(const YamlReader& root);

/// What checkCertificate() finds.
struct CertificateCheck {
  std::vector<double> max_eigenvalues;    ///< λ_max(M_i); (18) needs every one < 0
  std::vector<double> min_eigenvalues_P;  ///< λ_min(sym P_i); needs > 0
  std::vector<double> asymmetry;          ///< max |P_i − P_iᵀ| (0 for a symmetric P_i)
  bool satisfied = false;                 ///< every λ_max(M_i) < 0, every P_i > 0, every ε_i > 0
  /// With the given P_i but the best ε_i > 0 for each mode (λ_max(M_i) is convex in ε_i):
  std::vector<double> best_epsilon;
  std::vector<double> best_max_eigenvalues;
};

/**
 * @brief Evaluates (18) at the given (P_i, ε_i). A non-symmetric P_i is evaluated through its
 *        symmetric part (P_i + P_iᵀ)/2 and its asymmetry is reported.
 * @throws ConfigError naming @p where when the modes or sizes do not match the data
 */
CertificateCheck checkCertificate(const LmiData& data, const Certificate& certificate,
                                  const std::string& where, bool search_epsilon = false);

}  // namespace ncs
