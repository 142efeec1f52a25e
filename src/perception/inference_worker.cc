// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "inference_worker.h"

#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <exception>
#include <future>
#include <utility>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/core/timing.h"

namespace motionslam::perception_detail {

InferenceWorker::InferenceWorker(ObjectDetector* detector, SemanticSegmenter* segmenter,
                                 bool parallel, int nice)
    : detector_(detector), segmenter_(segmenter), parallel_(parallel), nice_(nice) {
  thread_ = std::thread([this] { loop(); });
}

InferenceWorker::~InferenceWorker() {
  {
    std::lock_guard<std::mutex> lk(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void InferenceWorker::submit(uint64_t frame, double t, const cv::Mat& bgr) {
  Job job{frame, t, bgr.clone()};
  {
    std::lock_guard<std::mutex> lk(mutex_);
    pending_ = std::move(job);
  }
  wake_.notify_one();
}

std::optional<InferenceResult> InferenceWorker::take() {
  std::lock_guard<std::mutex> lk(mutex_);
  if (!error_.empty()) {
    const std::string e = std::move(error_);
    error_.clear();
    throw Error(e);
  }
  if (!latest_) return std::nullopt;
  std::optional<InferenceResult> r = std::move(latest_);
  latest_.reset();
  return r;
}

void InferenceWorker::drain() {
  std::unique_lock<std::mutex> lk(mutex_);
  done_.wait(lk, [this] { return !pending_ && !busy_; });
}

void InferenceWorker::loop() {
  pthread_setname_np(pthread_self(), "ms-infer");  // visible in top, perf and gdb
  // Linux keeps a nice value per thread: this one (and the threads it starts) yield to tracking.
  // Raising it needs no privilege; a failure leaves the thread as it was.
  // Never lowered: a process already at a higher nice value keeps it (as root a lower one would
  // raise the thread above tracking).
  if (nice_ > 0) {
    const id_t tid = static_cast<id_t>(syscall(SYS_gettid));
    errno = 0;
    const int now = getpriority(PRIO_PROCESS, tid);
    if (errno == 0 && nice_ > now) (void)setpriority(PRIO_PROCESS, tid, nice_);
  }
  std::unique_lock<std::mutex> lk(mutex_);
  for (;;) {
    wake_.wait(lk, [this] { return stop_ || pending_; });
    if (stop_) return;
    Job job = std::move(*pending_);
    pending_.reset();
    busy_ = true;
    lk.unlock();
    InferenceResult r;
    std::string error;
    try {
      r = infer_frame(detector_, segmenter_, parallel_, job.bgr, job.t);
      r.frame = job.frame;
    } catch (const std::exception& e) {
      error = cat("inference (frame at t=", format_number(job.t), "): ", e.what());
    }
    lk.lock();
    busy_ = false;
    if (error.empty())
      latest_ = std::move(r);
    else
      error_ = std::move(error);
    done_.notify_all();
  }
}

InferenceResult infer_frame(ObjectDetector* detector, SemanticSegmenter* segmenter, bool parallel,
                            const cv::Mat& bgr, double t) {
  InferenceResult r;
  r.t = t;
  auto segment = [&]() {
    Stopwatch sw;
    cv::Mat m = segmenter->segment(bgr, t);
    r.segmenter_ms = sw.elapsed_ms();
    return m;
  };
  std::future<cv::Mat> seg;
  if (segmenter && detector && parallel) seg = std::async(std::launch::async, segment);
  if (detector) {
    Stopwatch sw;
    r.detections = detector->detect(bgr, t);
    r.detector_ms = sw.elapsed_ms();
  }
  if (seg.valid())
    r.segmentation = seg.get();
  else if (segmenter)
    r.segmentation = segment();
  return r;
}

}  // namespace motionslam::perception_detail
