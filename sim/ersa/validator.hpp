// Static checks of a Program: determinism, references, variables, and "restore before save".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ersa/program.hpp"

namespace ersa {

enum class Severity { Error, Warning, Info };
std::string_view to_string(Severity s);

// Diagnostic codes (stable; documented in docs/semantics.md).
namespace diag {
inline constexpr const char* kNoStates = "no_states";
inline constexpr const char* kMissingInitialState = "missing_initial_state";
inline constexpr const char* kMissingState = "missing_state";
inline constexpr const char* kMissingInput = "missing_input";
inline constexpr const char* kEpsilonBesideInput = "nondeterministic_epsilon";
inline constexpr const char* kDuplicateInput = "nondeterministic_duplicate_input";
inline constexpr const char* kVariableIndex = "variable_index";
inline constexpr const char* kObjectRelativeWithoutObject = "object_relative_without_object";
inline constexpr const char* kRestoreBeforeSave = "restore_before_save";
inline constexpr const char* kUnreachableState = "unreachable_state";
inline constexpr const char* kFinalState = "final_state";
inline constexpr const char* kUnusedVariable = "unused_variable";
}  // namespace diag

struct Diagnostic {
  std::string code;
  Severity severity = Severity::Error;
  std::string message;
  std::optional<StateId> state;
  std::optional<TransitionId> transition;
};

std::vector<Diagnostic> validate(const Program& program);
bool has_errors(const std::vector<Diagnostic>& diagnostics);

// For each state, the set of variables (bit k-1) saved on every path from the initial state
// (forward "must" data-flow over loops and branches). Unreachable states get all bits.
std::vector<std::vector<bool>> variables_saved_on_entry(const Program& program);

}  // namespace ersa
