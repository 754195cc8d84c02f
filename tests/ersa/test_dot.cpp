// The program diagram (ersa/dot.hpp) on the shipped reference program: the paper's pseudocode
// labels, the input on its own line, a move's tool only where it changes (the tool on entry being
// a fixed point over the graph), links vs gripper toggles, and a state entered both open and closed.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include "ersa/dot.hpp"
#include "ersa/program_json.hpp"

namespace ersa {
namespace {

Program shipped() {
  auto p = load_program_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/programs/dip_or_place.json");
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}

// The label of the edge "sF -> sT" (the first one), unescaped as DOT shows it.
std::string label(const std::string& dot, int from, int to) {
  const std::string edge = "  s" + std::to_string(from) + " -> s" + std::to_string(to) + " [label=\"";
  const auto at = dot.find(edge);
  if (at == std::string::npos) return "<no edge>";
  const auto start = at + edge.size();
  return dot.substr(start, dot.find("\", color=", start) - start);
}

}  // namespace

TEST(Dot, LabelsAreThePapersPseudocodeWithTheToolOnlyWhereItChanges) {
  const Program p = shipped();
  const std::string dot = program_to_dot(p);
  auto id = [&](const char* name) { return int(*p.find_state(name)); };
  EXPECT_EQ(label(dot, id("start"), id("observe")), "p <- (0.500, 0.050, 0.500) [open]") << "nothing enters start: its tool is unknown";
  EXPECT_EQ(label(dot, id("observe"), id("dip_above")), "dip_object:\\np <- p_b * (0.000, 0.000, 0.105)") << "the input on a line of its own";
  EXPECT_EQ(label(dot, id("dip_above"), id("dip_at")), "p <- p * (0.000, 0.000, 0.100)");
  EXPECT_EQ(label(dot, id("dip_at"), id("dip_closed")), "gripper closed");
  EXPECT_EQ(label(dot, id("dip_closed"), id("dip_saved")), "d1 <- p");
  EXPECT_EQ(label(dot, id("dip_saved"), id("dip_lifted")), "p <- p * (0.000, 0.000, -0.150)") << "a save passes the closed tool on";
  EXPECT_EQ(label(dot, id("dip_via"), id("dip_restored")), "p <- d1");
  EXPECT_EQ(label(dot, id("dip_restored"), id("dip_released")), "gripper open") << "after a restore the tool is unknown";
  EXPECT_EQ(label(dot, id("dip_home"), id("observe")), "link");
  EXPECT_NE(dot.find("s" + std::to_string(id("dip_home")) + " -> s" + std::to_string(id("observe")) + " [label=\"link\", color=\"#2b5fd9\", fontcolor=\"#2b5fd9\", style=dashed];"),
            std::string::npos);
  EXPECT_EQ(label(dot, id("cross_next"), id("cross_check")), "link");
  EXPECT_EQ(dot.find("[closed]"), std::string::npos) << "every closed move follows a gripper close:\n" << dot;
}

TEST(Dot, AStateEnteredOpenAndClosedWritesTheToolOfItsMoves) {
  ProgramSpec s = shipped().spec();
  const Program ref(s);
  // A second way into dip_lifted, straight from observe with the gripper open: the tool on entry
  // to dip_lifted is no longer known, so its move out names its tool.
  Transition t = ref.transitions()[0];  // start -> observe, absolute, open
  t.from = *ref.find_state("observe");
  t.to = *ref.find_state("dip_lifted");
  t.input = ref.transitions()[1].input;  // dip_object, as the branch to dip_above: no matter here
  s.transitions.push_back(t);
  const std::string dot = program_to_dot(Program(s));
  EXPECT_EQ(label(dot, *ref.find_state("dip_lifted"), *ref.find_state("dip_over_container")), "p <- (0.350, 0.400, 0.250) [closed]");
  EXPECT_EQ(label(dot, *ref.find_state("dip_over_container"), *ref.find_state("dip_in_container")), "p <- (0.350, 0.400, 0.095)");
}

}  // namespace ersa
