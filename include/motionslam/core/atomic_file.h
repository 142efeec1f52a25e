// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Atomic output: a file appears complete under its final name or not at all. The content is
/// written to a temporary file in the same folder (same extension, so that cv::imwrite picks the
/// format), which is renamed over the target on success and removed on failure.

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace motionslam {

/// Calls `write(tmp_path)`, which must create tmp_path, then renames tmp_path to `path`.
/// If `write` throws, the temporary file is removed and the exception propagates; `path` is
/// untouched. Throws Error when the rename fails.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string& tmp_path)>& write);

/// Writes `content` to `path` atomically (text or binary bytes). Throws Error on I/O failure.
void write_text_atomically(const std::string& path, const std::string& content);

/// cv::imwrite, atomically; `params` as for cv::imwrite. Throws Error when OpenCV cannot encode
/// or write the image.
void write_image_atomically(const std::string& path, const cv::Mat& image,
                            const std::vector<int>& params = {});

}  // namespace motionslam
