#include "ersa/program.hpp"

namespace ersa {

Program::Program(ProgramSpec spec) : spec_(std::move(spec)), outgoing_(spec_.states.size()) {
  for (TransitionId t = 0; t < static_cast<int>(spec_.transitions.size()); ++t) {
    const StateId from = spec_.transitions[t].from;
    if (valid_state(from)) outgoing_[from].push_back(t);
  }
}

const std::vector<TransitionId>& Program::transitions_from(StateId q) const {
  static const std::vector<TransitionId> kNone;
  return valid_state(q) ? outgoing_[q] : kNone;
}

std::optional<StateId> Program::find_state(const std::string& name) const {
  for (StateId q = 0; q < static_cast<int>(spec_.states.size()); ++q)
    if (spec_.states[q].name == name) return q;
  return std::nullopt;
}

std::optional<int> Program::find_input(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(spec_.inputs.size()); ++i)
    if (spec_.inputs[i].name == name) return i;
  return std::nullopt;
}

std::string Program::describe_input(const Input& input) const {
  switch (input.kind) {
    case InputKind::Epsilon: return "epsilon";
    case InputKind::NoObject: return "s0";
    case InputKind::Branch:
      if (input.sigma >= 0 && input.sigma < static_cast<int>(spec_.inputs.size())) return spec_.inputs[input.sigma].name;
      return "sigma#" + std::to_string(input.sigma);
  }
  return "?";
}

std::string Program::describe_transition(TransitionId t) const {
  if (t < 0 || t >= static_cast<int>(spec_.transitions.size())) return "transition #" + std::to_string(t);
  const Transition& tr = spec_.transitions[t];
  auto state_name = [&](StateId q, const std::string& ref) {
    if (valid_state(q)) return spec_.states[q].name;
    return ref.empty() ? "#" + std::to_string(q) : ref;
  };
  return "transition #" + std::to_string(t) + " (" + state_name(tr.from, tr.from_ref) + " --" +
         describe_input(tr.input) + "/" + std::string(to_string(tr.update.kind)) + "--> " +
         state_name(tr.to, tr.to_ref) + ")";
}

}  // namespace ersa
