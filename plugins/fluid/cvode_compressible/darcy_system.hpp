#pragma once
// The semi-discrete Darcy system of one coupling interval (darcy_core.hpp's formulation):
// its right-hand side and analytic Jacobian on the 7-point stencil, in the scaled state
// y_c = (m_c - rho0 V_f,c(t)) / (C_f V_f,c(dt)). No SUNDIALS types: cvode_session.cpp wraps it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "grainlab/fluid/field_cells.hpp"
#include "grainlab/mesh/structured_mesh.hpp"

namespace grainlab::fluid {

struct DarcyOptions;

// Compressed sparse rows of the 7-point stencil (columns sorted), fixed for a mesh shape.
struct CsrPattern {
  std::vector<std::int64_t> row, col;  // row: n + 1 offsets; col: nnz column indices
  std::vector<std::int64_t> diag;      // position of (c, c)
  std::size_t n() const { return row.empty() ? 0 : row.size() - 1; }
  std::size_t nnz() const { return col.size(); }
  std::int64_t at(std::size_t r, std::size_t c) const;  // position of (r, c); -1 if absent
};

class DarcySystem {
 public:
  // An interior face between cells P (lower) and N (upper along its axis).
  struct Face {
    std::size_t P, N;
    double T;  // k_f A / (mu d): Darcy volume flux per Pa from P to N
    double W;  // (v_s . A)_f - swept_f / dt: solid volume flux across the moving face (m^3/s)
    std::int64_t pp, pn, np, nn;  // Jacobian positions (P,P) (P,N) (N,P) (N,N)
  };
  // A drained box face of cell P: outward Darcy flux T (p_P - p_b).
  struct Drain {
    std::size_t P;
    double T, pb;
    std::int64_t pp;
  };

  // The pattern for the mesh's shape (call once; the shape never changes).
  void build_pattern(const mesh::StructuredMesh& m);
  // Geometry and forcing of the interval [0, dt]: m already moved to its end.
  void set_interval(const mesh::StructuredMesh& m, const SolidCells& s, double dt, const DarcyOptions& o);

  // dy/dt at local time t. Returns 0, or 1 (recoverable: CVODE retries with a smaller
  // step) when a pore volume, density or value is out of range; problem() says which.
  int rhs(double t, const double* y, double* ydot);
  // The Jacobian d(dy/dt)/dy into `vals` (pattern().nnz() values).
  int jacobian(double t, const double* y, double* vals);

  // Scaled state <-> masses.
  void to_state(const std::vector<double>& mass, double* y) const;
  void to_mass(const double* y, std::vector<double>& mass) const;

  const CsrPattern& pattern() const { return pat_; }
  const std::vector<Face>& faces() const { return faces_; }
  const std::vector<double>& pore_volume_end() const { return vf1_; }
  const std::string& problem() const { return problem_; }

 private:
  // Cell pressure, density and fluid fraction at t; false (problem_ set) when out of range.
  bool cell_state(double t, const double* y);

  CsrPattern pat_;
  double dt_ = 0, rho0_ = 0, C_f_ = 0;
  std::vector<double> vf0_, vf1_, v0_, v1_;  // pore and cell volumes at the interval's ends
  std::vector<Face> faces_;
  std::vector<Drain> drains_;
  std::vector<double> p_, rho_, af_, dpdy_, r_;  // scratch per cell
  std::string problem_;
};

}  // namespace grainlab::fluid
