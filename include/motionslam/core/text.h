// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Small text helpers for messages and files: "did you mean ...?" suggestions, exact numbers.

#include <string>
#include <vector>

namespace motionslam {

/// Case-insensitive Levenshtein distance.
size_t edit_distance(const std::string& a, const std::string& b);

/// " (did you mean X?)" for the candidate closest to `key` (also compared without a trailing
/// unit suffix such as "_mps"), or "" when none is close (within max(3, |key| / 3) edits).
std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates);

/// The shortest text that reads back (strtod) to exactly `v`, in plain decimal notation for
/// 1e-5 <= |v| < 1e16 (so "100000", "1700000000.033333", "0.5"), scientific otherwise; "nan",
/// "inf", "-inf" for non-finite values.
std::string format_number(double v);

/// Parses the whole of `text` as a finite number (no surrounding spaces, no "nan"/"inf").
/// Returns false, leaving `out` unspecified, otherwise.
bool parse_number(const std::string& text, double& out);

}  // namespace motionslam
