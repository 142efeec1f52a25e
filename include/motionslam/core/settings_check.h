// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Warnings about a loaded settings file that are not errors: keys in ORB-SLAM2's own sections
/// (the `Camera` and `ORBextractor` sections, and top-level keys such as `ThDepth` and
/// `DepthMapFactor`) that the schema does not know. ORB-SLAM2 files share those sections with
/// us, so an unknown key there is most likely misspelt (`ORBextractor.nFeature`) and its default
/// is used instead. Keys of ORB-SLAM2's other sections (the `Viewer` section) stay silent;
/// unknown keys of our own sections are errors already (Settings::load).

#include <string>
#include <vector>

namespace motionslam {

class Settings;

/// One message per suspicious ignored key, naming the file, the key and, when a known key is
/// close, the one it probably meant: "FILE: unknown key ORBextractor.nFeature is ignored and
/// its default used (did you mean ORBextractor.nFeatures?)".
std::vector<std::string> settings_warnings(const Settings& s);

/// The warnings as YAML comment lines ("# warning: ...\n"), "" when there are none.
std::string settings_warnings_as_comments(const Settings& s);

}  // namespace motionslam
