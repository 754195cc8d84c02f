// The ERSA M = (Q, Sigma, P, D, delta, u, q_s): immutable once built.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ersa/input.hpp"
#include "ersa/update.hpp"

namespace ersa {

using StateId = int;
using TransitionId = int;

struct State {
  std::string name;
  // TCP position while the state was being programmed: the circle (link) gesture picks the
  // existing state nearest the circle's centre. Optional for hand-written programs.
  std::optional<Eigen::Vector3d> taught_position;
};

struct Transition {
  StateId from = -1;  // index into states; out of range = a reference to a missing state
  StateId to = -1;
  Input input;
  Update update;
  // The names as written in a file, kept for diagnostics when a reference does not resolve.
  std::string from_ref, to_ref;
  // The link that closes a loop rolled from two demonstrated iterations (loop_roll.hpp); only
  // marks it (DOT draws it apart): it executes like any other link.
  bool rolled_loop = false;
};

// Plain data a Program is built from (by the JSON loader, the programmer, or code).
struct ProgramSpec {
  std::string name;
  std::string description;
  std::vector<State> states;
  std::vector<BranchInput> inputs;  // Sigma without s0 (s0 is built in)
  std::vector<Transition> transitions;
  int variables = 0;  // n
  StateId initial_state = 0;
};

class Program {
 public:
  Program() = default;
  explicit Program(ProgramSpec spec);

  const ProgramSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  const std::vector<State>& states() const { return spec_.states; }
  const std::vector<BranchInput>& inputs() const { return spec_.inputs; }
  const std::vector<Transition>& transitions() const { return spec_.transitions; }
  int variables() const { return spec_.variables; }
  StateId initial_state() const { return spec_.initial_state; }

  bool valid_state(StateId q) const { return q >= 0 && q < static_cast<int>(spec_.states.size()); }
  // Transitions leaving q, in file order (the order in which inputs are tried).
  const std::vector<TransitionId>& transitions_from(StateId q) const;
  std::optional<StateId> find_state(const std::string& name) const;
  std::optional<int> find_input(const std::string& name) const;
  bool is_final(StateId q) const { return transitions_from(q).empty(); }

  std::string describe_input(const Input& input) const;
  std::string describe_transition(TransitionId t) const;

 private:
  ProgramSpec spec_;
  std::vector<std::vector<TransitionId>> outgoing_;
};

}  // namespace ersa
