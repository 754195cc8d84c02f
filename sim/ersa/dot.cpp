#include "ersa/dot.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace ersa {

const char* update_colour(UpdateKind kind) {
  // Fig. 2: object-relative red, save cyan, absolute green, restore magenta, relative blue.
  switch (kind) {
    case UpdateKind::Absolute: return "#2e9e3e";
    case UpdateKind::Relative: return "#2b5fd9";
    case UpdateKind::RelativeToObject: return "#d62728";
    case UpdateKind::Save: return "#17becf";
    case UpdateKind::Restore: return "#c41fc4";
  }
  return "black";
}

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') {  // a line break in a label (DOT's \n)
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", std::abs(v) < 5e-4 ? 0.0 : v);
  return buf;
}

// In the paper's pseudocode (Fig. 2: "d <- p"). A move's tool state is written only where it is
// not the one the state was entered with (when every incoming move agrees on that), so a label is
// short and the gripper's changes stand out.
std::string update_label(const Program& p, const Transition& t, ToolState tool_before_known, bool tool_known) {
  const Update& u = t.update;
  const auto& X = u.p_bar.X_world_tcp;
  const Eigen::Vector3d x = X.translation();
  const std::string xyz = "(" + fmt(x.x()) + ", " + fmt(x.y()) + ", " + fmt(x.z()) + ")";
  const std::string tool_name = std::string(to_string(u.p_bar.tool));
  const std::string tool = tool_known && u.p_bar.tool == tool_before_known ? "" : " [" + tool_name + "]";
  switch (u.kind) {
    case UpdateKind::Absolute: return "p <- " + xyz + tool;
    case UpdateKind::Relative:
      if (u.is_identity_relative()) {
        if (tool_known && u.p_bar.tool == tool_before_known) return "link";
        return "gripper " + tool_name;
      }
      return "p <- p * " + xyz + tool;
    case UpdateKind::RelativeToObject: return "p <- p_b * " + xyz + tool;
    case UpdateKind::Save: return "d" + std::to_string(u.variable) + " <- p";
    case UpdateKind::Restore: return "p <- d" + std::to_string(u.variable);
  }
  return "?";
}

}  // namespace

std::string program_to_dot(const Program& p) {
  std::ostringstream o;
  o << "digraph \"" << escape(p.name().empty() ? "ersa" : p.name()) << "\" {\n";
  o << "  rankdir=LR;\n  node [shape=circle, fontname=\"Helvetica\", fontsize=11];\n";
  o << "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  o << "  __start [shape=point, width=0.08];\n";
  for (StateId q = 0; q < static_cast<StateId>(p.states().size()); ++q) {
    o << "  s" << q << " [label=\"" << escape(p.states()[q].name) << "\"";
    if (p.is_final(q)) o << ", shape=doublecircle";
    o << "];\n";
  }
  if (p.valid_state(p.initial_state())) o << "  __start -> s" << p.initial_state() << ";\n";

  // Tool state on entry to each state, where every way in agrees (to tell a link from a gripper
  // toggle, which are both identity relative updates, and to write a move's tool only where it
  // changes). A fixed point over the graph: a save passes its state's tool on, a restore makes it
  // unknown (the pose variable's tool depends on the path), every other update sets p_bar's tool.
  enum Tool : unsigned char { kNone, kOpen, kClosed, kMixed };
  const auto& ts = p.transitions();
  std::vector<unsigned char> tool_in(p.states().size(), kNone);
  for (bool changed = true; changed;) {
    changed = false;
    for (const Transition& t : ts) {
      if (!p.valid_state(t.from) || !p.valid_state(t.to)) continue;
      unsigned char out = t.update.kind == UpdateKind::Save      ? tool_in[std::size_t(t.from)]
                          : t.update.kind == UpdateKind::Restore ? kMixed
                          : t.update.p_bar.tool == ToolState::Open ? kOpen
                                                                   : kClosed;
      unsigned char& in = tool_in[std::size_t(t.to)];
      const unsigned char merged = out == kNone ? in : in == kNone ? out : in == out ? in : kMixed;
      if (merged != in) in = merged, changed = true;  // each state changes at most twice
    }
  }
  for (TransitionId id = 0; id < static_cast<TransitionId>(ts.size()); ++id) {
    const Transition& t = ts[id];
    if (!p.valid_state(t.from) || !p.valid_state(t.to)) continue;
    const unsigned char before = tool_in[std::size_t(t.from)];
    const bool tool_known = before == kOpen || before == kClosed;
    const ToolState tool_before = before == kClosed ? ToolState::Closed : ToolState::Open;
    // A loop rolled from two demonstrated iterations closes with a link; say so, and draw it bold,
    // so a reader sees which cycle the system made rather than the operator's circle.
    std::string label = update_label(p, t, tool_before, tool_known);
    if (t.rolled_loop) label = t.update.is_identity_relative() ? "rolled loop" : label + " (rolled loop)";
    // Fig. 2's "sigma:" prefix, on a line of its own so a branch's first edge stays narrow.
    if (t.input.kind != InputKind::Epsilon) label = p.describe_input(t.input) + ":\n" + label;
    const bool link = label.size() >= 4 && label.compare(label.size() - 4, 4, "link") == 0;
    const char* style = t.rolled_loop ? ", style=\"dashed,bold\", penwidth=2" : link ? ", style=dashed" : "";
    o << "  s" << t.from << " -> s" << t.to << " [label=\"" << escape(label) << "\", color=\"" << update_colour(t.update.kind)
      << "\", fontcolor=\"" << update_colour(t.update.kind) << "\"" << style << "];\n";
  }
  o << "}\n";
  return o.str();
}

}  // namespace ersa
