// A grid point's policy: the optimal control at τ* (or at τ0, when the target is
// not reached), read as a switching structure — which bound each control sits on,
// arc by arc, and the times at which it switches. Two grid points with the same
// structure have policies that differ only in τ and the switching times, which is
// what makes recalling a policy between grid points by interpolation meaningful.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "sweeps/time_sweep.hpp"
#include "sweeps/time_sweep/polish.hpp"
#include "sweeps/time_sweep/switching_structure.hpp"

namespace attain {

// The piecewise-constant control on `intervals` intervals of [0, tau] that the
// bang-bang arcs give: each interval holds the time average of the arcs over it
// (exact for the interval that holds a switch). Every arc must be a bang arc.
std::vector<double> bang_bang_control(const std::vector<ControlArcs>& controls, const std::vector<double>& lower,
                                      const std::vector<double>& upper, double tau, int intervals);

// A bang-bang control as arcs per control ('+' upper bound, '-' lower; the times between
// them), and back: the polish's form (every control's switches merged in time order).
std::vector<ControlArcs> arcs_of(const BangBangControl& control, const std::vector<double>& lower,
                                 const std::vector<double>& upper);
BangBangControl bang_bang_of(const std::vector<ControlArcs>& controls, const std::vector<double>& lower,
                             const std::vector<double>& upper, double tau);

struct Policy {
  bool available = false;  // false: no control (every terminal problem of the point failed)
  bool reached = false;    // at τ*; otherwise the nearest approach at τ0
  // tau and the switching times are the polished and certified τ* and switching times
  // (u, phi and final_state those of the bang-bang control they give on the grid's N
  // intervals); false: the grid solution's. polish: how the point's polish ended, in words.
  bool polished = false;
  std::string polish;
  double tau = std::numeric_limits<double>::quiet_NaN();
  double phi = std::numeric_limits<double>::quiet_NaN();  // of the kept control
  int intervals = 0;
  std::vector<double> u;  // intervals × m
  std::vector<double> final_state;
  std::vector<ControlArcs> controls;
  std::vector<double> sign_agreement;  // per control: eqs. 3.2–3.3, at the bracket's unreached end

  [[nodiscard]] bool bang_bang() const;  // every arc of every control on a bound
};

// The policy of a finished sweep of `config` (at its optimal task), with the polish's τ*
// and switching times when `polish` is polished and certified (and has the structure's
// switches: the arcs are then read from the polished control).
Policy make_policy(const TimeSweepConfig& config, const SweepOutcome& outcome, const PolishResult& polish = {});

}  // namespace attain
