// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Command-line parsing shared by the programs in apps/: `--name VALUE`, `--name=VALUE`, flags,
/// repeatable options and positional arguments, with a generated --help. Bad usage is a
/// UsageError that names the option; run_main() turns any error into one line on stderr and a
/// non-zero exit code.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "motionslam/core/error.h"

namespace motionslam {

/// The command line itself is wrong (unknown option, missing or malformed value).
class UsageError : public Error {
 public:
  using Error::Error;
};

class ArgParser {
 public:
  ArgParser(std::string program, std::string usage, std::string description);

  /// An option taking a value. `def` is shown in --help and returned when absent ("" = none).
  void option(const std::string& name, const std::string& value_name, const std::string& help,
              const std::string& def = "");
  /// An option that may be given several times (e.g. --set K=V).
  void repeated(const std::string& name, const std::string& value_name, const std::string& help);
  /// A flag without value.
  void flag(const std::string& name, const std::string& help);
  /// Allows up to `max` positional arguments, described in the usage line.
  void positionals(size_t max) { max_positionals_ = max; }

  /// Parses argv. Throws UsageError for an unknown option, a missing value, too many positionals.
  /// Returns false when --help was given (the help text is then on stdout).
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;         ///< given on the command line
  std::string get(const std::string& name) const;  ///< value, or the default
  /// The value as a number; UsageError naming the option when it is not one (or outside [lo, hi]).
  double get_double(const std::string& name, double lo = -1e300, double hi = 1e300) const;
  long long get_int(const std::string& name, long long lo = -(1LL << 62),
                    long long hi = 1LL << 62) const;
  /// The value, which must be one of `choices`.
  std::string get_choice(const std::string& name, const std::vector<std::string>& choices) const;
  /// The value, which must be given (UsageError otherwise).
  std::string require(const std::string& name) const;
  const std::vector<std::string>& get_all(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }
  std::string help() const;

 private:
  struct Spec {
    std::string value_name, help, def;
    bool takes_value = true, repeated = false;
  };
  std::string program_, usage_, description_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
  size_t max_positionals_ = 0;
};

/// Runs `body`; for an exception prints "<program>: error: <message>" as one line on stderr (line
/// breaks in the message become spaces) and returns `usage_status` for a UsageError, 1 for any
/// other error; else returns what body returns.
int run_main(const std::string& program, const std::function<int()>& body, int usage_status = 1);

/// Returns when the process gets SIGINT or SIGTERM (handlers installed here) or, with
/// `duration_s` > 0, when that many seconds have passed; true for a signal. For programs that
/// serve until stopped (rgbd_slam --viewer-hold, viewer).
bool wait_for_interrupt(double duration_s = 0);

}  // namespace motionslam
