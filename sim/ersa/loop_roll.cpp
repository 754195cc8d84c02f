#include "ersa/loop_roll.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace ersa {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

double bearing_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0));
}

std::optional<std::string> region_mismatch(const AcceptanceRegion& a, const AcceptanceRegion& b,
                                           const LoopRollConfig& config) {
  const auto* ca = std::get_if<ConeRegion>(&a);
  const auto* cb = std::get_if<ConeRegion>(&b);
  if (ca && cb) {
    const double angle = bearing_angle(ca->bearing_camera, cb->bearing_camera);
    if (angle > config.bearing_tolerance_rad)
      return "cone bearings " + number(angle) + " rad apart (tolerance " + number(config.bearing_tolerance_rad) + ")";
    return std::nullopt;
  }
  const auto* ba = std::get_if<WorldBoxRegion>(&a);
  const auto* bb = std::get_if<WorldBoxRegion>(&b);
  if (ba && bb) {
    const double d = std::max((ba->min_world - bb->min_world).norm(), (ba->max_world - bb->max_world).norm());
    if (d > config.translation_tolerance_m)
      return "world boxes " + number(d) + " m apart (tolerance " + number(config.translation_tolerance_m) + ")";
    return std::nullopt;
  }
  return std::string("a cone and a world box");
}

std::optional<std::string> input_mismatch(const Program& p, const Input& a, const Input& b,
                                          const LoopRollConfig& config) {
  if (a.kind != b.kind) return "inputs " + p.describe_input(a) + " and " + p.describe_input(b);
  if (a.kind != InputKind::Branch || a.sigma == b.sigma) return std::nullopt;
  const int n = static_cast<int>(p.inputs().size());
  if (a.sigma < 0 || a.sigma >= n || b.sigma < 0 || b.sigma >= n) return std::string("an input that does not exist");
  const BranchInput& sa = p.inputs()[static_cast<std::size_t>(a.sigma)];
  const BranchInput& sb = p.inputs()[static_cast<std::size_t>(b.sigma)];
  if (sa.conditions.size() != sb.conditions.size())
    return "inputs " + sa.name + " and " + sb.name + " with different numbers of objects";
  for (std::size_t i = 0; i < sa.conditions.size(); ++i) {
    if (sa.conditions[i].object_class != sb.conditions[i].object_class)
      return "inputs " + sa.name + " and " + sb.name + " see object classes " + sa.conditions[i].object_class + " and " +
             sb.conditions[i].object_class;
    if (auto why = region_mismatch(sa.conditions[i].region, sb.conditions[i].region, config))
      return "inputs " + sa.name + " and " + sb.name + ": " + *why;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> correspondence_mismatch(const Program& p, TransitionId a, TransitionId b,
                                                   const LoopRollConfig& config) {
  const int n = static_cast<int>(p.transitions().size());
  if (a < 0 || a >= n || b < 0 || b >= n) return std::string("a transition that does not exist");
  const Transition& ta = p.transitions()[static_cast<std::size_t>(a)];
  const Transition& tb = p.transitions()[static_cast<std::size_t>(b)];
  const Update& ua = ta.update;
  const Update& ub = tb.update;
  if (ua.kind != ub.kind)
    return "updates " + std::string(to_string(ua.kind)) + " and " + std::string(to_string(ub.kind));
  if (auto why = input_mismatch(p, ta.input, tb.input, config)) return why;
  switch (ua.kind) {
    case UpdateKind::Save:
    case UpdateKind::Restore:
      if (ua.variable != ub.variable)
        return std::string(to_string(ua.kind)) + " of pose variables " + std::to_string(ua.variable) + " and " +
               std::to_string(ub.variable);
      return std::nullopt;
    case UpdateKind::Absolute:
      // Absolute targets are not compared (the issue: "absolute targets excepted"); the tool is.
      if (ua.p_bar.tool != ub.p_bar.tool) return std::string("absolute moves with different tool states");
      return std::nullopt;
    case UpdateKind::Relative:
    case UpdateKind::RelativeToObject: {
      if (ua.p_bar.tool != ub.p_bar.tool) return std::string("moves with different tool states");
      const double dp = translation_distance(ua.p_bar.X_world_tcp, ub.p_bar.X_world_tcp);
      if (dp > config.translation_tolerance_m)
        return std::string(to_string(ua.kind)) + " moves " + number(dp) + " m apart (tolerance " +
               number(config.translation_tolerance_m) + ")";
      const double dr = rotation_distance(ua.p_bar.X_world_tcp, ub.p_bar.X_world_tcp);
      if (dr > config.rotation_tolerance_rad)
        return std::string(to_string(ua.kind)) + " moves turned " + number(dr) + " rad apart (tolerance " +
               number(config.rotation_tolerance_rad) + ")";
      return std::nullopt;
    }
  }
  return std::string("unknown update kind");
}

namespace {

// The two iterations of k transitions at the end of `demo`, if they are a loop that can be rolled.
std::optional<LoopCandidate> candidate_of(const Program& p, const std::vector<TransitionId>& demo, int k,
                                          const LoopRollConfig& config) {
  const int m = static_cast<int>(demo.size());
  const int n = static_cast<int>(p.transitions().size());
  LoopCandidate c;
  c.k = k;
  for (int i = m - 2 * k; i < m; ++i) {
    const TransitionId t = demo[static_cast<std::size_t>(i)];
    if (t < 0 || t >= n) return std::nullopt;
    (i < m - k ? c.first : c.second).push_back(t);
  }
  // Correspondence first: it fails fast for most k (the structure below looks at every transition).
  const auto& ts = p.transitions();
  bool needs_input = false;
  for (int i = 0; i < k; ++i) {
    if (correspondence_mismatch(p, c.first[static_cast<std::size_t>(i)], c.second[static_cast<std::size_t>(i)], config))
      return std::nullopt;
    needs_input = needs_input || ts[static_cast<std::size_t>(c.first[static_cast<std::size_t>(i)])].input.kind != InputKind::Epsilon;
  }
  if (config.require_input && !needs_input) return std::nullopt;
  // A chain: each transition starts where the one before it ended.
  c.states.push_back(ts[static_cast<std::size_t>(c.first.front())].from);
  for (const auto& iteration : {c.first, c.second})
    for (TransitionId t : iteration) {
      if (ts[static_cast<std::size_t>(t)].from != c.states.back()) return std::nullopt;
      c.states.push_back(ts[static_cast<std::size_t>(t)].to);
    }
  for (StateId q : c.states)
    if (!p.valid_state(q)) return std::nullopt;
  // Distinct states: a link inside the demonstration is not a body taught twice.
  if (std::set<StateId>(c.states.begin(), c.states.end()).size() != c.states.size()) return std::nullopt;
  // Rolling loses nothing: the states from where the second iteration began to where it ended
  // have no other outgoing transitions than its own (else a branch taught there only would be
  // lost; the correspondence would be partial), and the removed ones no other incoming.
  for (int i = 0; i <= k; ++i) {
    const StateId q = c.states[static_cast<std::size_t>(k + i)];
    const auto& out = p.transitions_from(q);
    if (i < k ? (out.size() != 1 || out.front() != c.second[static_cast<std::size_t>(i)]) : !out.empty())
      return std::nullopt;
    if (i == 0) continue;
    if (q == p.initial_state()) return std::nullopt;
    for (TransitionId t = 0; t < n; ++t)
      if (ts[static_cast<std::size_t>(t)].to == q && t != c.second[static_cast<std::size_t>(i - 1)]) return std::nullopt;
  }
  return c;
}

}  // namespace

std::optional<LoopCandidate> find_loop(const Program& program, const std::vector<TransitionId>& demonstrated,
                                       const LoopRollConfig& config) {
  if (!config.detect) return std::nullopt;
  // The largest body first: it starts the loop where the demonstration began the earliest.
  for (int k = static_cast<int>(demonstrated.size()) / 2; k >= 1; --k)
    if (auto c = candidate_of(program, demonstrated, k, config)) return c;
  return std::nullopt;
}

RolledLoop roll_loop(const ProgramSpec& spec, const LoopCandidate& c, ToolState tool_at_first_end,
                     const std::vector<int>& inputs_in_use) {
  RolledLoop r;
  const std::set<StateId> removed_states(c.states.begin() + c.k + 1, c.states.end());
  const std::set<TransitionId> removed_transitions(c.second.begin(), c.second.end());

  // Sigma the removed transitions used and nothing else uses any more.
  std::set<int> used(inputs_in_use.begin(), inputs_in_use.end()), orphans;
  for (TransitionId t = 0; t < static_cast<TransitionId>(spec.transitions.size()); ++t) {
    const Input& in = spec.transitions[static_cast<std::size_t>(t)].input;
    if (in.kind != InputKind::Branch) continue;
    (removed_transitions.count(t) ? orphans : used).insert(in.sigma);
  }
  r.input_map.assign(spec.inputs.size(), -1);
  r.state_map.assign(spec.states.size(), -1);

  r.spec.name = spec.name;
  r.spec.description = spec.description;
  r.spec.variables = spec.variables;
  for (int i = 0; i < static_cast<int>(spec.inputs.size()); ++i) {
    if (orphans.count(i) && !used.count(i)) continue;
    r.input_map[static_cast<std::size_t>(i)] = static_cast<int>(r.spec.inputs.size());
    r.spec.inputs.push_back(spec.inputs[static_cast<std::size_t>(i)]);
  }
  for (StateId q = 0; q < static_cast<StateId>(spec.states.size()); ++q) {
    if (removed_states.count(q)) continue;
    r.state_map[static_cast<std::size_t>(q)] = static_cast<StateId>(r.spec.states.size());
    r.spec.states.push_back(spec.states[static_cast<std::size_t>(q)]);
  }
  auto map_state = [&](StateId q) {
    return q >= 0 && q < static_cast<StateId>(r.state_map.size()) ? r.state_map[static_cast<std::size_t>(q)] : q;
  };
  r.spec.initial_state = map_state(spec.initial_state);
  for (TransitionId t = 0; t < static_cast<TransitionId>(spec.transitions.size()); ++t) {
    if (removed_transitions.count(t)) continue;
    Transition tr = spec.transitions[static_cast<std::size_t>(t)];
    tr.from = map_state(tr.from);
    tr.to = map_state(tr.to);
    if (tr.input.kind == InputKind::Branch && tr.input.sigma >= 0 && tr.input.sigma < static_cast<int>(r.input_map.size()))
      tr.input.sigma = r.input_map[static_cast<std::size_t>(tr.input.sigma)];
    r.spec.transitions.push_back(std::move(tr));
  }
  // The link that closes the loop: in execution it moves nothing, like the circle's link.
  Transition link;
  link.from = map_state(c.first_end());
  link.to = map_state(c.loop_start());
  link.input = Input::epsilon();
  link.update = Update::tool(tool_at_first_end);
  link.from_ref = r.spec.states[static_cast<std::size_t>(link.from)].name;
  link.to_ref = r.spec.states[static_cast<std::size_t>(link.to)].name;
  link.rolled_loop = true;
  r.spec.transitions.push_back(std::move(link));
  r.link = static_cast<TransitionId>(r.spec.transitions.size() - 1);
  return r;
}

}  // namespace ersa
