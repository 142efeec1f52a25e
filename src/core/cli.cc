// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/cli.h"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"

namespace motionslam {

ArgParser::ArgParser(std::string program, std::string usage, std::string description)
    : program_(std::move(program)), usage_(std::move(usage)), description_(std::move(description)) {
  flag("help", "show this help and exit");
}

void ArgParser::option(const std::string& name, const std::string& value_name,
                       const std::string& help, const std::string& def) {
  if (!specs_.count(name)) order_.push_back(name);
  specs_[name] = Spec{value_name, help, def, true, false};
}

void ArgParser::repeated(const std::string& name, const std::string& value_name,
                         const std::string& help) {
  if (!specs_.count(name)) order_.push_back(name);
  specs_[name] = Spec{value_name, help, "", true, true};
}

void ArgParser::flag(const std::string& name, const std::string& help) {
  if (!specs_.count(name)) order_.push_back(name);
  specs_[name] = Spec{"", help, "", false, false};
}

bool ArgParser::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      if (positional_.size() >= max_positionals_)
        throw UsageError(cat("unexpected argument '", a, "' (see --help)"));
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    bool inline_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    auto it = specs_.find(name);
    if (it == specs_.end()) throw UsageError(cat("unknown option --", name, " (see --help)"));
    const Spec& s = it->second;
    if (!s.takes_value) {
      if (inline_value) throw UsageError(cat("option --", name, " takes no value"));
      values_[name].push_back("1");
      if (name == "help") {
        std::cout << help();
        return false;
      }
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= argc)
        throw UsageError(cat("option --", name, " needs a value (", s.value_name, ")"));
      value = argv[++i];
    }
    if (!s.repeated && values_.count(name))
      throw UsageError(cat("option --", name, " given more than once"));
    values_[name].push_back(value);
  }
  return true;
}

bool ArgParser::has(const std::string& name) const {
  return values_.count(name) > 0;
}

std::string ArgParser::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second.back();
  auto s = specs_.find(name);
  return s == specs_.end() ? std::string() : s->second.def;
}

std::string ArgParser::require(const std::string& name) const {
  if (!has(name)) throw UsageError(cat("option --", name, " is required (see --help)"));
  return get(name);
}

double ArgParser::get_double(const std::string& name, double lo, double hi) const {
  const std::string v = get(name);
  double d = 0;
  if (!parse_number(v, d)) throw UsageError(cat("option --", name, ": '", v, "' is not a number"));
  if (d < lo || d > hi)
    throw UsageError(cat("option --", name, ": ", v, " is outside [", lo, ", ", hi, "]"));
  return d;
}

long long ArgParser::get_int(const std::string& name, long long lo, long long hi) const {
  const std::string v = get(name);
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || end != v.c_str() + v.size() || errno == ERANGE)
    throw UsageError(cat("option --", name, ": '", v, "' is not a whole number"));
  if (n < lo || n > hi)
    throw UsageError(cat("option --", name, ": ", v, " is outside [", lo, ", ", hi, "]"));
  return n;
}

std::string ArgParser::get_choice(const std::string& name,
                                  const std::vector<std::string>& choices) const {
  const std::string v = get(name);
  if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
    std::string allowed;
    for (const auto& c : choices) allowed += (allowed.empty() ? "" : "|") + c;
    throw UsageError(cat("option --", name, ": '", v, "' is not one of ", allowed));
  }
  return v;
}

const std::vector<std::string>& ArgParser::get_all(const std::string& name) const {
  static const std::vector<std::string> none;
  auto it = values_.find(name);
  return it == values_.end() ? none : it->second;
}

std::string ArgParser::help() const {
  std::string out = cat("usage: ", program_, " ", usage_, "\n\n", description_, "\n\noptions:\n");
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    std::string left = "  --" + name + (s.takes_value ? " " + s.value_name : "");
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "\n" + std::string(28, ' ');
    out += left + s.help;
    if (!s.def.empty()) out += " (default " + s.def + ")";
    if (s.repeated) out += " (repeatable)";
    out += "\n";
  }
  return out;
}

int run_main(const std::string& program, const std::function<int()>& body, int usage_status) {
  auto report = [&](std::string msg) {
    for (char& c : msg)
      if (c == '\n' || c == '\r') c = ' ';
    while (!msg.empty() && msg.back() == ' ') msg.pop_back();
    std::cerr << program << ": error: " << msg << std::endl;
  };
  try {
    return body();
  } catch (const UsageError& e) {
    report(e.what());
    return usage_status;
  } catch (const std::exception& e) {
    report(e.what());
  }
  return 1;
}

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) {
  g_interrupted = true;
}
}  // namespace

bool wait_for_interrupt(double duration_s) {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_interrupted) {
    if (duration_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= duration_s)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

}  // namespace motionslam
