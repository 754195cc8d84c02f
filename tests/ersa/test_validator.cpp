#include <gtest/gtest.h>

#include <algorithm>

#include "ersa/validator.hpp"
#include "program_builder_support.hpp"

using namespace ersa;
using namespace ersa::testing;

namespace {

int count(const std::vector<Diagnostic>& ds, const std::string& code) {
  return static_cast<int>(std::count_if(ds.begin(), ds.end(), [&](const Diagnostic& d) { return d.code == code; }));
}

const Eigen::Vector3d kLo(0, 0, 0), kHi(1, 1, 1);

}  // namespace

TEST(Validator, EpsilonBesideInputIsNondeterministic) {
  SpecBuilder b;
  auto q0 = b.state("q0"), q1 = b.state("q1"), q2 = b.state("q2");
  int s = b.input("red", {box_condition("red", kLo, kHi)});
  b.add(q0, q1, Input::epsilon(), Update::relative(offset(0, 0, 0.1)));
  b.add(q0, q2, Input::branch(s), Update::relative(offset(0, 0, 0.1)));
  auto ds = validate(b.build());
  EXPECT_EQ(count(ds, diag::kEpsilonBesideInput), 1);
  EXPECT_TRUE(has_errors(ds));
  auto it = std::find_if(ds.begin(), ds.end(), [](auto& d) { return d.code == diag::kEpsilonBesideInput; });
  EXPECT_NE(it->message.find("q0"), std::string::npos);
}

TEST(Validator, SameInputTwiceIsNondeterministic) {
  SpecBuilder b;
  auto q0 = b.state("q0"), q1 = b.state("q1"), q2 = b.state("q2");
  int s = b.input("red", {box_condition("red", kLo, kHi)});
  b.add(q0, q1, Input::branch(s), Update::relative(offset(0, 0, 0.1)));
  b.add(q0, q2, Input::branch(s), Update::relative(offset(0, 0, 0.2)));
  b.add(q0, q2, Input::no_object(), Update::relative(offset(0, 0, 0.2)));
  EXPECT_EQ(count(validate(b.build()), diag::kDuplicateInput), 1);
}

TEST(Validator, MissingStatesAndInputs) {
  SpecBuilder b;
  auto q0 = b.state("q0");
  b.add(q0, 7, Input::epsilon(), Update::relative(offset(0, 0, 0.1)));
  b.spec().transitions.back().to_ref = "nowhere";
  b.add(q0, q0, Input::branch(3), Update::relative(offset(0, 0, 0.1)));
  auto ds = validate(b.build());
  EXPECT_EQ(count(ds, diag::kMissingState), 1);
  EXPECT_EQ(count(ds, diag::kMissingInput), 1);
  auto it = std::find_if(ds.begin(), ds.end(), [](auto& d) { return d.code == diag::kMissingState; });
  EXPECT_NE(it->message.find("nowhere"), std::string::npos);

  SpecBuilder c;
  c.state("only");
  c.initial(4);
  EXPECT_EQ(count(validate(c.build()), diag::kMissingInitialState), 1);
  EXPECT_EQ(count(validate(Program(ProgramSpec{})), diag::kNoStates), 1);
}

TEST(Validator, VariableIndexOutsideRange) {
  SpecBuilder b;
  auto q0 = b.state("q0"), q1 = b.state("q1"), q2 = b.state("q2");
  b.add(q0, q1, Input::epsilon(), Update::save(0));
  b.add(q1, q2, Input::epsilon(), Update::save(2));
  auto ds = validate(b.variables(1).build());
  EXPECT_EQ(count(ds, diag::kVariableIndex), 2);
}

TEST(Validator, ObjectRelativeOnEpsilonOrS0) {
  SpecBuilder b;
  auto q0 = b.state("q0"), q1 = b.state("q1"), q2 = b.state("q2"), q3 = b.state("q3");
  int s = b.input("red", {box_condition("red", kLo, kHi)});
  b.add(q0, q1, Input::no_object(), Update::relative_to_object(offset(0, 0, 0.1)));
  b.add(q0, q2, Input::branch(s), Update::relative_to_object(offset(0, 0, 0.1)));  // fine
  b.add(q2, q3, Input::epsilon(), Update::relative_to_object(offset(0, 0, 0.1)));
  EXPECT_EQ(count(validate(b.build()), diag::kObjectRelativeWithoutObject), 2);
}

TEST(Validator, RestoreBeforeSaveThroughLoop) {
  // start -> a ; a -> b (restore 1) ; b -> c (save 1) ; c -> a (link). The first pass restores unset.
  SpecBuilder b;
  auto s = b.state("start"), a = b.state("a"), q = b.state("b"), c = b.state("c");
  b.add(s, a, Input::epsilon(), Update::absolute(pose_at(0.5, 0, 0.5)));
  b.add(a, q, Input::epsilon(), Update::restore(1));
  b.add(q, c, Input::epsilon(), Update::save(1));
  b.add(c, a, Input::epsilon(), Update::relative(offset(0, 0, 0)));
  auto ds = validate(b.variables(1).build());
  EXPECT_EQ(count(ds, diag::kRestoreBeforeSave), 1);

  // Saving before the loop fixes it even though the loop also saves.
  SpecBuilder f;
  auto s2 = f.state("start"), a2 = f.state("a"), b2 = f.state("b"), c2 = f.state("c");
  f.add(s2, a2, Input::epsilon(), Update::save(1));
  f.add(a2, b2, Input::epsilon(), Update::restore(1));
  f.add(b2, c2, Input::epsilon(), Update::save(1));
  f.add(c2, a2, Input::epsilon(), Update::relative(offset(0, 0, 0)));
  EXPECT_EQ(count(validate(f.variables(1).build()), diag::kRestoreBeforeSave), 0);
}

TEST(Validator, RestoreBeforeSaveThroughOneBranchOfTwo) {
  // observe -red-> r (save 1) -> join ; observe -blue-> j2 -> join ; join -> restore 1.
  SpecBuilder b;
  auto o = b.state("observe"), r = b.state("r"), bl = b.state("bl"), join = b.state("join"), end = b.state("end");
  int red = b.input("red", {box_condition("red", kLo, kHi)});
  int blue = b.input("blue", {box_condition("blue", kLo, kHi)});
  b.add(o, r, Input::branch(red), Update::relative(offset(0, 0, 0.1)));
  b.add(r, join, Input::epsilon(), Update::save(1));
  b.add(o, bl, Input::branch(blue), Update::relative(offset(0, 0, 0.1)));
  b.add(bl, join, Input::epsilon(), Update::relative(offset(0, 0, 0.1)));
  b.add(join, end, Input::epsilon(), Update::restore(1));
  auto ds = validate(b.variables(1).build());
  ASSERT_EQ(count(ds, diag::kRestoreBeforeSave), 1);
  auto it = std::find_if(ds.begin(), ds.end(), [](auto& d) { return d.code == diag::kRestoreBeforeSave; });
  EXPECT_NE(it->message.find("join"), std::string::npos);
  EXPECT_EQ(it->severity, Severity::Error);

  auto saved = variables_saved_on_entry(b.build());
  EXPECT_TRUE(saved[join].size() == 1 && !saved[join][0]);
}

TEST(Validator, UnreachableFinalAndUnusedVariable) {
  SpecBuilder b;
  auto q0 = b.state("q0"), q1 = b.state("q1");
  b.state("island");
  b.add(q0, q1, Input::epsilon(), Update::relative(offset(0, 0, 0.1)));
  auto ds = validate(b.variables(1).build());
  EXPECT_EQ(count(ds, diag::kUnreachableState), 1);
  EXPECT_EQ(count(ds, diag::kFinalState), 2);  // q1 and island
  EXPECT_EQ(count(ds, diag::kUnusedVariable), 1);
  EXPECT_FALSE(has_errors(ds));
}
