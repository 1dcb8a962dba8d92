#include "ncs_compensation/stability/csdp_solver.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <tuple>

#include <unistd.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

extern "C" {
#include <csdp/declarations.h>
}

namespace ncs {
namespace {

template <typename T>
T* allocate(size_t count) {
  // CSDP frees with free() and indexes from 1: allocate with calloc, one spare element.
  T* p = static_cast<T*>(std::calloc(count + 1, sizeof(T)));
  if (!p) {
    std::fprintf(stderr, "out of memory building the CSDP problem\n");
    _exit(205);
  }
  return p;
}

void writeParameters(const SdpSettings& s) {
  // Every parameter explicitly, so nothing depends on CSDP's defaults changing.
  FILE* f = std::fopen("param.csdp", "w");
  if (!f) throw SolverError("cannot write param.csdp in the solver's directory");
  std::fprintf(f,
               "axtol=%.17g\natytol=%.17g\nobjtol=%.17g\npinftol=1.0e8\ndinftol=1.0e8\nmaxiter=%d\n"
               "minstepfrac=0.90\nmaxstepfrac=0.97\nminstepp=1.0e-8\nminstepd=1.0e-8\nusexzgap=1\n"
               "tweakgap=0\naffine=0\nprintlevel=1\nperturbobj=1\nfastmode=0\n",
               s.tolerance, s.tolerance, s.tolerance, s.max_iterations);
  std::fclose(f);
}

/// Runs in the child: builds CSDP's structures, solves, serializes (code, pobj, dobj, y).
std::string solveInChild(const SdpProblem& p, const SdpSettings& settings) {
  writeParameters(settings);
  const int nblocks = static_cast<int>(p.blocks.size()), k = p.variables();
  int n = 0;
  blockmatrix C;
  C.nblocks = nblocks;
  C.blocks = allocate<blockrec>(static_cast<size_t>(nblocks));
  for (int b = 0; b < nblocks; ++b) {
    const int size = p.blocks[static_cast<size_t>(b)].size;
    n += size;
    blockrec& rec = C.blocks[b + 1];
    rec.blocksize = size;
    if (p.blocks[static_cast<size_t>(b)].kind == SdpBlockKind::kDiagonal) {
      rec.blockcategory = DIAG;
      rec.data.vec = allocate<double>(static_cast<size_t>(size));
    } else {
      rec.blockcategory = MATRIX;
      rec.data.mat = allocate<double>(static_cast<size_t>(size) * static_cast<size_t>(size));
    }
  }
  for (const SdpEntry& e : p.C) {
    blockrec& rec = C.blocks[e.block + 1];
    if (rec.blockcategory == DIAG) {
      rec.data.vec[e.i + 1] += e.value;
    } else {
      const int s = rec.blocksize;
      rec.data.mat[ijtok(e.i + 1, e.j + 1, s)] += e.value;
      if (e.i != e.j) rec.data.mat[ijtok(e.j + 1, e.i + 1, s)] += e.value;
    }
  }
  double* a = allocate<double>(static_cast<size_t>(k));
  constraintmatrix* constraints = allocate<constraintmatrix>(static_cast<size_t>(k));
  for (int v = 0; v < k; ++v) {
    a[v + 1] = p.objective(v);
    constraints[v + 1].blocks = nullptr;
    // One sparseblock per block the variable touches, entries 1-based.
    for (int b = nblocks - 1; b >= 0; --b) {
      int count = 0;
      for (const SdpEntry& e : p.A[static_cast<size_t>(v)]) count += e.block == b;
      if (count == 0) continue;
      sparseblock* sb = allocate<sparseblock>(1);
      sb->blocknum = b + 1;
      sb->blocksize = p.blocks[static_cast<size_t>(b)].size;
      sb->constraintnum = v + 1;
      sb->numentries = count;
      sb->entries = allocate<double>(static_cast<size_t>(count));
      sb->iindices = allocate<int>(static_cast<size_t>(count));
      sb->jindices = allocate<int>(static_cast<size_t>(count));
      int idx = 1;
      for (const SdpEntry& e : p.A[static_cast<size_t>(v)]) {
        if (e.block != b) continue;
        sb->iindices[idx] = e.i + 1;
        sb->jindices[idx] = e.j + 1;
        sb->entries[idx] = e.value;
        ++idx;
      }
      sb->next = constraints[v + 1].blocks;
      sb->nextbyblock = nullptr;
      constraints[v + 1].blocks = sb;
    }
  }
  blockmatrix X, Z;
  double* y = nullptr;
  double pobj = 0.0, dobj = 0.0;
  initsoln(n, k, C, a, constraints, &X, &y, &Z);
  const int32_t code = easy_sdp(n, k, C, a, constraints, 0.0, &X, &y, &Z, &pobj, &dobj);
  std::string out(sizeof(code) + 2 * sizeof(double) + static_cast<size_t>(k) * sizeof(double),
                  '\0');
  char* w = &out[0];
  std::memcpy(w, &code, sizeof(code));
  std::memcpy(w + sizeof(code), &pobj, sizeof(double));
  std::memcpy(w + sizeof(code) + sizeof(double), &dobj, sizeof(double));
  std::memcpy(w + sizeof(code) + 2 * sizeof(double), y + 1,
              static_cast<size_t>(k) * sizeof(double));
  // No free_prob(): the process ends right after, and the kernel reclaims everything at once.
  return out;
}

std::string explainCsdpExit(int code) {
  if (code == 205) return "CSDP: storage allocation failed";
  if (code == 206)
    return "CSDP: invalid problem data (empty constraint, bad block size or asymmetric C)";
  return "";
}

}  // namespace

void SdpProblem::validate() const {
  const std::string where = "SDP data";
  if (blocks.empty()) throw ConfigError(where + ".blocks", "[]", "need at least one block");
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].size <= 0) {
      throw ConfigError(where + ".blocks[" + std::to_string(b) + "]",
                        std::to_string(blocks[b].size), "block sizes must be >= 1");
    }
  }
  if (A.empty()) throw ConfigError(where + ".A", "0 variables", "need at least one variable");
  if (objective.size() != static_cast<Eigen::Index>(A.size()) || !objective.allFinite()) {
    throw ConfigError(
        where + ".objective", std::to_string(objective.size()) + " entries",
        "need one finite objective coefficient per variable (" + std::to_string(A.size()) + ")");
  }
  auto check = [&](const SdpEntry& e, const std::string& at) {
    if (e.block < 0 || e.block >= static_cast<int>(blocks.size())) {
      throw ConfigError(at, "block " + std::to_string(e.block), "is not a block of the problem");
    }
    const SdpBlockShape& shape = blocks[static_cast<size_t>(e.block)];
    if (e.i < 0 || e.i > e.j || e.j >= shape.size) {
      throw ConfigError(
          at, "(" + std::to_string(e.i) + ", " + std::to_string(e.j) + ")",
          "entries must satisfy 0 <= i <= j < block size " + std::to_string(shape.size));
    }
    if (shape.kind == SdpBlockKind::kDiagonal && e.i != e.j) {
      throw ConfigError(at, "(" + std::to_string(e.i) + ", " + std::to_string(e.j) + ")",
                        "a diagonal block has only (i, i) entries");
    }
    if (!std::isfinite(e.value))
      throw ConfigError(at, formatDouble(e.value), "entries must be finite");
  };
  for (size_t v = 0; v < A.size(); ++v) {
    const std::string at = where + ".A[" + std::to_string(v) + "]";
    // CSDP exit()s on an empty constraint: a variable that appears nowhere is a modelling error.
    if (A[v].empty())
      throw ConfigError(at, "(no entries)", "every variable must appear in some block");
    std::set<std::tuple<int, int, int>> seen;
    for (const SdpEntry& e : A[v]) {
      check(e, at);
      if (!seen.insert({e.block, e.i, e.j}).second) {
        throw ConfigError(at,
                          "(" + std::to_string(e.i) + ", " + std::to_string(e.j) + ") of block " +
                              std::to_string(e.block),
                          "each entry may appear once");
      }
    }
  }
  for (const SdpEntry& e : C) check(e, where + ".C");
}

std::string csdpReturnCodeText(int code) {
  switch (code) {
    case 0:
      return "success";
    case 1:
      return "primal infeasible";
    case 2:
      return "dual infeasible";
    case 3:
      return "partial success (reduced accuracy)";
    case 4:
      return "maximum iterations reached";
    case 5:
      return "stuck at the edge of primal feasibility";
    case 6:
      return "stuck at the edge of dual feasibility";
    case 7:
      return "lack of progress";
    case 8:
      return "X, Z or O singular";
    case 9:
      return "NaN or Inf detected";
    default:
      return "unknown return code";
  }
}

std::string csdpVersion() {
  return NCS_CSDP_VERSION;
}  // from dpkg (CMakeLists.txt)

SdpSolution solveSdp(const SdpProblem& problem, const SdpSettings& settings) {
  if (settings.check_input) problem.validate();
  IsolatedOptions options;
  options.timeout_s = settings.timeout_s;
  options.explain_exit = explainCsdpExit;
  const IsolatedOutcome outcome = runIsolated(
      "CSDP solve (" + std::to_string(problem.variables()) + " variables)",
      [&](const std::string&) { return solveInChild(problem, settings); }, options);
  const size_t k = static_cast<size_t>(problem.variables());
  const size_t expected = sizeof(int32_t) + 2 * sizeof(double) + k * sizeof(double);
  if (outcome.payload.size() != expected) {
    throw SolverError("CSDP solve: the solver process returned " +
                      std::to_string(outcome.payload.size()) + " bytes, expected " +
                      std::to_string(expected));
  }
  SdpSolution s;
  int32_t code = 0;
  const char* r = outcome.payload.data();
  std::memcpy(&code, r, sizeof(code));
  std::memcpy(&s.primal_objective, r + sizeof(code), sizeof(double));
  std::memcpy(&s.dual_objective, r + sizeof(code) + sizeof(double), sizeof(double));
  s.y.resize(static_cast<Eigen::Index>(k));
  std::memcpy(s.y.data(), r + sizeof(code) + 2 * sizeof(double), k * sizeof(double));
  s.code = code;
  s.seconds = outcome.seconds;
  s.log = outcome.log;
  if (code != 0 && code != 3) {
    throw SolverError("CSDP returned code " + std::to_string(code) + " (" +
                      csdpReturnCodeText(code) + ") after " + formatDouble(outcome.seconds) +
                      " s; no usable solution");
  }
  return s;
}

}  // namespace ncs
