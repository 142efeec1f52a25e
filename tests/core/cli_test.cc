// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/cli.h"

#include <gtest/gtest.h>

#include "motionslam/core/error.h"

namespace motionslam {
namespace {

struct Argv {
  std::vector<std::string> s;
  std::vector<char*> p;
  explicit Argv(std::vector<std::string> a) : s(std::move(a)) {
    for (auto& x : s) p.push_back(x.data());
  }
  int argc() const { return static_cast<int>(p.size()); }
  char** argv() { return p.data(); }
};

ArgParser make_parser() {
  ArgParser a("prog", "[options]", "test");
  a.option("delta", "D", "step", "1");
  a.option("mode", "M", "mode", "se3");
  a.repeated("set", "K=V", "override");
  a.flag("all", "flag");
  a.positionals(1);
  return a;
}

TEST(ArgParser, ParsesAllForms) {
  ArgParser a = make_parser();
  Argv v(
      {"prog", "--delta", "2.5", "--mode=sim3", "--set", "A=1", "--set", "B=2", "--all", "in.txt"});
  ASSERT_TRUE(a.parse(v.argc(), v.argv()));
  EXPECT_DOUBLE_EQ(a.get_double("delta"), 2.5);
  EXPECT_EQ(a.get_choice("mode", {"se3", "sim3"}), "sim3");
  EXPECT_EQ(a.get_all("set").size(), 2u);
  EXPECT_TRUE(a.has("all"));
  ASSERT_EQ(a.positional().size(), 1u);
  EXPECT_EQ(a.positional()[0], "in.txt");
}

TEST(ArgParser, DefaultsAndErrors) {
  {
    ArgParser a = make_parser();
    Argv v({"prog"});
    ASSERT_TRUE(a.parse(v.argc(), v.argv()));
    EXPECT_EQ(a.get("delta"), "1");
    EXPECT_THROW(a.require("mode") == "", Error);
  }
  for (std::vector<std::string> bad : {std::vector<std::string>{"prog", "--nope"},
                                       {"prog", "--delta"},
                                       {"prog", "a", "b"},
                                       {"prog", "--delta", "1", "--delta", "2"},
                                       {"prog", "--all=3"}}) {
    ArgParser a = make_parser();
    Argv v(bad);
    EXPECT_THROW(a.parse(v.argc(), v.argv()), Error) << bad.back();
  }
  ArgParser a = make_parser();
  Argv v({"prog", "--delta", "x", "--mode", "bogus"});
  ASSERT_TRUE(a.parse(v.argc(), v.argv()));
  EXPECT_THROW(a.get_double("delta"), Error);
  EXPECT_THROW(a.get_choice("mode", {"se3"}), Error);
}

TEST(ArgParser, RunMainTurnsErrorsIntoExitCode) {
  EXPECT_EQ(run_main("p", [] { return 0; }), 0);
  EXPECT_EQ(run_main("p", []() -> int { throw Error("boom"); }), 1);
  EXPECT_EQ(run_main("p", []() -> int { throw std::runtime_error("x"); }), 1);
}

}  // namespace
}  // namespace motionslam
